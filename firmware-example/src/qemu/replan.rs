//! The scripted replanning scenario of `bin/replan.rs` (SPEC §8, issue 18).
//!
//! `scenes/moving/crossing-fw.toml`: the paper scene (tuned preset, its detour grid) with two
//! drifting boxes; the second turns back at 22 s, and the loop learns of it only at the next
//! update (the surprise). The loop is `host-sim simulate`'s (`host-sim/src/simulate/mod.rs`),
//! on the target's capacities: a cold timed plan of 30 colony iterations before `t = 0`,
//! then every 1 s the obstacles' true places and velocities, the core's [`Closed`] cut, a
//! warm replan of 5 iterations from the cut's end, and adoption. It prints the executed
//! motion's digest ([`LogHash`]), which `tests/tests/firmware_qemu.rs` compares with
//! `host-sim simulate scenes/moving/crossing-fw.toml`'s `executed_hash`. (The scene file's
//! numbers are typed in here again; that test is what keeps the two equal.)
//!
//! Measured between the instruction-count markers (`scripts/fw-insn-count.sh m4 --replan`):
//! segment 0 the cold plan, 1 the warm replan of the first update, 2 the warm replan of the
//! first update after the surprise.

use crate::capacity::{OBSTACLE_FACES, OBSTACLE_VERTICES};
use cortex_m_semihosting::hprintln;
use spacearm_core::colony::{ColonyConfig, Fixed, TimedAnts, TimedConfig};
use spacearm_core::geometry::ConvexPolyhedron;
use spacearm_core::law;
use spacearm_core::motion::{Change, Dynamic, MoverState, Movers, TimedPlan, Track};
use spacearm_core::params::Preset;
use spacearm_core::reference::{SMALL_ANTS, SMALL_MOVES, SmallGrid};
use spacearm_core::replan::{Adopted, Closed, LogHash, LoopConfig};

use super::FwError;
use super::measure::{spacearm_mark_begin, spacearm_mark_end};
use super::plan::load_paper_scene;
use crate::core_planner::{ColonyOf, CorePlanner, PlanError};
use crate::decimal::Decimal9;

/// The moving boxes: as many as the scene has, hulls of 6 faces.
pub type ReplanMovers = Movers<2, 6>;
/// The timed ants.
pub type ReplanAnts = TimedAnts<SMALL_ANTS, SMALL_MOVES>;
type Plan = TimedPlan<SMALL_MOVES>;

/// What the loop needs besides the planner (about 2 KB).
pub struct ReplanState {
    ants: ReplanAnts,
    movers: ReplanMovers,
    tracks: [Track; 2],
}

impl ReplanState {
    /// Empty; build it inside a `static`.
    pub const fn new() -> Self {
        ReplanState {
            ants: TimedAnts::new(),
            movers: Movers::new(),
            tracks: [Track::still(), Track::still()],
        }
    }
}

impl Default for ReplanState {
    fn default() -> Self {
        Self::new()
    }
}

/// The seed and `[aco] iterations` of `scenes/moving/crossing-fw.toml`.
const SEED: u64 = 1;
const COLD_ITERATIONS: u16 = 30;
/// Its `[motion] speed`, `[replan] period`, `iterations` and `surprise`, and the clearance.
const SPEED: f64 = 1.0;
const PERIOD: f64 = 1.0;
const ITERATIONS: u16 = 5;
const SURPRISE: f64 = 0.3;
const CLEARANCE: f64 = 0.3;
/// One colony iteration per 10 ms control period (host-sim's `ITERATION_SECONDS`).
const ITERATION_SECONDS: f64 = 0.01;
/// The update after which segment 2 is measured: the first after the change at 22 s.
const SURPRISE_UPDATE: u32 = 23;

/// A moving box: its lowest and highest corners at `t = 0`, its velocity, its change.
type Box3 = ([f64; 3], [f64; 3], [f64; 3], Option<Change>);

