//! Tracking a planned Cartesian path with the free-floating arm (issues 5, 13, 14; SPEC §6).
//!
//! The planner works on the end-effector only; this module turns its waypoints into joint
//! motion while the base floats, and measures how well the arm follows. Two laws use the
//! redundancy: the **length law** (the paper's problem: the point only, a posture pull in
//! the null space) and the **arm law** (the same position task first, then every link clear
//! of every obstacle and the base as still as possible).
//!
//! # Method (one algorithm per file)
//! - [`workspace`]: a scene is scaled and placed in the inertial frame ([`Placement`]), and
//!   every waypoint is checked against the arm's reach ([`check_reach`]).
//! - [`initial`]: the initial joint configuration, by damped least squares from a home pose to
//!   the first waypoint **with the base held** at its initial pose (fixed-base Jacobian Jm).
//! - [`profile`]: each segment of the path is a straight line travelled with a quintic
//!   rest-to-rest time law whose peak speed is the speed bound ([`Segment`]).
//! - [`dls`]: joint rates from the damped least-squares inverse of the **position rows** of J*
//!   (3×7; the end-effector orientation is free), with a secondary task in the null space.
//! - [`limits`]: joint-rate scaling, a hard joint-angle guard, and the secondary task (a
//!   pull toward the initial posture plus a repulsion from joint limits).
//! - [`integrate`]: joints held at the commanded rate over a control period, the reacting
//!   base integrated with Runge–Kutta–Munthe-Kaas (order 4) sub-steps, attitude by the
//!   quaternion exponential map, base twist `−Hb⁻¹·Hbm·q̇` at every stage (zero momentum).
//! - [`clearance`]: every body's shape against every obstacle ([`ArmScene`]), and the rate
//!   at which each gap closes.
//! - [`nullspace`], [`ldp`], [`arm_rows`], [`arm_law`]: the arm law: an orthonormal basis of
//!   the position task's null space, an exact small inequality-constrained least squares
//!   (least distance by NNLS), its rows (clearance dampers, joint bounds), and the law.
//! - [`swivel`], [`posture`]: the arm law's start posture, chosen among the elbow swivel by
//!   running the law over the whole path ahead.
//! - [`settle`]: building blocks for a planner that knows the arm: the state the law
//!   settles into at a point, and the disturbance map (base rotation per small move).
//! - [`arm_table`]: the arm planner's entry of one grid point (configuration, reach, link
//!   clearance, disturbance map → cost), the same on the host and the firmware.
//! - [`config`], [`tracker`]: the loop's settings, and the closed loop, one control period per
//!   call to [`Tracker::step`]. The host drives it segment by segment and records the
//!   returned [`Sample`]s.
//!
//! Everything is generic over `T: RealField + Copy` (the host runs `f64`), fixed-size, without
//! heap or panics; every loop is bounded by the joint count, the sub-step count or an
//! iteration cap given in the configuration.

pub mod arm_law;
pub mod arm_rows;
pub mod arm_table;
pub mod clearance;
pub mod config;
pub mod dls;
pub mod initial;
pub mod integrate;
pub mod ldp;
pub mod limits;
pub mod nullspace;
pub mod posture;
pub mod profile;
pub mod settle;
pub mod swivel;
pub mod tracker;
pub mod workspace;

use core::fmt;

use nalgebra::SMatrix;

use crate::kinematics::{Body, DlsError, JOINTS, KinematicsError};

pub use arm_law::{ArmLawConfig, ArmRates, Relaxed, arm_rates, rotation_vector};
pub use arm_table::{ArmPoint, ArmPoints, PointClass, PointWeights, UNREACHABLE_COST};
pub use clearance::{ArmScene, Nearest, Obstacle, Proximity};
pub use dls::{PositionStep, position_dls};
pub use initial::{InitialConfig, InitialSolution, solve_initial};
pub use integrate::{advance, exp_map};
pub use limits::{LimitMargin, guard_angles, limit_margin, scale_rates, secondary_rates};
pub use posture::{StartChoice, StartConfig, choose_start, look_ahead};
pub use profile::Segment;
pub use settle::{Settled, compose, disturbance_map, settle};
pub use swivel::{SwivelFrame, swivel_configuration};
pub use tracker::{Sample, Tracker, TrackerConfig};
pub use workspace::{Placement, ReachReport, SCALE_RANGE, check_reach, reach_bound, shoulder};

/// 3×7 matrix: the position rows of a Jacobian.
pub type PositionJacobian<T> = SMatrix<T, 3, JOINTS>;

