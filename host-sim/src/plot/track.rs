//! The tracking figure (issues 6, 13, 14): stacked panels over time — the joint angles
//! q1..q7 with the joint limits near them as dashed lines, the end-effector position error on
//! a log scale, the base attitude drift (the angle of `R0ᵀ·R(t)`, `R0` the first sample's base
//! attitude, and the components of its rotation vector, in the initial base frame), and, when
//! the run measured it, the smallest link clearance with the required one. A second run of
//! the same path with the other objective may be drawn dashed in the last two panels for
//! comparison (its own time axis: the arm law may take longer).
//!
//! Curves are thinned before drawing, deterministically: the samples are cut into at most
//! [`BUCKETS`] runs of equal length and each run keeps its smallest and largest value in
//! time order, so that peaks survive (the error's especially) and the SVG stays small.

use plotters::prelude::*;
use spacearm_core::kinematics::JointLimit;
use spacearm_core::tracking::Sample;

/// Most runs a curve is thinned to (two points each at most).
pub const BUCKETS: usize = 1000;

/// Colours of q1..q7 (the "tab10" palette).
pub const JOINTS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];
/// Colour of the joint-limit lines.
pub const LIMIT: RGBColor = RGBColor(127, 127, 127);
/// Colour of the end-effector error curve.
pub const ERROR: RGBColor = RGBColor(23, 190, 207);
/// Colour of the base attitude drift angle.
pub const ATTITUDE: RGBColor = RGBColor(30, 30, 30);
/// Colour of the comparison run (the other objective), drawn dashed.
pub const OTHER: RGBColor = RGBColor(150, 150, 150);
/// Colour of the link-clearance curve.
pub const CLEARANCE: RGBColor = RGBColor(152, 78, 163);
/// Colour of the required clearance line.
pub const REQUIRED: RGBColor = RGBColor(228, 26, 28);
/// Colours of the attitude's rotation-vector components x, y, z.
pub const AXES: [RGBColor; 3] = [
    RGBColor(228, 26, 28),
    RGBColor(77, 175, 74),
    RGBColor(55, 126, 184),
];

/// Smallest error drawn (m): the log axis has no zero.
pub(super) const ERROR_FLOOR: f64 = 1e-15;
/// A joint limit is drawn when it lies within this many degrees of the joint angles' range.
pub(super) const LIMIT_NEAR_DEG: f64 = 45.0;

pub(super) const WIDTH: u32 = 1100;
/// Height with three panels; a clearance panel adds [`PANEL`].
pub(super) const HEIGHT: u32 = 1150;
pub(super) const PANEL: u32 = 370;
pub(super) const TITLE: u32 = 40;
pub(super) const LEGEND: u32 = 200;

/// One drawn curve: points (time s, value) already thinned.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Stroke width (px).
    pub width: u32,
    /// (t, value) points.
    pub points: Vec<(f64, f64)>,
}

/// A joint limit drawn as a dashed line.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitLine {
    /// Angle (deg).
    pub value_deg: f64,
    /// Joints (1..=7) with this limit.
    pub joints: Vec<u8>,
}

/// Everything the tracking figure shows.
#[derive(Clone, Debug)]
pub struct TrackFigure {
    /// Title line.
    pub title: String,
    /// Time range (s).
    pub time: (f64, f64),
    /// q1..q7 (deg).
    pub joints: Vec<Line>,
    /// Joint limits near the joint angles.
    pub limits: Vec<LimitLine>,
    /// End-effector position error (m, floored at 1e-15 for the log axis).
    pub error: Line,
    /// Largest position error (m).
    pub max_error: f64,
    /// Base attitude drift angle, then its rotation-vector components (deg).
    pub attitude: Vec<Line>,
    /// Largest drift angle (deg).
    pub max_drift_deg: f64,
    /// Start of the hold at the goal (s), marked in every panel.
    pub hold_start: Option<f64>,
    /// The comparison run's drift angle (deg), drawn dashed, and its largest value.
    pub other_attitude: Option<(Line, f64)>,
    /// Smallest link clearance per sample (mm), the comparison run's, the required (mm).
    pub clearance: Option<(Line, Option<Line>, f64)>,
}

/// A second run of the same path, drawn for comparison.
#[derive(Clone, Copy, Debug)]
pub struct Comparison<'a> {
    /// What it is (for the legends), e.g. "length law".
    pub label: &'a str,
    /// Its samples.
    pub samples: &'a [Sample<f64>],
}

fn drift_angles(samples: &[Sample<f64>]) -> Vec<(nalgebra::Vector3<f64>, f64)> {
    let Some(first) = samples.first() else {
        return Vec::new();
    };
    samples
        .iter()
        .map(|s| {
            let r = (first.base.orientation.inverse() * s.base.orientation).scaled_axis();
            (r, r.norm().to_degrees())
        })
        .collect()
}

/// The smallest link clearance of every sample (mm), `None` without a measured scene.
fn clearance_line(label: &str, color: RGBColor, samples: &[Sample<f64>]) -> Option<Line> {
    let time: Vec<f64> = samples.iter().map(|s| s.time).collect();
    let v: Option<Vec<f64>> = samples
        .iter()
        .map(|s| s.nearest.map(|n| n.clearance * 1e3))
        .collect();
    Some(Line {
        label: label.to_string(),
        color,
        width: 2,
        points: thin(&time, &v?),
    })
}

