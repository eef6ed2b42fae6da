//! The build's geometry: which grid points are free and which moves are clear, as the exact
//! `f64` tests of the scene decide, mostly decided in `f32` ([`crate::geometry::filter`]).
//!
//! Culling, each step sound against the exact test's box pre-test (a segment whose box misses
//! an obstacle's box is clear of it, whatever the faces say):
//! 1. per plane, the obstacles whose box meets the box of the plane and the next
//!    ([`Probe::slab`]);
//! 2. per point, those of them whose box meets the box of the point's whole fan of moves
//!    ([`Probe::at`]): a point with none has only clear moves;
//! 3. per move, the segment's own box ([`SolidF32::touches`]).
//!
//! Points are not culled by boxes: the exact containment test has no box pre-test, so a
//! point is tested against every obstacle's faces (until one face shows it outside).
//! Whatever the filter cannot decide goes to the exact test, on `f64` world points computed
//! as [`Frame::world`] computes them; [`FilterCounts`] says how often.

use core::cell::Cell;

use crate::frame::{Frame, GridCoord};
use crate::geometry::Vec3;
use crate::geometry::filter::{Certain, Margins, P32, SolidF32, max32, min32};
use crate::scene::Scene;

/// How often the build's tests went to the exact `f64` test.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FilterCounts {
    /// Move tests against one obstacle left after the plane and point culling.
    pub moves_filtered: u32,
    /// Of those, the ones the `f32` certificates left to the exact test.
    pub moves_exact: u32,
    /// Point tests against one obstacle.
    pub points_filtered: u32,
    /// Of those, the ones left to the exact test.
    pub points_exact: u32,
    /// Bounds tests left to the exact test (frames not aligned with the world).
    pub bounds_exact: u32,
}

/// The scene's geometry for the passes.
pub(crate) struct Probe<'a, const O: usize, const V: usize, const F: usize> {
    scene: &'a Scene<O, V, F>,
    frame: Frame,
    solids: &'a [SolidF32<F>],
    /// `None`: magnitudes too large for `f32` margins; every test is exact.
    margins: Option<Margins>,
    /// `f32` world point of grid point (0, 0, 0) and the step of each index.
    origin: P32,
    steps: [P32; 3],
    /// Frames aligned with the world: the in-bounds index range of each axis (half-open).
    inside: Option<[(u32, u32); 3]>,
    /// Window half-widths (rows, columns).
    window: [u32; 2],
    counts: Cell<FilterCounts>,
}

