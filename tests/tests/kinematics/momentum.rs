//! Momentum conservation with J*, its limit for a huge base, the SRS structure, f32 vs f64.

use super::*;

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