/// The two boxes, as in `crossing-fw.toml`.
fn boxes() -> [Box3; 2] {
    [
        ([8.0, 14.0, 1.0], [10.0, 16.0, 4.0], [0.0, -0.35, 0.0], None),
        (
            [14.0, -2.0, 1.0],
            [16.0, 0.0, 4.0],
            [0.0, 0.4, 0.0],
            Some(Change {
                at: 22.0,
                velocity: [0.0, -0.3, 0.0],
            }),
        ),
    ]
}

fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> [[f64; 3]; 8] {
    core::array::from_fn(|c| {
        let pick = |bit: usize, a: usize| if c >> bit & 1 == 0 { lo[a] } else { hi[a] };
        [pick(0, 0), pick(1, 1), pick(2, 2)]
    })
}

/// Any core refusal of the scripted scene (it is fixed, so none is expected).
fn fail<E>(_: E) -> FwError {
    FwError::Planner(PlanError::Grid)
}

/// The true tracks and the inflated hulls bound into `movers`. Not inlined: the hulls
/// (about 1.5 KB each) are on the stack only during this call.
#[inline(never)]
fn setup(grid: &SmallGrid, state: &mut ReplanState) -> Result<(), FwError> {
    let bad = fail::<spacearm_core::motion::MotionError>;
    state.movers.bind(grid, SPEED).map_err(bad)?;
    for (slot, (lo, hi, v, change)) in state.tracks.iter_mut().zip(boxes()) {
        // The board's hull capacities, as the static scene's: one instantiation of the hull
        // code in the image.
        let hull = ConvexPolyhedron::<OBSTACLE_VERTICES, OBSTACLE_FACES>::hull_of(&cuboid(lo, hi))
            .map_err(fail)?;
        state.movers.push(&hull.inflated(CLEARANCE)).map_err(bad)?;
        *slot = Track::new_checked(v, change.as_slice()).map_err(bad)?;
    }
    Ok(())
}

fn states_at(tracks: &[Track; 2], t: f64) -> [MoverState; 2] {
    tracks.each_ref().map(|m| MoverState {
        shift: m.displacement_at(t),
        velocity: m.velocity_at(t),
    })
}

/// Runs the colony's iterations (host-sim's `ColonyPlanner::iterate`).
fn iterate(
    grid: &SmallGrid,
    colony: &mut ColonyOf<Fixed>,
    movers: &ReplanMovers,
    ants: &mut ReplanAnts,
) -> Option<Plan> {
    for _ in 0..colony.config().iterations {
        let p = colony.step_timed(grid, movers, ants).ok()?;
        if p.done {
            break;
        }
    }
    colony.best_timed(ants)
}

/// The cold plan (host-sim's `ColonyPlanner::cold`).
fn cold(
    grid: &SmallGrid,
    colony: &mut ColonyOf<Fixed>,
    state: &mut ReplanState,
    origin: u32,
    start: u32,
) -> Option<Plan> {
    let mut config = ColonyConfig::improved(Preset::Tuned);
    config.iterations = COLD_ITERATIONS;
    let timed = TimedConfig::DEFAULT;
    let ants = &mut state.ants;
    colony
        .start_timed(grid, &config, SEED, &timed, ants, origin, start)
        .ok()?;
    iterate(grid, colony, &state.movers, ants)
}

/// A warm replan (host-sim's `ColonyPlanner::warm`).
fn warm(
    grid: &SmallGrid,
    colony: &mut ColonyOf<Fixed>,
    state: &mut ReplanState,
    origin: u32,
    start: u32,
) -> Option<Plan> {
    let ants = &mut state.ants;
    if colony
        .restart_timed(grid, ants, origin, start, ITERATIONS)
        .is_err()
    {
        return cold(grid, colony, state, origin, start);
    }
    iterate(grid, colony, &state.movers, ants)
}

fn add(hash: &mut LogHash, grid: &SmallGrid, w: &spacearm_core::motion::Waypoint) {
    let p = grid.world(w.point);
    hash.add(w.arrive, w.depart, [p.x, p.y, p.z]);
}

