//! Kinematics tests, each checking the core against something computed another way:
//! finite differences, momentum of every body, an independent standard-DH chain, the paper's
//! tables, and limit cases.

use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3, Vector6};
use spacearm_core::kinematics::{
    BasePose, Body, Cholesky, CholeskyError, DampingRule, DhRow, DlsError, JOINTS, JointVector,
    Model, ModelError, ModelParams, Part, StandardDhRow, damped_least_squares,
    modified_from_standard, standard_from_modified,
};
use spacearm_tests::kinematics_ref::{
    Rng, max_abs, reference_model, rotation_log_small, standard_dh_chain,
};

const H: f64 = core::f64::consts::FRAC_PI_2;

/// Table 1 read as standard DH (alpha_i, a_i, d_i) with SPEC section 6's d values.
const TABLE1_STANDARD: [(f64, f64, f64); JOINTS] = [
    (-H, 0.0, 0.13),
    (H, 0.0, 0.0),
    (-H, 0.0, 1.62),
    (H, 0.0, 0.0),
    (-H, 0.0, 1.46),
    (H, 0.0, 0.0),
    (0.0, 0.0, 0.08),
];

/// Table 2, B1..B7: mass, length.
const TABLE2_LINKS: [(f64, f64); JOINTS] = [
    (3.692, 0.13),
    (60.416, 1.5),
    (3.678, 0.12),
    (35.654, 1.24),
    (3.461, 0.22),
    (2.624, 0.07),
    (0.114, 0.01),
];

fn unit_q(i: usize) -> JointVector<f64> {
    JointVector::from_fn(|r, _| if r == i { 1.0 } else { 0.0 })
}

