//! Kinematics tests, each checking the core against something computed another way:
//! finite differences, momentum of every body, an independent standard-DH chain, the paper's
//! tables, and limit cases. One test binary, one module per subject: `chains` (model file,
//! forward kinematics, Jacobians), `momentum` (momentum, J*, SRS structure, precision),
//! `linalg` (Cholesky, damped least squares), `validation` (model checks).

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

mod chains;
mod linalg;
mod momentum;
mod validation;
