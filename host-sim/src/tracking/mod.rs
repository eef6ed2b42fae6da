//! The simulation behind `host-sim track` (issues 5, 13, 14), as library code: place a
//! planned path in the arm's workspace, solve the start, follow it with the core's tracker
//! (length law or arm law, start posture chosen by look-ahead for the latter), record every
//! sample and summarise. `commands::track` turns a [`TrackRun`] into the report, CSV and plot.

use nalgebra::Vector3;
use spacearm_core::kinematics::{ArmShapes, BasePose, JointVector, Model};
use spacearm_core::tracking::{
    ArmLawConfig, ArmScene, InitialConfig, Obstacle, Placement, ReachReport, Sample, Segment,
    StartChoice, StartConfig, TrackError, Tracker, TrackerConfig, check_reach, choose_start,
    solve_initial,
};

mod bounds;
mod summary;

use summary::summarise;
pub use summary::{Summary, trajectory_csv};

use crate::error::CliError;
use crate::scene_file::{SceneFile, Workspace};

/// Home pose the initial solve starts from (degrees): shoulder pitched 45° toward +x, elbow
/// bent 70°, wrist pitched 20°, roll joints at 0.
pub const HOME_POSE_DEG: [f64; 7] = [0.0, 45.0, 0.0, 70.0, 0.0, 20.0, 0.0];

/// [`HOME_POSE_DEG`] in radians.
pub fn home_pose() -> JointVector<f64> {
    JointVector::from(HOME_POSE_DEG.map(f64::to_radians))
}

/// Default fraction of the reach bound a waypoint may use.
pub const REACH_FRACTION: f64 = 0.9;

/// Every obstacle of `scene` (its own vertices, not inflated) in the inertial frame.
pub fn place_obstacles(scene: &SceneFile, placement: &Placement<f64>) -> Vec<Obstacle<f64>> {
    scene
        .scene
        .obstacles()
        .iter()
        .filter_map(|o| {
            let v: Vec<Vector3<f64>> = o
                .shape
                .vertices()
                .iter()
                .map(|p| placement.to_inertial(p))
                .collect();
            Obstacle::new_checked(&v)
        })
        .collect()
}

/// Everything one tracking run produced.
#[derive(Clone, Debug)]
pub struct TrackRun {
    /// Waypoints in the inertial frame (m).
    pub waypoints: Vec<Vector3<f64>>,
    /// Reach check.
    pub reach: ReachReport<f64>,
    /// Initial joint angles, solve iterations and residual (m) of the nearest solution.
    pub initial: (JointVector<f64>, u16, f64),
    /// The arm law's choice of start posture (`None` under the length law).
    pub start: Option<StartChoice<f64>>,
    /// One sample per control period.
    pub samples: Vec<Sample<f64>>,
    /// Final joint angles.
    pub final_q: JointVector<f64>,
    /// Final base pose.
    pub final_base: BasePose<f64>,
    /// Final end-effector position (m).
    pub final_position: Vector3<f64>,
    /// Summary figures.
    pub summary: Summary,
    /// The clearance every body had to keep (m): the scene's, scaled into the workspace.
    pub required_clearance_m: f64,
}

/// A tracking failure, said about what caused it: the placement about the scene's
/// `[workspace]` line, a setting about the setting, and a failure of the run itself about the
/// run (it depends on the scene's path and on the arm model together).
pub fn core_error(scene: &SceneFile, e: &TrackError) -> CliError {
    match e {
        TrackError::BeyondReach { .. }
        | TrackError::BadPlacement(_)
        | TrackError::NonFiniteWaypoint(_) => scene.workspace_error(&e.to_string()),
        TrackError::BadConfig(_) => CliError::input(e.to_string()),
        _ => CliError::input(format!(
            "{}: tracking this scene's path with the arm model: {e}",
            scene.path.display()
        )),
    }
}

/// Places `path` (scene units) by `workspace`, checks it against `reach_fraction` of the
/// reach, solves the initial configuration from [`HOME_POSE_DEG`] with the base held at the
/// origin, tracks every segment with `config` and the length law, and holds `hold` seconds
/// at the goal. The library entry point of `track --objective length` without the clearance
/// report; every failure is bad input (exit 2).
#[allow(clippy::too_many_arguments)]
pub fn track_path(
    model: &Model<f64>,
    scene: &SceneFile,
    workspace: &Workspace,
    path: &[[f64; 3]],
    config: &TrackerConfig<f64>,
    hold: f64,
    reach_fraction: f64,
) -> Result<TrackRun, CliError> {
    let setup = TrackSetup {
        model,
        shapes: None,
        law: None,
        config: *config,
        hold,
        reach_fraction,
    };
    track(&setup, scene, workspace, path)
}

