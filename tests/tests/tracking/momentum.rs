//! Zero momentum along a whole simulation of the paper scene, checked body by body.

use std::path::PathBuf;

use nalgebra::Vector3;
use spacearm_core::kinematics::{BasePose, JointVector, Model};
use spacearm_core::tracking::TrackerConfig;
use spacearm_tests::kinematics_ref::reference_model;

fn paper_scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/paper.toml")
}

/// Momentum `[P; L]` (L about the system CoM) summed body by body from the state, with the
/// base twist `tb` (zero: the arm with its base held). Uses only forward kinematics and the
/// CoM Jacobians, not Hb or Hbm.
fn body_momentum(
    m: &Model<f64>,
    base: &BasePose<f64>,
    q: &JointVector<f64>,
    qdot: &JointVector<f64>,
    tb: &nalgebra::Vector6<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let p = m.params();
    let fk = m.forward(base, q);
    let rb = fk.base.position;
    let vb = Vector3::new(tb.x, tb.y, tb.z);
    let wb = Vector3::new(tb.w, tb.a, tb.b);
    let mut bodies = vec![(
        p.base.mass,
        rb,
        fk.base.rotation * p.base.inertia * fk.base.rotation.transpose(),
        vb,
        wb,
    )];
    for (i, link) in p.links.iter().enumerate() {
        let j = fk.com_jacobian(i + 1).unwrap();
        let jq = j * qdot;
        let r = fk.link_coms[i];
        let v = vb + wb.cross(&(r - rb)) + Vector3::new(jq.x, jq.y, jq.z);
        let w = wb + Vector3::new(jq.w, jq.a, jq.b);
        let rot = fk.links[i].rotation;
        bodies.push((link.mass, r, rot * link.inertia * rot.transpose(), v, w));
    }
    let total: f64 = bodies.iter().map(|b| b.0).sum();
    let com = bodies.iter().map(|b| b.1 * b.0).sum::<Vector3<f64>>() / total;
    let lin = bodies.iter().map(|b| b.3 * b.0).sum::<Vector3<f64>>();
    let ang = bodies
        .iter()
        .map(|b| b.2 * b.4 + (b.1 - com).cross(&(b.3 * b.0)))
        .sum::<Vector3<f64>>();
    (lin, ang)
}

#[test]
fn momentum_residual_stays_within_its_bound_along_the_paper_scene() {
    let m = reference_model();
    let file = host_sim::scene_file::SceneFile::load(&paper_scene()).expect("paper scene");
    let workspace = file.workspace.expect("paper.toml has a [workspace] table");
    let prepared =
        host_sim::planner::Prepared::new(file, spacearm_core::params::Heuristic::Ratio).unwrap();
    let req = host_sim::planner::Request {
        method: spacearm_core::params::Algorithm::Optimal,
        config: prepared.file.improved,
        kernel: spacearm_core::params::KernelKind::Fixed,
        seed: 1,
    };
    let plan = host_sim::planner::run(&prepared, &req).unwrap();
    let run = host_sim::commands::track::track_path(
        &m,
        &prepared.file,
        &workspace,
        &plan.world,
        &TrackerConfig::reference(),
        1.0,
        0.9,
    )
    .expect("paper scene tracks");
    let zero = nalgebra::Vector6::zeros();
    let (mut p_scale, mut l_scale, mut p_res, mut l_res) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for s in run.samples.iter().step_by(5) {
        let (p, l) = body_momentum(&m, &s.base, &s.q, &s.qdot, &s.base_twist);
        let (pa, la) = body_momentum(&m, &s.base, &s.q, &s.qdot, &zero);
        p_res = p_res.max(p.norm());
        l_res = l_res.max(l.norm());
        p_scale = p_scale.max(pa.norm());
        l_scale = l_scale.max(la.norm());
    }
    let rel = (p_res / p_scale).max(l_res / l_scale);
    println!(
        "paper scene: {} samples; body-by-body momentum residual {rel:.2e} of the scale \
         (P {p_scale:.3} kg m/s, L {l_scale:.3} kg m^2/s); tracker's own {:.2e}; CoM drift {:.2e} m; \
         base attitude drift {:.3} deg",
        run.samples.len(),
        run.summary.max_momentum_residual,
        run.summary.com_drift_m,
        run.summary.base_attitude_drift_deg
    );
    assert!(p_scale > 1.0 && l_scale > 1.0, "the arm hardly moved");
    assert!(rel <= 1e-9, "momentum residual {rel}");
    assert!(run.summary.max_momentum_residual <= 1e-9);
    // Zero linear momentum, integrated: the system centre of mass stays put.
    assert!(
        run.summary.com_drift_m <= 1e-9,
        "CoM drift {}",
        run.summary.com_drift_m
    );
    // And the paper-scene targets.
    assert!(run.summary.max_position_error_m <= 1e-3);
    assert!(run.summary.final_position_error_m <= 1e-4);
    assert!(run.summary.min_joint_limit_margin_deg > 0.0);
    assert!(
        run.summary.base_attitude_drift_deg > 0.1,
        "a floating base must drift"
    );
}