fn twist(v: &Vector3<f64>, w: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// Rotation vector of `rp·rmᵀ` divided by `dt2`: the angular velocity between two attitudes.
fn fd_omega(rp: &Matrix3<f64>, rm: &Matrix3<f64>, dt2: f64) -> Vector3<f64> {
    rotation_log_small(&(rp * rm.transpose())) / dt2
}

#[test]
fn model_file_holds_the_paper_tables_and_spec_choices() {
    let m = reference_model();
    let p = m.params();
    let spec_alpha = [0.0, -H, H, -H, H, -H, H];
    for (i, row) in p.dh.iter().enumerate() {
        assert!((row.alpha - spec_alpha[i]).abs() < 1e-15, "alpha_{i}");
        assert_eq!(row.a, 0.0);
        assert_eq!(row.d, TABLE1_STANDARD[i].2);
        assert_eq!(row.theta_offset, 0.0);
    }
    assert_eq!(p.base.mass, 1146.342);
    assert_eq!(
        p.base.inertia.diagonal(),
        Vector3::new(291.077, 536.263, 669.647)
    );
    assert_eq!(
        p.base_to_joint1.position,
        Vector3::new(0.0, 0.0, 0.85 / 2.0)
    );
    assert_eq!(p.base_to_joint1.rotation, Matrix3::identity());
    for (l, &(mass, _)) in p.links.iter().zip(TABLE2_LINKS.iter()) {
        assert_eq!(l.mass, mass);
    }
    // Joint limits contain 0 and stay within one turn.
    for l in &p.limits {
        assert!(l.lower < 0.0 && l.upper > 0.0);
        assert!(l.upper - l.lower < 2.0 * core::f64::consts::PI);
    }
}

#[test]
fn link_coms_lie_half_way_along_each_body() {
    // The arm's spine: frame 0 -> shoulder -> elbow -> wrist -> flange, each segment split
    // into bodies with Table 2's lengths; each CoM must sit at the middle of its body.
    let m = reference_model();
    let mut rng = Rng::new(7);
    let bodies: [(usize, f64, f64); JOINTS] = [
        (0, 0.0, 0.13),
        (1, 0.0, 1.5),
        (1, 1.5, 1.62),
        (2, 0.0, 1.24),
        (2, 1.24, 1.46),
        (3, 0.0, 0.07),
        (3, 0.07, 0.08),
    ];
    for _ in 0..10 {
        let fk = m.forward(&rng.base_pose(), &rng.joints(2.5));
        let spine = [
            fk.frame0.position,
            fk.links[0].position,
            fk.links[2].position,
            fk.links[4].position,
            fk.links[6].position,
        ];
        for (i, &(seg, s0, s1)) in bodies.iter().enumerate() {
            let (a, b) = (spine[seg], spine[seg + 1]);
            let expected = a + (b - a).normalize() * (0.5 * (s0 + s1));
            assert!(
                (fk.link_coms[i] - expected).norm() < 1e-12,
                "CoM of B{}",
                i + 1
            );
            assert!(((s1 - s0) - TABLE2_LINKS[i].1).abs() < 1e-12);
        }
    }
}

#[test]
fn standard_and_modified_dh_give_the_same_forward_kinematics() {
    let m = reference_model();
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let q = rng.joints(3.0);
        let fk = m.forward(&BasePose::identity(), &q);
        let chain = standard_dh_chain(&TABLE1_STANDARD, &q);
        let (f0_r, f0_p) = (fk.frame0.rotation, fk.frame0.position);
        for (i, t) in chain.iter().enumerate() {
            let r_std = f0_r * t.fixed_view::<3, 3>(0, 0);
            let p_std = f0_p + f0_r * t.fixed_view::<3, 1>(0, 3);
            // Same origins; modified frame i = standard frame i · RotX(-alpha_i).
            assert!((fk.links[i].position - p_std).norm() < 1e-12, "origin {i}");
            let rx =
                nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), -TABLE1_STANDARD[i].0);
            let r_mod = r_std * rx.matrix();
            assert!(
                max_abs((fk.links[i].rotation - r_mod).iter().copied()) < 1e-12,
                "rot {i}"
            );
        }
        // Frame 7 (alpha_7 = 0), hence the end-effector, is the same in both.
        let r7 = f0_r * chain[6].fixed_view::<3, 3>(0, 0);
        assert!(max_abs((fk.end_effector.rotation - r7).iter().copied()) < 1e-12);
    }
    // The conversions are inverse of each other, and the file's rows are the converted Table 1.
    let std_rows = TABLE1_STANDARD.map(|(alpha, a, d)| StandardDhRow {
        alpha,
        a,
        d,
        theta_offset: 0.0,
    });
    let modified = modified_from_standard(&std_rows).expect("convertible");
    for (a, b) in modified.iter().zip(m.params().dh.iter()) {
        assert!((a.alpha - b.alpha).abs() < 1e-15 && a.d == b.d && a.a == b.a);
    }
    assert_eq!(
        standard_from_modified(&modified).expect("convertible"),
        std_rows
    );
    // Table 1 read literally as modified DH has alpha_0 = -pi/2: not the project's chain.
    let literal: [DhRow<f64>; JOINTS] = TABLE1_STANDARD.map(|(alpha, a, d)| DhRow {
        alpha,
        a,
        d,
        theta_offset: 0.0,
    });
    assert!(standard_from_modified(&literal).is_err());
}

#[test]
fn jm_and_com_jacobians_match_central_differences_of_forward_kinematics() {
    let m = reference_model();
    let mut rng = Rng::new(1);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for _ in 0..30 {
        let base = rng.base_pose();
        let q = rng.joints(3.0);
        let s = m.evaluate(&base, &q).expect("evaluates");
        for j in 0..JOINTS {
            let fp = m.forward(&base, &(q + unit_q(j) * h));
            let fm = m.forward(&base, &(q - unit_q(j) * h));
            let v = (fp.end_effector.position - fm.end_effector.position) / (2.0 * h);
            let w = fd_omega(
                &fp.end_effector.rotation,
                &fm.end_effector.rotation,
                2.0 * h,
            );
            let err = max_abs((s.jm.column(j) - twist(&v, &w)).iter().copied());
            worst = worst.max(err);
            for link in 1..=JOINTS {
                let jc = s.fk.com_jacobian(link).expect("link in range");
                let vc = (fp.link_coms[link - 1] - fm.link_coms[link - 1]) / (2.0 * h);
                let wc = fd_omega(
                    &fp.links[link - 1].rotation,
                    &fm.links[link - 1].rotation,
                    2.0 * h,
                );
                let e = max_abs((jc.column(j) - twist(&vc, &wc)).iter().copied());
                assert!(e < 1e-7, "CoM Jacobian of link {link}, column {j}: {e}");
            }
        }
    }
    println!("Jm vs central differences: max abs error {worst:.3e}");
    assert!(
        worst < 1e-7,
        "Jm differs from finite differences by {worst}"
    );
}