/// Refuses, before any work, what [`track`] would refuse on `path` (scene units, placed by
/// `workspace`): a waypoint beyond `setup`'s reach, then more control periods than allowed.
/// The arm objective calls it on the length plan's path before its planner tracks many
/// candidates, so its refusals read as the length objective's.
pub fn check_work(
    setup: &TrackSetup<'_>,
    scene: &SceneFile,
    workspace: &Workspace,
    path: &[[f64; 3]],
) -> Result<(), CliError> {
    let placement = workspace.placement().map_err(|e| core_error(scene, &e))?;
    let waypoints: Vec<Vector3<f64>> = path
        .iter()
        .map(|p| placement.to_inertial(&Vector3::from(*p)))
        .collect();
    check_reach(
        setup.model,
        &BasePose::identity(),
        &waypoints,
        setup.reach_fraction,
    )
    .map_err(|e| core_error(scene, &e))?;
    bounds::check_samples(scene, &waypoints, &setup.config, setup.hold)
}

/// What [`track`] runs with.
#[derive(Clone, Copy, Debug)]
pub struct TrackSetup<'a> {
    /// The arm.
    pub model: &'a Model<f64>,
    /// Its collision shapes: with them every body's clearance is measured at every sample.
    pub shapes: Option<&'a ArmShapes<f64>>,
    /// The arm law (needs `shapes`); `None`: the length law.
    pub law: Option<ArmLawConfig<f64>>,
    /// Tracker settings.
    pub config: TrackerConfig<f64>,
    /// Time held at the goal (s).
    pub hold: f64,
    /// Share of the reach a waypoint may use.
    pub reach_fraction: f64,
}

/// [`track_path`] with the options of `setup`: the clearance of every body measured when
/// `setup.shapes` is given, the arm law when `setup.law` is.
pub fn track(
    setup: &TrackSetup<'_>,
    scene: &SceneFile,
    workspace: &Workspace,
    path: &[[f64; 3]],
) -> Result<TrackRun, CliError> {
    let model = setup.model;
    let placement = workspace.placement().map_err(|e| core_error(scene, &e))?;
    let waypoints: Vec<Vector3<f64>> = path
        .iter()
        .map(|p| placement.to_inertial(&Vector3::from(*p)))
        .collect();
    let base0 = BasePose::identity();
    let reach = check_reach(model, &base0, &waypoints, setup.reach_fraction)
        .map_err(|e| core_error(scene, &e))?;
    bounds::check_samples(scene, &waypoints, &setup.config, setup.hold)?;
    let first = *waypoints
        .first()
        .ok_or_else(|| CliError::internal("empty path"))?;
    let init = solve_initial(
        model,
        &base0,
        &home_pose(),
        &first,
        &InitialConfig::reference(),
    )
    .map_err(|e| core_error(scene, &e))?;
    let obstacles = place_obstacles(scene, &placement);
    let required = scene.scene.params().clearance * workspace.scale;
    let arm = match setup.shapes {
        Some(shapes) => Some(
            ArmScene::new_checked(shapes, &obstacles, required)
                .map_err(|e| core_error(scene, &e))?,
        ),
        None => None,
    };
    // The arm law starts from the swivel position its look-ahead predicts best.
    let start = match (&arm, &setup.law) {
        (Some(a), Some(law)) => Some(
            choose_start(
                model,
                &setup.config,
                law,
                a,
                &base0,
                &init.q,
                &waypoints,
                setup.hold,
                &StartConfig::reference(),
            )
            .map_err(|e| core_error(scene, &e))?,
        ),
        _ => None,
    };
    let q0 = start.map_or(init.q, |s| s.q);
    let mut tracker =
        Tracker::new(model, setup.config, q0, base0).map_err(|e| core_error(scene, &e))?;
    if let Some(a) = arm {
        tracker = tracker
            .with_scene(a, setup.law)
            .map_err(|e| core_error(scene, &e))?;
    }
    let mut samples = Vec::new();
    let fail = |e: TrackError| core_error(scene, &e);
    // The arm law may slow down along a segment (it then takes more periods than
    // `segment_steps`); the core refuses a run that stops for good (`Stalled`).
    let run_segment = |t: &mut Tracker<'_, f64>, out: &mut Vec<Sample<f64>>| {
        while !t.segment_finished() {
            out.push(t.step().map_err(fail)?);
        }
        Ok::<(), CliError>(())
    };
    for w in waypoints.windows(2) {
        tracker.line_to(w[0], w[1]).map_err(fail)?;
        run_segment(&mut tracker, &mut samples)?;
    }
    let goal = *waypoints.last().unwrap_or(&first);
    tracker.set_segment(Segment::hold(goal, setup.hold).map_err(fail)?);
    run_segment(&mut tracker, &mut samples)?;

    let final_q = tracker.q();
    let final_base = tracker.base();
    let fk_end = model.forward(&final_base, &final_q);
    let final_position = fk_end.end_effector.position;
    let fk_start = model.forward(&base0, &q0);
    let summary = summarise(
        model,
        &samples,
        &base0,
        &q0,
        (&final_base, &final_q),
        (goal - final_position).norm(),
        fk_start.end_effector.rotation,
        fk_end.end_effector.rotation,
        tracker.time(),
    );
    Ok(TrackRun {
        waypoints,
        reach,
        initial: (q0, init.iterations, init.residual),
        start,
        samples,
        final_q,
        final_base,
        final_position,
        summary,
        required_clearance_m: required,
    })
}
