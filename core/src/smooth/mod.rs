//! Path post-processing: shorten a grid path toward the continuous shortest path.
//!
//! A grid path moves one plane at a time by whole cells, so it is a staircase. This layer
//! turns any valid world-point path (a grid path's points, or anything else) into an
//! off-grid waypoint path that is **never longer** and **still valid** under the same closed
//! segment test against the inflated obstacles, inside the world bounds.
//!
//! # Method
//!
//! 1. **Shortcut** (`shortcut.rs`; before the first round only with `initial_shortcut`):
//!    the shortest path through a *subsequence* of the current waypoints, by a forward dynamic programme over the visibility between them
//!    (O(n²) segment tests at most, pruned by the running cost). When the straight line
//!    start → goal is clear, the result is exactly `[start, goal]` (checked first).
//! 2. **Rounds** (`rounds`, fixed count), each:
//!    - *densify*: split every segment longer than `max_segment` at equally spaced points
//!      (up to the capacity `N`);
//!    - *relax* (`sweeps` Gauss–Seidel sweeps): move each interior waypoint toward its
//!      projection onto the chord between its two neighbours, the position that shortens its
//!      two adjacent segments most; when the full move makes a segment touch an obstacle or
//!      leaves the bounds, the step is halved up to `bisections` times toward the old
//!      position, and the waypoint stays put if no step is valid. The chain tightens like a
//!      string around the obstacles' inflated faces and edges;
//!    - *shortcut* (only with `mid_shortcut`), which drops redundant waypoints;
//!    - *edge sliding* (`edge_sweeps` sweeps, see `edges.rs`): a shortest path among
//!      convex polyhedra bends only on their edges (inside a box also where an obstacle face
//!      meets a bound face). Each interior waypoint tries every such line within
//!      `edge_radius` of it and moves to the point of the line that minimises its two
//!      segments (closed form by unfolding), if both segments stay valid. This is what
//!      lets a waypoint slide *along* an edge, which the chord pull cannot do;
//!    - *shortcut*, which drops the waypoints the relaxation made redundant.
//! 3. **Final check** with the scene's own exact test ([`Scene::segment_is_clear`], bounds
//!    with the scene tolerance). If it fails, or the result is not shorter, the input is
//!    returned unchanged: the output is never worse than the input.
//!
//! While smoothing, segments are tested against the inflated obstacles grown by a further
//! `margin` (default 1e-7 of the scene size), so that the result is clear of every inflated
//! face by at least that much and no checker with different rounding can disagree.
//!
//! # Limits
//!
//! This is a local method: it keeps the homotopy class (the corridor) of its input, so a
//! path around an obstacle stays around it. Feed it several distinct inputs (the grid
//! optimum, the colony's best ants: [`smooth_best_of`]) and keep the shortest. Within a
//! corridor it is block coordinate descent on a convex problem once every bend sits on
//! its edge, but the assignment of bends to edges is found greedily (nearest lines within
//! `edge_radius`), so it can stop at a local optimum a little above the corridor's
//! geodesic; the measured gaps are in `docs/smoothing.md`. Every loop is bounded by the
//! configuration: per round at most `sweeps · N · (bisections + 1) · 2` chord tests,
//! `edge_sweeps · N · (lines + 2)` edge tests and `2 · N²` shortcut tests.

mod edges;
mod population;
mod relax;
mod shortcut;

pub use population::{smooth_best_of, smooth_screened, world_points};

use crate::geometry::{Vec3, vec3};
use crate::scene::Scene;
use core::fmt;
use heapless::Vec;

/// Default waypoint capacity of a smoothed path.
pub const DEFAULT_WAYPOINTS: usize = 64;

/// Tuning of the smoother. Every field bounds a loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothConfig {
    /// Densify → chord sweeps → edge sweeps → shortcut rounds.
    pub rounds: u8,
    /// Relaxation sweeps per round.
    pub sweeps: u16,
    /// Step halvings per waypoint move before the waypoint stays put.
    pub bisections: u8,
    /// Densification: segments longer than this (world units) are split.
    pub max_segment: f64,
    /// Edge sliding: obstacle edges (and obstacle-face/bound-face lines) within this
    /// distance of a waypoint are candidate positions for it (world units).
    pub edge_radius: f64,
    /// Edge-sliding sweeps per round (after the chord sweeps).
    pub edge_sweeps: u16,
    /// Shortcut the input before the first round. Off by default: an early long shortcut
    /// can land the string in a worse local optimum (measured on the paper scene).
    pub initial_shortcut: bool,
    /// Shortcut between the chord sweeps and the edge sweeps (off by default, as above).
    pub mid_shortcut: bool,
    /// Extra clearance kept while smoothing, relative to the scene size (`1 + extent`).
    pub margin: f64,
}

