//! The arm planner (issues 13–14, planner side): `--objective arm` for `plan`, `bench` and
//! `track`.
//!
//! 1. **Arm-aware grid** ([`costs`]): for every live point the configuration the tracker
//!    would hold there, its reach, link clearance and disturbance map, in the core's
//!    [`spacearm_core::colony::ArmCosts`] table (built here: the colony may not use the
//!    tracking stack).
//! 2. **Attitude-aware colony**: the colony ranks and rewards every ant's whole path by
//!    length + point costs + weight · the composed predicted base rotation
//!    ([`spacearm_core::colony::Colony::step_arm`]).
//! 3. **Check by the tracker**: the candidates are the best-scored distinct paths the runs
//!    met (the best after every iteration, the last iteration's ants), the best paths through
//!    every live point within the bound ([`crate::planner::dp_through_paths`]), the additive
//!    DP at [`ADDITIVE_LADDER`]'s scales and the length objective's own path, those no longer
//!    than [`ArmWeights::length_bound`] × the shortest path (the exact grid optimum, always
//!    a candidate). The best-scored [`SCREENED`] are screened by the arm law at 0.1 s from
//!    the nearest start; the best screened few get the start-posture look-ahead
//!    ([`choose_start`]) and then the tracker itself at the tracking period from the start it
//!    chose (what `track` runs): the least tracked final drift is the plan.
pub mod additive;
mod colony;
pub mod compare;
pub mod costs;
pub mod ground;
mod look;
pub mod report;

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use spacearm_core::colony::{Fixed, Float};
use spacearm_core::kinematics::{ArmShapes, BasePose, JointVector, Model};
use spacearm_core::params::{Algorithm, KernelKind};
use spacearm_core::reference::HostPath;
use spacearm_core::tracking::{
    ArmLawConfig, ArmScene, InitialConfig, Obstacle, Placement, TrackerConfig, solve_initial,
};

use crate::error::CliError;
use crate::planner::{Outcome, Prepared, Request, outcome_of, run as run_length};

use crate::scene_file::Workspace;
use crate::tracking::{home_pose, place_obstacles};
/// Most distinct best-paths-through-a-point (within the length bound) taken as candidates.
pub const ARM_CORRIDORS: usize = 256;

/// Scales of the arm terms of the additive DP's candidates (1: the additive objective).
pub const ADDITIVE_LADDER: [f64; 6] = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];

/// Most candidates the quick screen looks at (48 on the paper scene: 1.047°, 96: 0.994°).
pub const SCREENED: usize = 96;

use colony::arm_colony;
pub use compare::{Compared, compare};
pub use costs::{ArmTable, HOST_ARM_LIVE, HostArmCosts, build_table};

/// The arm objective's weights (the scene's `[objective]` table; defaults documented in
/// docs/armplan.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmWeights {
    /// Scene length units charged per degree of predicted composed base rotation.
    pub attitude_per_deg: f64,
    /// Scene length units charged per point whose configuration is a whole band too close.
    pub clearance_weight: f64,
    /// Width of the clearance band above the requirement (m).
    pub band_m: f64,
    /// Candidate paths checked by the tracker's look-ahead.
    pub candidates: usize,
    /// Longest accepted path, as a multiple of the shortest path (the grid optimum).
    pub length_bound: f64,
    /// Colony runs of the portfolio (seeds `seed`, `seed + 1`, ...).
    pub runs: usize,
}

impl ArmWeights {
    /// The defaults.
    pub const DEFAULT: ArmWeights = ArmWeights {
        attitude_per_deg: 0.5,
        clearance_weight: 1.0,
        band_m: 0.05,
        candidates: 4,
        length_bound: 1.10,
        runs: 4,
    };
}

impl Default for ArmWeights {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Everything the arm planner needs besides the grid.
pub struct ArmContext<'a> {
    /// The arm.
    pub model: &'a Model<f64>,
    /// The scene placed in the inertial frame.
    pub placement: Placement<f64>,
    /// The arm's shapes against the placed obstacles.
    pub scene: ArmScene<'a, f64>,
    /// The clearance every body keeps (m).
    pub required: f64,
    /// The nearest solution at the start (the branch every point's configuration is on).
    pub q_start: JointVector<f64>,
    /// The arm law.
    pub law: ArmLawConfig<f64>,
    /// Tracker settings of the look-ahead (its period is [`StartConfig::look_dt`]).
    pub config: TrackerConfig<f64>,
    /// Time held at the goal (s).
    pub hold: f64,
    /// The weights.
    pub weights: ArmWeights,
}

