//! One evaluation of J* (forward kinematics, Jm, Hb, Hbm, Cholesky solve) in f32 and f64.
//!
//! Run: `cargo bench -p spacearm-core --bench kinematics`.
//! The model repeats the numbers of `models/srs7.toml` (the core has no file I/O).

#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use spacearm_core::kinematics::{
    BaseInertia, BasePose, DhRow, JointLimit, JointVector, LinkInertia, Model, ModelParams, Mount,
};

fn srs7() -> Model<f64> {
    use core::f64::consts::FRAC_PI_2 as H;
    let alpha = [0.0, -H, H, -H, H, -H, H];
    let d = [0.13, 0.0, 1.62, 0.0, 1.46, 0.0, 0.08];
    let masses = [3.692, 60.416, 3.678, 35.654, 3.461, 2.624, 0.114];
    let coms = [
        [0.0, 0.0, -0.065],
        [0.0, -0.75, 0.0],
        [0.0, 0.0, -0.06],
        [0.0, -0.62, 0.0],
        [0.0, 0.0, -0.11],
        [0.0, -0.035, 0.0],
        [0.0, 0.0, -0.005],
    ];
    let inertias = [
        [0.013, 0.005, 0.015],
        [13.556, 2.274, 15.756],
        [0.012, 0.010, 0.005],
        [1.235, 7.309, 6.104],
        [0.061, 0.028, 0.035],
        [0.046, 0.024, 0.024],
        [0.0, 0.0, 0.0],
    ];
    let params = ModelParams {
        dh: core::array::from_fn(|i| DhRow {
            alpha: alpha[i],
            a: 0.0,
            d: d[i],
            theta_offset: 0.0,
        }),
        base_to_joint1: Mount {
            position: Vector3::new(0.0, 0.0, 0.425),
            rotation: Matrix3::identity(),
        },
        base: BaseInertia {
            mass: 1146.342,
            inertia: Matrix3::from_diagonal(&Vector3::new(291.077, 536.263, 669.647)),
        },
        links: core::array::from_fn(|i| LinkInertia {
            mass: masses[i],
            com: Vector3::from(coms[i]),
            inertia: Matrix3::from_diagonal(&Vector3::from(inertias[i])),
        }),
        tool: Vector3::zeros(),
        limits: [JointLimit {
            lower: -3.0,
            upper: 3.0,
        }; 7],
    };
    Model::new_checked(params).expect("reference model is valid")
}

fn bench(c: &mut Criterion) {
    let m64 = srs7();
    let m32 = m64.cast::<f32>().expect("f32 model is valid");
    let q64 = JointVector::<f64>::from([0.3, -0.7, 0.5, 1.1, -0.4, 0.9, 0.2]);
    let q32: JointVector<f32> = q64.cast();
    let b64 = BasePose {
        position: Vector3::new(0.1, -0.2, 0.3),
        orientation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    };
    let b32 = BasePose {
        position: b64.position.cast(),
        orientation: b64.orientation.cast(),
    };
    c.bench_function("jstar_f32", |b| {
        b.iter(|| m32.generalized_jacobian(black_box(&b32), black_box(&q32)))
    });
    c.bench_function("jstar_f64", |b| {
        b.iter(|| m64.generalized_jacobian(black_box(&b64), black_box(&q64)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
