//! The arm law: the end-effector on its path first, then clearance and the base's rest.
//!
//! One control period, at the state `(q, base)` with its [`KinematicState`]:
//!
//! 1. **Position task (priority 1).** `q̇_task = J⁺·ẋ_c`, the damped minimum-norm rates of
//!    the length law ([`super::position_dls`] with no secondary task), and an orthonormal
//!    basis `N` (7×4) of the task's null space ([`super::nullspace`]). Every rate the law
//!    returns is `q̇ = q̇_task + N·y`: nothing below can move the end-effector.
//! 2. **Hard limits, in that null space (priority 2):** inequality rows ([`super::arm_rows`])
//!    solved together by the exact small QP of [`super::ldp`]: a velocity damper
//!    `ḋ ≥ −(d − floor)/τ` on every (body, obstacle) pair closer than `floor + influence`
//!    (`floor = required + margin`: a gap closes no faster than `exp(−t/τ)` toward the floor,
//!    and opens when below it), and the joint angle and rate bounds.
//! 3. **Base disturbance (priority 3, the objective):** among the `y` that satisfy every row,
//!    the one minimising `|B·q̇ − ω_d|² + μ·|q̇ − z|²`, with `B` the angular rows of
//!    `−Hb⁻¹·Hbm` (`B·q̇` is the base angular velocity; `B·q̇ = 0` is the reaction null space
//!    of Nenchev), `ω_d = −k_a·θ` a pull of the accumulated base rotation `θ` back to zero,
//!    and `z` the length law's secondary rates (posture pull, joint-limit repulsion) as a
//!    weak regulariser (`μ` small) that keeps the problem strictly convex where the base
//!    does not care.
//!
//! Why this order: the path is what the planner guaranteed clear, so the point must stay on
//! it (a deviation could touch an obstacle the planner avoided); a collision of a link is a
//! failure while a base rotation is only a cost, so clearance and the physical limits are
//! constraints and the disturbance is what is optimised in the room they leave.
//!
//! **When the rows cannot all hold** (the path drives a link toward an obstacle faster than
//! the null space can steer it away within the rate limits), the law keeps the point on its
//! path but **slows down along it**: the reference's feed-forward is scaled by `s ∈ [0, 1]`
//! (the largest that satisfies every row, by bisection, [`BISECTIONS`] solves at most) and
//! the tracker advances its path clock by `s·dt`. The geometry of the motion is kept, only
//! its timing changes. Only if even `s = 0` is infeasible are the dampers softened by one
//! common slack `σ ≥ 0` (weighted far above everything else), and then the rate bounds
//! dropped (the rates are scaled into their limits afterwards). The dampers are a
//! look-ahead, not the requirement: the tracker's clearance check stops the run when a body
//! actually comes closer than required. [`ArmRates::relaxed`] and [`ArmRates::scale`] say
//! what happened.

use nalgebra::{RealField, SMatrix, Vector3};

use super::arm_rows::{Dampers, RowSource, lift};
use super::clearance::{ArmScene, Nearest};
use super::ldp::{QpError, Var, solve};
use super::limits::secondary_rates;
use super::nullspace::{NULL_DIM, null_basis};
use super::{TrackError, TrackerConfig, position_dls, position_rows};
use crate::kinematics::{DampingRule, JOINTS, JointVector, KinematicState, Model, c, el};

/// Bisection steps on the time scale when the full speed is infeasible.
pub const BISECTIONS: u8 = 6;

/// Weight of the squared damper slack in the softened problem (it must dominate the
/// objective, whose terms are squared rates of order 1e-4 (rad/s)²).
const SLACK_WEIGHT: f64 = 1e4;

/// Settings of the arm law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmLawConfig<T> {
    /// Extra clearance the dampers keep above the required one (m).
    pub margin: T,
    /// Width of the zone above the damper floor in which the dampers act (m).
    pub influence: T,
    /// Time constant `τ` of the dampers (s).
    pub time_constant: T,
    /// Weight `μ` of `|q̇ − z|²` against the base angular velocity (dimensionless).
    pub rate_weight: T,
    /// Gain `k_a` of the pull of the base attitude back to its start (1/s).
    pub attitude_gain: T,
}

impl<T: RealField + Copy> ArmLawConfig<T> {
    /// The project's values (docs/tracking.md).
    pub fn reference() -> Self {
        Self {
            margin: c(0.002),
            influence: c(0.05),
            time_constant: c(0.5),
            rate_weight: c(1e-4),
            attitude_gain: c(1.0),
        }
    }

