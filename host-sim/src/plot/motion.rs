//! The motion figure of `host-sim simulate`: the executed motion over time. Left, the top
//! view (x–y): static obstacles filled grey, each moving obstacle's outline at five instants
//! (coloured by time), the executed path, and the arm at those instants in the same colours.
//! Right, the end-effector's distance to the nearest obstacle over time, with the clearance.

use super::scene::hull_2d;
use super::{FONT, Figure, OBSTACLE, err, house_legend, house_mesh, padded, tick};
use crate::planner::Prepared;
use crate::simulate::SimRun;
use crate::simulate::clearance::{Executed, distance};
use plotters::coord::Shift;
use plotters::prelude::*;
use spacearm_core::geometry::vec3;
use spacearm_core::law::quintic;

/// The instants' colours, earliest first.
const INSTANTS: [RGBColor; 5] = [
    RGBColor(68, 1, 84),
    RGBColor(59, 82, 139),
    RGBColor(33, 145, 140),
    RGBColor(94, 201, 98),
    RGBColor(220, 170, 20),
];

/// One instant: its time, each moving obstacle's outline then, and the arm's place.
type Instant = (f64, Vec<Vec<(f64, f64)>>, (f64, f64));

/// Everything the motion figure shows.
pub struct MotionFigure {
    title: String,
    min: [f64; 3],
    max: [f64; 3],
    statics: Vec<Vec<(f64, f64)>>,
    /// Per instant: its time and each moving obstacle's outline then.
    instants: Vec<Instant>,
    path: Vec<(f64, f64)>,
    start: (f64, f64),
    goal: (f64, f64),
    /// (t, distance to the nearest obstacle).
    distances: Vec<(f64, f64)>,
    clearance: f64,
}

/// Where the executed motion is at time `t`.
pub fn position_at(executed: &[Executed], t: f64) -> [f64; 3] {
    for (i, w) in executed.iter().enumerate() {
        let Some(next) = executed.get(i + 1) else {
            break;
        };
        if t <= w.depart {
            return w.point;
        }
        if t < next.arrive {
            let f = (t - w.depart) / (next.arrive - w.depart);
            let s = quintic(f);
            let (a, b) = (vec3(w.point), vec3(next.point));
            let p = a + (b - a) * s;
            return [p.x, p.y, p.z];
        }
    }
    executed.last().map_or([0.0; 3], |w| w.point)
}

impl MotionFigure {
    /// The figure of one simulation.
    pub fn of(p: &Prepared, sim: &SimRun, once: bool) -> Self {
        let scene = &p.file.scene;
        let motion = &p.file.motion;
        let params = scene.params();
        let xy = |v: &[f64; 3]| (v[0], v[1]);
        let statics = scene
            .obstacles()
            .iter()
            .map(|o| hull_2d(o.shape.vertices().iter().map(|v| (v.x, v.y)).collect()))
            .collect();
        let end = sim.time_s.max(1e-9);
        let instants = (0..INSTANTS.len())
            .map(|k| {
                let t = end * k as f64 / (INSTANTS.len() - 1) as f64;
                let outlines = motion
                    .movers
                    .iter()
                    .map(|m| {
                        let d = m.track.displacement_at(t);
                        hull_2d(
                            m.vertices
                                .iter()
                                .map(|v| (v[0] + d[0], v[1] + d[1]))
                                .collect(),
                        )
                    })
                    .collect();
                (t, outlines, xy(&position_at(&sim.executed, t)))
            })
            .collect();
        let n = 400;
        let distances = (0..=n)
            .map(|i| {
                let t = end * f64::from(i) / f64::from(n);
                let q = vec3(position_at(&sim.executed, t));
                let statics = scene.obstacles().iter().map(|o| distance(&o.shape, &q));
                let moving = motion
                    .movers
                    .iter()
                    .map(|m| distance(&m.shape, &(q - vec3(m.track.displacement_at(t)))));
                (t, statics.chain(moving).fold(f64::INFINITY, f64::min))
            })
            .filter(|(_, d)| d.is_finite())
            .collect();
        let how = if once { "planned once" } else { "replanning" };
        let verdict = if sim.reached {
            "reached"
        } else {
            "not reached"
        };
        MotionFigure {
            title: format!(
                "{}: executed motion ({how}), {verdict} at {:.1} s",
                p.file.name, sim.time_s
            ),
            min: params.bounds_min,
            max: params.bounds_max,
            statics,
            instants,
            path: sim.executed.iter().map(|w| xy(&w.point)).collect(),
            start: xy(&params.start),
            goal: xy(&params.goal),
            distances,
            clearance: params.clearance,
        }
    }