fn f32s(v: &Vec3) -> P32 {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn norm_inf(v: &Vec3) -> f64 {
    v.x.abs().max(v.y.abs()).max(v.z.abs())
}

impl<'a, const O: usize, const V: usize, const F: usize> Probe<'a, O, V, F> {
    /// The probe of `scene` on `frame`, with `solids` the `f32` images of its inflated
    /// obstacles (in order).
    pub(crate) fn new(
        scene: &'a Scene<O, V, F>,
        frame: &Frame,
        solids: &'a [SolidF32<F>],
        window: [u16; 2],
    ) -> Self {
        let origin = frame.world([0, 0, 0]);
        let [a0, a1, a2] = frame.axes();
        let h = frame.step();
        let steps = [a0 * h[0], a1 * h[1], a2 * h[2]];
        let dims = frame.dims();
        // Bounds every term of both point formulas (module docs of `filter`), every grid
        // point and every box corner.
        let mut m = norm_inf(&origin) + norm_inf(&frame.world([0; 3]));
        for (s, n) in steps.iter().zip(dims) {
            m += norm_inf(s) * (f64::from(n) + 2.0);
        }
        let b = scene.bounds();
        m = m.max(norm_inf(&b.min)).max(norm_inf(&b.max));
        let mut d = 0.0f64;
        for o in scene.obstacles() {
            let ob = o.inflated.bounds();
            m = m.max(norm_inf(&ob.min)).max(norm_inf(&ob.max));
            for f in o.inflated.faces() {
                d = d.max(f.offset.abs());
            }
        }
        Probe {
            scene,
            frame: *frame,
            solids,
            margins: Margins::new(m, d),
            origin: f32s(&origin),
            steps: [f32s(&steps[0]), f32s(&steps[1]), f32s(&steps[2])],
            inside: axis_ranges(scene, frame),
            window: [u32::from(window[0]), u32::from(window[1])],
            counts: Cell::new(FilterCounts::default()),
        }
    }

    /// What the filter left to the exact tests so far.
    pub(crate) fn counts(&self) -> FilterCounts {
        self.counts.get()
    }

    fn count(&self, f: impl FnOnce(&mut FilterCounts)) {
        let mut c = self.counts.get();
        f(&mut c);
        self.counts.set(c);
    }

    /// The `f32` world point of `c`: `((o + i·s0) + j·s1) + k·s2` per coordinate.
    #[inline]
    pub(crate) fn point(&self, c: GridCoord) -> P32 {
        let (i, j, k) = (c[0] as f32, c[1] as f32, c[2] as f32);
        let mut p = [0.0f32; 3];
        for (n, out) in p.iter_mut().enumerate() {
            let s = |m: usize| self.steps.get(m).and_then(|v| v.get(n)).copied();
            let o = self.origin.get(n).copied().unwrap_or(0.0);
            *out =
                ((o + i * s(0).unwrap_or(0.0)) + j * s(1).unwrap_or(0.0)) + k * s(2).unwrap_or(0.0);
        }
        p
    }

    /// The exact world point of `c` (as [`Frame::world`]).
    fn world(&self, c: GridCoord) -> Vec3 {
        self.frame.world(c)
    }

    /// Whether grid point `c` is inside the scene's bounds (the exact test's answer): three
    /// index comparisons on frames aligned with the world (inlined: one per move).
    #[inline(always)]
    pub(crate) fn in_bounds(&self, c: GridCoord) -> bool {
        match &self.inside {
            Some([a, b, d]) => {
                (a.0..a.1).contains(&c[0])
                    && (b.0..b.1).contains(&c[1])
                    && (d.0..d.1).contains(&c[2])
            }
            None => self.in_bounds_turned(c),
        }
    }

    /// [`Probe::in_bounds`] on a frame not aligned with the world: in `f32` where the margin
    /// decides, exactly otherwise.
    fn in_bounds_turned(&self, c: GridCoord) -> bool {
        let b = self.scene.bounds();
        let tol = self.scene.tolerance();
        if let Some(m) = self.margins {
            let p = self.point(c);
            let lo = [b.min.x - tol, b.min.y - tol, b.min.z - tol];
            let hi = [b.max.x + tol, b.max.y + tol, b.max.z + tol];
            let (mut sure_in, mut sure_out) = (true, false);
            for ((&x, l), h) in p.iter().zip(lo).zip(hi) {
                let (l, h) = (l as f32, h as f32);
                sure_in &= x > l + m.coord && x < h - m.coord;
                sure_out |= x < l - m.coord || x > h + m.coord;
            }
            if sure_out {
                return false;
            }
            if sure_in {
                return true;
            }
        }
        self.count(|c| c.bounds_exact += 1);
        b.contains(&self.world(c), tol)
    }

    /// Whether grid point `c` is free: inside the bounds and outside every inflated obstacle
    /// ([`Scene::is_free`]).
    pub(crate) fn is_free(&self, c: GridCoord) -> bool {
        if !self.in_bounds(c) {
            return false;
        }
        let p = self.point(c);
        let mut exact: Option<Vec3> = None;
        for (s, o) in self.solids.iter().zip(self.scene.obstacles()) {
            self.count(|c| c.points_filtered += 1);
            let inside = match self.margins.map(|m| s.contains(&p, &m)) {
                Some(Certain::Yes) => true,
                Some(Certain::No) => false,
                _ => {
                    self.count(|c| c.points_exact += 1);
                    o.inflated
                        .contains(exact.get_or_insert_with(|| self.world(c)))
                }
            };
            if inside {
                return false;
            }
        }
        true
    }

    /// The obstacles whose box may meet a move from plane `i` (a bit each).
    pub(crate) fn slab(&self, i: u32) -> u64 {
        let [_, rows, cols] = self.frame.dims();
        let corners = [[i, 0, 0], [i + 1, rows - 1, cols - 1]];
        self.overlapping(u64::MAX, corners)
    }

    /// The obstacles of `among` whose box may meet the box of the grid points spanned by the
    /// index corners `c` (the box of a parallelepiped is the box of its eight corners).
    #[inline(never)] // once per point: one copy, not one per caller (flash on the boards)
    fn overlapping(&self, among: u64, c: [GridCoord; 2]) -> u64 {
        let Some(m) = self.margins else { return among };
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        let [c0, c1] = c;
        for corner in 0..8u8 {
            let mut q = c0;
            for ((a, x), y) in q.iter_mut().enumerate().zip(c1) {
                if corner >> a & 1 == 1 {
                    *x = y;
                }
            }
            let p = self.point(q);
            for ((l, h), x) in lo.iter_mut().zip(hi.iter_mut()).zip(p) {
                *l = min32(*l, x);
                *h = max32(*h, x);
            }
        }
        let mut out = 0u64;
        for (n, s) in self.solids.iter().enumerate().take(64) {
            if among >> n & 1 == 1 && s.box_may_overlap(&lo, &hi, &m) {
                out |= 1 << n;
            }
        }
        out
    }

    /// The moves of grid point `c` (on a plane before the last), with `slab` the plane's
    /// obstacles ([`Probe::slab`]).
    pub(crate) fn at<'p>(&'p self, c: GridCoord, slab: u64) -> Moves<'p, 'a, O, V, F> {
        let [_, rows, cols] = self.frame.dims();
        let [wa, wb] = self.window;
        let near = [
            [c[0], c[1].saturating_sub(wa), c[2].saturating_sub(wb)],
            [
                c[0] + 1,
                (c[1] + wa).min(rows - 1),
                (c[2] + wb).min(cols - 1),
            ],
        ];
        let candidates = if slab == 0 {
            0
        } else {
            self.overlapping(slab, near)
        };
        Moves {
            probe: self,
            from: c,
            candidates,
            values: None,
            exact_from: None,
        }
    }
}

