//! The arm planner's inputs besides the grid: the objective's weights (the scene's
//! `[objective]` table) and the context every step reads (the arm, the placed scene, the
//! nearest start configuration, the law and the tracker's settings), built once per plan.

use nalgebra::{Matrix3, Vector3};
use spacearm_core::kinematics::{ArmShapes, BasePose, JointVector, Model};
use spacearm_core::tracking::{
    ArmLawConfig, ArmScene, InitialConfig, Obstacle, Placement, TrackerConfig, solve_initial,
};

use crate::error::CliError;
use crate::planner::Prepared;
use crate::scene_file::Workspace;
use crate::tracking::{home_pose, place_obstacles};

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