impl SmoothConfig {
    /// The project's default, measured on the scenes under `scenes/` (see `docs/smoothing.md`).
    pub const fn new() -> Self {
        SmoothConfig {
            rounds: 32,
            sweeps: 24,
            bisections: 8,
            max_segment: 2.0,
            edge_radius: 1.0,
            edge_sweeps: 8,
            initial_shortcut: false,
            mid_shortcut: false,
            margin: 1e-7,
        }
    }

    fn is_valid(&self) -> bool {
        self.max_segment.is_finite()
            && self.max_segment > 0.0
            && self.edge_radius.is_finite()
            && self.edge_radius >= 0.0
            && self.margin.is_finite()
            && self.margin >= 0.0
    }
}

impl Default for SmoothConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// Why a path could not be smoothed.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SmoothError {
    /// Fewer than two points.
    TooFewPoints,
    /// More input points than the capacity `N`.
    TooManyPoints,
    /// A configuration number is NaN, infinite or not positive.
    BadConfig,
    /// Input point `i` is NaN/infinite or outside the world bounds.
    BadPoint(u16),
    /// Input segment `i` → `i + 1` touches an inflated obstacle: the input is not valid.
    Blocked(u16),
}

impl fmt::Display for SmoothError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SmoothError::TooFewPoints => write!(f, "a path needs at least two points"),
            SmoothError::TooManyPoints => write!(f, "the path exceeds the smoother capacity"),
            SmoothError::BadConfig => write!(f, "bad smoothing parameter"),
            SmoothError::BadPoint(i) => write!(f, "point {i} is not finite or out of bounds"),
            SmoothError::Blocked(i) => write!(f, "segment {i} touches an inflated obstacle"),
        }
    }
}

impl core::error::Error for SmoothError {}

/// A smoothed path: world waypoints, start first, goal last, and their length.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothed<const N: usize> {
    points: Vec<[f64; 3], N>,
    length: f64,
}

impl<const N: usize> Smoothed<N> {
    /// The waypoints, start first, goal last.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// Euclidean length: the sum of the segment lengths, in path order.
    pub fn length(&self) -> f64 {
        self.length
    }
}

/// Sum of segment lengths, in order.
pub fn polyline_length(points: &[[f64; 3]]) -> f64 {
    points.windows(2).fold(0.0, |acc, w| {
        acc + w.first().zip(w.get(1)).map_or(0.0, |(a, b)| dist(a, b))
    })
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (vec3(*a) - vec3(*b)).norm()
}

/// The segment test used while smoothing: the scene's inflated obstacles grown by `margin`,
/// and the world bounds.
pub(crate) struct Checker<'s, const O: usize, const V: usize, const F: usize> {
    pub(crate) scene: &'s Scene<O, V, F>,
    pub(crate) margin: f64,
}

impl<const O: usize, const V: usize, const F: usize> Checker<'_, O, V, F> {
    /// Inside the world bounds (closed, no tolerance).
    pub(crate) fn point_ok(&self, p: &Vec3) -> bool {
        p.iter().all(|c| c.is_finite()) && self.scene.bounds().contains(p, 0.0)
    }

    /// The closed segment misses every obstacle grown by the margin (Cyrus–Beck clipping
    /// over the inflated face planes with offsets `d + margin`).
    pub(crate) fn segment_ok(&self, a: &Vec3, b: &Vec3) -> bool {
        let m = self.margin;
        let dir = b - a;
        let lo = a.inf(b);
        let hi = a.sup(b);
        for o in self.scene.obstacles() {
            let bx = o.inflated.bounds();
            let m3 = Vec3::repeat(m);
            let (bmin, bmax) = (bx.min - m3, bx.max + m3);
            if lo.x > bmax.x
                || lo.y > bmax.y
                || lo.z > bmax.z
                || hi.x < bmin.x
                || hi.y < bmin.y
                || hi.z < bmin.z
            {
                continue;
            }
            if o.inflated.touches_grown_segment(a, &dir, m) {
                return false;
            }
        }
        true
    }
}