/// Linear momentum, and angular momentum about `point`, of all bodies, from the
/// finite-difference velocities between the states `minus` and `plus` (`dt2` apart).
fn fd_momentum(
    m: &Model<f64>,
    (bm, qm): (&BasePose<f64>, &JointVector<f64>),
    (bp, qp): (&BasePose<f64>, &JointVector<f64>),
    dt2: f64,
    point: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let p = m.params();
    let (fm, fp) = (m.forward(bm, qm), m.forward(bp, qp));
    // (mass, inertia in body frame, CoM at -, CoM at +, attitude at -, attitude at +)
    let mut bodies = vec![(
        p.base.mass,
        p.base.inertia,
        fm.base.position,
        fp.base.position,
        fm.base.rotation,
        fp.base.rotation,
    )];
    for i in 0..JOINTS {
        bodies.push((
            p.links[i].mass,
            p.links[i].inertia,
            fm.link_coms[i],
            fp.link_coms[i],
            fm.links[i].rotation,
            fp.links[i].rotation,
        ));
    }
    let (mut lin, mut ang) = (Vector3::zeros(), Vector3::zeros());
    for (mass, inertia, cm, cp, rm, rp) in bodies {
        let v = (cp - cm) / dt2;
        let w = fd_omega(&rp, &rm, dt2);
        // Midpoint position and attitude.
        let c = (cp + cm) * 0.5;
        let half = UnitQuaternion::from_scaled_axis(w * (0.5 * dt2)).to_rotation_matrix();
        let r_mid = half.matrix() * rm;
        let i_world = r_mid * inertia * r_mid.transpose();
        lin += v * mass;
        ang += i_world * w + (c - point).cross(&(v * mass));
    }
    (lin, ang)
}

#[test]
fn momentum_stays_zero_and_end_effector_moves_with_jstar() {
    let m = reference_model();
    let mut rng = Rng::new(3);
    let dt = 1e-6;
    let (mut worst_p, mut worst_l, mut worst_ee): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..30 {
        let base = rng.base_pose();
        let q = rng.joints(3.0);
        let qdot = rng.joints(1.0);
        let s = m.evaluate(&base, &q).expect("evaluates");
        let tw = s.base_twist_per_qdot * qdot;
        let (vb, wb) = (
            tw.fixed_rows::<3>(0).into_owned(),
            tw.fixed_rows::<3>(3).into_owned(),
        );
        // Step ±dt: joints by q̇·dt, base CoM by v_b·dt, attitude by exp(ω_b·dt) (ω inertial).
        let step = |sgn: f64| {
            let b = BasePose {
                position: base.position + vb * (sgn * dt),
                orientation: UnitQuaternion::from_scaled_axis(wb * (sgn * dt)) * base.orientation,
            };
            (b, q + qdot * (sgn * dt))
        };
        let ((bp, qp), (bm, qm)) = (step(1.0), step(-1.0));
        // Angular momentum about the system CoM at this state (independent of the core's point).
        let mut g = base.position * m.params().base.mass;
        for (l, c) in m.params().links.iter().zip(s.fk.link_coms.iter()) {
            g += c * l.mass;
        }
        let g = g / m.total_mass();
        let (p, l) = fd_momentum(&m, (&bm, &qm), (&bp, &qp), 2.0 * dt, &g);
        // Scale: momentum of the same joint motion with the base held still.
        let (qa, qb) = (q - qdot * dt, q + qdot * dt);
        let (p0, l0) = fd_momentum(&m, (&base, &qa), (&base, &qb), 2.0 * dt, &g);
        let scale = (p0.norm_squared() + l0.norm_squared()).sqrt();
        worst_p = worst_p.max(p.norm() / scale);
        worst_l = worst_l.max(l.norm() / scale);
        assert!(
            p.norm() / scale < 1e-6,
            "linear momentum {p:?} vs scale {scale}"
        );
        assert!(
            l.norm() / scale < 1e-6,
            "angular momentum {l:?} vs scale {scale}"
        );
        // End-effector velocity between the same two states.
        let (fp, fm) = (m.forward(&bp, &qp), m.forward(&bm, &qm));
        let v = (fp.end_effector.position - fm.end_effector.position) / (2.0 * dt);
        let w = fd_omega(
            &fp.end_effector.rotation,
            &fm.end_effector.rotation,
            2.0 * dt,
        );
        let predicted = s.jstar * qdot;
        let rel_ee = (predicted - twist(&v, &w)).norm() / predicted.norm();
        worst_ee = worst_ee.max(rel_ee);
        assert!(
            rel_ee < 1e-6,
            "end-effector velocity differs from J*·q̇ by {rel_ee:e}"
        );
    }
    println!(
        "momentum residual relative to joint-only momentum, max over 30 states: \
         linear {worst_p:.3e}, angular {worst_l:.3e}"
    );
    println!("end-effector FD velocity vs J*·qdot, relative, max: {worst_ee:.3e}");
}

