//! The kinematics path: the model, its Jacobians, the tracker, the arm law and the arm
//! table's entries.

use nalgebra::Vector3;
use spacearm_core::kinematics::{ArmShapes, BaseBox, JOINTS, LinkCapsule};
use spacearm_core::kinematics::{
    BasePose, DampingRule, JointVector, KinematicState, Model, ModelParams, Vector6,
    damped_least_squares,
};
use spacearm_core::tracking::{
    ArmLawConfig, ArmPoints, ArmScene, InitialConfig, Obstacle, Placement, PointWeights,
    StartConfig, Tracker, TrackerConfig, choose_start, disturbance_map, settle, solve_initial,
};

/// Everything the kinematics path depends on.
#[derive(Clone, Copy, Debug)]
pub struct KinematicsInput {
    /// The arm.
    pub params: ModelParams<f64>,
    /// Base pose.
    pub base: BasePose<f64>,
    /// Joint angles.
    pub q: JointVector<f64>,
    /// Desired end-effector twist.
    pub xdot: Vector6<f64>,
    /// Damping threshold on manipulability.
    pub w0: f64,
    /// Damping at a singularity.
    pub lambda_max: f64,
    /// Tracking settings.
    pub tracker: TrackerConfig<f64>,
    /// Initial-configuration settings.
    pub initial: InitialConfig<f64>,
    /// Where the tracked line ends, relative to the start.
    pub line: Vector3<f64>,
    /// Control periods to track.
    pub periods: u32,
    /// Collision shapes of the arm (base box, link capsules).
    pub shapes: (BaseBox<f64>, [LinkCapsule<f64>; JOINTS]),
    /// One obstacle's vertices (inertial), near the tracked line.
    pub obstacle: [[f64; 3]; 8],
}

fn fold(s: &KinematicState<f64>) -> f64 {
    s.jstar.sum() + s.base_twist_per_qdot.sum() + s.hb.sum() + s.fk.end_effector.position.sum()
}

/// Model validation, evaluation (forward kinematics, Jacobians, momentum matrices,
/// Cholesky, J*) in `f64` and `f32`, and the damped least-squares solve.
pub fn kinematics(input: &KinematicsInput) -> f64 {
    let model = match Model::new_checked(input.params) {
        Ok(m) => m,
        Err(_) => return -1.0,
    };
    let mut acc = 0.0;
    let state = match model.evaluate(&input.base, &input.q) {
        Ok(s) => s,
        Err(_) => return -2.0,
    };
    acc += fold(&state);
    match DampingRule::new(input.w0, input.lambda_max) {
        Ok(rule) => match damped_least_squares(&state.jstar, &input.xdot, &rule) {
            Ok(sol) => acc += sol.qdot.sum() + sol.manipulability + sol.lambda_squared,
            Err(_) => acc -= 3.0,
        },
        Err(_) => acc -= 4.0,
    }
    acc += tracking(&model, input);
    acc += arm(&model, input);
    if let Ok(m32) = model.cast::<f32>() {
        let base = BasePose::<f32> {
            position: input.base.position.cast(),
            orientation: input.base.orientation.cast(),
        };
        if let Ok(s) = m32.evaluate(&base, &input.q.cast()) {
            acc += f64::from(s.jstar.sum());
        }
    }
    acc + Vector3::new(acc, 0.0, 0.0).norm()
}

/// The arm planner's table entry of one grid point (`tracking::arm_table`, as host-sim's
/// table build and the firmware call it), the scene placed at scale 1.
fn arm_table_entry<T: nalgebra::RealField + Copy>(
    model: &Model<T>,
    scene: &ArmScene<'_, T>,
    law: &ArmLawConfig<T>,
    cfg: &TrackerConfig<T>,
    q: &JointVector<T>,
    at: &Vector3<T>,
) -> f64 {
    let back = |x: T| nalgebra::try_convert::<T, f64>(x).unwrap_or(-1.0);
    let Ok(placement) =
        Placement::new_checked(T::one(), Vector3::zeros(), nalgebra::Matrix3::identity())
    else {
        return -30.0;
    };
    let weights = PointWeights {
        clearance_weight: T::one(),
        band: nalgebra::convert(0.05),
    };
    match ArmPoints::new_checked(model, &placement, scene, law, cfg, *q, weights) {
        Ok(points) => {
            let e = points.at(at);
            back(e.cost) + e.map.iter().fold(0.0, |a, &m| a + back(m))
        }
        Err(_) => -31.0,
    }
}

