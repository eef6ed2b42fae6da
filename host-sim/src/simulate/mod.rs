//! `host-sim simulate`'s work: the closed loop of SPEC §8 against the true obstacle motion.
//!
//! Before `t = 0` the planner makes a full plan from the start against the obstacles'
//! places and velocities of `t = 0`. With replanning, every `[replan] period` it receives
//! their current places and velocities (velocity changes are learned only here: the
//! surprises), and the core's step-wise loop ([`Session`], the firmware's too) commits the
//! unit in progress, replans warm from its end (all of the replan's slices at once here),
//! and adopts or falls back. Without (`--no-replan`), the first
//! plan is executed as it is. Afterwards the executed motion is sampled against the true
//! motion ([`clearance`]).

pub mod clearance;
pub mod planner;

use crate::error::CliError;
use crate::scene_motion::Motion;
use clearance::{Body, Clearance, Executed, least_clearance};
use indicatif::ProgressBar;
use planner::{HostMovers, TimedPlanner};
use spacearm_core::law;
use spacearm_core::motion::{Dynamic, MoverState, Timing, Waypoint};
use spacearm_core::reference::{HOST_MOVES, HostGrid};
use spacearm_core::replan::{Adopted, LoopStats, Outcome, Session, SessionError, Update};
use spacearm_core::scene::Scene;
use std::time::Instant;

/// A run's time limit: ten times the straight line's time at full speed, plus ten periods.
pub fn time_limit(grid: &HostGrid, motion: &Motion) -> f64 {
    let straight = (grid.world(grid.goal()) - grid.world(grid.start())).norm();
    10.0 * law::duration(straight, motion.speed) + 10.0 * motion.loop_config.period
}

/// What a simulation did.
#[derive(Clone, Debug)]
pub struct SimRun {
    /// Every waypoint passed, start first.
    pub executed: Vec<Executed>,
    /// Whether the arm arrived at the goal.
    pub reached: bool,
    /// Arrival at the goal (s), or when the run stopped.
    pub time_s: f64,
    /// The loop's counts (all zero without replanning).
    pub stats: LoopStats,
    /// Ants dropped over the run.
    pub dropped: u64,
    /// Wall time of the plan before `t = 0` (ms).
    pub first_ms: f64,
    /// Wall time of each replan (ms).
    pub replan_ms: Vec<f64>,
    /// What the arm did that a reader should know (late replans, holds), one line each.
    pub events: Vec<String>,
    /// The least clearance along the executed motion.
    pub clearance: Clearance,
}

/// The true states of the moving obstacles at time `t`.
pub fn states_at(motion: &Motion, t: f64) -> Vec<MoverState> {
    motion
        .movers
        .iter()
        .map(|m| MoverState {
            shift: m.track.displacement_at(t),
            velocity: m.track.velocity_at(t),
        })
        .collect()
}

/// The moving obstacles bound to `grid` at the scene's speed.
pub fn movers_for(grid: &HostGrid, motion: &Motion) -> Result<Box<HostMovers>, CliError> {
    let mut m = Box::new(HostMovers::new());
    let bad = |e: spacearm_core::motion::MotionError| CliError::input(e.to_string());
    m.bind(grid, motion.speed).map_err(bad)?;
    for o in &motion.movers {
        m.push(&o.inflated).map_err(bad)?;
    }
    Ok(m)
}

