//! The model file against the paper's tables; forward kinematics and Jacobians against an
//! independent standard-DH chain and central differences.

use super::*;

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
