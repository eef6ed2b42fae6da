//! The start posture of the arm law: chosen among the elbow swivel, by looking ahead.
//!
//! The nearest inverse-kinematics solution ([`super::solve_initial`]) fixes one point of
//! the arm's self-motion; the arm law then keeps close to whatever branch it starts in, and
//! the branch decides both how much the base turns and whether the links can stay clear
//! (on the paper scene, from 2.1° to 14.5° of final drift, or no clear motion at all, over
//! the swivel circle). [`choose_start`] therefore tries [`StartConfig::swivel_steps`]
//! elbow positions around the shoulder–wrist line ([`super::swivel`]), keeps those whose
//! start is clear, and **predicts** each one by running the arm-law tracker itself over the
//! whole path with a coarse period ([`StartConfig::look_dt`]; the same law, joint limits,
//! rate limits, clearance and free-floating base): a candidate is feasible when that run
//! ends without a collision or a stall, and the feasible candidate with the least final
//! base rotation wins (ties: the larger clearance, then the smaller swivel index). Without
//! any feasible candidate the nearest solution is returned, marked infeasible, and the
//! tracker will refuse the run with its own error.
//!
//! Bounded work: `swivel_steps` candidates, each at most the look-ahead tracker's periods
//! (capped by the path's nominal duration times [`LOOK_SLOWDOWN`]).

use nalgebra::{RealField, Vector3};

use super::arm_law::ArmLawConfig;
use super::clearance::ArmScene;
use super::swivel::{SwivelFrame, swivel_configuration};
use super::{Segment, TrackError, Tracker, TrackerConfig};
use crate::kinematics::{BasePose, JointVector, Model, c};

/// The look-ahead gives up on a candidate that takes this many times the path's nominal
/// number of periods.
pub const LOOK_SLOWDOWN: u32 = 8;

/// Settings of [`choose_start`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartConfig<T> {
    /// Elbow positions tried, evenly around the circle, the first at the nearest solution.
    pub swivel_steps: u8,
    /// Control period of the look-ahead runs (s).
    pub look_dt: T,
    /// Distance kept from the joint limits by the candidates (rad).
    pub guard: T,
}

impl<T: RealField + Copy> StartConfig<T> {
    /// 12 swivel angles (every 30°), look-ahead at 0.1 s, 2° from the limits.
    pub fn reference() -> Self {
        Self {
            swivel_steps: 12,
            look_dt: c(0.1),
            guard: c(2f64.to_radians()),
        }
    }
}

/// What [`choose_start`] found.
#[derive(Clone, Copy, Debug)]
pub struct StartChoice<T: nalgebra::Scalar> {
    /// The start configuration.
    pub q: JointVector<T>,
    /// Its swivel angle from the nearest solution (rad).
    pub swivel: T,
    /// Whether the look-ahead run of this start reached the goal clear of every obstacle.
    pub feasible: bool,
    /// Predicted final base rotation (rad), from the look-ahead.
    pub predicted_drift: T,
    /// Predicted smallest clearance (m), from the look-ahead.
    pub predicted_clearance: T,
    /// Candidates with a clear start / with a feasible look-ahead.
    pub candidates: (u8, u8),
}

