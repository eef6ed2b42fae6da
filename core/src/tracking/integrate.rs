//! Integration of the joints and of the reacting base over one control period.
//!
//! The joint rates are held constant over the period (zero-order hold, ideal rate servos), so
//! `q(t0 + s) = q0 + s·q̇` exactly. The base is free: at every instant its twist is
//! `[v_b; ω_b] = −Hb⁻¹·Hbm·q̇` (zero momentum), which depends on `q(s)` and on the base
//! attitude. It is integrated with `n` sub-steps of the Runge–Kutta–Munthe-Kaas method of
//! order 4 (RKMK4): `Ṙ = [ω]×·R` is written `R = exp([θ]×)·R0` with
//! `θ̇ = dexp⁻¹_θ(ω) ≈ ω − ½·θ×ω + (1/12)·θ×(θ×ω)` (exact to the order needed), the
//! classical RK4 tableau is applied to `θ` in the Lie algebra, and every stage attitude is
//! `exp(θ_i) ⊗ Q` on the unit sphere (the quaternion exponential map, inertial `ω`,
//! body-to-inertial `Q`). The base CoM position takes the matching RK4 average of `v_b`. The
//! quaternion is renormalised after every product, so it stays a unit quaternion. Without the
//! `dexp⁻¹` correction the scheme would only be of order 2 (measured: the attitude error
//! falls 4× per halving of the sub-step instead of 16×).

use nalgebra::{Quaternion, RealField, UnitQuaternion, Vector3};

use crate::kinematics::{BasePose, JointVector, KinematicsError, Model, Vector6, c};

/// `exp(h·ω/2) ⊗ q`: rotates the body-to-inertial attitude `q` by the inertial angular
/// velocity `w` held for `h` seconds.
pub fn exp_map<T: RealField + Copy>(
    q: &UnitQuaternion<T>,
    w: &Vector3<T>,
    h: T,
) -> UnitQuaternion<T> {
    let phi = w * h;
    let angle = phi.norm();
    let half = angle * c::<T>(0.5);
    // sin(θ/2)/θ, by its Taylor series near 0 (no division by a tiny angle).
    let k = if angle > c::<T>(1e-4) {
        half.sin() / angle
    } else {
        c::<T>(0.5) - angle * angle / c::<T>(48.0)
    };
    let dq = Quaternion::new(half.cos(), phi.x * k, phi.y * k, phi.z * k);
    UnitQuaternion::new_normalize(dq * q.quaternion())
}

fn base_twist<T: RealField + Copy>(
    model: &Model<T>,
    position: &Vector3<T>,
    attitude: &UnitQuaternion<T>,
    q: &JointVector<T>,
    qdot: &JointVector<T>,
) -> Result<Vector6<T>, KinematicsError> {
    let pose = BasePose {
        position: *position,
        orientation: *attitude,
    };
    Ok(model.evaluate(&pose, q)?.base_twist_per_qdot * qdot)
}

/// `dexp⁻¹_θ(ω)` on so(3), truncated after the term of order `|θ|²` (enough for order 4).
fn dexp_inv<T: RealField + Copy>(theta: &Vector3<T>, w: &Vector3<T>) -> Vector3<T> {
    let tw = theta.cross(w);
    w - tw * c::<T>(0.5) + theta.cross(&tw) * c::<T>(1.0 / 12.0)
}

fn split<T: RealField + Copy>(t: &Vector6<T>) -> (Vector3<T>, Vector3<T>) {
    (Vector3::new(t.x, t.y, t.z), Vector3::new(t.w, t.a, t.b))
}

/// The state after holding `qdot` for `dt` seconds from `(base, q)`, with `substeps` RKMK4
/// sub-steps for the base (at least 1).
pub fn advance<T: RealField + Copy>(
    model: &Model<T>,
    base: &BasePose<T>,
    q: &JointVector<T>,
    qdot: &JointVector<T>,
    dt: T,
    substeps: u8,
) -> Result<(BasePose<T>, JointVector<T>), KinematicsError> {
    let n = substeps.max(1);
    let h = dt / c::<T>(f64::from(n));
    let half = h * c::<T>(0.5);
    let mut att = base.orientation;
    let mut pos = base.position;
    for i in 0..n {
        let s0 = h * c::<T>(f64::from(i));
        let q0 = q + qdot * s0;
        let qm = q + qdot * (s0 + half);
        let q1 = q + qdot * (s0 + h);
        let (v1, k1) = split(&base_twist(model, &pos, &att, &q0, qdot)?);
        let a2 = exp_map(&att, &k1, half);
        let (v2, w2) = split(&base_twist(model, &(pos + v1 * half), &a2, &qm, qdot)?);
        let k2 = dexp_inv(&(k1 * half), &w2);
        let a3 = exp_map(&att, &k2, half);
        let (v3, w3) = split(&base_twist(model, &(pos + v2 * half), &a3, &qm, qdot)?);
        let k3 = dexp_inv(&(k2 * half), &w3);
        let a4 = exp_map(&att, &k3, h);
        let (v4, w4) = split(&base_twist(model, &(pos + v3 * h), &a4, &q1, qdot)?);
        let k4 = dexp_inv(&(k3 * h), &w4);
        let sixth = c::<T>(1.0 / 6.0);
        let two = c::<T>(2.0);
        let k = (k1 + (k2 + k3) * two + k4) * sixth;
        let v = (v1 + (v2 + v3) * two + v4) * sixth;
        att = exp_map(&att, &k, h);
        pos += v * h;
    }
    let pose = BasePose {
        position: pos,
        orientation: att,
    };
    Ok((pose, q + qdot * dt))
}
