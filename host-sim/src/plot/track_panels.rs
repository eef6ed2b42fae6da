//! Drawing the tracking figure ([`super::track::TrackFigure`]): one function per panel, the
//! legends, and the [`Figure`] implementation that stacks them.

use super::track::{
    ERROR_FLOOR, HEIGHT, LEGEND, LIMIT, Line, PANEL, REQUIRED, TITLE, TrackFigure, WIDTH,
};
use super::{FONT, Figure, err, house_mesh, padded, tick};
use plotters::coord::Shift;
use plotters::prelude::*;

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

/// Draws `l` solid (or dashed) into `chart`.
fn curve<DB: DrawingBackend, CT>(
    chart: &mut ChartContext<'_, DB, CT>,
    l: &Line,
    dashed: bool,
) -> Result<(), String>
where
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    let style = l.color.stroke_width(l.width);
    if dashed {
        chart
            .draw_series(DashedLineSeries::new(l.points.iter().copied(), 8, 5, style))
            .map_err(err)?;
    } else {
        chart
            .draw_series(LineSeries::new(l.points.iter().copied(), style))
            .map_err(err)?;
    }
    Ok(())
}

/// A time-axis range that is never empty.
/// The builder of one time panel: `caption` at 17 pt, the house margins and label areas.
fn panel<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: impl AsRef<str>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.caption(caption, (FONT, 17))
        .margin(8)
        .margin_right(16)
        .x_label_area_size(40)
        .y_label_area_size(64);
    b
}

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
        let mut chart = panel(&chart_area, "joint angles")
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
            curve(&mut chart, l, false)?;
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
        let mut chart = panel(
            &chart_area,
            format!("end-effector position error (max {:.2e} m)", self.max_error),
        )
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
        curve(&mut chart, l, false)?;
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
        let mut chart = panel(
            &chart_area,
            format!(
                "base attitude drift from the initial attitude (max {:.2}°)",
                self.max_drift_deg
            ),
        )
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
            curve(&mut chart, l, true)?;
        }
        // Components first, the angle on top.
        for l in self.attitude.iter().rev() {
            curve(&mut chart, l, false)?;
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
        let mut chart = panel(
            &chart_area,
            format!(
                "smallest link-to-obstacle clearance (min {min:.1} mm, required {required:.1} mm)"
            ),
        )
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
            curve(&mut chart, o, true)?;
        }
        curve(&mut chart, main, false)?;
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