/// `values` thinned to at most [`BUCKETS`] runs, keeping each run's extremes in time order.
pub fn thin(time: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    let n = time.len().min(values.len());
    let k = n.div_ceil(BUCKETS).max(1);
    let mut out = Vec::with_capacity(2 * n.div_ceil(k));
    let mut start = 0;
    while start < n {
        let end = (start + k).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if values[i] < values[lo] {
                lo = i;
            }
            if values[i] > values[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((time[a], values[a]));
        if b != a {
            out.push((time[b], values[b]));
        }
        start = end;
    }
    out
}

impl TrackFigure {
    /// The figure of a run: `samples` (one per control period; the attitude drift is
    /// measured from the first one's base attitude), the model's joint limits, and the start
    /// of the hold at the goal. `None` when there are no samples.
    pub fn of(
        title: String,
        samples: &[Sample<f64>],
        limits: &[JointLimit<f64>; 7],
        hold_start: Option<f64>,
    ) -> Option<TrackFigure> {
        Self::compared(title, samples, limits, hold_start, None, None)
    }

    /// [`TrackFigure::of`] with a comparison run (`other`) in the attitude and clearance
    /// panels, and the required clearance `required` (m) when the runs measured clearance.
    pub fn compared(
        title: String,
        samples: &[Sample<f64>],
        limits: &[JointLimit<f64>; 7],
        hold_start: Option<f64>,
        other: Option<Comparison<'_>>,
        required: Option<f64>,
    ) -> Option<TrackFigure> {
        let (first, last) = (samples.first()?, samples.last()?);
        let time: Vec<f64> = samples.iter().map(|s| s.time).collect();
        let joints: Vec<Line> = (0..7)
            .map(|j| {
                let v: Vec<f64> = samples.iter().map(|s| s.q[j].to_degrees()).collect();
                Line {
                    label: format!("q{}", j + 1),
                    color: JOINTS[j],
                    width: 2,
                    points: thin(&time, &v),
                }
            })
            .collect();
        let (lo, hi) = joints
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        let mut near: Vec<LimitLine> = Vec::new();
        for (j, l) in limits.iter().enumerate() {
            for v in [l.lower.to_degrees(), l.upper.to_degrees()] {
                if !(v.is_finite() && v >= lo - LIMIT_NEAR_DEG && v <= hi + LIMIT_NEAR_DEG) {
                    continue;
                }
                match near.iter_mut().find(|n| (n.value_deg - v).abs() < 1e-9) {
                    Some(n) => n.joints.push(j as u8 + 1),
                    None => near.push(LimitLine {
                        value_deg: v,
                        joints: vec![j as u8 + 1],
                    }),
                }
            }
        }
        near.sort_by(|a, b| b.value_deg.total_cmp(&a.value_deg));
        let err: Vec<f64> = samples.iter().map(|s| s.error.max(ERROR_FLOOR)).collect();
        let max_err = samples.iter().map(|s| s.error).fold(0.0, f64::max);
        let drift = drift_angles(samples);
        let rel: Vec<nalgebra::Vector3<f64>> = drift.iter().map(|d| d.0).collect();
        let angle: Vec<f64> = drift.iter().map(|d| d.1).collect();
        let max_angle = angle.iter().copied().fold(0.0, f64::max);
        let mut attitude = vec![Line {
            label: "drift angle".to_string(),
            color: ATTITUDE,
            width: 2,
            points: thin(&time, &angle),
        }];
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let v: Vec<f64> = rel.iter().map(|r| r[i].to_degrees()).collect();
            attitude.push(Line {
                label: format!("rotation vector {axis}"),
                color: AXES[i],
                width: 1,
                points: thin(&time, &v),
            });
        }
        Some(TrackFigure {
            title,
            time: (first.time, last.time),
            joints,
            limits: near,
            error: Line {
                label: "|x_ref − x|".to_string(),
                color: ERROR,
                width: 2,
                points: thin(&time, &err),
            },
            max_error: max_err,
            attitude,
            max_drift_deg: max_angle,
            hold_start,
            other_attitude: other.map(|o| {
                let t: Vec<f64> = o.samples.iter().map(|s| s.time).collect();
                let a: Vec<f64> = drift_angles(o.samples).iter().map(|d| d.1).collect();
                let max = a.iter().copied().fold(0.0, f64::max);
                let line = Line {
                    label: o.label.to_string(),
                    color: OTHER,
                    width: 2,
                    points: thin(&t, &a),
                };
                (line, max)
            }),
            clearance: required.and_then(|r| {
                let main = clearance_line("this run", CLEARANCE, samples)?;
                let o = other.and_then(|o| clearance_line(o.label, OTHER, o.samples));
                Some((main, o, r * 1e3))
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_extremes_in_time_order_and_short_series_whole() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let v = [0.0, 5.0, 1.0, 2.0, 3.0, 4.0, 9.0, 7.0, 8.0, 6.0];
        assert_eq!(thin(&t, &v), t.iter().copied().zip(v).collect::<Vec<_>>());
        let n = 5 * BUCKETS + 3;
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut v = vec![0.0; n];
        v[1234] = 1.0;
        v[4321] = -1.0;
        let th = thin(&t, &v);
        assert!(th.len() <= 2 * BUCKETS);
        assert!(th.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(th.contains(&(1234.0, 1.0)) && th.contains(&(4321.0, -1.0)));
        assert!(thin(&[], &[]).is_empty());
    }
}
