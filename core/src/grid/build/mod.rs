//! The grid build, one pass per file: free points ([`free`]), backward reachability
//! ([`reach`]), then one forward sweep for the live points, their ranks, masks and η
//! ([`tables`], with [`window`] and [`eta`]).
//!
//! Every geometric question goes to the [`probe::Probe`]: culled by boxes, decided in `f32`
//! where a proven margin allows, exactly in `f64` otherwise, so the grid is the one the exact
//! tests give. During the build the η array doubles as the per-point flag store (free /
//! reaches goal / live), so the build needs no memory beyond the grid itself. The backward and
//! the forward pass each test a move at most once; the verdicts are not cached between them,
//! trading build time for RAM.

mod eta;
mod free;
pub(crate) mod probe;
#[cfg(test)]
mod probe_tests;
mod reach;
mod tables;
mod window;

use super::{
    DETOUR_LAMBDA, DETOUR_LAMBDA_MAX, Grid, GridError, GridStats, Heuristic, Offsets, WIDE_WORDS,
};
use crate::frame::{Frame, GridCoord};
use crate::geometry::filter::SolidF32;
use crate::scene::Scene;
use probe::Probe;

pub(crate) const FREE: u16 = 1;
pub(crate) const REACH: u16 = 2;
pub(crate) const LIVE: u16 = 4;

/// Where the passes keep their per-point flags ([`FREE`], [`REACH`], [`LIVE`]).
pub(crate) trait Flags {
    /// The flags of point `g` (0 past the end).
    fn get(&self, g: u32) -> u16;
    /// Adds flag `f` to point `g`.
    fn set(&mut self, g: u32, f: u16);
    /// Replaces the flags of point `g` by `f`.
    fn put(&mut self, g: u32, f: u16);
}

/// The dense grid's flags: its η array, before pass 5 overwrites it.
impl Flags for [u16] {
    fn get(&self, g: u32) -> u16 {
        <[u16]>::get(self, g as usize).copied().unwrap_or(0)
    }
    fn set(&mut self, g: u32, f: u16) {
        if let Some(e) = self.get_mut(g as usize) {
            *e |= f;
        }
    }
    fn put(&mut self, g: u32, f: u16) {
        if let Some(e) = self.get_mut(g as usize) {
            *e = f;
        }
    }
}

/// Read-only context shared by the passes.
pub(crate) struct Ctx<'a, const O: usize, const V: usize, const F: usize, const S: usize> {
    pub(crate) probe: Probe<'a, O, V, F>,
    pub(crate) frame: Frame,
    pub(crate) offsets: Offsets<S>,
}

impl<const O: usize, const V: usize, const F: usize, const S: usize> Ctx<'_, O, V, F, S> {
    /// Target of offset `o` from point `g` at `c`, when it lies inside the grid: its index
    /// and coordinates.
    #[inline]
    pub(crate) fn target(&self, g: u32, c: GridCoord, o: usize) -> Option<(u32, GridCoord)> {
        let [planes, rows, cols] = self.frame.dims();
        let (dj, dk) = self.offsets.step(o);
        let tj = u32::try_from(i64::from(c[1]) + i64::from(dj)).ok()?;
        let tk = u32::try_from(i64::from(c[2]) + i64::from(dk)).ok()?;
        (c[0] + 1 < planes && tj < rows && tk < cols).then(|| {
            (
                g.wrapping_add_signed(self.offsets.delta(o)),
                [c[0] + 1, tj, tk],
            )
        })
    }
}

/// The `f32` images of a scene's inflated obstacles, for the [`Probe`]; the slots past the
/// scene's obstacles are [`SolidF32::EMPTY`] (the storage may hold an earlier scene's).
pub(crate) fn solids_of<const O: usize, const V: usize, const F: usize>(
    scene: &Scene<O, V, F>,
    out: &mut [SolidF32<F>; O],
) {
    let mut obstacles = scene.obstacles().iter();
    for s in out.iter_mut() {
        *s = obstacles
            .next()
            .map_or(SolidF32::EMPTY, |o| SolidF32::of(&o.inflated));
    }
}