#[test]
fn a_huge_base_makes_jstar_tend_to_jm() {
    let m = reference_model();
    let mut p = *m.params();
    p.base.mass = 1e12;
    p.base.inertia = Matrix3::identity() * 1e12;
    let heavy = Model::new_checked(p).expect("valid");
    let mut rng = Rng::new(5);
    let (mut light_gap, mut heavy_gap): (f64, f64) = (0.0, 0.0);
    for _ in 0..20 {
        let base = rng.base_pose();
        let q = rng.joints(3.0);
        let s = heavy.evaluate(&base, &q).expect("evaluates");
        heavy_gap = heavy_gap.max(max_abs((s.jstar - s.jm).iter().copied()));
        let s = m.evaluate(&base, &q).expect("evaluates");
        light_gap = light_gap.max(max_abs((s.jstar - s.jm).iter().copied()));
    }
    println!("max |J* - Jm|: reference base {light_gap:.3e}, 1e12 kg base {heavy_gap:.3e}");
    assert!(light_gap > 1e-2, "the reference base must react visibly");
    assert!(
        heavy_gap < 1e-8,
        "J* should equal Jm for an immovable base, gap {heavy_gap}"
    );
}

/// Closest points of two lines `p + s·u`, `q + t·v` (unit directions, not parallel).
fn closest_points(
    p: &Vector3<f64>,
    u: &Vector3<f64>,
    q: &Vector3<f64>,
    v: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let w = p - q;
    let (b, d, e) = (u.dot(v), u.dot(&w), v.dot(&w));
    let den = 1.0 - b * b;
    assert!(den > 1e-6, "axes must not be parallel here");
    let s = (b * e - d) / den;
    let t = (e - b * d) / den;
    (p + u * s, q + v * t)
}

#[test]
fn srs_structure_shoulder_and_wrist_axes_meet_and_jm_has_rank_six() {
    let m = reference_model();
    let mut rng = Rng::new(9);
    let mut smallest: f64 = f64::INFINITY;
    for _ in 0..50 {
        let q = rng.regular_joints();
        let fk = m.forward(&rng.base_pose(), &q);
        let axis = |i: usize| (fk.links[i].position, fk.links[i].z_axis());
        let mut centres = Vec::new();
        for group in [[0usize, 1, 2], [4, 5, 6]] {
            let mut points = Vec::new();
            for (a, b) in [
                (group[0], group[1]),
                (group[1], group[2]),
                (group[0], group[2]),
            ] {
                let ((pa, ua), (pb, ub)) = (axis(a), axis(b));
                let (ca, cb) = closest_points(&pa, &ua, &pb, &ub);
                assert!(
                    (ca - cb).norm() < 1e-12,
                    "axes {} and {} do not meet",
                    a + 1,
                    b + 1
                );
                points.push(ca);
            }
            for p in &points {
                assert!(
                    (p - points[0]).norm() < 1e-12,
                    "axes {group:?} meet in several points"
                );
            }
            centres.push(points[0]);
        }
        // Shoulder and wrist are distinct, and the elbow axis 4 passes through neither.
        assert!((centres[0] - centres[1]).norm() > 0.1);
        let (p4, u4) = axis(3);
        for c in &centres {
            let off = (c - p4) - u4 * u4.dot(&(c - p4));
            assert!(
                off.norm() > 1.0,
                "elbow axis passes through a spherical joint centre"
            );
        }
        let sv = fk.end_effector_jacobian().svd(false, false).singular_values;
        smallest = smallest.min(sv.min());
    }
    println!("S-R-S: smallest singular value of Jm over 50 regular states: {smallest:.4}");
    assert!(
        smallest > 1e-2,
        "Jm lost rank away from singularities: {smallest}"
    );
    // The check can fail: the stretched-out arm (q = 0) is singular.
    let fk = m.forward(&BasePose::identity(), &JointVector::zeros());
    let sv = fk.end_effector_jacobian().svd(false, false).singular_values;
    assert!(
        sv.min() < 1e-9,
        "q = 0 should be singular, got {}",
        sv.min()
    );
}