/// The placement of `workspace` and the obstacles it places (owned by the caller, borrowed
/// by [`ArmContext::new`]).
pub fn placed(
    file: &crate::scene_file::SceneFile,
    workspace: &Workspace,
) -> Result<(Placement<f64>, Vec<Obstacle<f64>>), CliError> {
    let rot = Matrix3::from_fn(|i, j| workspace.rotation[i][j]);
    let placement = Placement::new_checked(workspace.scale, Vector3::from(workspace.origin), rot)
        .map_err(|e| file.workspace_error(&e.to_string()))?;
    let obstacles = place_obstacles(file, &placement);
    Ok((placement, obstacles))
}

impl<'a> ArmContext<'a> {
    /// The context of `p`'s scene at `placement` (obstacles already placed).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        p: &Prepared,
        model: &'a Model<f64>,
        shapes: &'a ArmShapes<f64>,
        placement: Placement<f64>,
        obstacles: &'a [Obstacle<f64>],
        config: TrackerConfig<f64>,
        hold: f64,
        weights: ArmWeights,
    ) -> Result<Self, CliError> {
        let file = &p.file;
        let fail = |e: spacearm_core::tracking::TrackError| {
            CliError::input(format!("{}: {e}", file.path.display()))
        };
        let required = file.scene.params().clearance * placement.scale();
        let scene = ArmScene::new_checked(shapes, obstacles, required).map_err(fail)?;
        let s = p.grid.world(p.grid.start());
        let first = placement.to_inertial(&Vector3::new(s.x, s.y, s.z));
        // The start must be within reach before any configuration is solved there (the same
        // check and message as `track`'s).
        spacearm_core::tracking::check_reach(
            model,
            &BasePose::identity(),
            &[first],
            crate::tracking::REACH_FRACTION,
        )
        .map_err(|e| file.workspace_error(&e.to_string()))?;
        let q_start = solve_initial(
            model,
            &BasePose::identity(),
            &home_pose(),
            &first,
            &InitialConfig::reference(),
        )
        .map_err(|e| file.workspace_error(&e.to_string()))?
        .q;
        Ok(ArmContext {
            model,
            placement,
            scene,
            required,
            q_start,
            law: ArmLawConfig::reference(),
            config,
            hold,
            weights,
        })
    }
}

/// One candidate path.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Moves from the start.
    pub moves: Vec<u8>,
    /// Exact length (scene units).
    pub length: f64,
    /// Arm score beyond the length ([`spacearm_core::colony::ArmCosts::extra`]).
    pub extra: f64,
    /// Predicted composed base rotation from the disturbance maps (deg).
    pub map_rotation_deg: f64,
    /// The look-ahead's predicted final drift (deg), when checked and feasible.
    pub look_ahead_deg: Option<f64>,
    /// The final drift (deg) of the tracker at the tracking period from the look-ahead's
    /// start posture, when checked and clear.
    pub tracked_deg: Option<f64>,
    /// Whether this is the length objective's own path.
    pub is_length_plan: bool,
    /// Whether this is the shortest path (the grid optimum).
    pub is_shortest: bool,
}

/// What the arm planner chose.
pub struct ArmPlan {
    /// The chosen path, as any planner's outcome (`history`: the arm colony's best length
    /// after each iteration).
    pub outcome: Outcome,
    /// The chosen candidate.
    pub chosen: Candidate,
    /// The length objective's path.
    pub length_plan: Outcome,
    /// The shortest path's length (the grid optimum, scene units): the length bound's
    /// reference.
    pub shortest_length: f64,
    /// Candidates met / checked by the look-ahead.
    pub candidates: (usize, usize),
    /// The table's build figures.
    pub unreachable: u32,
    /// Points with a clearance cost.
    pub penalised: u32,
    /// Table build time (ms).
    pub table_ms: f64,
    /// The table.
    pub table: Box<HostArmCosts>,
    /// The first run's own result (seed `req.seed`), before the tracker's screening.
    pub colony: Option<ColonyResult>,
}

/// The arm colony's own result for the request's seed: what the firmware's
/// `PLAN … objective=arm` line reports (`plan --json`: `arm_planner.colony`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColonyResult {
    /// The seed.
    pub seed: u64,
    /// Exact length (scene units).
    pub length: f64,
    /// The path's hash (the `PLAN` line's).
    pub hash: u64,
    /// Waypoints, start and goal included.
    pub waypoints: usize,
}

