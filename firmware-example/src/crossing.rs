//! The scripted replanning scenario (SPEC §8, issue 18) over the link: the loopback of a
//! ground station that watches the moving obstacles and sends their places and velocities
//! every `[replan] period` as mover update frames ([`crate::protocol::MoverUpdate`]), to the
//! control loop ([`Controller`]) over the [`ReplanPlanner`].
//!
//! `scenes/moving/crossing-fw.toml`: the paper scene (tuned preset, its detour grid) with two
//! drifting boxes; the second turns back at 22 s, and the loop learns of it only at the next
//! update (the surprise). The scene file's numbers are typed in here again;
//! `tests/tests/firmware_qemu.rs` (the `replan` image on the M4F) and
//! `tests/tests/replan_link.rs` (this loop on the host) keep the two equal by comparing the
//! executed motion's digest with `host-sim simulate scenes/moving/crossing-fw.toml`'s.
//!
//! The ground's clock is the control loop's: one [`Controller::run_period`] is
//! [`CONTROL_PERIOD_S`], so the update of second `n` arrives after the replan of second
//! `n − 1` has run its periods. Its frames go through the same receiver and decoder as every
//! other command.

use embedded_hal::digital::OutputPin;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::geometry::ConvexPolyhedron;
use spacearm_core::law;
use spacearm_core::motion::{Change, MoverState, Track};

use crate::app::{AppError, Controller};
use crate::capacity::{MOVERS, OBSTACLE_FACES, OBSTACLE_VERTICES};
use crate::core_planner::PlanError;
use crate::link::MemLink;
use crate::protocol::{
    Algorithm, EncodeError, EncodeScratch, FRAME_OVERHEAD, MoverUpdate, PlanRequest, PlanState,
    Preset, msg_type,
};
use crate::replan_planner::{CONTROL_PERIOD_S, Outcome, ReplanConfig, ReplanPlanner};

/// The link of the scenario: room for an update frame in, a waypoints and a status frame out
/// (the ground drains it every period).
pub type CrossingLink = MemLink<256, 512>;

/// The longest frame the ground sends (a mover update of [`MOVERS`] movers), with its
/// delimiter.
const GROUND_WIRE: usize =
    cobs::max_encoding_length(FRAME_OVERHEAD + crate::protocol::movers::layout::MAX_LEN) + 1;
/// The control loop of the scenario.
pub type CrossingController<'c, 'p, B> = Controller<'c, ReplanPlanner<'p>, B, &'c mut CrossingLink>;

/// Updates of the shortened run (the `replan` image with feature `replan-short`: the
/// Cortex-M3's check in CI).
pub const SHORT_UPDATES: u32 = 2;

/// The seed and `[aco] iterations` of `crossing-fw.toml`.
pub const SEED: u64 = 1;
const COLD_ITERATIONS: u16 = 30;
/// Its `[motion] speed`, `[replan] period`, `iterations` and `surprise`, and the clearance.
const SPEED: f64 = 1.0;
const PERIOD: f64 = 1.0;
const WARM_ITERATIONS: u16 = 5;
/// Its `[replan] ants_per_period` (0: a whole colony iteration per control period).
const ANTS_PER_PERIOD: u8 = 2;
const SURPRISE: f64 = 0.3;
const CLEARANCE: f64 = 0.3;

/// The loop's numbers of `crossing-fw.toml`.
pub fn config() -> Result<ReplanConfig, PlanError> {
    let ants = ColonyConfig::for_algorithm(REQUEST.algorithm, REQUEST.preset).ants;
    let iterations = (COLD_ITERATIONS, WARM_ITERATIONS);
    ReplanConfig::new_checked(SPEED, PERIOD, SURPRISE, iterations, (ants, ANTS_PER_PERIOD))
}