#[test]
fn f32_and_f64_agree_on_jstar() {
    let m64 = reference_model();
    let m32 = m64.cast::<f32>().expect("f32 model is valid");
    let mut rng = Rng::new(13);
    let (mut normwise, mut entrywise): (f64, f64) = (0.0, 0.0);
    for _ in 0..200 {
        let base = rng.base_pose();
        let q = rng.joints(3.0);
        let j64 = m64.generalized_jacobian(&base, &q).expect("f64");
        let b32 = BasePose {
            position: base.position.cast::<f32>(),
            orientation: base.orientation.cast::<f32>(),
        };
        let j32 = m32
            .generalized_jacobian(&b32, &q.cast::<f32>())
            .expect("f32");
        let diff: SMatrix<f64, 6, 7> = j32.cast::<f64>() - j64;
        let scale = max_abs(j64.iter().copied());
        normwise = normwise.max(max_abs(diff.iter().copied()) / scale);
        for (d, x) in diff.iter().zip(j64.iter()) {
            if x.abs() > 1e-3 * scale {
                entrywise = entrywise.max(d.abs() / x.abs());
            }
        }
    }
    println!(
        "f32 vs f64 J* over 200 states: max|dJ*|/max|J*| = {normwise:.3e}, \
         max entrywise relative (entries > 1e-3 max) = {entrywise:.3e}"
    );
    assert!(normwise < 1e-5, "f32 J* too far from f64: {normwise}");
}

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

/// The reference model with `f` applied is refused with `want`.
fn refused_as(f: &dyn Fn(&mut ModelParams<f64>), want: ModelError) {
    let mut p = *reference_model().params();
    f(&mut p);
    assert_eq!(Model::new_checked(p).err(), Some(want));
}

#[test]
fn model_validation_rejects_unphysical_models() {
    let good = *reference_model().params();
    let check = refused_as;
    // Table 2's own B6 moments (0.066, 0.004, 0.004) break the triangle inequality.
    check(
        &|p| p.links[5].inertia = Matrix3::from_diagonal(&Vector3::new(0.066, 0.004, 0.004)),
        ModelError::InertiaNotPhysical(Body::Link(6)),
    );
    check(
        &|p| p.links[2].mass = -1.0,
        ModelError::NonPositiveMass(Body::Link(3)),
    );
    check(
        &|p| p.base.mass = 0.0,
        ModelError::NonPositiveMass(Body::Base),
    );
    check(
        &|p| p.links[0].inertia[(0, 1)] = 0.001,
        ModelError::InertiaNotSymmetric(Body::Link(1)),
    );
    check(
        &|p| p.base.inertia = Matrix3::zeros(),
        ModelError::BaseInertiaSingular,
    );
    check(
        &|p| p.links[3].inertia[(1, 1)] = -7.0,
        ModelError::InertiaNotPhysical(Body::Link(4)),
    );
    check(
        &|p| p.limits[4].lower = p.limits[4].upper,
        ModelError::BadJointLimits(5),
    );
    check(
        &|p| p.base_to_joint1.rotation[(0, 0)] = -1.0,
        ModelError::MountNotRotation,
    );
    check(
        &|p| p.dh[2].d = f64::INFINITY,
        ModelError::NonFinite(Part::Dh(3)),
    );
    // A point-mass link (zero inertia, like B7 in Table 2) is physical.
    let mut p = good;
    p.links[3].inertia = Matrix3::zeros();
    assert!(Model::new_checked(p).is_ok());
    // A non-finite state is an error, not NaN.
    let m = reference_model();
    let mut q = JointVector::zeros();
    q[2] = f64::NAN;
    assert!(m.evaluate(&BasePose::identity(), &q).is_err());
}