/// Why tracking could not start or had to stop.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrackError {
    /// A tracker or initial-solve setting is not finite or out of range (names the setting).
    BadConfig(&'static str),
    /// The workspace placement is unusable (names the field).
    BadPlacement(&'static str),
    /// Waypoint `waypoint` (0-based) is `distance` m from the shoulder; the limit is `limit` m.
    BeyondReach {
        /// Index of the waypoint.
        waypoint: u16,
        /// Its distance from the shoulder (m).
        distance: f32,
        /// The allowed distance (m).
        limit: f32,
    },
    /// A waypoint is not finite.
    NonFiniteWaypoint(u16),
    /// The initial solve did not reach the start point (`residual` m left).
    InitialSolve {
        /// Remaining position error (m).
        residual: f32,
    },
    /// The initial joint configuration is outside the limits of joint 1..=7.
    OutsideLimits(u8),
    /// The position error exceeded the abort threshold.
    Diverged {
        /// Position error (m).
        error: f32,
        /// Abort threshold (m).
        limit: f32,
    },
    /// The kinematics failed (non-finite state, Hb not factorable).
    Kinematics(KinematicsError),
    /// The damped least-squares step failed.
    Dls(DlsError),
    /// A body came closer to an obstacle than the required clearance.
    Collision {
        /// The body.
        body: Body,
        /// The obstacle (1-based, scene order).
        obstacle: u8,
        /// Its clearance (m).
        clearance: f32,
        /// The required clearance (m).
        required: f32,
        /// Time since tracking started (s).
        time: f32,
    },
    /// The arm law's constrained least squares failed even with every relaxation.
    Qp(ldp::QpError),
    /// The arm law held the end-effector still for longer than [`tracker::STALL_TIME`] (or a
    /// look-ahead ran out of periods): the arm cannot go on along the path while keeping
    /// clear. Names the nearest pair when it stopped.
    Stalled {
        /// Time since tracking started (s).
        time: f32,
        /// The body nearest to an obstacle then.
        body: Body,
        /// That obstacle (1-based; 0 without obstacles).
        obstacle: u8,
        /// Their clearance (m; NaN without obstacles).
        clearance: f32,
    },
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadConfig(s) => write!(f, "tracker setting {s} is not finite or out of range"),
            Self::BadPlacement(s) => write!(f, "workspace {s} is not valid"),
            Self::BeyondReach {
                waypoint,
                distance,
                limit,
            } => write!(
                f,
                "waypoint {waypoint} is beyond reach: {distance:.3} m from the shoulder, \
                 limit {limit:.3} m"
            ),
            Self::NonFiniteWaypoint(i) => write!(f, "waypoint {i} is not finite"),
            Self::InitialSolve { residual } => write!(
                f,
                "initial configuration not found: {residual:.3e} m from the start point"
            ),
            Self::OutsideLimits(j) => write!(f, "joint {j} starts outside its limits"),
            Self::Diverged { error, limit } => write!(
                f,
                "tracking diverged: position error {error:.4} m exceeds {limit:.4} m"
            ),
            Self::Kinematics(e) => write!(f, "kinematics: {e}"),
            Self::Dls(e) => write!(f, "damped least squares: {e}"),
            Self::Collision {
                body,
                obstacle,
                clearance,
                required,
                time,
            } => write!(
                f,
                "{body} cannot stay clear of obstacle {obstacle}: {:.1} mm at t = {time:.2} s \
                 (needs {:.1} mm)",
                clearance * 1e3,
                required * 1e3
            ),
            Self::Qp(e) => write!(f, "arm law: {e}"),
            Self::Stalled {
                time,
                body,
                obstacle,
                clearance,
            } => write!(
                f,
                "{body} cannot stay clear of obstacle {obstacle} along the path: the arm \
                 stopped at t = {time:.2} s, {:.1} mm from it",
                clearance * 1e3
            ),
        }
    }
}

impl core::error::Error for TrackError {}

impl From<KinematicsError> for TrackError {
    fn from(e: KinematicsError) -> Self {
        Self::Kinematics(e)
    }
}

impl From<DlsError> for TrackError {
    fn from(e: DlsError) -> Self {
        Self::Dls(e)
    }
}

impl TrackError {
    /// [`TrackError::Stalled`] at `time` with the nearest pair `nearest`.
    pub(crate) fn stalled<T: nalgebra::RealField + Copy>(
        time: T,
        nearest: Option<Nearest<T>>,
    ) -> Self {
        Self::Stalled {
            time: to_f32(time),
            body: nearest.map_or(Body::Base, |n| n.body),
            obstacle: nearest.map_or(0, |n| n.obstacle.saturating_add(1)),
            clearance: nearest.map_or(f32::NAN, |n| to_f32(n.clearance)),
        }
    }
}

/// `x` as `f32` for error reports (NaN if it cannot be converted).
pub(crate) fn to_f32<T: nalgebra::RealField + Copy>(x: T) -> f32 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN) as f32
}

/// `x` as `f64` (NaN if it cannot be converted).
pub(crate) fn to_f64<T: nalgebra::RealField + Copy>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// The position rows (0..3) of a 6×7 Jacobian.
pub fn position_rows<T: nalgebra::RealField + Copy>(
    j: &crate::kinematics::Jacobian<T>,
) -> PositionJacobian<T> {
    PositionJacobian::from_fn(|r, k| crate::kinematics::el(j, r, k))
}
