//! Where a decision reads its candidates' τ and η: one fixed-size window slice indexed by a
//! byte when the grid's window is narrow enough ([`Window`]), the tables from the current
//! point on otherwise ([`Tables`]).

use super::candidates::Candidate;
use super::{Colony, Kernel};
use crate::grid::{Grid, SLOTS, WINDOW_SPAN};

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// The tables one decision reads, taken out of the grid and the colony once so that
    /// the candidate loop keeps their addresses in registers.
    #[inline(always)]
    pub(super) fn tables<'a, const L: usize, const W: usize, const S: usize, const B: usize>(
        &'a self,
        grid: &'a Grid<P, L, W, S, B>,
        at: u32,
    ) -> Tables<'a, K> {
        let from = at as usize;
        Tables {
            tau: self.tau.get(from..).unwrap_or(&[]),
            eta: grid.eta_table().get(from..).unwrap_or(&[]),
            delta: grid.offsets().delta_table(),
        }
    }

    /// The decision's [`Window`], when the grid's window is narrow enough and the slice
    /// from `at` fits the tables (all but the last plane or so).
    #[inline(always)]
    pub(super) fn window<'a, const L: usize, const W: usize, const S: usize, const B: usize>(
        &'a self,
        grid: &'a Grid<P, L, W, S, B>,
        at: u32,
    ) -> Option<Window<'a, K>> {
        let (d0, rel) = grid.offsets().window()?;
        // Wrapping: a window starting before point 0 wraps past the tables' end and fails
        // the slice below like one ending past it.
        let from = at.wrapping_add_signed(d0) as usize;
        let to = from.checked_add(WINDOW_SPAN)?;
        Some(Window {
            tau: self.tau.get(from..to)?.try_into().ok()?,
            eta: grid.eta_table().get(from..to)?.try_into().ok()?,
            rel,
        })
    }
}

/// The tables of one decision from point `at`: τ and η from `at` on, so that a target's
/// index is the offset's delta itself (positive for every set mask bit: a move goes to the
/// next plane).
pub(super) struct Tables<'a, K: Kernel> {
    tau: &'a [K::Tau],
    eta: &'a [u16],
    delta: &'a [i32; SLOTS],
}

// Manual, not derived: a derive would ask `K: Copy`, and only the references are copied.
impl<K: Kernel> Clone for Window<'_, K> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<K: Kernel> Copy for Window<'_, K> {}
impl<K: Kernel> Clone for Tables<'_, K> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<K: Kernel> Copy for Tables<'_, K> {}

/// Where a decision reads its candidates' τ and η.
pub(super) trait Targets<K: Kernel>: Copy {
    /// Whether most decisions read through these targets, so that a loop specialised for
    /// β = 1 earns its flash.
    const HOT: bool;

    /// τ and η of the target of candidate `c`.
    fn target(&self, c: Candidate) -> (K::Tau, u16);
}

/// The fast [`Targets`]: one slice of [`WINDOW_SPAN`] points of τ and of η, from the
/// decision's first window point, indexed by a byte ([`crate::grid::Offsets::window`]), so
/// no candidate needs a bounds check.
pub(super) struct Window<'a, K: Kernel> {
    tau: &'a [K::Tau; WINDOW_SPAN],
    eta: &'a [u16; WINDOW_SPAN],
    rel: &'a [u8; SLOTS],
}

impl<K: Kernel> Targets<K> for Window<'_, K> {
    const HOT: bool = true;

    #[inline(always)]
    fn target(&self, c: Candidate) -> (K::Tau, u16) {
        let r = usize::from(c.of(self.rel).unwrap_or(0));
        at::<K>(self.tau, self.eta, r)
    }
}

impl<K: Kernel> Targets<K> for Tables<'_, K> {
    const HOT: bool = false;

    /// τ and η of the target of candidate `c`; τ = 0 and η = 0 off the grid (never for a
    /// set mask bit of a built grid).
    #[inline(always)]
    fn target(&self, c: Candidate) -> (K::Tau, u16) {
        let t = c.of(self.delta).unwrap_or(-1) as usize;
        at::<K>(self.tau, self.eta, t)
    }
}

/// τ and η at index `i` of a decision's tables; τ = 0 and η = 0 past their ends.
#[inline(always)]
fn at<K: Kernel>(tau: &[K::Tau], eta: &[u16], i: usize) -> (K::Tau, u16) {
    match (tau.get(i), eta.get(i)) {
        (Some(tau), Some(eta)) => (*tau, *eta),
        _ => (K::TAU_ZERO, 0),
    }
}