/// Issue 16: numbers where the kinematics means nothing or overflows are refused by the
/// model, naming the part (before: lengths near 1e308 passed, `host-sim model` printed the
/// model and `track` blamed the scene file; a subnormal base mass passed).
#[test]
fn model_validation_rejects_numbers_out_of_range() {
    let good = *reference_model().params();
    let check = refused_as;
    check(
        &|p| p.dh[2].d = 1e308,
        ModelError::LengthOutOfRange(Part::Dh(3)),
    );
    check(
        &|p| p.dh[0].a = -2e3,
        ModelError::LengthOutOfRange(Part::Dh(1)),
    );
    check(
        &|p| p.dh[6].alpha = 1e10,
        ModelError::AngleOutOfRange(Part::Dh(7)),
    );
    check(
        &|p| p.base_to_joint1.position.z = 1e300,
        ModelError::LengthOutOfRange(Part::Mount),
    );
    check(
        &|p| p.tool.x = 1e4,
        ModelError::LengthOutOfRange(Part::Tool),
    );
    check(
        &|p| p.limits[3].upper = 1e308,
        ModelError::AngleOutOfRange(Part::Limit(4)),
    );
    check(
        &|p| p.base.mass = 5e-324,
        ModelError::MassOutOfRange(Body::Base),
    );
    check(
        &|p| p.links[4].mass = 1e16,
        ModelError::MassOutOfRange(Body::Link(5)),
    );
    check(
        &|p| p.base.inertia = Matrix3::identity() * 1e-310,
        ModelError::InertiaOutOfRange(Body::Base),
    );
    check(
        &|p| p.links[1].inertia = Matrix3::identity() * 1e22,
        ModelError::InertiaOutOfRange(Body::Link(2)),
    );
    check(
        &|p| p.links[6].com.y = -1e5,
        ModelError::LengthOutOfRange(Part::Body(Body::Link(7))),
    );
    // The bounds themselves are accepted, and in f32 too.
    let mut p = good;
    p.links[4].mass = 1e15;
    p.dh[2].d = 1e3;
    let m = Model::new_checked(p).expect("at the bounds");
    assert!(m.cast::<f32>().is_ok());
}

/// The model's messages spell their bounds as text (float formatting would add kilobytes to
/// the flight image): the text must be the constants'.
#[test]
fn model_messages_name_the_bounds_the_checks_use() {
    use spacearm_core::kinematics::{
        MASS_RANGE, MAX_ANGLE, MAX_INERTIA, MAX_LENGTH, MIN_BASE_INERTIA,
    };
    let cases = [
        (
            ModelError::LengthOutOfRange(Part::Tool),
            format!("±{MAX_LENGTH:e} m"),
        ),
        (
            ModelError::AngleOutOfRange(Part::Dh(1)),
            format!("±{MAX_ANGLE:e} rad"),
        ),
        (
            ModelError::MassOutOfRange(Body::Base),
            format!("[{:e}, {:e}] kg", MASS_RANGE[0], MASS_RANGE[1]),
        ),
        (
            ModelError::InertiaOutOfRange(Body::Base),
            format!("±{MAX_INERTIA:e}"),
        ),
        (
            ModelError::InertiaOutOfRange(Body::Base),
            format!("least {MIN_BASE_INERTIA:e}"),
        ),
    ];
    for (e, text) in cases {
        assert!(e.to_string().contains(&text), "{e} lacks {text:?}");
    }
}
