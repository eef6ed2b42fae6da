//! The convergence figure (the paper's Figs. 8 and 10): the best length after each
//! iteration, averaged over runs, with the runs' min–max band, and the optimum as a
//! horizontal line.

use super::{FONT, Figure, OPTIMAL, err, house_legend, house_mesh, padded, tick};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One colony's curve over many runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Colour of the mean line and (lighter) the band.
    pub color: RGBColor,
    /// Mean best length after iteration i (index 0 = iteration 1).
    pub mean: Vec<f64>,
    /// Lowest best length over the runs after iteration i.
    pub min: Vec<f64>,
    /// Highest best length over the runs after iteration i.
    pub max: Vec<f64>,
}

impl Curve {
    /// Mean, min and max per iteration of the runs' histories; a run shorter than the
    /// longest counts only where it has values. `None` when no run has any value.
    pub fn of(label: String, color: RGBColor, histories: &[Vec<f64>]) -> Option<Curve> {
        let mut sum = CurveSum::default();
        histories.iter().for_each(|h| sum.add(h));
        sum.curve(label, color)
    }
}

/// The per-iteration sums of [`Curve::of`], added one run at a time: `plot` folds its runs in
/// seed order, a chunk at a time, so memory does not grow with `--runs`. Values add in run
/// order, so the means are the same bits as summing all histories at once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurveSum {
    sum: Vec<f64>,
    count: Vec<u32>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl CurveSum {
    /// Adds one run's history (non-finite values are left out).
    pub fn add(&mut self, history: &[f64]) {
        if history.len() > self.sum.len() {
            let n = history.len();
            self.sum.resize(n, 0.0);
            self.count.resize(n, 0);
            self.min.resize(n, f64::INFINITY);
            self.max.resize(n, f64::NEG_INFINITY);
        }
        for (i, &x) in history.iter().enumerate().filter(|(_, x)| x.is_finite()) {
            if let (Some(s), Some(c), Some(lo), Some(hi)) = (
                self.sum.get_mut(i),
                self.count.get_mut(i),
                self.min.get_mut(i),
                self.max.get_mut(i),
            ) {
                *s += x;
                *c += 1;
                *lo = lo.min(x);
                *hi = hi.max(x);
            }
        }
    }

    /// The curve; `None` when some iteration has no value at all.
    pub fn curve(&self, label: String, color: RGBColor) -> Option<Curve> {
        if self.sum.is_empty() || self.count.contains(&0) {
            return None;
        }
        let mean = self
            .sum
            .iter()
            .zip(&self.count)
            .map(|(s, &c)| s / f64::from(c))
            .collect();
        Some(Curve {
            label,
            color,
            mean,
            min: self.min.clone(),
            max: self.max.clone(),
        })
    }
}

/// Everything the convergence figure shows.
#[derive(Clone, Debug)]
pub struct ConvergenceFigure {
    /// Title line.
    pub title: String,
    /// The colonies' curves, drawn in this order.
    pub curves: Vec<Curve>,
    /// The grid optimum's length and its legend text.
    pub optimum: Option<(f64, String)>,
}

impl Figure for ConvergenceFigure {
    fn size(&self) -> (u32, u32) {
        (900, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let iterations = self.curves.iter().map(|c| c.mean.len()).max().unwrap_or(1);
        let values = self
            .curves
            .iter()
            .flat_map(|c| c.min.iter().chain(&c.max))
            .chain(self.optimum.as_ref().map(|o| &o.0))
            .copied()
            .filter(|x| x.is_finite());
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        let last = iterations.max(2) as f64;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 20))
            .margin(14)
            .margin_right(24)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(1.0..last, padded(lo, hi, 0.06))
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 13)
            .x_desc("iteration")
            .y_desc("best path length")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        let it = |i: usize| (i + 1) as f64;
        for c in &self.curves {
            let upper = c.max.iter().enumerate().map(|(i, &y)| (it(i), y));
            let lower = c.min.iter().enumerate().rev().map(|(i, &y)| (it(i), y));
            let band: Vec<(f64, f64)> = upper.chain(lower).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    c.color.mix(0.15).filled(),
                )))
                .map_err(err)?;
        }
        for c in &self.curves {
            let color = c.color;
            chart
                .draw_series(LineSeries::new(
                    c.mean.iter().enumerate().map(|(i, &y)| (it(i), y)),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(c.label.clone())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + Rectangle::new([(0, -6), (24, 6)], color.mix(0.25).filled())
                        + PathElement::new(vec![(0, 0), (24, 0)], color.stroke_width(2))
                });
        }
        if let Some((length, label)) = &self.optimum {
            chart
                .draw_series(LineSeries::new(
                    [(1.0, *length), (last, *length)],
                    OPTIMAL.stroke_width(2),
                ))
                .map_err(err)?
                .label(label.clone())
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], OPTIMAL.stroke_width(2))
                });
        }
        house_legend(&mut chart, SeriesLabelPosition::UpperRight, 12, 15)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_of_two_runs() {
        let c = Curve::of(
            "x".into(),
            OPTIMAL,
            &[vec![4.0, 2.0, 2.0], vec![6.0, 6.0, 4.0]],
        )
        .unwrap();
        assert_eq!(c.mean, vec![5.0, 4.0, 3.0]);
        assert_eq!(c.min, vec![4.0, 2.0, 2.0]);
        assert_eq!(c.max, vec![6.0, 6.0, 4.0]);
        assert!(Curve::of("x".into(), OPTIMAL, &[]).is_none());
        assert!(Curve::of("x".into(), OPTIMAL, &[vec![]]).is_none());
    }
}