/// Plans `req` on `p` under the arm objective (module docs). The length bound is taken
/// against the shortest path, the exact grid optimum.
pub fn plan_arm(p: &Prepared, req: &Request, ctx: &ArmContext<'_>) -> Result<ArmPlan, CliError> {
    let length_plan = run_length(p, req)?;
    let mut table = build_table(ctx, p)?;
    // The best paths through every live point within the length bound of the grid optimum
    // (the first is the optimum itself): the bound's reference, and short candidates.
    let (corridors, shortest_length) = shortest_paths(p, ctx.weights.length_bound, ARM_CORRIDORS)?;
    let shortest = corridors
        .first()
        .ok_or_else(|| CliError::internal("no grid optimum"))?
        .clone();
    let bound = ctx.weights.length_bound * shortest_length;
    table
        .costs
        .set_length_cap(bound)
        .map_err(|e| CliError::internal(e.to_string()))?;
    let t = std::time::Instant::now();
    let mut met: Vec<Vec<u8>> = Vec::new();
    let (mut history, mut best_iteration, mut colony_best) = (Vec::new(), 0, Vec::new());
    // A portfolio of runs (seeds `seed`, `seed + 1`, ...): the first one's history and
    // result are reported.
    for r in 0..ctx.weights.runs {
        let req = Request {
            seed: req.seed.wrapping_add(r as u64),
            ..*req
        };
        let run = match (req.method, req.kernel) {
            (Algorithm::Optimal, _) => continue,
            (m, KernelKind::Fixed) => arm_colony::<Fixed>(p, m, &req, &table.costs)?,
            (m, KernelKind::Float) => arm_colony::<Float>(p, m, &req, &table.costs)?,
        };
        if r == 0 {
            (history, best_iteration) = (run.history, run.best_iteration);
            colony_best = run.best;
        }
        push_distinct(&mut met, run.met);
    }
    let weight = ctx.weights.attitude_per_deg * 180.0 / std::f64::consts::PI;
    // The additive DP on the arm score, its arm terms scaled down step by step (shorter
    // paths, fewer arm terms): one candidate per rung.
    let ladder = ADDITIVE_LADDER
        .iter()
        .filter_map(|&k| additive::additive_optimum(p, &table.costs, weight, k));
    push_distinct(&mut met, ladder.chain(corridors.into_iter().skip(1)));
    let length_moves = moves_of(p, &length_plan.points);
    push_distinct(&mut met, [length_moves.clone()]);
    met.retain(|m| *m != shortest);
    met.insert(0, shortest);
    let mut cands: Vec<Candidate> = met
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut c = candidate(p, &table.costs, m, *m == length_moves);
            c.is_shortest = i == 0;
            c
        })
        .collect();
    // The grid optimum first (always checked), then by score.
    cands[1..].sort_by(|a, b| (a.length + a.extra).total_cmp(&(b.length + b.extra)));
    // Screen every candidate within the bound (at most SCREENED, best scores first), then
    // the full start-posture look-ahead on the best screened few.
    let within: Vec<usize> = (0..cands.len())
        .filter(|&i| cands[i].is_shortest || cands[i].length <= bound)
        .take(SCREENED)
        .collect();
    let screens: Vec<Option<f64>> = within
        .par_iter()
        .map(|&i| ctx.world_screen(p, &cands[i].moves))
        .collect();
    let mut order: Vec<(usize, f64)> = within
        .iter()
        .zip(&screens)
        .filter_map(|(&i, s)| s.map(|d| (i, d)))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut picked: Vec<usize> = order
        .iter()
        .take(ctx.weights.candidates)
        .map(|&(i, _)| i)
        .collect();
    if !picked.contains(&0) {
        picked.push(0);
    }
    let checked = within.len();
    let looks: Vec<Option<(f64, Option<f64>)>> = picked
        .par_iter()
        .map(|&i| ctx.world_look_and_track(p, &cands[i].moves))
        .collect();
    for (&i, l) in picked.iter().zip(looks) {
        cands[i].look_ahead_deg = l.map(|l| l.0.to_degrees());
        cands[i].tracked_deg = l.and_then(|l| l.1).map(f64::to_degrees);
    }
    let chosen = cands
        .iter()
        .filter(|c| c.tracked_deg.is_some())
        .min_by(|a, b| a.tracked_deg.total_cmp_opt(&b.tracked_deg))
        .or(cands.first())
        .cloned()
        .ok_or_else(|| CliError::internal("no candidate path"))?;
    let path = HostPath::from_moves(&p.grid, &chosen.moves)
        .ok_or_else(|| CliError::internal("the chosen path is not a valid grid path"))?;
    let colony = HostPath::from_moves(&p.grid, &colony_best).map(|path| ColonyResult {
        seed: req.seed,
        length: path.length(),
        hash: path.hash(&p.grid),
        waypoints: path.points().len(),
    });
    let millis = t.elapsed().as_secs_f64() * 1e3 + table.build_ms;
    let outcome = outcome_of(p, &path, best_iteration, history, millis);
    Ok(ArmPlan {
        outcome,
        chosen,
        length_plan,
        shortest_length,
        candidates: (cands.len(), checked),
        unreachable: table.unreachable,
        penalised: table.penalised,
        table_ms: table.build_ms,
        table: table.costs,
        colony,
    })
}