/// The moves of one grid point: its candidate obstacles, and (once a move needed them) the
/// `f32` face values at the point.
pub(crate) struct Moves<'p, 'a, const O: usize, const V: usize, const F: usize> {
    probe: &'p Probe<'a, O, V, F>,
    from: GridCoord,
    candidates: u64,
    values: Option<(P32, [[f32; F]; O])>,
    exact_from: Option<Vec3>,
}

impl<const O: usize, const V: usize, const F: usize> Moves<'_, '_, O, V, F> {
    /// Whether the move to grid point `to` is clear ([`Scene::segment_is_clear`]).
    /// Obstacles past the 64th are never culled (the masks hold 64): always candidates.
    pub(crate) fn clear(&mut self, to: GridCoord) -> bool {
        let solids = self.probe.solids.len();
        if self.candidates == 0 && solids <= 64 {
            return true;
        }
        let (probe, from, candidates) = (self.probe, self.from, self.candidates);
        let is_candidate = |n: usize| n >= 64 || candidates >> n & 1 == 1;
        let (a, values) = self.values.get_or_insert_with(|| {
            let a = probe.point(from);
            let mut v = [[0.0f32; F]; O];
            for (n, (s, out)) in probe.solids.iter().zip(v.iter_mut()).enumerate() {
                if is_candidate(n) {
                    s.values(&a, out);
                }
            }
            (a, v)
        });
        let b = probe.point(to);
        let mut bits = candidates;
        let beyond = 64..solids;
        let lowest = core::iter::from_fn(|| {
            (bits != 0).then(|| {
                let n = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                n
            })
        });
        for n in lowest.chain(beyond) {
            let (Some(s), Some(va)) = (probe.solids.get(n), values.get(n)) else {
                continue;
            };
            if probe.hits(n, s, (a, va, &b), &mut self.exact_from, (from, to)) {
                return false;
            }
        }
        true
    }
}

impl<const O: usize, const V: usize, const F: usize> Probe<'_, O, V, F> {
    /// Whether the move `from`–`to` touches obstacle `n` (its `f32` image `s`; `f32` ends
    /// and face values at `from` in `p`): the certificate, else the exact test on the
    /// `f64` ends (`exact_from` keeps `from`'s for the point's other moves).
    fn hits(
        &self,
        n: usize,
        s: &SolidF32<F>,
        p: (&P32, &[f32; F], &P32),
        exact_from: &mut Option<Vec3>,
        (from, to): (GridCoord, GridCoord),
    ) -> bool {
        let Some(o) = self.scene.obstacles().get(n) else {
            return false;
        };
        self.count(|c| c.moves_filtered += 1);
        let verdict = match self.margins {
            Some(m) => s.touches(p.0, p.1, p.2, &m),
            None => Certain::Unsure,
        };
        match verdict {
            Certain::Yes => true,
            Certain::No => false,
            Certain::Unsure => {
                self.count(|c| c.moves_exact += 1);
                let a = *exact_from.get_or_insert_with(|| self.world(from));
                o.inflated.intersects_segment(&a, &self.world(to))
            }
        }
    }
}

/// For frames aligned with the world, the in-bounds index range of each axis, by the exact
/// test on each axis's coordinates (a coordinate depends on one index only, and rounding
/// keeps it monotone; checked: a range that is not one interval gives `None`).
fn axis_ranges<const O: usize, const V: usize, const F: usize>(
    scene: &Scene<O, V, F>,
    frame: &Frame,
) -> Option<[(u32, u32); 3]> {
    if !frame.is_world_aligned() {
        return None;
    }
    let b = scene.bounds();
    let tol = scene.tolerance();
    let mut out = [(0u32, 0u32); 3];
    for (a, slot) in out.iter_mut().enumerate() {
        let n = frame.dims().get(a).copied().unwrap_or(0);
        let lo = b.min.get(a).copied().unwrap_or(0.0) - tol;
        let hi = b.max.get(a).copied().unwrap_or(0.0) + tol;
        let mut first: Option<u32> = None;
        let mut end = 0u32;
        for x in 0..n {
            let mut c = [0u32; 3];
            if let Some(slot) = c.get_mut(a) {
                *slot = x;
            }
            let w = frame.world(c).get(a).copied().unwrap_or(f64::NAN);
            let inside = w >= lo && w <= hi;
            match (inside, first) {
                (true, None) => {
                    first = Some(x);
                    end = x + 1;
                }
                (true, Some(_)) if end == x => end = x + 1,
                (true, Some(_)) => return None,
                (false, _) => {}
            }
        }
        *slot = (first.unwrap_or(0), end);
    }
    Some(out)
}
