//! The arm objective's colony score (issues 13–14), against things it did not compute:
//! the composed predicted rotation against the test's own rotation matrices (Rodrigues'
//! formula, products in f64) and against the tracker's own composition
//! (`tracking::compose`, nalgebra); an all-zero table against the length objective.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use spacearm_core::colony::{ArmCosts, ColonyConfig, Preset, compose_rotation, rotation_angle};
use spacearm_core::grid::Heuristic;
use spacearm_core::reference::{SMALL_LIVE, SmallColony, SmallGrid, paper_scene};
use spacearm_tests::kinematics_ref::Rng;

/// Rodrigues: the rotation matrix of rotation vector `t`.
fn rodrigues(t: [f64; 3]) -> Matrix3<f64> {
    let v = Vector3::from(t);
    let a = v.norm();
    if a == 0.0 {
        return Matrix3::identity();
    }
    let k = v / a;
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    Matrix3::identity() + kx * a.sin() + kx * kx * (1.0 - a.cos())
}

/// Angle of a rotation matrix.
fn matrix_angle(r: &Matrix3<f64>) -> f64 {
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

#[test]
fn composed_rotations_match_rotation_matrices_and_the_tracker_composition() {
    let mut rng = Rng::new(0x005e_eda7);
    for case in 0..200 {
        let n = 1 + case % 24;
        let mut q = [1.0f32, 0.0, 0.0, 0.0];
        let mut r = Matrix3::identity();
        let mut t = UnitQuaternion::<f64>::identity();
        for _ in 0..n {
            let scale = if case % 3 == 0 { 1e-4 } else { 0.05 };
            let th = [0; 3].map(|_| rng.uniform(-scale, scale));
            q = compose_rotation(&q, &th.map(|v| v as f32));
            r = rodrigues(th) * r;
            t = spacearm_core::tracking::compose(&t, &Vector3::from(th));
        }
        let ours = f64::from(rotation_angle(&q));
        let want = matrix_angle(&r);
        let theirs = t.angle();
        assert!((ours - want).abs() < 2e-5, "case {case}: {ours} vs {want}");
        assert!(
            (theirs - want).abs() < 1e-9,
            "case {case}: tracker {theirs} vs {want}"
        );
    }
}

fn paper_grid() -> Box<SmallGrid> {
    let mut g = Box::new(SmallGrid::new());
    g.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
    g
}

#[test]
fn a_constant_map_composes_the_path_rotation_from_the_grid_steps() {
    let g = paper_grid();
    let m = [0.02, -0.01, 0.03, 0.015, 0.0, -0.02, 0.01, 0.025, -0.005];
    let mut costs = Box::new(ArmCosts::<SMALL_LIVE>::new());
    costs.begin(&*g, 1.0).unwrap();
    for p in 0..g.stats().points {
        if g.is_live(p) {
            costs.set(&*g, p, m, 0.0).unwrap();
        }
    }
    let mut c = Box::new(SmallColony::new());
    c.start(&*g, &ColonyConfig::improved(Preset::Paper), 3)
        .unwrap();
    c.run(&*g).unwrap();
    let moves = c.best().unwrap().moves.to_vec();
    // The test's own composition: θ_k = M·(world(b) − world(a)), R = Π exp([θ_k]×).
    let mm = Matrix3::from_row_slice(&m);
    let mut at = g.start();
    let mut r = Matrix3::identity();
    for &o in &moves {
        let to = g.target(at, usize::from(o));
        let th = mm * (g.world(to) - g.world(at));
        r = rodrigues([th.x, th.y, th.z]) * r;
        at = to;
    }
    assert_eq!(at, g.goal());
    let want = matrix_angle(&r);
    let q = costs.rotation(&*g, &moves);
    let got = f64::from(rotation_angle(&q));
    assert!((got - want).abs() < 1e-5, "{got} vs {want}");
    assert!(want > 0.1, "a rotation worth checking: {want}");
    // The extra score is the weight (1 per rad) times that angle: no point costs, no cap.
    assert!((costs.extra(&*g, &moves) - want).abs() < 1e-5);
}

#[test]
fn an_all_zero_table_gives_the_length_objective_bit_for_bit() {
    let g = paper_grid();
    let mut costs = Box::new(ArmCosts::<SMALL_LIVE>::new());
    costs.begin(&*g, 0.0).unwrap();
    for seed in [1, 7] {
        let cfg = ColonyConfig::improved(Preset::Paper);
        let mut a = Box::new(SmallColony::new());
        a.start(&*g, &cfg, seed).unwrap();
        a.run(&*g).unwrap();
        let mut b = Box::new(SmallColony::new());
        b.start(&*g, &cfg, seed).unwrap();
        b.run_arm(&*g, &costs).unwrap();
        assert_eq!(a.best(), b.best(), "seed {seed}");
        assert_eq!(a.history(), b.history());
    }
    // A table made for another build is refused.
    let mut g2 = paper_grid();
    g2.build(&paper_scene().unwrap(), Heuristic::Ratio).unwrap();
    let mut c = Box::new(SmallColony::new());
    c.start(&*g2, &ColonyConfig::improved(Preset::Paper), 1)
        .unwrap();
    assert!(c.step_arm(&*g2, &costs).is_err());
}

#[test]
fn point_costs_steer_the_colony_away() {
    // Every live point of rows y >= 10 costs 5 units: the arm score's best path avoids
    // them where the length objective's does not.
    let g = paper_grid();
    let mut costs = Box::new(ArmCosts::<SMALL_LIVE>::new());
    costs.begin(&*g, 0.0).unwrap();
    let cfg = ColonyConfig::improved(Preset::Paper);
    let mut a = Box::new(SmallColony::new());
    a.start(&*g, &cfg, 1).unwrap();
    a.run(&*g).unwrap();
    let plain = a.best().unwrap().moves.to_vec();
    let y_of = |moves: &[u8]| {
        let mut at = g.start();
        let mut ys = vec![g.world(at).y];
        for &o in moves {
            at = g.target(at, usize::from(o));
            ys.push(g.world(at).y);
        }
        ys
    };
    let band = |y: f64| (6.0..=9.0).contains(&y);
    for p in 0..g.stats().points {
        if g.is_live(p) && band(g.world(p).y) {
            costs.set(&*g, p, [0.0; 9], 5.0).unwrap();
        }
    }
    let mut b = Box::new(SmallColony::new());
    b.start(&*g, &cfg, 1).unwrap();
    b.run_arm(&*g, &costs).unwrap();
    let arm = b.best().unwrap().moves.to_vec();
    let inside = |m: &[u8]| y_of(m).iter().filter(|y| band(**y)).count();
    assert!(
        inside(&arm) < inside(&plain),
        "arm {} vs plain {} points in the costly band",
        inside(&arm),
        inside(&plain)
    );
}