/// The best paths through every live point within `bound` × the grid optimum (at most
/// `max`; the first is the optimum itself) and the optimum's exact length: the reference of
/// the length bound.
pub fn shortest_paths(
    p: &Prepared,
    bound: f64,
    max: usize,
) -> Result<(Vec<Vec<u8>>, f64), CliError> {
    let corridors = crate::planner::dp_through_paths(p, bound, max)?;
    let shortest = corridors
        .first()
        .ok_or_else(|| CliError::internal("no grid optimum"))?;
    let length = spacearm_core::path::exact_length(&p.grid, shortest);
    Ok((corridors, length))
}

/// Appends the paths of `more` not yet in `met`.
fn push_distinct(met: &mut Vec<Vec<u8>>, more: impl IntoIterator<Item = Vec<u8>>) {
    for c in more {
        if !met.contains(&c) {
            met.push(c);
        }
    }
}

trait OptCmp {
    fn total_cmp_opt(&self, other: &Self) -> std::cmp::Ordering;
}

impl OptCmp for Option<f64> {
    fn total_cmp_opt(&self, other: &Self) -> std::cmp::Ordering {
        self.unwrap_or(f64::INFINITY)
            .total_cmp(&other.unwrap_or(f64::INFINITY))
    }
}

fn candidate(p: &Prepared, costs: &HostArmCosts, moves: &[u8], is_length_plan: bool) -> Candidate {
    let length = spacearm_core::path::exact_length(&p.grid, moves);
    let q = costs.rotation(&p.grid, moves);
    Candidate {
        moves: moves.to_vec(),
        length,
        extra: costs.extra(&p.grid, moves),
        map_rotation_deg: f64::from(spacearm_core::colony::rotation_angle(&q)).to_degrees(),
        look_ahead_deg: None,
        tracked_deg: None,
        is_length_plan,
        is_shortest: false,
    }
}

/// The offsets of a path given by its points.
fn moves_of(p: &Prepared, points: &[u32]) -> Vec<u8> {
    points
        .windows(2)
        .filter_map(|w| {
            (0..p.grid.offsets().count())
                .find(|&o| p.grid.target(w[0], o) == w[1] && p.grid.mask(w[0]) >> o & 1 == 1)
                .map(|o| o as u8)
        })
        .collect()
}

/// The planner's side of an arm plan, for a command's JSON (`"planner"`).
pub fn planner_json(ap: &ArmPlan, scale: f64) -> serde_json::Value {
    serde_json::json!({
        "objective": "arm",
        "length_plan_length_m": ap.length_plan.length * scale,
        "length_plan_hash": ap.length_plan.hash_hex(),
        "shortest_length_m": ap.shortest_length * scale,
        "length_ratio_to_shortest": ap.outcome.length / ap.shortest_length,
        "chosen_is_length_plan": ap.chosen.is_length_plan,
        "chosen_is_shortest": ap.chosen.is_shortest,
        "map_rotation_deg": ap.chosen.map_rotation_deg,
        "score_extra": ap.chosen.extra,
        "look_ahead_drift_deg": ap.chosen.look_ahead_deg,
        "tracked_drift_deg": ap.chosen.tracked_deg,
        "candidates_met": ap.candidates.0,
        "candidates_checked": ap.candidates.1,
        "unreachable_points": ap.unreachable,
        "penalised_points": ap.penalised,
        "table_ms": ap.table_ms,
        "colony": ap.colony.map(|c| serde_json::json!({
            "seed": c.seed,
            "length": c.length,
            "length_m": c.length * scale,
            "hash": format!("{:016x}", c.hash),
            "waypoints": c.waypoints,
        })),
    })
}
