//! The figures of a tracking run ([`Summary`]) and its CSV trajectory.

use std::fmt::Write as _;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;
use spacearm_core::kinematics::{BasePose, Body, JointVector, Model};
use spacearm_core::tracking::{Relaxed, Sample, limit_margin};

/// The figures of the report; each serialised field is a key of `track --json` (SPEC §7).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Summary {
    /// Largest position error over every sample and the final state (m).
    pub max_position_error_m: f64,
    /// Position error at the end of the hold (m).
    pub final_position_error_m: f64,
    /// Rotation angle between the initial and final base attitude (deg).
    pub base_attitude_drift_deg: f64,
    /// Largest base attitude change seen along the run (deg).
    pub max_base_attitude_drift_deg: f64,
    /// Base CoM displacement at the end (m).
    pub base_position_drift_m: f64,
    /// Smallest joint-limit margin over the run (deg) and its joint.
    pub min_joint_limit_margin_deg: f64,
    /// Joint of the smallest margin (1..=7).
    #[serde(rename = "min_joint_limit_margin_joint")]
    pub min_margin_joint: u8,
    /// Largest momentum residual relative to the momentum scale.
    pub max_momentum_residual: f64,
    /// Largest linear / angular momentum residual (kg·m/s, kg·m²/s).
    pub max_momentum_residual_abs: [f64; 2],
    /// Momentum scale: the largest linear / angular momentum of the arm with the base held.
    pub momentum_scale: [f64; 2],
    /// Largest displacement of the system centre of mass (m): zero linear momentum keeps it.
    pub com_drift_m: f64,
    /// Samples.
    pub samples: usize,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Smallest manipulability of J*'s position rows (m³).
    pub min_manipulability: f64,
    /// Samples with damping active.
    pub damped_samples: usize,
    /// Largest joint rate applied (rad/s).
    #[serde(rename = "max_joint_rate_rad_s")]
    pub max_joint_rate: f64,
    /// Samples where the rate limiter scaled the rates.
    pub rate_limited_samples: usize,
    /// Samples where the angle guard clamped a joint.
    pub guarded_samples: usize,
    /// Rotation of the end-effector between start and end (deg; orientation is free).
    pub end_effector_rotation_deg: f64,
    /// Final base rotation vector in the inertial (= initial base) frame (deg): the split
    /// of the drift by base axis.
    pub base_attitude_drift_axis_deg: [f64; 3],
    /// Smallest body-to-obstacle clearance over every sample (m), with its body, obstacle
    /// (1-based) and time; `None` without obstacles. Reported as the `min_link_clearance_*`
    /// keys.
    #[serde(skip)]
    pub min_link_clearance: Option<(f64, Body, u8, f64)>,
    /// Samples where the arm law softened its clearance dampers / dropped its rate bounds.
    #[serde(skip)]
    pub relaxed_samples: [usize; 2],
    /// Most damper rows in one sample.
    #[serde(rename = "max_damper_rows")]
    pub max_dampers: u8,
}

fn angle_deg(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b).to_degrees()
}

fn system_com(model: &Model<f64>, base: &BasePose<f64>, q: &JointVector<f64>) -> Vector3<f64> {
    let p = model.params();
    let fk = model.forward(base, q);
    let sum = p
        .links
        .iter()
        .zip(fk.link_coms.iter())
        .fold(fk.base.position * p.base.mass, |s, (l, c)| s + c * l.mass);
    sum / model.total_mass()
}

