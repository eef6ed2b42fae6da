//! Tracking tests (issue 5): a free-space segment within the error bounds, a path through the
//! stretched (singular) arm handled by the damping, zero momentum along a whole simulation
//! checked body by body (`momentum.rs`), the reach check, and the numerics the tracker
//! stands on (`numerics.rs`).

mod momentum;
mod numerics;

use nalgebra::{Matrix3, Vector3};
use spacearm_core::kinematics::{BasePose, JointVector, Model};
use spacearm_core::tracking::{
    InitialConfig, Placement, Sample, Segment, TrackError, Tracker, TrackerConfig, check_reach,
    reach_bound, shoulder, solve_initial,
};
use spacearm_tests::kinematics_ref::reference_model;

fn home() -> JointVector<f64> {
    host_sim::commands::track::home_pose()
}

/// Follows `points` from rest (base at the origin, initial solve from the home pose), holds
/// `hold` seconds at the last one, and returns the samples and the final error.
fn follow<'m>(
    model: &'m Model<f64>,
    config: TrackerConfig<f64>,
    points: &[Vector3<f64>],
    hold: f64,
) -> (Vec<Sample<f64>>, f64, Tracker<'m, f64>) {
    let base = BasePose::identity();
    let init = solve_initial(
        model,
        &base,
        &home(),
        &points[0],
        &InitialConfig::reference(),
    )
    .expect("initial solve");
    assert!(init.residual <= 1e-10, "initial residual {}", init.residual);
    let mut t = Tracker::new(model, config, init.q, base).expect("tracker");
    let mut samples = Vec::new();
    for w in points.windows(2) {
        t.line_to(w[0], w[1]).expect("segment");
        for _ in 0..t.segment_steps() {
            samples.push(t.step().expect("step"));
        }
    }
    let goal = *points.last().unwrap();
    t.set_segment(Segment::hold(goal, hold).unwrap());
    for _ in 0..t.segment_steps() {
        samples.push(t.step().expect("hold step"));
    }
    let fk = model.forward(&t.base(), &t.q());
    let final_error = (goal - fk.end_effector.position).norm();
    (samples, final_error, t)
}

fn all_finite(s: &Sample<f64>) -> bool {
    s.q.iter()
        .chain(s.qdot.iter())
        .chain(s.base.position.iter())
        .chain(s.base.orientation.coords.iter())
        .chain(s.position.iter())
        .chain(s.base_twist.iter())
        .all(|x| x.is_finite())
        && s.error.is_finite()
        && s.dls_rate_norm.is_finite()
}

fn within_limits(model: &Model<f64>, q: &JointVector<f64>) -> bool {
    q.iter()
        .zip(model.params().limits.iter())
        .all(|(&x, l)| x > l.lower && x < l.upper)
}

#[test]
fn straight_segment_in_free_space_is_tracked_within_the_error_bounds() {
    let m = reference_model();
    // 0.66 m across the front of the arm, 2.1-2.3 m from the shoulder.
    let a = Vector3::new(2.2, -0.3, 1.1);
    let b = Vector3::new(2.0, 0.3, 0.8);
    let cfg = TrackerConfig::reference();
    let (samples, final_error, t) = follow(&m, cfg, &[a, b], 1.0);
    let max_error = samples.iter().map(|s| s.error).fold(0.0, f64::max);
    println!(
        "straight segment: {} samples, max error {max_error:.3e} m, final {final_error:.3e} m",
        samples.len()
    );
    assert!(samples.iter().all(all_finite));
    assert!(max_error <= 1e-3, "max error {max_error}");
    assert!(final_error <= 1e-4, "final error {final_error}");
    assert!(within_limits(&m, &t.q()));
    // The reference really travels the segment, and never faster than the speed bound.
    let first = samples.first().unwrap().reference;
    let last = samples.last().unwrap().reference;
    assert!((first - a).norm() < 1e-12 && (last - b).norm() < 1e-12);
    let fastest = samples
        .windows(2)
        .map(|w| (w[1].reference - w[0].reference).norm() / cfg.dt)
        .fold(0.0, f64::max);
    assert!(
        fastest <= cfg.speed * (1.0 + 1e-9),
        "reference speed {fastest}"
    );
    assert!(fastest >= cfg.speed * 0.99, "reference speed {fastest}");
    // Without feedback and feed-forward the arm would not move: the motion is real.
    let moved = (samples.last().unwrap().position - samples[0].position).norm();
    assert!((moved - (b - a).norm()).abs() < 1e-4, "moved {moved}");
}