/// The tracking loop: initial configuration, a straight segment, bounded control periods.
fn tracking(model: &Model<f64>, input: &KinematicsInput) -> f64 {
    let mut acc = 0.0;
    let Ok(state) = model.evaluate(&input.base, &input.q) else {
        return -5.0;
    };
    let from = state.fk.end_effector.position;
    let to = from + input.line;
    if let Ok(init) = solve_initial(model, &input.base, &input.q, &to, &input.initial) {
        acc += init.residual + f64::from(init.iterations);
    }
    let Ok(mut tracker) = Tracker::new(model, input.tracker, input.q, input.base) else {
        return acc - 6.0;
    };
    if tracker.line_to(from, to).is_err() {
        return acc - 7.0;
    }
    for _ in 0..input.periods {
        match tracker.step() {
            Ok(sample) => acc += sample.error + sample.manipulability,
            Err(_) => return acc - 8.0,
        }
    }
    acc + tracker.time() + tracker.q().sum()
}

/// The arm law (clearance dampers, the constrained least squares, time scaling), the start
/// posture's swivel look-ahead, `settle`, the disturbance map and the arm planner's table
/// entry, in `f64` and `f32`.
pub fn arm(model: &Model<f64>, input: &KinematicsInput) -> f64 {
    let Ok(shapes) = ArmShapes::new_checked(input.shapes.0, input.shapes.1) else {
        return -20.0;
    };
    let mut acc = arm_in(model, &shapes, input);
    if let (Ok(m32), Ok(s32)) = (model.cast::<f32>(), shapes.cast::<f32>()) {
        acc += arm_in(&m32, &s32, input);
    }
    acc
}

fn arm_in<T: nalgebra::RealField + Copy>(
    model: &Model<T>,
    shapes: &ArmShapes<T>,
    input: &KinematicsInput,
) -> f64 {
    let cv = |x: f64| -> T { nalgebra::convert(x) };
    let back = |x: T| nalgebra::try_convert::<T, f64>(x).unwrap_or(-1.0);
    let mut verts = [Vector3::<T>::zeros(); 8];
    for (d, v) in verts.iter_mut().zip(input.obstacle.iter()) {
        *d = Vector3::new(cv(v[0]), cv(v[1]), cv(v[2]));
    }
    let Some(obstacle) = Obstacle::new_checked(&verts) else {
        return -21.0;
    };
    let obstacles = [obstacle];
    let Ok(scene) = ArmScene::new_checked(shapes, &obstacles, cv(0.015)) else {
        return -22.0;
    };
    let base = BasePose::<T> {
        position: input.base.position.map(cv),
        orientation: input.base.orientation.cast(),
    };
    let q = input.q.map(cv);
    let law = ArmLawConfig::<T>::reference();
    let cfg = TrackerConfig::<T>::reference();
    let Ok(state) = model.evaluate(&base, &q) else {
        return -23.0;
    };
    let from = state.fk.end_effector.position;
    let to = from + input.line.map(cv);
    let mut acc = 0.0;
    if let Ok(rule) = DampingRule::new(cfg.damping_w0, cfg.damping_lambda_max) {
        if let Ok(d) = disturbance_map(model, &law, &rule, &base, &q) {
            acc += back(d.sum());
        }
    }
    acc += arm_table_entry(model, &scene, &law, &cfg, &q, &to);
    let mut coarse = cfg;
    coarse.dt = cv(0.1);
    coarse.gain = cv(10.0);
    if let Ok(s) = settle(
        model,
        &coarse,
        &law,
        &scene,
        &q,
        &base,
        &base.orientation,
        &to,
        cv(0.2),
    ) {
        acc += back(s.residual) + f64::from(s.periods);
    }
    let path = [from, to];
    let mut start = StartConfig::<T>::reference();
    start.swivel_steps = 3;
    if let Ok(c) = choose_start(
        model,
        &coarse,
        &law,
        &scene,
        &base,
        &q,
        &path,
        cv(0.2),
        &start,
    ) {
        acc += back(c.predicted_drift) + f64::from(c.candidates.0);
    }
    let Ok(t) = Tracker::new(model, cfg, q, base) else {
        return acc - 24.0;
    };
    let Ok(mut t) = t.with_scene(scene, Some(law)) else {
        return acc - 25.0;
    };
    if t.line_to(from, to).is_err() {
        return acc - 26.0;
    }
    for _ in 0..input.periods {
        match t.step() {
            Ok(s) => acc += back(s.error) + back(s.time_scale),
            Err(_) => return acc - 27.0,
        }
    }
    acc
}