#[allow(clippy::too_many_arguments)]
pub(super) fn summarise(
    model: &Model<f64>,
    samples: &[Sample<f64>],
    base0: &BasePose<f64>,
    q0: &JointVector<f64>,
    end: (&BasePose<f64>, &JointVector<f64>),
    final_error: f64,
    ee_rot_start: Matrix3<f64>,
    ee_rot_end: Matrix3<f64>,
    duration: f64,
) -> Summary {
    let com0 = system_com(model, base0, q0);
    let mut s = Summary {
        final_position_error_m: final_error,
        max_position_error_m: final_error,
        samples: samples.len(),
        duration_s: duration,
        min_manipulability: f64::INFINITY,
        min_joint_limit_margin_deg: f64::INFINITY,
        ..Summary::default()
    };
    let lin = |v: &nalgebra::Vector6<f64>| Vector3::new(v.x, v.y, v.z).norm();
    let ang = |v: &nalgebra::Vector6<f64>| Vector3::new(v.w, v.a, v.b).norm();
    for x in samples {
        s.max_position_error_m = s.max_position_error_m.max(x.error);
        s.max_base_attitude_drift_deg = s
            .max_base_attitude_drift_deg
            .max(angle_deg(&base0.orientation, &x.base.orientation));
        let m = x.margin.margin.to_degrees();
        if m < s.min_joint_limit_margin_deg {
            s.min_joint_limit_margin_deg = m;
            s.min_margin_joint = x.margin.joint;
        }
        s.momentum_scale[0] = s.momentum_scale[0].max(lin(&x.arm_momentum));
        s.momentum_scale[1] = s.momentum_scale[1].max(ang(&x.arm_momentum));
        s.max_momentum_residual_abs[0] = s.max_momentum_residual_abs[0].max(lin(&x.momentum));
        s.max_momentum_residual_abs[1] = s.max_momentum_residual_abs[1].max(ang(&x.momentum));
        s.com_drift_m = s
            .com_drift_m
            .max((system_com(model, &x.base, &x.q) - com0).norm());
        s.min_manipulability = s.min_manipulability.min(x.manipulability);
        s.damped_samples += usize::from(x.lambda_squared > 0.0);
        s.max_joint_rate = s.max_joint_rate.max(x.qdot.amax());
        // The arm law solves with the rate bounds as constraints: a scale within rounding of 1
        // is not a limited sample.
        s.rate_limited_samples += usize::from(x.rate_scale < 1.0 - 1e-9);
        s.guarded_samples += usize::from(x.guarded > 0);
        if let Some(n) = &x.nearest {
            if s.min_link_clearance.is_none_or(|m| n.clearance < m.0) {
                s.min_link_clearance = Some((n.clearance, n.body, n.obstacle + 1, x.time));
            }
        }
        s.relaxed_samples[0] += usize::from(x.relaxed == Relaxed::Clearance);
        s.relaxed_samples[1] += usize::from(x.relaxed == Relaxed::RateBounds);
        s.max_dampers = s.max_dampers.max(x.dampers);
    }
    let (base_end, q_end) = end;
    let m_end = limit_margin(&model.params().limits, q_end);
    if m_end.margin.to_degrees() < s.min_joint_limit_margin_deg {
        s.min_joint_limit_margin_deg = m_end.margin.to_degrees();
        s.min_margin_joint = m_end.joint;
    }
    s.com_drift_m = s
        .com_drift_m
        .max((system_com(model, base_end, q_end) - com0).norm());
    s.base_attitude_drift_deg = angle_deg(&base0.orientation, &base_end.orientation);
    let theta = spacearm_core::tracking::rotation_vector(&base_end.orientation, &base0.orientation);
    s.base_attitude_drift_axis_deg = [theta.x, theta.y, theta.z].map(f64::to_degrees);
    s.max_base_attitude_drift_deg = s.max_base_attitude_drift_deg.max(s.base_attitude_drift_deg);
    s.base_position_drift_m = (base_end.position - base0.position).norm();
    let rel = |r: f64, scale: f64| if scale > 0.0 { r / scale } else { r };
    s.max_momentum_residual = rel(s.max_momentum_residual_abs[0], s.momentum_scale[0])
        .max(rel(s.max_momentum_residual_abs[1], s.momentum_scale[1]));
    let dr = ee_rot_start.transpose() * ee_rot_end;
    let cos = ((dr.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    s.end_effector_rotation_deg = cos.acos().to_degrees();
    s
}

/// The trajectory as CSV: one row per control period, SI units, radians.
pub fn trajectory_csv(samples: &[Sample<f64>]) -> String {
    let mut out = String::from("t");
    for i in 1..=7 {
        let _ = write!(out, ",q{i}");
    }
    for i in 1..=7 {
        let _ = write!(out, ",qdot{i}");
    }
    out += ",base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,ee_x,ee_y,ee_z,ref_x,ref_y,ref_z,\
            error,manipulability,lambda2,min_link_clearance,nearest_body,nearest_obstacle,\
            base_rot_x,base_rot_y,base_rot_z\n";
    for s in samples {
        let mut row = format!("{}", s.time);
        for v in s.q.iter().chain(s.qdot.iter()) {
            let _ = write!(row, ",{v}");
        }
        let b = &s.base;
        let qb = b.orientation.quaternion();
        for v in [
            b.position.x,
            b.position.y,
            b.position.z,
            qb.w,
            qb.i,
            qb.j,
            qb.k,
            s.position.x,
            s.position.y,
            s.position.z,
            s.reference.x,
            s.reference.y,
            s.reference.z,
            s.error,
            s.manipulability,
            s.lambda_squared,
        ] {
            let _ = write!(row, ",{v}");
        }
        // Added columns (SPEC §7 allows them after the fixed ones): nearest pair, base
        // rotation vector (rad, inertial). Body 0 is the base, 1..=7 the links.
        match &s.nearest {
            Some(n) => {
                let body = match n.body {
                    Body::Base => 0,
                    Body::Link(i) => i,
                };
                let _ = write!(row, ",{},{body},{}", n.clearance, n.obstacle + 1);
            }
            None => row += ",nan,0,0",
        }
        for v in s.attitude.iter() {
            let _ = write!(row, ",{v}");
        }
        out += &row;
        out.push('\n');
    }
    out
}
