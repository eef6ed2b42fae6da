//! The closed tracking loop: one control period per [`Tracker::step`].
//!
//! At step `k` (time `t_k = k·dt` into the current segment), with the state `(q, base)`:
//!
//! 1. J*, Jb, Hb, Hbm at the state ([`Model::evaluate`]); actual end-effector position `x`.
//! 2. Command `ẋ_c = (x_ref(t_{k+1}) − x_ref(t_k))/dt + K·(x_ref(t_k) − x)`: the reference's
//!    mean velocity over the period (exact feed-forward for a held rate) plus proportional
//!    feedback on the position error.
//! 3. `q̇ = J⁺·ẋ_c + (E − J⁺J)·z` with the damped inverse of J*'s position rows
//!    ([`super::position_dls`]) and the secondary task `z` of [`super::limits`]. Orientation
//!    is free.
//! 4. Rate scaling into the joint-rate limits, then the joint-angle guard.
//! 5. Base twist `−Hb⁻¹·Hbm·q̇`; momentum residual `Hb·[v_b; ω_b] + Hbm·q̇` (zero up to
//!    rounding) and the arm's own momentum `Hbm·q̇` (what it would be with the base held),
//!    both recorded.
//! 6. Joints and base advanced over `dt` ([`super::advance`]).
//!
//! That is the **length law** (the paper's problem: only the point matters), and steps 3-4
//! are all it does with the redundancy. Given an [`ArmScene`] ([`Tracker::with_scene`]), the
//! tracker also measures every body's clearance at every sample (reported, not acted on);
//! with an [`ArmLawConfig`] too it runs the **arm law** of [`super::arm_law`] in step 3
//! instead (clearance dampers and joint bounds as constraints, least base rotation as the
//! objective, all in the null space of the position task), and stops with
//! [`TrackError::Collision`] as soon as a body is closer to an obstacle than required.
//!
//! The returned [`Sample`] describes the state at `t_k` and the rates applied from it.

use nalgebra::{RealField, UnitQuaternion, Vector3};

use super::arm_law::{
    ArmInput, ArmLawConfig, Relaxed, arm_rates, dampers, nearest_at, rotation_vector,
};
use super::clearance::{ArmScene, Nearest};
use super::limits::{guard_angles, limit_margin, scale_rates, secondary_rates};
use super::{Segment, TrackError, advance, position_dls, position_rows, to_f32, to_f64};
use crate::kinematics::{BasePose, DampingRule, JointVector, KinematicState, Model, Vector6, c};

pub use super::config::{REFERENCE_LAMBDA_MAX, REFERENCE_W0, TrackerConfig};

/// One control period, as recorded by the host.
#[derive(Clone, Copy, Debug)]
pub struct Sample<T: nalgebra::Scalar> {
    /// Time since tracking started (s).
    pub time: T,
    /// Joint angles at the start of the period (rad).
    pub q: JointVector<T>,
    /// Joint rates applied over the period (rad/s).
    pub qdot: JointVector<T>,
    /// Base pose at the start of the period.
    pub base: BasePose<T>,
    /// Base twist `[v_b; ω_b]` induced by `qdot` at that state.
    pub base_twist: Vector6<T>,
    /// Actual end-effector position (m).
    pub position: Vector3<T>,
    /// Reference position (m).
    pub reference: Vector3<T>,
    /// `|reference − position|` (m).
    pub error: T,
    /// Commanded end-effector velocity `ẋ_c` (feed-forward plus feedback, m/s).
    pub command: Vector3<T>,
    /// Momentum residual `Hb·[v_b; ω_b] + Hbm·q̇` (`[P; L_b]`, kg·m/s and kg·m²/s).
    pub momentum: Vector6<T>,
    /// The arm's momentum with the base held, `Hbm·q̇` (the scale of `momentum`).
    pub arm_momentum: Vector6<T>,
    /// Manipulability of J*'s position rows (m³).
    pub manipulability: T,
    /// Damping `λ²` used (m²).
    pub lambda_squared: T,
    /// `|q̇|` straight out of the damped least squares, before any limit (rad/s).
    pub dls_rate_norm: T,
    /// Factor applied by the rate limiter (1 when inactive).
    pub rate_scale: T,
    /// Joints clamped by the angle guard in this period.
    pub guarded: u8,
    /// Smallest joint-limit margin at `q` (rad) and its joint.
    pub margin: super::LimitMargin<T>,
    /// Base rotation since the start (rotation vector, rad, inertial) at the sample.
    pub attitude: Vector3<T>,
    /// The nearest (body, obstacle) pair at the sample, when the tracker has a scene.
    pub nearest: Option<Nearest<T>>,
    /// Rows the arm law dropped ([`Relaxed::None`] for the length law).
    pub relaxed: Relaxed,
    /// Damper rows the arm law used (0 for the length law).
    pub dampers: u8,
    /// Factor by which the arm law slowed the reference in this period (1: full speed).
    pub time_scale: T,
}

