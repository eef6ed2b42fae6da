//! The scene figure: obstacles drawn by their hull edges, start and goal marked, and the
//! planned paths, in an oblique 3D view (left) with top (x–y) and side (x–z) projections
//! (right), the projections at one common scale.

use super::{FONT, Figure, OBSTACLE, err, house_legend, house_mesh, padded, tick};
use plotters::coord::Shift;
use plotters::prelude::*;
use spacearm_core::geometry::ConvexPolyhedron;

/// A world point.
pub type P3 = [f64; 3];

/// One planned path and how it is shown.
#[derive(Clone, Debug)]
pub struct PathLine {
    /// Legend text.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// World points, start first.
    pub points: Vec<P3>,
}

/// Everything the scene figure shows.
#[derive(Clone, Debug)]
pub struct SceneFigure {
    /// Title line.
    pub title: String,
    /// World box, lowest corner.
    pub min: P3,
    /// World box, highest corner.
    pub max: P3,
    /// Obstacles: their hull edges.
    pub obstacles: Vec<Vec<(P3, P3)>>,
    /// Obstacles: their vertices (for the filled silhouettes of the projections).
    pub vertices: Vec<Vec<P3>>,
    /// Start point.
    pub start: P3,
    /// Goal point.
    pub goal: P3,
    /// Paths, drawn in this order (the last on top).
    pub paths: Vec<PathLine>,
}

/// The edges of a convex hull: pairs of its vertices that lie together on two distinct
/// faces. Vertices that are not corners (inside the hull or on a face) make no edge; a
/// vertex on an edge splits it in two collinear pieces, which draws the same line.
pub fn hull_edges(poly: &ConvexPolyhedron) -> Vec<(P3, P3)> {
    let v = poly.vertices();
    let b = poly.bounds();
    let tol = 1e-7 * (1.0 + (b.max - b.min).norm());
    let on: Vec<Vec<bool>> = v
        .iter()
        .map(|p| {
            poly.faces()
                .iter()
                .map(|f| f.signed_distance(p).abs() <= tol)
                .collect()
        })
        .collect();
    let mut edges = Vec::new();
    for (i, (a, fa)) in v.iter().zip(&on).enumerate() {
        for (b, fb) in v.iter().zip(&on).skip(i + 1) {
            let shared = fa.iter().zip(fb).filter(|(x, y)| **x && **y).count();
            // Two corners on two common faces are joined by the faces' common line; a third
            // vertex between them (collinear) would make a longer, duplicate edge: skip it.
            if shared >= 2 && !v.iter().any(|c| strictly_between(a, b, c, tol)) {
                edges.push(([a.x, a.y, a.z], [b.x, b.y, b.z]));
            }
        }
    }
    edges
}

fn strictly_between(
    a: &spacearm_core::geometry::Vec3,
    b: &spacearm_core::geometry::Vec3,
    c: &spacearm_core::geometry::Vec3,
    tol: f64,
) -> bool {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= 0.0 {
        return false;
    }
    let t = (c - a).dot(&ab) / len2;
    let off = (c - a - ab * t).norm();
    off <= tol && t > 1e-9 && t < 1.0 - 1e-9
}

