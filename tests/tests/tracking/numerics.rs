//! The numerics the tracker stands on: placements, the exponential map, the position DLS,
//! the base integration's order, and the f32 build.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use spacearm_core::kinematics::{BasePose, JointVector, Model};
use spacearm_core::tracking::{
    InitialConfig, Placement, Segment, Tracker, TrackerConfig, exp_map, position_dls,
    position_rows, solve_initial,
};
use spacearm_tests::kinematics_ref::reference_model;

use super::*;

#[test]
fn placement_rejects_non_rotations_and_bad_scales() {
    let r = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let p = Placement::new_checked(0.05, Vector3::new(2.05, -0.55, 0.55), r).unwrap();
    let q = p.to_inertial(&Vector3::new(1.0, 4.0, 2.0));
    assert!((q - Vector3::new(2.15, -0.5, 0.75)).norm() < 1e-12);
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    for (scale, rot) in [
        (0.0, r),
        (-1.0, r),
        (f64::NAN, r),
        (0.05, mirror),
        (0.05, r * 1.01),
    ] {
        assert!(Placement::new_checked(scale, Vector3::zeros(), rot).is_err());
    }
}

#[test]
fn exponential_map_stays_unit_and_matches_the_rotation() {
    let q0: UnitQuaternion<f64> = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let w = Vector3::new(0.2, -0.4, 0.7);
    let mut q: UnitQuaternion<f64> = q0;
    for _ in 0..1000 {
        q = exp_map(&q, &w, 0.01);
    }
    let expect = UnitQuaternion::from_scaled_axis(w * 10.0) * q0;
    let norm: f64 = q.quaternion().norm();
    assert!((norm - 1.0).abs() < 1e-14);
    assert!(q.angle_to(&expect) < 1e-12, "{}", q.angle_to(&expect));
    // Tiny angles take the series branch and stay exact to first order.
    let tiny = exp_map(&q0, &Vector3::new(1e-9, 0.0, 0.0), 1.0);
    let angle: f64 = tiny.angle_to(&q0);
    assert!((angle - 1e-9).abs() < 1e-15);
}

#[test]
fn position_dls_is_exact_when_regular_and_keeps_the_secondary_task_out_of_the_task() {
    let m = reference_model();
    let rule = spacearm_core::kinematics::DampingRule::new(0.05, 0.05).unwrap();
    let q = JointVector::from([0.1, 0.7, -0.2, 1.4, 0.3, 0.5, -0.1]);
    let ks = m.evaluate(&BasePose::identity(), &q).unwrap();
    let j = position_rows(&ks.jstar);
    let xdot = Vector3::new(0.01, -0.02, 0.03);
    let z = JointVector::from([0.05, -0.02, 0.04, 0.0, 0.03, -0.01, 0.02]);
    let s = position_dls(&j, &xdot, &z, &rule).unwrap();
    assert_eq!(s.lambda_squared, 0.0);
    assert!((j * s.qdot - xdot).norm() < 1e-14);
    let plain = position_dls(&j, &xdot, &JointVector::zeros(), &rule).unwrap();
    // The secondary task only adds null-space motion.
    assert!((j * (s.qdot - plain.qdot)).norm() < 1e-14);
    assert!((s.qdot - plain.qdot).norm() > 1e-3);
    assert!(position_dls(&j, &Vector3::new(f64::NAN, 0.0, 0.0), &z, &rule).is_err());
}

#[test]
fn base_integration_converges_at_fourth_order() {
    let m = reference_model();
    let base = BasePose::identity();
    let q = JointVector::from([0.1, 0.7, -0.2, 1.4, 0.3, 0.5, -0.1]);
    let qdot = JointVector::from([0.4, -0.3, 0.5, 0.35, -0.4, 0.3, 0.2]);
    let reference = spacearm_core::tracking::advance(&m, &base, &q, &qdot, 1.0, 128).unwrap();
    let err = |n: u8| {
        let (b, qq) = spacearm_core::tracking::advance(&m, &base, &q, &qdot, 1.0, n).unwrap();
        assert_eq!(qq, reference.1, "joints are integrated exactly");
        b.orientation.angle_to(&reference.0.orientation)
            + (b.position - reference.0.position).norm()
    };
    let (e2, e4, e8) = (err(2), err(4), err(8));
    println!(
        "base integration error, 1 s at 0.3-0.5 rad/s: n=2 {e2:.2e}, n=4 {e4:.2e}, n=8 {e8:.2e}"
    );
    assert!(
        e4 > 0.0 && e2 / e4 > 12.0 && e4 / e8 > 12.0,
        "not fourth order: {e2} {e4} {e8}"
    );
}

#[test]
fn the_tracker_also_runs_in_f32() {
    let m64 = reference_model();
    let m: Model<f32> = m64.cast().unwrap();
    let base = BasePose::identity();
    let a = Vector3::new(2.2f32, -0.3, 1.1);
    let b = Vector3::new(2.0f32, 0.3, 0.8);
    let home: JointVector<f32> = home().map(|x| x as f32);
    let mut icfg = InitialConfig::<f32>::reference();
    icfg.tolerance = 1e-5;
    let init = solve_initial(&m, &base, &home, &a, &icfg).unwrap();
    let mut t = Tracker::new(&m, TrackerConfig::reference(), init.q, base).unwrap();
    t.line_to(a, b).unwrap();
    let mut max_error = 0.0f32;
    for _ in 0..t.segment_steps() {
        max_error = max_error.max(t.step().unwrap().error);
    }
    t.set_segment(Segment::hold(b, 1.0).unwrap());
    for _ in 0..t.segment_steps() {
        max_error = max_error.max(t.step().unwrap().error);
    }
    let end = (m.forward(&t.base(), &t.q()).end_effector.position - b).norm();
    println!("f32 straight segment: max error {max_error:.3e} m, final {end:.3e} m");
    assert!(max_error <= 1e-3 && end <= 1e-4, "{max_error} {end}");
}
