//! The arm planner's data at one grid point (issue 13): the configuration the tracker would
//! hold there, its reach, link clearance and disturbance map, and the cost they give.
//!
//! One function for the host and the firmware: both fill the colony's arm table
//! (`colony::ArmCosts`, a layer this one may not name) point by point from [`ArmPoints::at`],
//! so the same scene gives the same table bits on every target (basic IEEE operations, and
//! nalgebra's transcendental functions through `libm`; docs/armplan.md).
//!
//! The configuration at a point is the damped least-squares solution from the start's
//! nearest solution (base held at its initial pose, [`solve_initial`]): minimum-norm steps
//! stay on the start's branch, as the arm law does (it keeps to the branch it starts in).
//! From it:
//! - **reach**: a point the solve cannot reach (beyond reach, or stopped by a joint limit),
//!   or whose clearance cannot be evaluated, costs [`UNREACHABLE_COST`] clearance weights;
//! - **clearance**: the smallest link clearance of that configuration; a point whose
//!   configuration is closer than `required + band` costs `clearance_weight ·
//!   (required + band − clearance)/band` (capped at 2): the arm law would have to
//!   reconfigure there, which is what turns the base most (docs/tracking.md);
//! - **disturbance map** `D` ([`disturbance_map`]), mapped to rad per scene unit.
//!
//! Work per point: one [`solve_initial`] (at most `max_iterations` steps), one kinematics
//! evaluation with the link distances, one disturbance map. No heap, no panics.

use nalgebra::{RealField, Vector3};

use super::arm_law::{ArmLawConfig, nearest_at};
use super::clearance::ArmScene;
use super::{InitialConfig, Placement, TrackError, TrackerConfig, disturbance_map, solve_initial};
use crate::kinematics::{BasePose, DampingRule, JointVector, Model, c, el};

/// Cost, in clearance weights, of a point the arm's configuration cannot reach.
pub const UNREACHABLE_COST: f64 = 4.0;

/// The clearance cost's two numbers (the scene's `[objective]` table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointWeights<T> {
    /// Scene length units charged per point whose configuration is a whole band too close.
    pub clearance_weight: T,
    /// Width of the clearance band above the requirement (m).
    pub band: T,
}

/// What decided a point's cost.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointClass {
    /// No configuration (or no clearance) there: [`UNREACHABLE_COST`] weights.
    Unreachable,
    /// A configuration within `required + band` of an obstacle.
    Penalised,
    /// A configuration clear by more than the band.
    Clear,
}

/// One point's entry of the arm table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPoint<T: nalgebra::Scalar> {
    /// The configuration the tracker would hold there (`None`: the solve failed).
    pub q: Option<JointVector<T>>,
    /// `D`, row-major, rad of base rotation per scene unit (zero when unreachable).
    pub map: [T; 9],
    /// Cost of visiting the point (scene length units).
    pub cost: T,
    /// Why.
    pub class: PointClass,
}

/// Everything [`ArmPoints::at`] needs, checked once.
#[derive(Clone, Copy, Debug)]
pub struct ArmPoints<'s, 'a, T: RealField + Copy> {
    model: &'s Model<T>,
    placement: &'s Placement<T>,
    scene: &'s ArmScene<'a, T>,
    law: &'s ArmLawConfig<T>,
    damping: DampingRule<T>,
    q_start: JointVector<T>,
    weights: PointWeights<T>,
}

impl<'s, 'a, T: RealField + Copy> ArmPoints<'s, 'a, T> {
    /// The point data of `scene` placed by `placement`, every configuration solved from
    /// `q_start` (the start's nearest solution); `config` gives the damping of the maps.
    /// Refuses an invalid tracker or law setting, and weights that are not finite with
    /// `band > 0`, `clearance_weight ≥ 0`.
    #[allow(clippy::too_many_arguments)]
    pub fn new_checked(
        model: &'s Model<T>,
        placement: &'s Placement<T>,
        scene: &'s ArmScene<'a, T>,
        law: &'s ArmLawConfig<T>,
        config: &TrackerConfig<T>,
        q_start: JointVector<T>,
        weights: PointWeights<T>,
    ) -> Result<Self, TrackError> {
        let damping = config.validate()?;
        law.validate()?;
        let w = weights;
        let ok = w.band.is_finite()
            && w.band > T::zero()
            && w.clearance_weight.is_finite()
            && w.clearance_weight >= T::zero();
        if !ok {
            return Err(TrackError::BadConfig(
                "objective clearance_weight/clearance_band",
            ));
        }
        if !q_start.iter().all(|x| x.is_finite()) {
            return Err(TrackError::BadConfig("start configuration"));
        }
        Ok(Self {
            model,
            placement,
            scene,
            law,
            damping,
            q_start,
            weights,
        })
    }

    /// The entry of the grid point at scene coordinates `p` (module docs).
    pub fn at(&self, p: &Vector3<T>) -> ArmPoint<T> {
        let target = self.placement.to_inertial(p);
        let base = BasePose::identity();
        let cfg = InitialConfig::reference();
        let Ok(sol) = solve_initial(self.model, &base, &self.q_start, &target, &cfg) else {
            return self.unreachable();
        };
        let q = sol.q;
        let mut map = [T::zero(); 9];
        if let Ok(d) = disturbance_map(self.model, self.law, &self.damping, &base, &q) {
            // rad per metre (inertial) → rad per scene unit: δx_inertial = scale·R·δx_scene.
            let m = d * self.placement.rotation() * self.placement.scale();
            for (i, o) in map.iter_mut().enumerate() {
                *o = el(&m, i / 3, i % 3);
            }
        }
        let clearance = self
            .model
            .evaluate(&base, &q)
            .ok()
            .and_then(|ks| nearest_at(self.scene, &ks))
            .map(|n| n.clearance);
        let Some(clearance) = clearance else {
            // Solved, but no clearance (no obstacle, or the kinematics failed): charged as
            // unreachable, with the map kept.
            return ArmPoint {
                q: Some(q),
                map,
                ..self.unreachable()
            };
        };
        let w = &self.weights;
        let required = self.scene.required();
        let deficit = clamp((required + w.band - clearance) / w.band, T::zero(), c(2.0));
        ArmPoint {
            q: Some(q),
            map,
            cost: w.clearance_weight * deficit,
            class: if deficit > T::zero() {
                PointClass::Penalised
            } else {
                PointClass::Clear
            },
        }
    }

    fn unreachable(&self) -> ArmPoint<T> {
        ArmPoint {
            q: None,
            map: [T::zero(); 9],
            cost: self.weights.clearance_weight * c(UNREACHABLE_COST),
            class: PointClass::Unreachable,
        }
    }
}

/// `x` clamped to `[lo, hi]` as `f64::clamp` does it (NaN stays NaN).
fn clamp<T: RealField + Copy>(x: T, lo: T, hi: T) -> T {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}