impl<const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Grid<P, L, W, S, B>
{
    /// Builds the grid of `scene` in place. On error the grid is left empty (not built).
    /// [`Heuristic::Detour`] uses the default sharpness [`DETOUR_LAMBDA`].
    pub fn build<const O: usize, const V: usize, const F: usize>(
        &mut self,
        scene: &Scene<O, V, F>,
        heuristic: Heuristic,
    ) -> Result<GridStats, GridError> {
        let mut solids = [SolidF32::<F>::EMPTY; O];
        self.build_inner(scene, heuristic, DETOUR_LAMBDA, &mut solids)
    }

    /// [`Grid::build`] with the `f32` images of the obstacles (the build's filter data,
    /// about 0.2 KB per obstacle) in `solids`, storage the caller owns, instead of on the
    /// stack: the same grid. A firmware keeps them beside the scene.
    pub fn build_in<const O: usize, const V: usize, const F: usize>(
        &mut self,
        scene: &Scene<O, V, F>,
        heuristic: Heuristic,
        solids: &mut [SolidF32<F>; O],
    ) -> Result<GridStats, GridError> {
        self.build_inner(scene, heuristic, DETOUR_LAMBDA, solids)
    }

    /// Builds a [`Heuristic::Detour`] grid with sharpness `lambda` (e-folds per plane step,
    /// in (0, [`DETOUR_LAMBDA_MAX`]]): the tuning hook (`examples/tune.rs`).
    pub fn build_detour<const O: usize, const V: usize, const F: usize>(
        &mut self,
        scene: &Scene<O, V, F>,
        lambda: f64,
    ) -> Result<GridStats, GridError> {
        let mut solids = [SolidF32::<F>::EMPTY; O];
        self.build_inner(scene, Heuristic::Detour, lambda, &mut solids)
    }

    fn build_inner<const O: usize, const V: usize, const F: usize>(
        &mut self,
        scene: &Scene<O, V, F>,
        heuristic: Heuristic,
        lambda: f64,
        solids: &mut [SolidF32<F>; O],
    ) -> Result<GridStats, GridError> {
        self.frame = None;
        if heuristic == Heuristic::Detour && !(lambda > 0.0 && lambda <= DETOUR_LAMBDA_MAX) {
            return Err(GridError::Lambda);
        }
        self.generation = self.generation.wrapping_add(1);
        let frame = Frame::new(scene.params()).map_err(|e| GridError::Scene(e.into()))?;
        let points = frame.len();
        if points as usize > P {
            return Err(GridError::TooManyPoints {
                needed: points,
                capacity: P as u32,
            });
        }
        solids_of(scene, solids);
        let window = scene.params().window;
        let offsets = (2 * u32::from(window[0]) + 1) * (2 * u32::from(window[1]) + 1);
        if offsets as usize > Self::MAX_OFFSETS {
            return Err(GridError::TooManyOffsets {
                needed: offsets,
                capacity: Self::MAX_OFFSETS as u32,
            });
        }
        // The context owns the one copy of the offset tables on the stack, filled in place;
        // the grid's copy is written once at the end.
        let mut ctx = Ctx {
            probe: Probe::new(scene, &frame, solids, window),
            frame,
            offsets: Offsets::new(),
        };
        ctx.offsets.rebuild(&frame, window);
        let start = frame.index(frame.start()).unwrap_or(0);
        let goal = frame.index(frame.goal()).unwrap_or(0);
        let free = free::mark(self.eta.as_mut_slice(), &ctx);
        reach::mark(self.eta.as_mut_slice(), &ctx, goal);
        let live = if Self::NARROW {
            self.fill_tables::<u64, O, V, F>(&ctx, (start, goal), heuristic, lambda)
        } else {
            self.fill_tables::<[u64; WIDE_WORDS], O, V, F>(&ctx, (start, goal), heuristic, lambda)
        }?;
        self.filter = ctx.probe.counts();
        self.offsets.clone_from(&ctx.offsets);
        let detour = (heuristic == Heuristic::Detour).then_some(lambda);
        self.offsets.set_detour(detour, frame.step()[0]);
        self.heuristic = heuristic;
        self.lambda = if detour.is_some() { lambda } else { 0.0 };
        self.stats = GridStats {
            points,
            free,
            live,
            reachable: self.eta(start) != 0,
        };
        self.frame = Some(frame);
        Ok(self.stats)
    }
}