/// Control periods of the cold plan: its iterations, each `⌈ants / ANTS_PER_PERIOD⌉`
/// periods (one with `ANTS_PER_PERIOD` 0).
fn cold_periods() -> u32 {
    let ants = ColonyConfig::for_algorithm(REQUEST.algorithm, REQUEST.preset).ants;
    let slices = match ANTS_PER_PERIOD {
        0 => 1,
        k => ants.div_ceil(u16::from(k)),
    };
    u32::from(COLD_ITERATIONS) * u32::from(slices)
}

/// The start request the ground sends: improved colony, tuned preset, the scene's seed.
pub const REQUEST: PlanRequest = PlanRequest {
    seed: SEED,
    algorithm: Algorithm::Improved,
    preset: Preset::Tuned,
};

/// A moving box: its lowest and highest corners at `t = 0`, its velocity, its change.
type Box3 = ([f64; 3], [f64; 3], [f64; 3], Option<Change>);

/// The two boxes, as in `crossing-fw.toml`.
fn boxes() -> [Box3; MOVERS] {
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

/// The true motion of the boxes (what the ground station observes).
pub fn tracks() -> Result<[Track; MOVERS], PlanError> {
    let mut out: [Track; MOVERS] = core::array::from_fn(|_| Track::still());
    for (slot, (_, _, v, change)) in out.iter_mut().zip(boxes()) {
        *slot = Track::new_checked(v, change.as_slice()).map_err(PlanError::Motion)?;
    }
    Ok(out)
}

/// Binds the boxes' hulls, inflated by the clearance, to the planner's loaded scene. Not
/// inlined: the hulls (about 1.5 KB) are on the stack only during this call.
#[inline(never)]
pub fn bind(planner: &mut ReplanPlanner<'_>) -> Result<(), PlanError> {
    let mut hulls: heapless::Vec<_, MOVERS> = heapless::Vec::new();
    for (lo, hi, _, _) in boxes() {
        // The board's hull capacities, as the static scene's: one instantiation of the hull
        // code in the image.
        let hull = ConvexPolyhedron::<OBSTACLE_VERTICES, OBSTACLE_FACES>::hull_of(&cuboid(lo, hi))
            .map_err(|_| PlanError::Grid)?;
        let _ = hulls.push(hull.inflated(CLEARANCE));
    }
    planner.bind_movers(&hulls)
}

/// What the scenario tells its host (the image prints lines and brackets the measured
/// segments; the host test collects).
pub trait Hooks {
    /// The work of update `n` (0: the start and its cold plan) begins: its frame is sent
    /// next.
    fn begin(&mut self, _n: u32) {}
    /// That work ended (after the period that finished it).
    fn end(&mut self, _n: u32) {}
    /// The cold plan is ready (`found`: a plan, or holding at the start).
    fn cold(&mut self, _found: bool) {}
    /// The replan of the update at second `n` ended as `planner.outcome()` says.
    fn replanned(&mut self, _n: u32, _planner: &ReplanPlanner<'_>) {}
}

/// The ground station: the true motion it observes and its encoder (about 1.2 KB; keep it
/// in a static on the target).
pub struct Ground {
    tracks: [Track; MOVERS],
    scratch: EncodeScratch,
    wire: [u8; GROUND_WIRE],
}

impl Ground {
    /// Observing nothing yet ([`Ground::observe`]).
    pub const fn new() -> Self {
        Ground {
            tracks: [Track::still(), Track::still()],
            scratch: EncodeScratch::new(),
            wire: [0; GROUND_WIRE],
        }
    }

    /// Observes the boxes' true motion ([`tracks`]). Not inlined: its temporaries are not
    /// on the loop's stack.
    #[inline(never)]
    pub fn observe(&mut self) -> Result<(), PlanError> {
        self.tracks = tracks()?;
        Ok(())
    }

    /// Encodes the message whose payload `emit` writes (the two this ground sends, not
    /// [`crate::protocol::encode_command`]'s every command: less flash) and queues it.
    #[inline(never)]
    fn send(
        &mut self,
        link: &mut CrossingLink,
        ty: u8,
        emit: impl FnOnce(&mut [u8]) -> Result<usize, EncodeError>,
    ) -> Result<(), RunError> {
        let len = emit(self.scratch.payload_mut()).map_err(|_| RunError::Encode)?;
        let n = self
            .scratch
            .encode(ty, len, &mut self.wire)
            .map_err(|_| RunError::Encode)?;
        let bytes = self.wire.get(..n).ok_or(RunError::Encode)?;
        if link.inject(bytes) == n {
            Ok(())
        } else {
            Err(RunError::Link)
        }
    }

    /// The true places and velocities at `t`, as an update frame.
    fn update(&mut self, link: &mut CrossingLink, t: f64) -> Result<(), RunError> {
        let states = self.tracks.each_ref().map(|m| MoverState {
            shift: m.displacement_at(t),
            velocity: m.velocity_at(t),
        });
        let u = MoverUpdate::new_checked(t, &states).map_err(|_| RunError::Encode)?;
        self.send(link, msg_type::MOVER_UPDATE, |buf| u.emit(buf))
    }
}

impl Default for Ground {
    fn default() -> Self {
        Self::new()
    }
}

/// Why the scenario stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunError {
    /// The control loop failed.
    App(AppError),
    /// A command could not be encoded.
    Encode,
    /// The link's queue was full.
    Link,
    /// The controller refused a command or a frame (it counts them).
    Refused,
    /// The planner kept planning past the periods a replan may take.
    Stuck,
}

/// Runs periods until the planner stops planning (at most `limit`), draining what the
/// controller sends; returns how many.
#[inline(never)]
fn run_until_ready<B: OutputPin>(
    ctl: &mut CrossingController<'_, '_, B>,
    limit: u32,
) -> Result<u32, RunError> {
    let mut n = 0;
    loop {
        ctl.run_period().map_err(RunError::App)?;
        while ctl.link_mut().take().is_some() {}
        n += 1;
        if ctl.state() != PlanState::Planning {
            return Ok(n);
        }
        if n >= limit {
            return Err(RunError::Stuck);
        }
    }
}

/// The closed loop (the ground observing [`tracks`]): the update at `t = 0`, the start (the
/// cold plan), then an update every period until the arm is on its last move, the time limit
/// (ten times the straight line's time plus ten periods, host-sim's) or update `last` (a
/// shortened run: the executed motion then ends with the rest of the current plan). The
/// run's end is read from the planner (`ReplanPlanner::executed`).
#[inline(never)]
pub fn run<B: OutputPin, H: Hooks>(
    ctl: &mut CrossingController<'_, '_, B>,
    ground: &mut Ground,
    hooks: &mut H,
    last: u32,
) -> Result<(), RunError> {
    let grid = ctl.planner().grid();
    let straight = (grid.world(grid.goal()) - grid.world(grid.start())).norm();
    let limit = 10.0 * law::duration(straight, SPEED) + 10.0 * PERIOD;
    let per_update = (PERIOD / CONTROL_PERIOD_S) as u32;
    ground.update(ctl.link_mut(), 0.0)?;
    run_until_ready(ctl, 1)?;
    hooks.begin(0);
    ground.send(ctl.link_mut(), msg_type::START_PLAN, |buf| {
        REQUEST.emit(buf)
    })?;
    run_until_ready(ctl, cold_periods() + 1)?;
    hooks.end(0);
    hooks.cold(ctl.planner().outcome() == Some(Outcome::Cold(true)));
    for n in 1..=(limit as u32).min(last) {
        let t = f64::from(n) * PERIOD;
        hooks.begin(n);
        ground.update(ctl.link_mut(), t)?;
        run_until_ready(ctl, per_update)?;
        hooks.end(n);
        if ctl.planner().is_finished() {
            break;
        }
        hooks.replanned(n, ctl.planner());
    }
    if ctl.stats().commands_rejected > 0 || ctl.stats().frames_rejected() > 0 {
        return Err(RunError::Refused);
    }
    Ok(())
}