    fn draw_top<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = area.titled("top view (x–y)", (FONT, 16)).map_err(err)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(44)
            .build_cartesian_2d(
                padded(self.min[0], self.max[0], 0.02),
                padded(self.min[1], self.max[1], 0.02),
            )
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 12)
            .x_desc("x")
            .y_desc("y")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        chart
            .draw_series(
                self.statics
                    .iter()
                    .map(|h| Polygon::new(h.clone(), OBSTACLE.mix(0.25).filled())),
            )
            .map_err(err)?;
        for (k, (t, outlines, arm)) in self.instants.iter().enumerate() {
            let c = INSTANTS.get(k).copied().unwrap_or(BLACK);
            chart
                .draw_series(
                    outlines
                        .iter()
                        .map(|h| Polygon::new(h.clone(), c.mix(0.12).filled())),
                )
                .map_err(err)?;
            for h in outlines {
                let mut ring = h.clone();
                ring.extend(h.first().copied());
                chart
                    .draw_series(std::iter::once(PathElement::new(ring, c.stroke_width(2))))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(Circle::new(*arm, 6, c.filled())))
                .map_err(err)?
                .label(format!("t = {t:.1} s"))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
        }
        chart
            .draw_series(LineSeries::new(
                self.path.iter().copied(),
                BLACK.stroke_width(2),
            ))
            .map_err(err)?
            .label("executed path")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(2)));
        let font = (FONT, 15).into_font();
        chart
            .draw_series([
                EmptyElement::at(self.start)
                    + Circle::new((0, 0), 4, BLACK.filled())
                    + Text::new("S", (6, -16), font.clone()),
                EmptyElement::at(self.goal)
                    + Circle::new((0, 0), 4, BLACK.filled())
                    + Text::new("G", (6, -16), font),
            ])
            .map_err(err)?;
        house_legend(&mut chart, SeriesLabelPosition::UpperLeft, 10, 13)
    }

    fn draw_distance<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let area = area
            .titled("distance to the nearest obstacle", (FONT, 16))
            .map_err(err)?;
        let t_end = self.distances.last().map_or(1.0, |d| d.0).max(1e-9);
        let top = self
            .distances
            .iter()
            .map(|d| d.1)
            .fold(self.clearance, f64::max);
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_end, 0.0..(top * 1.08).max(1e-6))
            .map_err(err)?;
        house_mesh(&mut chart.configure_mesh(), 12)
            .x_desc("t (s)")
            .y_desc("distance")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                self.distances.iter().copied(),
                BLACK.stroke_width(2),
            ))
            .map_err(err)?;
        let red = RGBColor(214, 39, 40);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, self.clearance), (t_end, self.clearance)],
                red.stroke_width(2),
            )))
            .map_err(err)?
            .label("clearance")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], red.stroke_width(2)));
        for (k, (t, _, _)) in self.instants.iter().enumerate() {
            let c = INSTANTS.get(k).copied().unwrap_or(BLACK);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(*t, 0.0), (*t, top * 1.08)],
                    c.mix(0.6),
                )))
                .map_err(err)?;
        }
        house_legend(&mut chart, SeriesLabelPosition::UpperRight, 10, 13)
    }
}

impl Figure for MotionFigure {
    fn size(&self) -> (u32, u32) {
        (1400, 640)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let root = root.titled(&self.title, (FONT, 20)).map_err(err)?;
        let (left, right) = root.split_horizontally(760);
        self.draw_top(&left)?;
        self.draw_distance(&right)
    }
}