/// Runs the closed loop (or, with `replan` false, the plan-once baseline): the core's
/// [`Session`], the same loop the firmware runs.
pub fn simulate(
    grid: &HostGrid,
    scene: &Scene,
    motion: &Motion,
    planner: &mut dyn TimedPlanner,
    replan: bool,
    bar: &ProgressBar,
) -> Result<SimRun, CliError> {
    let mut movers = movers_for(grid, motion)?;
    let timing = *movers.timing();
    let cfg = motion.loop_config;
    let limit = time_limit(grid, motion);
    let bad = |e: SessionError| CliError::internal(e.to_string());
    let mut session: Session<HOST_MOVES> = Session::new(cfg);
    let states = states_at(motion, 0.0);
    if replan {
        session
            .update(grid, &mut movers, planner, 0.0, &states)
            .map_err(bad)?;
    } else {
        // The baseline plans against the prediction of t = 0 without the surprise guard.
        let bad = |e: spacearm_core::motion::MotionError| CliError::internal(e.to_string());
        movers.predict(0.0, &states).map_err(bad)?;
    }
    let clock = Instant::now();
    if session
        .start(grid, &*movers, planner, grid.start())
        .map_err(bad)?
        .is_err()
    {
        session.hold(grid.start());
    }
    run_slices(&mut session, grid, &movers, planner)?;
    let first_ms = clock.elapsed().as_secs_f64() * 1e3;
    let mut events = Vec::new();
    if session.outcome() == Some(Outcome::Cold(false)) {
        events.push("t=0: no safe plan from the start: holding".to_string());
    }
    let mut log: Vec<Waypoint> = Vec::new();
    let mut replan_ms = Vec::new();
    let mut late = 0;
    for n in 1u32.. {
        let t = f64::from(n) * cfg.period;
        let Some(closed) = session.closed() else {
            break;
        };
        if !replan || t > limit || closed.is_final(grid, &timing, t) {
            break;
        }
        bar.set_position(u64::from(n));
        let clock = Instant::now();
        let update = session.update(grid, &mut movers, planner, t, &states_at(motion, t));
        let Update::Replanning(req) = update.map_err(bad)? else {
            break;
        };
        if let Some(c) = session.closed() {
            log.extend(c.committed(grid, &timing));
        }
        run_slices(&mut session, grid, &movers, planner)?;
        replan_ms.push(clock.elapsed().as_secs_f64() * 1e3);
        let where_ = fmt_point(grid, req.origin);
        if session.stats().late > late {
            events.push(format!(
                "t={t}: replan late: holding at {where_} until {:.3} s for it",
                timing.at(req.start)
            ));
        }
        late = session.stats().late;
        match session.outcome() {
            Some(Outcome::Replan(Adopted::KeptOld)) => {
                events.push(format!("t={t}: no new plan: kept the previous one"))
            }
            Some(Outcome::Replan(Adopted::Held)) => {
                events.push(format!("t={t}: no safe plan: holding at {where_}"))
            }
            _ => {}
        }
    }
    bar.finish_and_clear();
    if let Some(c) = session.closed() {
        log.extend(c.waypoints(grid, &timing));
    }
    let reached = log.last().is_some_and(|w| w.point == grid.goal());
    let mut executed: Vec<Executed> = log.iter().map(|w| executed(grid, w)).collect();
    let time_s = if reached {
        executed.last().map_or(0.0, |w| w.arrive)
    } else {
        // Held until the run stopped.
        let end = limit.max(executed.last().map_or(0.0, |w| w.arrive));
        if let Some(w) = executed.last_mut() {
            w.depart = end;
        }
        end
    };
    let clearance = clearance_of(&executed, scene, motion);
    Ok(SimRun {
        executed,
        reached,
        time_s,
        stats: session.stats(),
        dropped: planner.dropped(),
        first_ms,
        replan_ms,
        events,
        clearance,
    })
}

/// Steps the running plan or replan to its end (the host does all its slices at once).
fn run_slices(
    session: &mut Session<HOST_MOVES>,
    grid: &HostGrid,
    movers: &HostMovers,
    planner: &mut dyn TimedPlanner,
) -> Result<(), CliError> {
    while session.is_planning() {
        session
            .step(grid, movers, planner)
            .map_err(|e| CliError::internal(e.to_string()))?;
    }
    Ok(())
}

fn executed(grid: &HostGrid, w: &Waypoint) -> Executed {
    let p = grid.world(w.point);
    Executed {
        arrive: w.arrive,
        depart: w.depart,
        point: [p.x, p.y, p.z],
    }
}

fn fmt_point(grid: &HostGrid, g: u32) -> String {
    let p = grid.world(g);
    format!("({}, {}, {})", p.x, p.y, p.z)
}

/// The least clearance of `executed` against every obstacle of the scene, static and moving.
pub fn clearance_of(executed: &[Executed], scene: &Scene, motion: &Motion) -> Clearance {
    let still = spacearm_core::motion::Track::still();
    let mut bodies: Vec<Body<'_>> = Vec::new();
    // Static obstacles: their file indices are the ones no moving obstacle has.
    let mut file_index = (0..).filter(|i| !motion.movers.iter().any(|m| m.index == *i));
    for o in scene.obstacles() {
        let index = file_index.next().unwrap_or(0);
        bodies.push(Body {
            shape: &o.shape,
            track: &still,
            index,
        });
    }
    for m in &motion.movers {
        bodies.push(Body {
            shape: &m.shape,
            track: &m.track,
            index: m.index,
        });
    }
    least_clearance(executed, &bodies)
}

/// The timing of the scene's moves (for reports).
pub fn timing_of(grid: &HostGrid, motion: &Motion) -> Option<Timing> {
    let h0 = grid.frame()?.step()[0];
    Timing::of(grid.offsets(), h0, motion.speed).ok()
}
