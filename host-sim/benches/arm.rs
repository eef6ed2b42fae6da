//! Cost per call of the arm law's pieces and of the planner's building blocks
//! (`tracking::settle`, `tracking::disturbance_map`), in f64 and f32, on the paper scene.
//!
//! Run: `cargo bench -p host-sim --bench arm`. The state is the paper path's start
//! (the arm-law start posture's nearest solution), the move the path's first one (0.07 m),
//! settled with a 0.1 s period: what a grid build would call per point.

#![allow(missing_docs)]

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3, RealField, UnitQuaternion, Vector3};
use spacearm_core::kinematics::{ArmShapes, BasePose, DampingRule, JointVector, Model};
use spacearm_core::tracking::arm_law::{ArmInput, dampers, nearest_at};
use spacearm_core::tracking::{
    ArmLawConfig, ArmScene, InitialConfig, Obstacle, Placement, TrackerConfig, arm_rates,
    disturbance_map, settle, solve_initial,
};

struct Setup<T: RealField + Copy> {
    model: Model<T>,
    shapes: ArmShapes<T>,
    obstacles: Vec<Obstacle<T>>,
    q: JointVector<T>,
    to: Vector3<T>,
}

fn setup() -> Setup<f64> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let m = host_sim::model_file::load_model(Some(&root.join("models/srs7.toml"))).unwrap();
    let file = host_sim::scene_file::SceneFile::load(&root.join("scenes/paper.toml")).unwrap();
    let ws = file.workspace.unwrap();
    let rot = Matrix3::from_fn(|i, j| ws.rotation[i][j]);
    let pl = Placement::new_checked(ws.scale, Vector3::from(ws.origin), rot).unwrap();
    let obstacles = host_sim::tracking::place_obstacles(&file, &pl);
    let start = pl.to_inertial(&Vector3::new(1.0, 4.0, 2.0));
    let to = pl.to_inertial(&Vector3::new(2.0, 5.0, 2.0));
    let home = host_sim::commands::track::home_pose();
    let q = solve_initial(
        &m.model,
        &BasePose::identity(),
        &home,
        &start,
        &InitialConfig::reference(),
    )
    .unwrap()
    .q;
    Setup {
        model: m.model,
        shapes: m.shapes,
        obstacles,
        q,
        to,
    }
}

fn cast(s: &Setup<f64>) -> Setup<f32> {
    Setup {
        model: s.model.cast().unwrap(),
        shapes: s.shapes.cast().unwrap(),
        obstacles: s
            .obstacles
            .iter()
            .map(|o| {
                let v: Vec<Vector3<f32>> = o.vertices().iter().map(|p| p.cast()).collect();
                Obstacle::new_checked(&v).unwrap()
            })
            .collect(),
        q: s.q.cast(),
        to: s.to.cast(),
    }
}

fn group<T: RealField + Copy>(c: &mut Criterion, name: &str, s: &Setup<T>) {
    let scene = ArmScene::new_checked(&s.shapes, &s.obstacles, nalgebra::convert(0.015)).unwrap();
    let law = ArmLawConfig::<T>::reference();
    let mut coarse = TrackerConfig::<T>::reference();
    coarse.dt = nalgebra::convert(0.1);
    coarse.gain = nalgebra::convert(10.0);
    let cfg = TrackerConfig::<T>::reference();
    let damping = DampingRule::new(cfg.damping_w0, cfg.damping_lambda_max).unwrap();
    let base = BasePose::<T>::identity();
    let att = UnitQuaternion::identity();
    let ks = s.model.evaluate(&base, &s.q).unwrap();
    c.bench_function(&format!("settle_{name}"), |b| {
        b.iter(|| {
            settle(
                &s.model,
                &coarse,
                &law,
                &scene,
                black_box(&s.q),
                &base,
                &att,
                black_box(&s.to),
                T::zero(),
            )
        })
    });
    c.bench_function(&format!("disturbance_map_{name}"), |b| {
        b.iter(|| disturbance_map(&s.model, &law, &damping, &base, black_box(&s.q)))
    });
    c.bench_function(&format!("clearance_{name}"), |b| {
        b.iter(|| nearest_at(&scene, black_box(&ks)))
    });
    let ff = (s.to - ks.fk.end_effector.position) * nalgebra::convert::<f64, T>(0.5);
    let fb = Vector3::zeros();
    let zero = Vector3::zeros();
    c.bench_function(&format!("dampers_and_arm_rates_{name}"), |b| {
        b.iter(|| {
            let input = ArmInput {
                ks: black_box(&ks),
                q: &s.q,
                posture: &s.q,
                attitude: &zero,
                feedforward: &ff,
                feedback: &fb,
            };
            let (rows, _) = dampers(&scene, &law, black_box(&ks));
            arm_rates(&s.model, &cfg, &damping, &law, &scene, &rows, &input)
        })
    });
}

fn bench(c: &mut Criterion) {
    let s64 = setup();
    let s32 = cast(&s64);
    group(c, "f64", &s64);
    group(c, "f32", &s32);
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotting backend needs system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