/// The predicted final drift and smallest clearance of the arm law from `q` along
/// `waypoints` (then `hold` s at the goal), with the period `dt`.
#[allow(clippy::too_many_arguments)]
pub fn look_ahead<T: RealField + Copy>(
    model: &Model<T>,
    config: &TrackerConfig<T>,
    law: &ArmLawConfig<T>,
    scene: &ArmScene<'_, T>,
    base: &BasePose<T>,
    q: &JointVector<T>,
    waypoints: &[Vector3<T>],
    hold: T,
) -> Result<(T, T), TrackError> {
    let mut t = Tracker::new(model, *config, *q, *base)?.with_scene(*scene, Some(*law))?;
    let mut cap: u64 = 0;
    for w in waypoints.windows(2) {
        if let [a, b] = w {
            cap += u64::from(Segment::new(*a, *b, config.speed)?.steps(config.dt));
        }
    }
    cap = (cap + u64::from(Segment::hold(Vector3::zeros(), hold)?.steps(config.dt)) + 1)
        .saturating_mul(u64::from(LOOK_SLOWDOWN));
    let mut used: u64 = 0;
    let mut min_clear = T::max_value().unwrap_or_else(T::one);
    let mut run = |t: &mut Tracker<'_, T>| -> Result<(), TrackError> {
        while !t.segment_finished() {
            let s = t.step()?;
            if let Some(n) = s.nearest {
                min_clear = min_clear.min(n.clearance);
            }
            used += 1;
            if used > cap {
                return Err(TrackError::stalled(t.time(), s.nearest));
            }
        }
        Ok(())
    };
    for w in waypoints.windows(2) {
        if let [a, b] = w {
            t.line_to(*a, *b)?;
            run(&mut t)?;
        }
    }
    if let Some(goal) = waypoints.last() {
        t.set_segment(Segment::hold(*goal, hold)?);
        run(&mut t)?;
    }
    let drift = t.base().orientation.angle_to(&base.orientation);
    Ok((drift, min_clear))
}

/// The start posture of the module docs, from the nearest solution `nearest` at the first
/// waypoint. `config.dt` is replaced by `start.look_dt` for the look-ahead runs.
#[allow(clippy::too_many_arguments)]
pub fn choose_start<T: RealField + Copy>(
    model: &Model<T>,
    config: &TrackerConfig<T>,
    law: &ArmLawConfig<T>,
    scene: &ArmScene<'_, T>,
    base: &BasePose<T>,
    nearest: &JointVector<T>,
    waypoints: &[Vector3<T>],
    hold: T,
    start: &StartConfig<T>,
) -> Result<StartChoice<T>, TrackError> {
    if !(start.look_dt.is_finite() && start.look_dt > T::zero() && start.swivel_steps > 0) {
        return Err(TrackError::BadConfig("start look_dt/swivel_steps"));
    }
    let mut look = *config;
    look.dt = start.look_dt;
    look.gain = look.gain.min(T::one() / look.dt);
    let mut choice = StartChoice {
        q: *nearest,
        swivel: T::zero(),
        feasible: false,
        predicted_drift: T::zero(),
        predicted_clearance: T::zero(),
        candidates: (0, 0),
    };
    let Some(frame) = SwivelFrame::of(model, base, nearest) else {
        return Ok(choice);
    };
    let floor = scene.required() + law.margin;
    let mut best: Option<(T, T, u8)> = None;
    let steps = start.swivel_steps;
    for k in 0..steps {
        let phi = T::two_pi() * c::<T>(f64::from(k)) / c::<T>(f64::from(steps));
        let q = if k == 0 {
            Some(*nearest)
        } else {
            swivel_configuration(model, base, nearest, &frame, phi, start.guard)
        };
        let Some(q) = q else { continue };
        let ks = model.evaluate(base, &q)?;
        let clear0 = super::arm_law::nearest_at(scene, &ks).map_or(floor, |n| n.clearance);
        if clear0 < floor || !clear0.is_finite() {
            continue;
        }
        choice.candidates.0 = choice.candidates.0.saturating_add(1);
        let Ok((drift, clear)) = look_ahead(model, &look, law, scene, base, &q, waypoints, hold)
        else {
            continue;
        };
        choice.candidates.1 = choice.candidates.1.saturating_add(1);
        let better = best.is_none_or(|(d, cl, _)| drift < d || (drift == d && clear > cl));
        if better {
            best = Some((drift, clear, k));
            choice.q = q;
            choice.swivel = phi;
            choice.feasible = true;
            choice.predicted_drift = drift;
            choice.predicted_clearance = clear;
        }
    }
    Ok(choice)
}
