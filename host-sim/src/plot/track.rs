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

use super::{FONT, Figure, err, house_mesh, padded, tick};
use plotters::coord::Shift;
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
const ERROR_FLOOR: f64 = 1e-15;
/// A joint limit is drawn when it lies within this many degrees of the joint angles' range.
const LIMIT_NEAR_DEG: f64 = 45.0;

const WIDTH: u32 = 1100;
/// Height with three panels; a clearance panel adds [`PANEL`].
const HEIGHT: u32 = 1150;
const PANEL: u32 = 370;
const TITLE: u32 = 40;
const LEGEND: u32 = 200;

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

/// One legend entry: text, colour, stroke width, dashed.
type Entry = (String, RGBColor, u32, bool);

/// Draws `entries` top-down in the legend column `area`.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), String> {
    let top = 46;
    for (i, (text, color, width, dashed)) in entries.iter().enumerate() {
        let y = top + 22 * i as i32;
        let style = color.stroke_width(*width);
        if *dashed {
            for x in [4, 14, 24] {
                area.draw(&PathElement::new(vec![(x, y), (x + 6, y)], style))
                    .map_err(err)?;
            }
        } else {
            area.draw(&PathElement::new(vec![(4, y), (30, y)], style))
                .map_err(err)?;
        }
        area.draw(&Text::new(
            text.clone(),
            (38, y - 8),
            (FONT, 14).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// A time-axis range that is never empty.
fn time_range(t: (f64, f64)) -> std::ops::Range<f64> {
    if t.1 > t.0 {
        t.0..t.1
    } else {
        padded(t.0, t.1, 0.0)
    }
}

fn log_tick(v: &f64) -> String {
    format!("{v:.0e}")
}

impl TrackFigure {
    fn joints_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let (chart_area, key) = area.split_horizontally(WIDTH - LEGEND);
        let values = self
            .joints
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1))
            .chain(self.limits.iter().map(|l| l.value_deg));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
            (lo.min(y), hi.max(y))
        });
        let x = time_range(self.time);
        let y = padded(lo, hi, 0.05);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption("joint angles", (FONT, 17))
            .margin(8)
            .margin_right(16)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x.clone(), y.clone())
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 13)
            .x_desc("time (s)")
            .y_desc("joint angle (deg)")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        self.hold_marker(&mut chart, y.start, y.end)?;
        for l in &self.limits {
            chart
                .draw_series(DashedLineSeries::new(
                    [(x.start, l.value_deg), (x.end, l.value_deg)],
                    8,
                    6,
                    LIMIT.stroke_width(1),
                ))
                .map_err(err)?;
            let joints: Vec<String> = l.joints.iter().map(|j| format!("q{j}")).collect();
            let sign = if l.value_deg > 0.0 { "+" } else { "" };
            let text = format!(
                "limit {sign}{}° ({})",
                tick(&l.value_deg),
                joints.join(", ")
            );
            let above = l.value_deg >= (y.start + y.end) / 2.0;
            let dy = if above { 4 } else { -18 };
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((x.start, l.value_deg))
                        + Text::new(text, (6, dy), (FONT, 13).into_font().color(&LIMIT)),
                ))
                .map_err(err)?;
        }
        for l in &self.joints {
            chart
                .draw_series(LineSeries::new(
                    l.points.iter().copied(),
                    l.color.stroke_width(l.width),
                ))
                .map_err(err)?;
        }
        let mut entries: Vec<Entry> = self
            .joints
            .iter()
            .map(|l| (l.label.clone(), l.color, l.width, false))
            .collect();
        if !self.limits.is_empty() {
            entries.push(("joint limit".to_string(), LIMIT, 1, true));
        }
        legend(&key, &entries)
    }

    fn error_panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (chart_area, key) = area.split_horizontally(WIDTH - LEGEND);
        let (lo, hi) = self
            .error
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo > 0.0 {
            (lo, hi)
        } else {
            (ERROR_FLOOR, 1.0)
        };
        // Whole decades, at least two.
        let lo_e = lo.log10().floor();
        let hi_e = hi.log10().ceil().max(lo_e + 2.0);
        let y = 10f64.powf(lo_e)..10f64.powf(hi_e);
        let x = time_range(self.time);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(
                format!("end-effector position error (max {:.2e} m)", self.max_error),
                (FONT, 17),
            )
            .margin(8)
            .margin_right(16)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x, y.clone().log_scale())
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 13)
            .x_desc("time (s)")
            .y_desc("position error (m, log)")
            .x_label_formatter(&tick)
            .y_label_formatter(&log_tick)
            .draw()
            .map_err(err)?;
        self.hold_marker(&mut chart, y.start, y.end)?;
        let l = &self.error;
        chart
            .draw_series(LineSeries::new(
                l.points.iter().copied(),
                l.color.stroke_width(l.width),
            ))
            .map_err(err)?;
        legend(&key, &[(l.label.clone(), l.color, l.width, false)])
    }

    fn attitude_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let (chart_area, key) = area.split_horizontally(WIDTH - LEGEND);
        let (lo, hi) = self
            .attitude
            .iter()
            .chain(self.other_attitude.iter().map(|o| &o.0))
            .flat_map(|l| l.points.iter().map(|p| p.1))
            .chain([0.0])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        let x = time_range(self.time);
        let y = padded(lo, hi, 0.05);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(
                format!(
                    "base attitude drift from the initial attitude (max {:.2}°)",
                    self.max_drift_deg
                ),
                (FONT, 17),
            )
            .margin(8)
            .margin_right(16)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x, y.clone())
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 13)
            .x_desc("time (s)")
            .y_desc("base attitude (deg)")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        self.hold_marker(&mut chart, y.start, y.end)?;
        if let Some((l, _)) = &self.other_attitude {
            chart
                .draw_series(DashedLineSeries::new(
                    l.points.iter().copied(),
                    8,
                    5,
                    l.color.stroke_width(l.width),
                ))
                .map_err(err)?;
        }
        // Components first, the angle on top.
        for l in self.attitude.iter().rev() {
            chart
                .draw_series(LineSeries::new(
                    l.points.iter().copied(),
                    l.color.stroke_width(l.width),
                ))
                .map_err(err)?;
        }
        let mut entries: Vec<Entry> = self
            .attitude
            .iter()
            .map(|l| (l.label.clone(), l.color, l.width, false))
            .collect();
        if let Some((l, max)) = &self.other_attitude {
            entries.push((
                format!("{} (max {max:.1}°)", l.label),
                l.color,
                l.width,
                true,
            ));
        }
        legend(&key, &entries)
    }

    fn clearance_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let Some((main, other, required)) = &self.clearance else {
            return Ok(());
        };
        let (chart_area, key) = area.split_horizontally(WIDTH - LEGEND);
        let (lo, hi) = main
            .points
            .iter()
            .chain(other.iter().flat_map(|o| o.points.iter()))
            .map(|p| p.1)
            .chain([*required, 0.0])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        let min = main
            .points
            .iter()
            .map(|p| p.1)
            .fold(f64::INFINITY, f64::min);
        let x = time_range(self.time);
        let y = padded(lo, hi, 0.05);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(
                format!("smallest link-to-obstacle clearance (min {min:.1} mm, required {required:.1} mm)"),
                (FONT, 17),
            )
            .margin(8)
            .margin_right(16)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x.clone(), y.clone())
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 13)
            .x_desc("time (s)")
            .y_desc("clearance (mm)")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        self.hold_marker(&mut chart, y.start, y.end)?;
        chart
            .draw_series(DashedLineSeries::new(
                [(x.start, *required), (x.end, *required)],
                8,
                6,
                REQUIRED.stroke_width(1),
            ))
            .map_err(err)?;
        if let Some(o) = other {
            chart
                .draw_series(DashedLineSeries::new(
                    o.points.iter().copied(),
                    8,
                    5,
                    o.color.stroke_width(o.width),
                ))
                .map_err(err)?;
        }
        chart
            .draw_series(LineSeries::new(
                main.points.iter().copied(),
                main.color.stroke_width(main.width),
            ))
            .map_err(err)?;
        let mut entries: Vec<Entry> = vec![(main.label.clone(), main.color, main.width, false)];
        if let Some(o) = other {
            entries.push((o.label.clone(), o.color, o.width, true));
        }
        entries.push(("required".to_string(), REQUIRED, 1, true));
        legend(&key, &entries)
    }

    /// A dotted vertical line where the hold at the goal starts, labelled in the top panel
    /// only (the caller draws it in every panel).
    fn hold_marker<DB: DrawingBackend, Y>(
        &self,
        chart: &mut ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
        lo: Y::ValueType,
        hi: Y::ValueType,
    ) -> Result<(), String>
    where
        Y: plotters::coord::ranged1d::Ranged,
        Y::ValueType: Clone + 'static,
    {
        let Some(t) = self.hold_start else {
            return Ok(());
        };
        chart
            .draw_series(DashedLineSeries::new(
                [(t, lo), (t, hi.clone())],
                3,
                4,
                BLACK.mix(0.5).stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((t, hi))
                    + Text::new(
                        "hold",
                        (4, 4),
                        (FONT, 12).into_font().color(&BLACK.mix(0.6)),
                    ),
            ))
            .map_err(err)?;
        Ok(())
    }
}

impl Figure for TrackFigure {
    fn size(&self) -> (u32, u32) {
        let extra = if self.clearance.is_some() { PANEL } else { 0 };
        (WIDTH, HEIGHT + extra)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (title, body) = root.split_vertically(TITLE);
        title.titled(&self.title, (FONT, 20)).map_err(err)?;
        let n = if self.clearance.is_some() { 4 } else { 3 };
        let panels = body.split_evenly((n, 1));
        self.joints_panel(&panels[0])?;
        self.error_panel(&panels[1])?;
        self.attitude_panel(&panels[2])?;
        match panels.get(3) {
            Some(p) => self.clearance_panel(p),
            None => Ok(()),
        }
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
