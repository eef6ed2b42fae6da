//! The fallible decompositions: Cholesky and damped least squares.

use super::*;

#[test]
fn cholesky_reconstructs_random_spd_and_solves() {
    let mut rng = Rng::new(17);
    for _ in 0..100 {
        let a = SMatrix::<f64, 6, 6>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let spd = a * a.transpose() + SMatrix::<f64, 6, 6>::identity() * 0.1;
        let c = Cholesky::new(&spd).expect("SPD");
        let l = c.l();
        assert_eq!(
            l.upper_triangle(),
            SMatrix::<f64, 6, 6>::from_diagonal(&l.diagonal())
        );
        assert!(max_abs((l * l.transpose() - spd).iter().copied()) < 1e-12);
        let b = Vector6::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        assert!((spd * c.solve_vector(&b) - b).norm() < 1e-9);
        assert!(((c.determinant() - spd.determinant()) / spd.determinant()).abs() < 1e-9);
    }
}

#[test]
fn cholesky_rejects_non_spd_without_panicking() {
    let mut indefinite = SMatrix::<f64, 6, 6>::identity();
    indefinite[(3, 3)] = -1.0;
    assert_eq!(
        Cholesky::new(&indefinite).err(),
        Some(CholeskyError::NotPositiveDefinite { pivot: 3 })
    );
    let v = Vector6::<f64>::from_fn(|i, _| i as f64 + 1.0);
    let singular = v * v.transpose();
    assert!(matches!(
        Cholesky::new(&singular),
        Err(CholeskyError::NotPositiveDefinite { .. })
    ));
    assert!(Cholesky::new(&(-SMatrix::<f64, 6, 6>::identity())).is_err());
    let mut nan = SMatrix::<f64, 6, 6>::identity();
    nan[(2, 4)] = f64::NAN;
    assert_eq!(Cholesky::new(&nan).err(), Some(CholeskyError::NonFinite));
}

#[test]
fn damped_least_squares_is_exact_when_regular_and_bounded_when_singular() {
    let m = reference_model();
    let rule = DampingRule::new(0.05, 0.2).expect("valid rule");
    let mut rng = Rng::new(19);
    let mut undamped = 0;
    let (mut w_min, mut w_max) = (f64::INFINITY, 0.0_f64);
    for _ in 0..20 {
        let s = m
            .evaluate(&rng.base_pose(), &rng.regular_joints())
            .expect("evaluates");
        let xdot = Vector6::from_fn(|_, _| rng.uniform(-0.1, 0.1));
        let sol = damped_least_squares(&s.jstar, &xdot, &rule).expect("solves");
        w_min = w_min.min(sol.manipulability);
        w_max = w_max.max(sol.manipulability);
        if sol.lambda_squared == 0.0 {
            undamped += 1;
            assert!((s.jstar * sol.qdot - xdot).norm() < 1e-9);
        }
    }
    println!(
        "J* manipulability over 20 regular states: {w_min:.4} .. {w_max:.4}, {undamped} undamped"
    );
    assert!(
        undamped > 0,
        "no regular state was undamped: w0 is too high"
    );
    // Exactly singular (stretched arm): finite, and bounded by |xdot| / (2 lambda).
    let s = m
        .evaluate(&BasePose::identity(), &JointVector::zeros())
        .expect("evaluates");
    let xdot = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let sol = damped_least_squares(&s.jstar, &xdot, &rule).expect("solves");
    assert!(sol.qdot.iter().all(|x| x.is_finite()));
    assert!(sol.lambda_squared > 0.0);
    assert!(sol.qdot.norm() <= xdot.norm() / (2.0 * sol.lambda_squared.sqrt()) + 1e-12);
    // The rule: zero above w0, continuous at w0, lambda_max² at w = 0.
    assert_eq!(rule.damping_squared(0.06), 0.0);
    assert!(rule.damping_squared(0.05 - 1e-9) < 1e-15);
    assert!((rule.damping_squared(0.0) - 0.04).abs() < 1e-15);
    // Bad input is an error, not NaN.
    let bad = Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        damped_least_squares(&s.jstar, &bad, &rule).err(),
        Some(DlsError::NonFiniteInput)
    );
    assert!(DampingRule::new(0.0, 0.1).is_err());
    assert!(DampingRule::new(0.1, f64::NAN).is_err());
}