    /// Checks every setting.
    pub fn validate(&self) -> Result<(), TrackError> {
        let pos = |x: T| x.is_finite() && x > T::zero();
        let nonneg = |x: T| x.is_finite() && x >= T::zero();
        if !(nonneg(self.margin) && pos(self.influence) && pos(self.time_constant)) {
            return Err(TrackError::BadConfig(
                "arm law margin/influence/time_constant",
            ));
        }
        if !(pos(self.rate_weight) && nonneg(self.attitude_gain)) {
            return Err(TrackError::BadConfig("arm law rate_weight/attitude_gain"));
        }
        Ok(())
    }
}

/// How far [`arm_rates`] had to depart from the full problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relaxed {
    /// Every row held at full speed, or at a reduced [`ArmRates::scale`].
    None,
    /// Even standing still the dampers could not all hold: softened by a common slack
    /// (joint angle and rate bounds still held).
    Clearance,
    /// The rate bounds could not hold either: dropped (the rates are scaled afterwards).
    RateBounds,
}

/// What the arm law produced in one period.
#[derive(Clone, Copy, Debug)]
pub struct ArmRates<T: nalgebra::Scalar> {
    /// Joint rates (rad/s).
    pub qdot: JointVector<T>,
    /// Damping of the task.
    pub lambda_squared: T,
    /// Manipulability of the task.
    pub manipulability: T,
    /// Factor on the reference's feed-forward (1: full speed; the path clock advances by
    /// `scale·dt`).
    pub scale: T,
    /// Damper rows used.
    pub dampers: u8,
    /// Rows departed from.
    pub relaxed: Relaxed,
}

impl<T: RealField + Copy> From<super::PositionStep<T>> for ArmRates<T> {
    /// The length law's step: full speed, no rows.
    fn from(s: super::PositionStep<T>) -> Self {
        Self {
            qdot: s.qdot,
            lambda_squared: s.lambda_squared,
            manipulability: s.manipulability,
            scale: T::one(),
            dampers: 0,
            relaxed: Relaxed::None,
        }
    }
}

/// The state-dependent inputs of one period.
#[derive(Clone, Copy, Debug)]
pub struct ArmInput<'s, T: RealField + Copy> {
    /// Kinematics at the state.
    pub ks: &'s KinematicState<T>,
    /// Joint angles.
    pub q: &'s JointVector<T>,
    /// Posture of the secondary task.
    pub posture: &'s JointVector<T>,
    /// Accumulated base rotation (rotation vector, inertial).
    pub attitude: &'s Vector3<T>,
    /// The reference's feed-forward velocity at full speed (m/s).
    pub feedforward: &'s Vector3<T>,
    /// The position feedback `K·e` (m/s), never scaled.
    pub feedback: &'s Vector3<T>,
}

/// The objective `½yᵀ·H·y + c(s)ᵀ·y` of step 3, with `c` affine in the task rates.
struct Objective<T: RealField + Copy> {
    h: SMatrix<T, NULL_DIM, NULL_DIM>,
    bn: SMatrix<T, 3, NULL_DIM>,
    b: SMatrix<T, 3, JOINTS>,
    nt: SMatrix<T, NULL_DIM, JOINTS>,
    w_d: Vector3<T>,
    z: JointVector<T>,
    mu: T,
}

impl<T: RealField + Copy> Objective<T> {
    fn linear(&self, task: &JointVector<T>) -> Var<T, NULL_DIM> {
        self.bn.transpose() * (self.b * task - self.w_d) + self.nt * (task - self.z) * self.mu
    }
}

/// The damper rows of `scene` at `ks` for `law` (every pair within the influence zone of the
/// floor), and the nearest pair: [`arm_rates`] needs the first, the tracker's clearance check
/// the second.
pub fn dampers<T: RealField + Copy>(
    scene: &ArmScene<'_, T>,
    law: &ArmLawConfig<T>,
    ks: &KinematicState<T>,
) -> (Dampers<T>, Option<Nearest<T>>) {
    let floor = scene.required() + law.margin;
    Dampers::collect(scene, ks, floor + law.influence)
}