/// Smooths the world-point path `input` (start first, goal last) through `scene`.
///
/// The input must be valid: finite points inside the world bounds (with the scene
/// tolerance) and every segment clear by [`Scene::segment_is_clear`]. The result keeps the
/// first and last point bit for bit, is valid by the same test, and is never longer.
pub fn smooth<const O: usize, const V: usize, const F: usize, const N: usize>(
    scene: &Scene<O, V, F>,
    input: &[[f64; 3]],
    config: &SmoothConfig,
) -> Result<Smoothed<N>, SmoothError> {
    if !config.is_valid() {
        return Err(SmoothError::BadConfig);
    }
    if input.len() < 2 {
        return Err(SmoothError::TooFewPoints);
    }
    if input.len() > N {
        return Err(SmoothError::TooManyPoints);
    }
    check_path(scene, input)?;
    let mut original: Vec<[f64; 3], N> = Vec::new();
    original
        .extend_from_slice(input)
        .map_err(|_| SmoothError::TooManyPoints)?;
    let input_length = polyline_length(input);
    let checker = Checker {
        scene,
        margin: config.margin * (1.0 + scene.bounds().extent()),
    };

    // Pushed one by one: heapless's `collect` panics on overflow (the length is checked
    // above, but the firmware's image must not link a panic path).
    let mut pts: Vec<Vec3, N> = Vec::new();
    for p in input {
        pts.push(vec3(*p)).map_err(|_| SmoothError::TooManyPoints)?;
    }
    // A free straight line is the shortest path: return exactly it, whatever the options.
    if let (Some(s), Some(g)) = (input.first(), input.last()) {
        if pts.len() > 2 && checker.segment_ok(&vec3(*s), &vec3(*g)) {
            pts.truncate(1);
            let _ = pts.push(vec3(*g));
        }
    }
    if config.initial_shortcut {
        shortcut::shortcut(&checker, &mut pts);
    }
    for _ in 0..config.rounds {
        if pts.len() <= 2 {
            break;
        }
        relax::densify(&checker, &mut pts, config.max_segment);
        relax::relax(&checker, &mut pts, config.sweeps, config.bisections, 0.0);
        if config.mid_shortcut {
            shortcut::shortcut(&checker, &mut pts);
        }
        relax::relax(
            &checker,
            &mut pts,
            config.edge_sweeps,
            config.bisections,
            config.edge_radius,
        );
        shortcut::shortcut(&checker, &mut pts);
    }

    let mut out: Vec<[f64; 3], N> = Vec::new();
    for p in &pts {
        out.push([p.x, p.y, p.z])
            .map_err(|_| SmoothError::TooManyPoints)?;
    }
    // The end points never move; restore their exact bits all the same.
    if let (Some(o), Some(i)) = (out.first_mut(), input.first()) {
        *o = *i;
    }
    if let (Some(o), Some(i)) = (out.last_mut(), input.last()) {
        *o = *i;
    }
    let length = polyline_length(&out);
    if check_path(scene, &out).is_err() || length.is_nan() || length > input_length {
        return Ok(Smoothed {
            points: original,
            length: input_length,
        });
    }
    Ok(Smoothed {
        points: out,
        length,
    })
}

/// Validity of a world path by the scene's own exact tests.
fn check_path<const O: usize, const V: usize, const F: usize>(
    scene: &Scene<O, V, F>,
    pts: &[[f64; 3]],
) -> Result<(), SmoothError> {
    let tol = scene.tolerance();
    for (i, p) in pts.iter().enumerate() {
        let v = vec3(*p);
        if !crate::geometry::is_finite3(p) || !scene.bounds().contains(&v, tol) {
            return Err(SmoothError::BadPoint(index16(i)));
        }
    }
    for (i, w) in pts.windows(2).enumerate() {
        if let (Some(a), Some(b)) = (w.first(), w.get(1)) {
            if !scene.segment_is_clear(&vec3(*a), &vec3(*b)) {
                return Err(SmoothError::Blocked(index16(i)));
            }
        }
    }
    Ok(())
}

fn index16(i: usize) -> u16 {
    u16::try_from(i).unwrap_or(u16::MAX)
}