#[test]
fn path_through_the_stretched_arm_is_damped_without_nan_or_rate_blow_up() {
    let m = reference_model();
    let base = BasePose::identity();
    // The stretched arm (q = 0) is singular; its tip is the one point at full reach.
    let stretched = m
        .forward(&base, &JointVector::zeros())
        .end_effector
        .position;
    let s = shoulder(&m, &base);
    assert!(((stretched - s).norm() - reach_bound(&m)).abs() < 1e-12);
    let a = s + Vector3::new(0.6, 0.0, 2.7);
    let c = s + Vector3::new(-0.5, 0.4, 2.6);
    let mut cfg = TrackerConfig::reference();
    // Let the damped least squares speak for itself: no rate limiter, no secondary task.
    cfg.rate_limits = [50.0; 7];
    cfg.posture_gain = 0.0;
    cfg.limit_zone = 0.0;
    cfg.abort_error = 1.0;
    let (samples, final_error, t) = follow(&m, cfg, &[a, stretched, c], 2.0);
    let damped: Vec<&Sample<f64>> = samples.iter().filter(|s| s.lambda_squared > 0.0).collect();
    let min_w = samples
        .iter()
        .map(|s| s.manipulability)
        .fold(f64::INFINITY, f64::min);
    let max_rate = samples.iter().map(|s| s.dls_rate_norm).fold(0.0, f64::max);
    let max_error = samples.iter().map(|s| s.error).fold(0.0, f64::max);
    println!(
        "singular path: min manipulability {min_w:.3e} m^3 (w0 {}), {} damped samples, \
         max |qdot| {max_rate:.4} rad/s, max error {max_error:.4} m, final {final_error:.2e} m",
        cfg.damping_w0,
        damped.len()
    );
    assert!(
        samples.iter().all(all_finite),
        "NaN or infinity in a sample"
    );
    assert!(
        min_w < cfg.damping_w0 / 10.0,
        "did not get near the singularity"
    );
    assert!(!damped.is_empty(), "damping never engaged");
    // The damped inverse obeys |J+ v| <= |v| / (2 lambda) at every damped sample.
    for s in &damped {
        let bound = s.command.norm() / (2.0 * s.lambda_squared.sqrt());
        assert!(
            s.dls_rate_norm <= bound * (1.0 + 1e-9),
            "{} > {bound}",
            s.dls_rate_norm
        );
    }
    assert!(max_rate < 2.0, "joint rates blew up: {max_rate} rad/s");
    // The reach point is not exactly reachable once the base recoils: an error appears there,
    // and the arm recovers once the path comes back inside.
    assert!(
        max_error > 1e-4,
        "expected a saturation error at full reach"
    );
    assert!(final_error <= 1e-4, "final error {final_error}");
    assert!(within_limits(&m, &t.q()));
}

#[test]
fn waypoint_beyond_reach_is_refused_with_a_typed_error() {
    let m = reference_model();
    let base = BasePose::identity();
    let s = shoulder(&m, &base);
    let reach = reach_bound(&m);
    assert!((reach - 3.16).abs() < 1e-12, "reach {reach}");
    let near = s + Vector3::new(2.0, 0.0, 0.5);
    let far = s + Vector3::new(3.0, 0.0, 1.0);
    let ok = check_reach(&m, &base, &[near], 0.9).expect("within reach");
    assert!((ok.max_distance - (near - s).norm()).abs() < 1e-12);
    match check_reach(&m, &base, &[near, far], 0.9) {
        Err(TrackError::BeyondReach {
            waypoint,
            distance,
            limit,
        }) => {
            assert_eq!(waypoint, 1);
            assert!((f64::from(distance) - 10f64.sqrt()).abs() < 1e-5);
            assert!((f64::from(limit) - 0.9 * 3.16).abs() < 1e-5);
        }
        other => panic!("expected BeyondReach, got {other:?}"),
    }
    let msg = check_reach(&m, &base, &[far], 0.9).unwrap_err().to_string();
    assert!(msg.contains("beyond reach"), "{msg}");
    assert!(matches!(
        check_reach(&m, &base, &[Vector3::new(f64::NAN, 0.0, 0.0)], 0.9),
        Err(TrackError::NonFiniteWaypoint(0))
    ));
    assert!(matches!(
        check_reach(&m, &base, &[near], 1.5),
        Err(TrackError::BadConfig(_))
    ));
    // The paper scene at 1 m per unit is far out of reach.
    let big = Placement::new_checked(1.0, Vector3::zeros(), Matrix3::identity()).unwrap();
    let p = big.to_inertial(&Vector3::new(21.0, 14.0, 1.0));
    assert!(matches!(
        check_reach(&m, &base, &[p], 0.9),
        Err(TrackError::BeyondReach { .. })
    ));
}