/// The tracking loop's state. Holds the model (and the scene) by reference; no heap.
#[derive(Clone, Copy, Debug)]
pub struct Tracker<'m, T: RealField + Copy> {
    model: &'m Model<T>,
    config: TrackerConfig<T>,
    damping: DampingRule<T>,
    scene: Option<ArmScene<'m, T>>,
    law: Option<ArmLawConfig<T>>,
    attitude0: UnitQuaternion<T>,
    q: JointVector<T>,
    base: BasePose<T>,
    posture: JointVector<T>,
    segment: Segment<T>,
    segment_steps: u32,
    step_in_segment: u32,
    total_steps: u64,
    /// Path clock within the segment under the arm law (s), which may run slow.
    path_time: T,
    /// Periods in a row in which the path clock did not advance.
    stalled: u32,
}

/// Time (s) the arm law may hold the path clock still before the run is refused
/// ([`TrackError::Stalled`]).
pub const STALL_TIME: f64 = 10.0;

impl<'m, T: RealField + Copy> Tracker<'m, T> {
    /// A tracker at rest in `(q, base)`; the posture of the secondary task is `q`. The first
    /// segment is a zero-length hold at the current end-effector position.
    pub fn new(
        model: &'m Model<T>,
        config: TrackerConfig<T>,
        q: JointVector<T>,
        base: BasePose<T>,
    ) -> Result<Self, TrackError> {
        let damping = config.validate()?;
        for ((&qi, l), n) in q.iter().zip(model.params().limits.iter()).zip(1u8..) {
            if !(qi.is_finite() && qi >= l.lower && qi <= l.upper) {
                return Err(TrackError::OutsideLimits(n));
            }
        }
        let x = model.evaluate(&base, &q)?.fk.end_effector.position;
        let segment = Segment::hold(x, T::zero())?;
        Ok(Self {
            model,
            config,
            damping,
            scene: None,
            law: None,
            attitude0: base.orientation,
            q,
            base,
            posture: q,
            segment,
            segment_steps: 0,
            step_in_segment: 0,
            total_steps: 0,
            path_time: T::zero(),
            stalled: 0,
        })
    }

    /// Measures every body's clearance from `scene`'s obstacles at every sample; with
    /// `law`, follows with the arm law instead of the length law and refuses a state closer
    /// than the scene's required clearance (also the initial one).
    pub fn with_scene(
        mut self,
        scene: ArmScene<'m, T>,
        law: Option<ArmLawConfig<T>>,
    ) -> Result<Self, TrackError> {
        if let Some(l) = &law {
            l.validate()?;
        }
        self.scene = Some(scene);
        self.law = law;
        let ks = self.model.evaluate(&self.base, &self.q)?;
        self.check_clear(&ks)?;
        Ok(self)
    }

    /// Measures the base rotation (and pulls it back, under the arm law) from `attitude`
    /// instead of the start attitude: a tracker that continues a run started elsewhere.
    pub fn with_attitude_reference(mut self, attitude: UnitQuaternion<T>) -> Self {
        self.attitude0 = attitude;
        self
    }

    /// The settings.
    pub fn config(&self) -> &TrackerConfig<T> {
        &self.config
    }

    /// The nearest pair at `ks`; an error under the arm law when it is too close.
    fn check_clear(&self, ks: &KinematicState<T>) -> Result<Option<Nearest<T>>, TrackError> {
        let Some(scene) = &self.scene else {
            return Ok(None);
        };
        self.refuse_close(nearest_at(scene, ks))
    }

    /// `nearest`, or [`TrackError::Collision`] under the arm law when it is too close.
    fn refuse_close(&self, nearest: Option<Nearest<T>>) -> Result<Option<Nearest<T>>, TrackError> {
        let Some(scene) = &self.scene else {
            return Ok(nearest);
        };
        if let (Some(n), Some(_)) = (&nearest, &self.law) {
            if n.clearance < scene.required() || !n.clearance.is_finite() {
                return Err(TrackError::Collision {
                    body: n.body,
                    obstacle: n.obstacle.saturating_add(1),
                    clearance: to_f32(n.clearance),
                    required: to_f32(scene.required()),
                    time: to_f32(self.time()),
                });
            }
        }
        Ok(nearest)
    }

    /// Current joint angles (rad).
    pub fn q(&self) -> JointVector<T> {
        self.q
    }

    /// Current base pose.
    pub fn base(&self) -> BasePose<T> {
        self.base
    }

    /// Time since tracking started (s): control periods times `dt`.
    pub fn time(&self) -> T {
        self.config.dt * c::<T>(self.total_steps as f64)
    }

