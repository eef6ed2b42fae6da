//! Reference helpers for the kinematics tests, written without the core's formulas:
//! a seeded random source, random states, the rotation log map, and a standard-DH chain.

use std::path::PathBuf;

use nalgebra::{Matrix3, Matrix4, UnitQuaternion, Vector3};
use spacearm_core::kinematics::{BasePose, JOINTS, JointVector, Model};

/// Path of the reference model file in the repository.
pub fn reference_model_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/srs7.toml")
}

/// The reference model, loaded the way host-sim loads it.
pub fn reference_model() -> Model<f64> {
    match host_sim::model_file::load_model_file(&reference_model_path()) {
        Ok(m) => m.model,
        Err(e) => panic!("reference model does not load: {e}"),
    }
}

/// SplitMix64: tiny, seeded, reproducible.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    /// Random joint vector in [-range, range].
    pub fn joints(&mut self, range: f64) -> JointVector<f64> {
        JointVector::from_fn(|_, _| self.uniform(-range, range))
    }

    /// Joint vector away from the S-R-S singularities: the three pitch joints (2, 4, 6)
    /// keep at least 0.3 rad from 0 and from ±π, so axes 1/3, 3/5 and 5/7 never align.
    pub fn regular_joints(&mut self) -> JointVector<f64> {
        JointVector::from_fn(|i, _| {
            if i % 2 == 1 {
                let s = if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
                s * self.uniform(0.3, 2.5)
            } else {
                self.uniform(-3.0, 3.0)
            }
        })
    }

    /// Random unit vector.
    pub fn unit(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }

    /// Random base pose: position within 5 m, any attitude.
    pub fn base_pose(&mut self) -> BasePose<f64> {
        let position = self.unit() * self.uniform(0.0, 5.0);
        let axis = self.unit();
        let angle = self.uniform(-3.1, 3.1);
        BasePose {
            position,
            orientation: UnitQuaternion::from_scaled_axis(axis * angle),
        }
    }
}

/// Rotation vector `θ·u` of a rotation smaller than π/2, accurate for tiny angles
/// (unlike `acos` of the trace).
pub fn rotation_log_small(r: &Matrix3<f64>) -> Vector3<f64> {
    let a = (r - r.transpose()) * 0.5;
    let v = Vector3::new(a[(2, 1)], a[(0, 2)], a[(1, 0)]);
    let s = v.norm();
    if s == 0.0 {
        v
    } else {
        v * (s.min(1.0).asin() / s)
    }
}

/// Homogeneous transforms of a standard-DH chain `RotZ(θ)·TransZ(d)·TransX(a)·RotX(α)`,
/// frames 1..=7 relative to frame 0.
pub fn standard_dh_chain(
    rows: &[(f64, f64, f64); JOINTS],
    q: &JointVector<f64>,
) -> [Matrix4<f64>; JOINTS] {
    let mut out = [Matrix4::identity(); JOINTS];
    let mut t = Matrix4::identity();
    for (i, &(alpha, a, d)) in rows.iter().enumerate() {
        let (st, ct) = q[i].sin_cos();
        let (sa, ca) = alpha.sin_cos();
        #[rustfmt::skip]
        let step = Matrix4::new(
            ct, -st * ca,  st * sa, a * ct,
            st,  ct * ca, -ct * sa, a * st,
            0.0,      sa,       ca,      d,
            0.0,     0.0,      0.0,    1.0,
        );
        t *= step;
        out[i] = t;
    }
    out
}

/// Largest absolute entry.
pub fn max_abs<I: IntoIterator<Item = f64>>(it: I) -> f64 {
    it.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}
