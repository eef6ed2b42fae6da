//! Building blocks for a planner that knows the arm (issues 13–14): the configuration the
//! arm law settles into at a point, and the base rotation a small move costs there.
//!
//! - [`settle`]: from a neighbouring state `(q, base)` (its end-effector at some point), the
//!   arm-law tracker itself follows the straight move to `to` (quintic profile, the caller's
//!   [`TrackerConfig`], typically a coarse period) and holds `hold` seconds; it returns the
//!   state it ends in, the smallest link clearance met on the way and at the end, and the base
//!   rotation of the move. The law pulls the base back toward `attitude_ref` (the attitude at
//!   the start of the whole path, for a chain of moves). A point whose move fails ([`TrackError::Collision`],
//!   [`TrackError::Stalled`], ...) is one the arm cannot reach clear from that neighbour: a
//!   grid build can mark it not live. Chaining calls along a path chains the law's state
//!   (pass the previous result's `q` and `base`).
//! - [`disturbance_map`]: the 3×3 matrix `D(q)` with `δθ_base ≈ D·δx` for a small
//!   end-effector displacement `δx` under the arm law's objective without its constraints and
//!   without the attitude pull (the linear part of the law: `q̇ = J⁺·δx + N·y*`,
//!   `y* = −H⁻¹·(B·N)ᵀ·B·J⁺·δx`, `H = (B·N)ᵀ·(B·N) + μ·E`). Composing `exp([D·δx]×)`
//!   along a path predicts its base rotation as a rotation (non-commutative, as the real
//!   drift is); `tests/tests/tracking_arm.rs` compares that prediction with the tracker.
//!
//! Both are generic over the scalar (no heap, no panics); their cost per call on the host is
//! measured by `cargo bench -p spacearm-core --bench arm` (docs/tracking.md).

use nalgebra::{Matrix3, RealField, SMatrix, UnitQuaternion, Vector3};

use super::arm_law::ArmLawConfig;
use super::clearance::{ArmScene, Nearest};
use super::nullspace::{NULL_DIM, null_basis};
use super::{Segment, TrackError, Tracker, TrackerConfig, position_dls, position_rows};
use crate::kinematics::{BasePose, Cholesky, DampingRule, JOINTS, JointVector, Model, c, el};

/// Most periods [`settle`] runs, in multiples of the move's nominal periods (the law may
/// slow down; beyond this the move is refused as stalled).
pub const SETTLE_SLOWDOWN: u32 = 20;

/// What [`settle`] ends in.
#[derive(Clone, Copy, Debug)]
pub struct Settled<T: RealField + Copy> {
    /// Joint angles at the end.
    pub q: JointVector<T>,
    /// Base pose at the end.
    pub base: BasePose<T>,
    /// The nearest (body, obstacle) pair over the move, `None` without obstacles.
    pub min_clearance: Option<Nearest<T>>,
    /// The nearest pair at the end state.
    pub end_clearance: Option<Nearest<T>>,
    /// Base rotation over the move (rotation vector, rad, inertial).
    pub rotation: Vector3<T>,
    /// End-effector distance from `to` at the end (m).
    pub residual: T,
    /// Control periods used.
    pub periods: u32,
}

fn keep_min<T: RealField + Copy>(
    a: Option<Nearest<T>>,
    b: Option<Nearest<T>>,
) -> Option<Nearest<T>> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.clearance < x.clearance { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

/// The arm law's end state after the straight move from the end-effector of `(q, base)` to
/// `to`, then `hold` seconds there (module docs).
#[allow(clippy::too_many_arguments)]
pub fn settle<T: RealField + Copy>(
    model: &Model<T>,
    config: &TrackerConfig<T>,
    law: &ArmLawConfig<T>,
    scene: &ArmScene<'_, T>,
    q: &JointVector<T>,
    base: &BasePose<T>,
    attitude_ref: &UnitQuaternion<T>,
    to: &Vector3<T>,
    hold: T,
) -> Result<Settled<T>, TrackError> {
    let mut t = Tracker::new(model, *config, *q, *base)?
        .with_attitude_reference(*attitude_ref)
        .with_scene(*scene, Some(*law))?;
    let from = model.forward(base, q).end_effector.position;
    let mv = Segment::new(from, *to, config.speed)?;
    let dwell = Segment::hold(*to, hold)?;
    let nominal = mv
        .steps(config.dt)
        .saturating_add(dwell.steps(config.dt))
        .saturating_add(1);
    let cap = nominal.saturating_mul(SETTLE_SLOWDOWN);
    let mut periods = 0u32;
    let mut min_clearance = None;
    for seg in [mv, dwell] {
        t.set_segment(seg);
        while !t.segment_finished() {
            let s = t.step()?;
            min_clearance = keep_min(min_clearance, s.nearest);
            periods += 1;
            if periods > cap {
                return Err(TrackError::stalled(t.time(), s.nearest));
            }
        }
    }
    let end = t.base();
    let ks = model.evaluate(&end, &t.q())?;
    let end_clearance = super::arm_law::nearest_at(scene, &ks);
    Ok(Settled {
        q: t.q(),
        base: end,
        min_clearance: keep_min(min_clearance, end_clearance),
        end_clearance,
        rotation: super::rotation_vector(&end.orientation, &base.orientation),
        residual: (ks.fk.end_effector.position - to).norm(),
        periods,
    })
}

/// `D(q)` of the module docs at `(q, base)`: base rotation vector per end-effector
/// displacement (rad/m), inertial.
pub fn disturbance_map<T: RealField + Copy>(
    model: &Model<T>,
    law: &ArmLawConfig<T>,
    damping: &DampingRule<T>,
    base: &BasePose<T>,
    q: &JointVector<T>,
) -> Result<Matrix3<T>, TrackError> {
    let ks = model.evaluate(base, q)?;
    let j = position_rows(&ks.jstar);
    let n = null_basis(&j);
    let b = SMatrix::<T, 3, JOINTS>::from_fn(|r, k| el(&ks.base_twist_per_qdot, 3 + r, k));
    let bn = b * n;
    let h: SMatrix<T, NULL_DIM, NULL_DIM> =
        bn.transpose() * bn + SMatrix::<T, NULL_DIM, NULL_DIM>::identity() * law.rate_weight;
    let chol = Cholesky::new(&h).map_err(|_| TrackError::BadConfig("arm law rate_weight"))?;
    let zero = JointVector::zeros();
    let mut d = Matrix3::zeros();
    for (k, mut col) in d.column_iter_mut().enumerate() {
        let e = Vector3::from_fn(|i, _| if i == k { T::one() } else { T::zero() });
        let task = position_dls(&j, &e, &zero, damping)?.qdot;
        let y = -chol.solve_vector(&(bn.transpose() * (b * task)));
        let w = b * (task + n * y);
        col.iter_mut().zip(w.iter()).for_each(|(dst, s)| *dst = *s);
    }
    Ok(d)
}

/// The rotation `exp([θ]×)·R` for a rotation vector `θ` (composition of predicted moves).
pub fn compose<T: RealField + Copy>(
    r: &UnitQuaternion<T>,
    theta: &Vector3<T>,
) -> UnitQuaternion<T> {
    super::exp_map(r, theta, c::<T>(1.0))
}