/// Runs the scenario, printing `REPLAN` lines and the summary.
pub fn run(planner: &mut CorePlanner<Fixed>, state: &mut ReplanState) -> Result<(), FwError> {
    load(planner)?;
    let (grid, colony) = planner.grid_and_colony().map_err(FwError::Planner)?;
    setup(grid, state)?;
    closed_loop(grid, colony, state)
}

/// Loads the paper scene on its detour grid. Not inlined: the deepest call (the grid build)
/// is then not below the loop's frame.
#[inline(never)]
fn load(planner: &mut CorePlanner<Fixed>) -> Result<(), FwError> {
    load_paper_scene(planner, Preset::Tuned.heuristic()).map_err(FwError::Planner)
}

/// The closed loop (host-sim's `simulate`).
#[inline(never)]
fn closed_loop(
    grid: &SmallGrid,
    colony: &mut ColonyOf<Fixed>,
    state: &mut ReplanState,
) -> Result<(), FwError> {
    let bad = fail::<spacearm_core::motion::MotionError>;
    let latency = f64::from(ITERATIONS) * ITERATION_SECONDS;
    let cfg = LoopConfig::new_checked(PERIOD, latency, SURPRISE).map_err(bad)?;
    let timing = *state.movers.timing();
    let straight = (grid.world(grid.goal()) - grid.world(grid.start())).norm();
    let limit = 10.0 * law::duration(straight, SPEED) + 10.0 * PERIOD;
    state
        .movers
        .predict(0.0, &states_at(&state.tracks, 0.0))
        .map_err(bad)?;
    let before = timing.bucket_at_or_after(PERIOD);
    state.movers.guard(SURPRISE, before, PERIOD).map_err(bad)?;
    spacearm_mark_begin();
    let first = cold(grid, colony, state, grid.start(), 0);
    spacearm_mark_end();
    hprintln!("REPLAN t=0 cold plan={}", first.is_some());
    let mut closed: Closed<SMALL_MOVES> = Closed::new(first, grid.start(), cfg);
    let mut hash = LogHash::new();
    let mut last = None;
    let mut measured = false;
    for n in 1..=limit as u32 {
        let t = f64::from(n) * PERIOD;
        if closed.is_final(grid, &timing, t) {
            break;
        }
        state
            .movers
            .predict(t, &states_at(&state.tracks, t))
            .map_err(bad)?;
        let before = closed.guard_before(&timing, t);
        state.movers.guard(SURPRISE, before, PERIOD).map_err(bad)?;
        let Some(req) = closed.cut(grid, &state.movers, t) else {
            break;
        };
        for w in closed.committed(grid, &timing) {
            add(&mut hash, grid, &w);
        }
        let mark = n == 1 || (!measured && n >= SURPRISE_UPDATE);
        if mark {
            spacearm_mark_begin();
        }
        let plan = warm(grid, colony, state, req.origin, req.start);
        if mark {
            spacearm_mark_end();
            measured |= n >= SURPRISE_UPDATE;
            hprintln!("REPLAN t={} warm measured", n);
        }
        match closed.adopt(grid, &state.movers, plan.as_ref()) {
            Adopted::Replanned => {}
            Adopted::KeptOld => hprintln!("REPLAN t={} kept the previous plan", n),
            Adopted::Held => hprintln!("REPLAN t={} no safe plan: holding", n),
        }
    }
    for w in closed.waypoints(grid, &timing) {
        add(&mut hash, grid, &w);
        last = Some(w);
    }
    let reached = last.is_some_and(|w| w.point == grid.goal());
    let arrival = last.map_or(0.0, |w| w.arrive);
    let s = closed.stats();
    hprintln!(
        "REPLAN scene=crossing-fw seed={} reached={} time_s={} replans={} late={} held={} executed_hash={:016x}",
        SEED,
        reached,
        Decimal9(arrival),
        s.replans,
        s.late,
        s.held,
        hash.finish()
    );
    if reached {
        Ok(())
    } else {
        Err(FwError::PlanFailed(SEED))
    }
}
