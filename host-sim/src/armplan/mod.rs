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
//!
//! This file is that sequence ([`plan_arm`]); the weights and the context it reads are
//! `context.rs`, one candidate's figures and the candidate list `candidates.rs`.
pub mod additive;
mod candidates;
mod colony;
pub mod compare;
mod context;
pub mod costs;
pub mod ground;
mod look;
pub mod report;

use rayon::prelude::*;
use spacearm_core::colony::{Fixed, Float};
use spacearm_core::params::{Algorithm, KernelKind};
use spacearm_core::reference::HostPath;

use crate::error::CliError;
use crate::planner::{Outcome, Prepared, Request, outcome_of, run as run_length};

/// Most distinct best-paths-through-a-point (within the length bound) taken as candidates.
pub const ARM_CORRIDORS: usize = 256;

/// Scales of the arm terms of the additive DP's candidates (1: the additive objective).
pub const ADDITIVE_LADDER: [f64; 6] = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];

/// Most candidates the quick screen looks at (48 on the paper scene: 1.047°, 96: 0.994°).
pub const SCREENED: usize = 96;

pub use candidates::Candidate;
use candidates::{OptCmp, push_distinct};
use candidates::{candidate, moves_of};
use colony::arm_colony;
pub use compare::{Compared, compare};
pub use context::{ArmContext, ArmWeights, placed};
pub use costs::{ArmTable, HOST_ARM_LIVE, HostArmCosts, build_table};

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