/// Joint rates for one period (module docs); `dampers` from [`dampers`] at the same state.
pub fn arm_rates<T: RealField + Copy>(
    model: &Model<T>,
    cfg: &TrackerConfig<T>,
    damping: &DampingRule<T>,
    law: &ArmLawConfig<T>,
    scene: &ArmScene<'_, T>,
    dampers: &Dampers<T>,
    input: &ArmInput<'_, T>,
) -> Result<ArmRates<T>, TrackError> {
    let ks = input.ks;
    let j = position_rows(&ks.jstar);
    let zero = JointVector::zeros();
    let ff = position_dls(&j, input.feedforward, &zero, damping)?;
    let fb = position_dls(&j, input.feedback, &zero, damping)?;
    let n = null_basis(&j);
    let b = SMatrix::<T, 3, JOINTS>::from_fn(|r, k| el(&ks.base_twist_per_qdot, 3 + r, k));
    let bn = b * n;
    let obj = Objective {
        h: bn.transpose() * bn + SMatrix::<T, NULL_DIM, NULL_DIM>::identity() * law.rate_weight,
        bn,
        b,
        nt: n.transpose(),
        w_d: -input.attitude * law.attitude_gain,
        z: secondary_rates(
            &model.params().limits,
            &cfg.rate_limits,
            input.q,
            input.posture,
            cfg.posture_gain,
            cfg.limit_zone,
        ),
        mu: law.rate_weight,
    };
    let floor = scene.required() + law.margin;
    let src = RowSource {
        model,
        cfg,
        law,
        floor,
        dampers,
        n: &n,
        q: input.q,
    };
    let done = |task: JointVector<T>, y: &Var<T, NULL_DIM>, scale: T, relaxed: Relaxed| ArmRates {
        qdot: task + n * y,
        lambda_squared: ff.lambda_squared,
        manipulability: ff.manipulability,
        scale,
        dampers: dampers.len() as u8,
        relaxed,
    };
    let task_at = |s: T| ff.qdot * s + fb.qdot;
    let attempt = |s: T| {
        let task = task_at(s);
        solve(
            &obj.h,
            &obj.linear(&task),
            &src.rows::<NULL_DIM>(&task, true),
        )
        .map(|x| (task, x))
    };
    if let Ok((task, sol)) = attempt(T::one()) {
        return Ok(done(task, &sol.y, T::one(), Relaxed::None));
    }
    if let Ok(mut best) = attempt(T::zero()) {
        let (mut lo, mut hi) = (T::zero(), T::one());
        for _ in 0..BISECTIONS {
            let mid = (lo + hi) * c::<T>(0.5);
            match attempt(mid) {
                Ok(x) => {
                    best = x;
                    lo = mid;
                }
                Err(_) => hi = mid,
            }
        }
        return Ok(done(best.0, &best.1.y, lo, Relaxed::None));
    }
    // Standing still is infeasible: soften the dampers (then drop the rate bounds).
    let task = task_at(T::zero());
    let h5 = SMatrix::<T, 5, 5>::from_fn(|r, k| {
        if r < NULL_DIM && k < NULL_DIM {
            el(&obj.h, r, k)
        } else if r == k {
            c(SLACK_WEIGHT)
        } else {
            T::zero()
        }
    });
    let c5 = lift::<T, 5>(&obj.linear(&task), T::zero());
    let mut last = QpError::Infeasible;
    for (rates, relaxed) in [(true, Relaxed::Clearance), (false, Relaxed::RateBounds)] {
        match solve(&h5, &c5, &src.rows::<5>(&task, rates)) {
            Ok(sol) => {
                let y = Var::<T, NULL_DIM>::from_fn(|k, _| el(&sol.y, k, 0));
                return Ok(done(task, &y, T::zero(), relaxed));
            }
            Err(e) => last = e,
        }
    }
    Err(TrackError::Qp(last))
}

/// The rotation vector `θ` (rad, inertial) of the attitude `q` relative to `q0`:
/// `exp([θ]×)·R0 = R`. Exact for any angle below π; a series near zero.
pub fn rotation_vector<T: RealField + Copy>(
    q: &nalgebra::UnitQuaternion<T>,
    q0: &nalgebra::UnitQuaternion<T>,
) -> Vector3<T> {
    let rel = q * q0.inverse();
    let qq = rel.quaternion();
    let (w, v) = if qq.w < T::zero() {
        (-qq.w, -qq.imag())
    } else {
        (qq.w, qq.imag())
    };
    let s = v.norm();
    let two = c::<T>(2.0);
    if s < c::<T>(1e-6) {
        // atan2(s, w)/s = (1 − s²/(3w²))/w + O(s⁴)
        let k = if w > T::zero() {
            two / w * (T::one() - s * s / (c::<T>(3.0) * w * w))
        } else {
            two
        };
        v * k
    } else {
        v * (two * s.atan2(w) / s)
    }
}

/// The nearest body at a state, for the tracker's check and report.
pub fn nearest_at<T: RealField + Copy>(
    scene: &ArmScene<'_, T>,
    ks: &KinematicState<T>,
) -> Option<Nearest<T>> {
    scene.nearest(&scene.shapes().place(&ks.fk))
}