    /// Starts following `segment` from its beginning.
    pub fn set_segment(&mut self, segment: Segment<T>) {
        self.segment_steps = segment.steps(self.config.dt);
        self.segment = segment;
        self.step_in_segment = 0;
        self.path_time = T::zero();
    }

    /// Starts the straight segment `from → to` at the configured speed.
    pub fn line_to(&mut self, from: Vector3<T>, to: Vector3<T>) -> Result<(), TrackError> {
        let s = Segment::new(from, to, self.config.speed)?;
        self.set_segment(s);
        Ok(())
    }

    /// The segment being followed.
    pub fn segment(&self) -> &Segment<T> {
        &self.segment
    }

    /// Control periods the current segment takes at full speed (the arm law may take more).
    pub fn segment_steps(&self) -> u32 {
        self.segment_steps
    }

    /// True once the reference has reached the segment's end: after
    /// [`Tracker::segment_steps`] periods under the length law, when the (possibly slowed)
    /// path clock reaches the segment's duration under the arm law.
    pub fn segment_finished(&self) -> bool {
        if self.law.is_some() {
            self.path_time >= self.segment.duration() || self.segment_steps == 0
        } else {
            self.step_in_segment >= self.segment_steps
        }
    }

    /// Runs one control period (module docs) and returns what happened in it.
    pub fn step(&mut self) -> Result<Sample<T>, TrackError> {
        let cfg = self.config;
        let model = self.model;
        let limits = &model.params().limits;
        let ks = model.evaluate(&self.base, &self.q)?;
        let x = ks.fk.end_effector.position;
        let t0 = if self.law.is_some() {
            self.path_time
        } else {
            cfg.dt * c::<T>(f64::from(self.step_in_segment))
        };
        let r0 = self.segment.position(t0);
        let r1 = self.segment.position(t0 + cfg.dt);
        let e = r0 - x;
        let error = e.norm();
        // A NaN error also aborts.
        if !error.is_finite() || error > cfg.abort_error {
            return Err(TrackError::Diverged {
                error: to_f32(error),
                limit: to_f32(cfg.abort_error),
            });
        }
        let xdot = (r1 - r0) / cfg.dt + e * cfg.gain;
        let attitude = rotation_vector(&self.base.orientation, &self.attitude0);
        let nearest;
        let s = match (&self.law, &self.scene) {
            (Some(law), Some(scene)) => {
                let (rows, near) = dampers(scene, law, &ks);
                nearest = self.refuse_close(near)?;
                let feedforward = (r1 - r0) / cfg.dt;
                let feedback = e * cfg.gain;
                let input = ArmInput {
                    ks: &ks,
                    q: &self.q,
                    posture: &self.posture,
                    attitude: &attitude,
                    feedforward: &feedforward,
                    feedback: &feedback,
                };
                arm_rates(model, &cfg, &self.damping, law, scene, &rows, &input)?
            }
            _ => {
                nearest = self.check_clear(&ks)?;
                let z = secondary_rates(
                    limits,
                    &cfg.rate_limits,
                    &self.q,
                    &self.posture,
                    cfg.posture_gain,
                    cfg.limit_zone,
                );
                let j = position_rows(&ks.jstar);
                position_dls(&j, &xdot, &z, &self.damping)?.into()
            }
        };
        let (scaled, rate_scale) = scale_rates(&s.qdot, &cfg.rate_limits);
        let (qdot, guarded) = guard_angles(limits, &self.q, &scaled, cfg.dt, cfg.limit_guard);
        let base_twist = ks.base_twist_per_qdot * qdot;
        let arm_momentum = ks.hbm * qdot;
        let momentum = ks.hb * base_twist + arm_momentum;
        let sample = Sample {
            time: self.time(),
            q: self.q,
            qdot,
            base: self.base,
            base_twist,
            position: x,
            reference: r0,
            error,
            command: xdot,
            momentum,
            arm_momentum,
            manipulability: s.manipulability,
            lambda_squared: s.lambda_squared,
            dls_rate_norm: s.qdot.norm(),
            rate_scale,
            guarded,
            margin: limit_margin(limits, &self.q),
            attitude,
            nearest,
            relaxed: s.relaxed,
            dampers: s.dampers,
            time_scale: s.scale,
        };
        let (base, q) = advance(model, &self.base, &self.q, &qdot, cfg.dt, cfg.substeps)?;
        self.base = base;
        self.q = q;
        if self.law.is_some() {
            self.path_time += cfg.dt * s.scale;
            self.stalled = if s.scale > T::zero() {
                0
            } else {
                self.stalled.saturating_add(1)
            };
            if to_f64(cfg.dt) * f64::from(self.stalled) > STALL_TIME && !self.segment_finished() {
                return Err(TrackError::stalled(self.time(), nearest));
            }
        }
        self.step_in_segment = self.step_in_segment.saturating_add(1);
        self.total_steps = self.total_steps.saturating_add(1);
        Ok(sample)
    }
}
