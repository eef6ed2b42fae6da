//! Joint limits in the tracking loop: margins, the secondary task, rate scaling, angle guard.
//!
//! - **Secondary task** ([`secondary_rates`]), projected into the null space of the position
//!   task: `z_i = −k·(q_i − q_posture,i)` (keeps the self-motion near the initial posture,
//!   which is well inside the limits) plus a repulsion `r_i·(1 − m_i/zone)` away from a limit
//!   once the margin `m_i` to it is below `zone`, with `r_i` the joint's rate limit.
//! - **Rate limit** ([`scale_rates`]): when some `|q̇_i| > r_i`, the whole vector is scaled by
//!   `min_i r_i/|q̇_i|`, which keeps the direction of motion (the end-effector slows down along
//!   its path instead of leaving it; the position feedback catches up).
//! - **Angle guard** ([`guard_angles`]): a joint whose next angle `q_i + q̇_i·dt` would come
//!   closer than `guard` to a limit gets the rate that lands it exactly at `limit ∓ guard`
//!   (or zero). This is the hard stop; the repulsion normally keeps it inactive.

use nalgebra::RealField;

use crate::kinematics::{JOINTS, JointLimit, JointVector};

/// The smallest distance of any joint to either of its limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitMargin<T> {
    /// Margin (rad); negative when a joint is outside its limits.
    pub margin: T,
    /// The joint (1..=7) with that margin.
    pub joint: u8,
}

fn margin_of<T: RealField + Copy>(l: &JointLimit<T>, q: T) -> T {
    (q - l.lower).min(l.upper - q)
}

/// Smallest margin to the joint limits at `q`.
pub fn limit_margin<T: RealField + Copy>(
    limits: &[JointLimit<T>; JOINTS],
    q: &JointVector<T>,
) -> LimitMargin<T> {
    let mut best = LimitMargin {
        margin: T::max_value().unwrap_or_else(T::one),
        joint: 1,
    };
    for ((l, &qi), n) in limits.iter().zip(q.iter()).zip(1u8..) {
        let m = margin_of(l, qi);
        if m < best.margin {
            best = LimitMargin {
                margin: m,
                joint: n,
            };
        }
    }
    best
}

/// The secondary joint rates `z` of the module docs.
pub fn secondary_rates<T: RealField + Copy>(
    limits: &[JointLimit<T>; JOINTS],
    rate_limits: &[T; JOINTS],
    q: &JointVector<T>,
    posture: &JointVector<T>,
    posture_gain: T,
    zone: T,
) -> JointVector<T> {
    let mut z = (posture - q) * posture_gain;
    let parts = limits.iter().zip(rate_limits.iter()).zip(q.iter());
    for (zi, ((l, &r), &qi)) in z.iter_mut().zip(parts) {
        if zone > T::zero() {
            let low = qi - l.lower;
            let high = l.upper - qi;
            if low < zone {
                *zi += r * (T::one() - low.max(T::zero()) / zone);
            }
            if high < zone {
                *zi -= r * (T::one() - high.max(T::zero()) / zone);
            }
        }
    }
    z
}

/// Scales `qdot` uniformly into the rate limits; returns the rates and the factor (1 when
/// no limit was exceeded).
pub fn scale_rates<T: RealField + Copy>(
    qdot: &JointVector<T>,
    rate_limits: &[T; JOINTS],
) -> (JointVector<T>, T) {
    let mut s = T::one();
    for (&v, &r) in qdot.iter().zip(rate_limits.iter()) {
        if v.abs() * s > r {
            s = r / v.abs();
        }
    }
    (qdot * s, s)
}

/// Clamps the rates so that no joint ends the period `dt` closer than `guard` to a limit;
/// returns the rates and how many joints were clamped.
pub fn guard_angles<T: RealField + Copy>(
    limits: &[JointLimit<T>; JOINTS],
    q: &JointVector<T>,
    qdot: &JointVector<T>,
    dt: T,
    guard: T,
) -> (JointVector<T>, u8) {
    let mut out = *qdot;
    let mut clamped = 0u8;
    for ((v, l), &qi) in out.iter_mut().zip(limits.iter()).zip(q.iter()) {
        let lo = l.lower + guard;
        let hi = l.upper - guard;
        let next = qi + *v * dt;
        if next > hi && *v > T::zero() {
            *v = ((hi - qi) / dt).max(T::zero());
            clamped += 1;
        } else if next < lo && *v < T::zero() {
            *v = ((lo - qi) / dt).min(T::zero());
            clamped += 1;
        }
    }
    (out, clamped)
}