/// 2D convex hull (Andrew's monotone chain), counter-clockwise, for filled silhouettes.
pub(crate) fn hull_2d(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while let [.., a, b] = lower[..] {
            if cross(a, b, p) > 0.0 {
                break;
            }
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while let [.., a, b] = upper[..] {
            if cross(a, b, p) > 0.0 {
                break;
            }
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Draws the start (filled circle, "S") and goal (filled triangle, "G") markers on `chart`
/// at the already projected coordinates `$s` and `$g`.
macro_rules! markers {
    ($chart:expr, $s:expr, $g:expr) => {{
        let font = (FONT, 16).into_font();
        let dot = BLACK.filled();
        $chart
            .draw_series(std::iter::once(
                EmptyElement::at($s)
                    + Circle::new((0, 0), 5, dot)
                    + Text::new("S", (7, -18), font.clone()),
            ))
            .map_err(err)?;
        $chart
            .draw_series(std::iter::once(
                EmptyElement::at($g)
                    + TriangleMarker::new((0, 0), 7, dot)
                    + Text::new("G", (-16, -24), font),
            ))
            .map_err(err)?;
    }};
}

/// A projection of world points onto two of their coordinates.
#[derive(Clone, Copy)]
struct View {
    name: &'static str,
    axes: [usize; 2],
}

const NAMES: [&str; 3] = ["x", "y", "z"];

impl SceneFigure {
    fn extent(&self, axis: usize) -> f64 {
        let (lo, hi) = (self.min.get(axis), self.max.get(axis));
        match (lo, hi) {
            (Some(lo), Some(hi)) if hi > lo => hi - lo,
            _ => 1.0,
        }
    }

    fn range(&self, axis: usize) -> std::ops::Range<f64> {
        let lo = self.min.get(axis).copied().unwrap_or(0.0);
        let hi = self.max.get(axis).copied().unwrap_or(1.0);
        padded(lo, hi, 0.0)
    }

    fn draw_3d<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        // plotters' 3D frame is x right, y up, z towards the viewer: world (x, y, z) is drawn
        // as (x, z, -y), a right-handed view with world y going into the picture.
        let up = |p: &P3| (p[0], p[2], -p[1]);
        let mut chart = ChartBuilder::on(area)
            .caption("oblique view", (FONT, 18))
            .margin(10)
            .build_cartesian_3d(self.range(0), self.range(2), {
                let r = self.range(1);
                -r.end..-r.start
            })
            .map_err(err)?;
        let (w, h) = area.dim_in_pixel();
        let (ex, ey, ez) = (self.extent(0), self.extent(1), self.extent(2));
        let big = ex.max(ey).max(ez);
        let size = f64::from(w.min(h)) * 0.72;
        let px = |e: f64| ((size * e / big).round() as i32).max(1);
        chart.set_3d_pixel_range((px(ex), px(ez), px(ey)));
        chart.with_projection(|mut pb| {
            pb.yaw = 0.55;
            pb.pitch = 0.6;
            pb.scale = 0.85;
            pb.into_matrix()
        });
        chart
            .configure_axes()
            .light_grid_style(BLACK.mix(0.06))
            .bold_grid_style(BLACK.mix(0.12))
            .axis_panel_style(BLACK.mix(0.03))
            .max_light_lines(1)
            .label_style((FONT, 12))
            .x_formatter(&tick)
            .y_formatter(&tick)
            .z_formatter(&|v| tick(&-v))
            .draw()
            .map_err(err)?;
        // Axis names just past the middle of the box's lower front edges.
        let (x0, x1) = (self.min[0], self.max[0]);
        let (y0, y1) = (self.min[1], self.max[1]);
        let (z0, z1) = (self.min[2], self.max[2]);
        let names = [
            ("x", [(x0 + x1) / 2.0, y0 - 0.12 * ey, z0]),
            ("y", [x1 + 0.1 * ex, (y0 + y1) / 2.0, z0]),
            ("z", [x0, y0 - 0.06 * ey, z1 + 0.16 * ez]),
        ];
        chart
            .draw_series(
                names.iter().map(|(n, p)| {
                    Text::new(*n, up(p), (FONT, 16).into_font().style(FontStyle::Bold))
                }),
            )
            .map_err(err)?;
        let edge_style = OBSTACLE.stroke_width(1);
        for edges in &self.obstacles {
            chart
                .draw_series(
                    edges
                        .iter()
                        .map(|(a, b)| PathElement::new(vec![up(a), up(b)], edge_style)),
                )
                .map_err(err)?;
        }
        for path in &self.paths {
            let color = path.color;
            chart
                .draw_series(LineSeries::new(
                    path.points.iter().map(up),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(path.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                });
        }
        markers!(chart, up(&self.start), up(&self.goal));
        house_legend(&mut chart, SeriesLabelPosition::UpperLeft, 12, 15)
    }

    fn draw_view<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        view: View,
    ) -> Result<(), String> {
        let [a, b] = view.axes;
        let pick = |p: &P3| {
            (
                p.get(a).copied().unwrap_or(0.0),
                p.get(b).copied().unwrap_or(0.0),
            )
        };
        let area = area.titled(view.name, (FONT, 16)).map_err(err)?;
        // One scale on both axes: the plot area is known exactly (the area less margins and
        // label areas), so widen the range of the axis that has room to spare.
        let (w, h) = area.dim_in_pixel();
        let pw = f64::from(w.saturating_sub(2 * MARGIN + 8 + Y_LABELS).max(1));
        let ph = f64::from(h.saturating_sub(2 * MARGIN + X_LABELS).max(1));
        let (ra, rb) = (self.range(a), self.range(b));
        let per_px = ((ra.end - ra.start) / pw).max((rb.end - rb.start) / ph);
        let widen = |r: std::ops::Range<f64>, px: f64| {
            let extra = (per_px * px - (r.end - r.start)).max(0.0) / 2.0;
            (r.start - extra)..(r.end + extra)
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .margin_right(MARGIN + 8)
            .x_label_area_size(X_LABELS)
            .y_label_area_size(Y_LABELS)
            .build_cartesian_2d(widen(ra, pw), widen(rb, ph))
            .map_err(err)?;
        let (na, nb) = (NAMES.get(a).copied(), NAMES.get(b).copied());
        house_mesh(&mut chart.configure_mesh(), 12)
            .x_desc(na.unwrap_or("?"))
            .y_desc(nb.unwrap_or("?"))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        let silhouettes = self
            .vertices
            .iter()
            .map(|vs| hull_2d(vs.iter().map(pick).collect()));
        chart
            .draw_series(silhouettes.map(|h| Polygon::new(h, OBSTACLE.mix(0.12).filled())))
            .map_err(err)?;
        for edges in &self.obstacles {
            chart
                .draw_series(
                    edges
                        .iter()
                        .map(|(p, q)| PathElement::new(vec![pick(p), pick(q)], OBSTACLE.mix(0.8))),
                )
                .map_err(err)?;
        }
        for path in &self.paths {
            chart
                .draw_series(LineSeries::new(
                    path.points.iter().map(pick),
                    path.color.stroke_width(2),
                ))
                .map_err(err)?;
        }
        markers!(chart, pick(&self.start), pick(&self.goal));
        Ok(())
    }
}

const MARGIN: u32 = 8;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 48;
/// Caption height of a projection panel (font size and its padding), for the layout.
const CAPTION: u32 = 28;

/// Figure width in pixels.
const WIDTH: u32 = 1200;
/// Height of the title strip.
const TITLE: u32 = 36;

impl SceneFigure {
    /// Width of the right column and the projections' common scale (pixels per unit).
    fn layout(&self) -> (u32, f64) {
        let (ex, ey, ez) = (self.extent(0), self.extent(1), self.extent(2));
        let right = 500u32;
        let plot_w = f64::from(right - Y_LABELS - 2 * MARGIN - 8);
        // Height of the two projections together, at most 720 px of plot area.
        let s = (plot_w / ex).min(560.0 / (ey + ez));
        (right, s)
    }
}

impl Figure for SceneFigure {
    fn size(&self) -> (u32, u32) {
        let (_, s) = self.layout();
        // At most 560 px by the layout; the clamp keeps a degenerate extent from sizing the
        // image (NaN becomes 0).
        let plots = (s * (self.extent(1) + self.extent(2)))
            .round()
            .clamp(0.0, 560.0) as u32;
        let h = TITLE + plots + 2 * (CAPTION + X_LABELS + 2 * MARGIN);
        (WIDTH, h.max(560))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (_, h) = self.size();
        let (right, s) = self.layout();
        let (title, body) = root.split_vertically(TITLE);
        title.titled(&self.title, (FONT, 20)).map_err(err)?;
        let (left, column) = body.split_horizontally(WIDTH - right);
        self.draw_3d(&left)?;
        let top_h =
            (s * self.extent(1)).round().clamp(0.0, 560.0) as u32 + CAPTION + X_LABELS + 2 * MARGIN;
        let top_h = top_h.min(h - TITLE);
        let (top, side) = column.split_vertically(top_h);
        self.draw_view(
            &top,
            View {
                name: "top view (x–y)",
                axes: [0, 1],
            },
        )?;
        self.draw_view(
            &side,
            View {
                name: "side view (x–z)",
                axes: [0, 2],
            },
        )
    }
}

#[cfg(test)]
mod tests;
