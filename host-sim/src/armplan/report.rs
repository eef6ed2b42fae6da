//! What `plan --objective arm` adds to its report: the planner's figures, the *predicted*
//! tracking figures of the chosen path (the arm-law tracker itself at the look-ahead's
//! 0.1 s period, from the chosen start posture: a prediction, not the 0.01 s run of
//! `track`), and the comparison with the additive DP and the shortest path.

use serde::Serialize;
use spacearm_core::tracking::{StartConfig, TrackerConfig};

use super::{ArmContext, ArmPlan, ArmWeights, Compared, compare, placed, plan_arm};
use crate::error::CliError;
use crate::model_file::LoadedModel;
use crate::planner::{Outcome, Prepared, Request};
use crate::scene_file::Workspace;
use crate::tracking::{REACH_FRACTION, TrackSetup, track};

/// Time held at the goal by the prediction and the look-ahead (s), as `track`'s default.
pub const HOLD_S: f64 = 2.0;

/// The predicted tracking figures of a plan.
#[derive(Clone, Debug, Serialize)]
pub struct Predicted {
    /// Always true: these come from the coarse look-ahead run, not from `track`.
    pub predicted: bool,
    /// The prediction's control period (s).
    pub period_s: f64,
    /// Final base rotation (deg).
    pub base_attitude_drift_deg: f64,
    /// Largest base rotation along the run (deg).
    pub max_base_attitude_drift_deg: f64,
    /// Final rotation vector by inertial axis (deg).
    pub base_attitude_drift_axis_deg: [f64; 3],
    /// Smallest link clearance (m).
    pub min_link_clearance_m: Option<f64>,
}

/// The arm keys of `plan --json`.
#[derive(Clone, Debug, Serialize)]
pub struct ArmKeys {
    /// The planner's own figures (`"planner"` of `track`).
    pub arm_planner: serde_json::Value,
    /// Predicted tracking figures (module docs); `None` when the prediction refuses the path.
    pub arm_prediction: Option<Predicted>,
    /// The arm colony, the additive DP, the shortest path and the length colony on the same
    /// table and look-ahead.
    pub arm_comparison: Vec<Compared>,
    /// The weights used.
    pub arm_weights: WeightsJson,
}

/// [`ArmWeights`] as reported.
#[derive(Clone, Debug, Serialize)]
pub struct WeightsJson {
    /// Scene units per degree.
    pub attitude_weight: f64,
    /// Scene units per point a band too close.
    pub clearance_weight: f64,
    /// Band (m).
    pub clearance_band: f64,
    /// Candidates given the full look-ahead.
    pub candidates: usize,
    /// Length bound (× the shortest path, the grid optimum).
    pub length_bound: f64,
    /// Colony runs of the portfolio.
    pub runs: usize,
}

impl From<ArmWeights> for WeightsJson {
    fn from(w: ArmWeights) -> Self {
        WeightsJson {
            attitude_weight: w.attitude_per_deg,
            clearance_weight: w.clearance_weight,
            clearance_band: w.band_m,
            candidates: w.candidates,
            length_bound: w.length_bound,
            runs: w.runs,
        }
    }
}

/// The arm context `plan` plans with (and the ground's table is built for): the reference
/// tracker settings, [`HOLD_S`], the scene's weights.
pub fn plan_context<'a>(
    p: &Prepared,
    model: &'a LoadedModel,
    placement: spacearm_core::tracking::Placement<f64>,
    obstacles: &'a [spacearm_core::tracking::Obstacle<f64>],
) -> Result<ArmContext<'a>, CliError> {
    ArmContext::new(
        p,
        &model.model,
        &model.shapes,
        placement,
        obstacles,
        TrackerConfig::<f64>::reference(),
        HOLD_S,
        p.file.arm_weights,
    )
}

/// Plans `req` on `p` under the arm objective with `model`, and the keys of its report.
pub fn plan_with_report(
    p: &Prepared,
    req: &Request,
    model: &LoadedModel,
) -> Result<(Outcome, ArmKeys), CliError> {
    let file = &p.file;
    let workspace = file.workspace.unwrap_or(Workspace::PAPER);
    let (placement, obstacles) = placed(file, &workspace)?;
    let config = TrackerConfig::<f64>::reference();
    let ctx = plan_context(p, model, placement, &obstacles)?;
    let ap: ArmPlan = plan_arm(p, req, &ctx)?;
    let mut coarse = config;
    coarse.dt = StartConfig::<f64>::reference().look_dt;
    coarse.gain = coarse.gain.min(1.0 / coarse.dt);
    let setup = TrackSetup {
        model: &model.model,
        shapes: Some(&model.shapes),
        law: Some(ctx.law),
        config: coarse,
        hold: HOLD_S,
        reach_fraction: REACH_FRACTION,
    };
    let arm_prediction = track(&setup, file, &workspace, &ap.outcome.world)
        .ok()
        .map(|r| Predicted {
            predicted: true,
            period_s: coarse.dt,
            base_attitude_drift_deg: r.summary.base_attitude_drift_deg,
            max_base_attitude_drift_deg: r.summary.max_base_attitude_drift_deg,
            base_attitude_drift_axis_deg: r.summary.base_attitude_drift_axis_deg,
            min_link_clearance_m: r.summary.min_link_clearance.map(|m| m.0),
        });
    let keys = ArmKeys {
        arm_planner: super::planner_json(&ap, workspace.scale),
        arm_prediction,
        arm_comparison: compare(p, &ctx, &ap)?,
        arm_weights: file.arm_weights.into(),
    };
    Ok((ap.outcome, keys))
}
