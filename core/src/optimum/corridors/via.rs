//! The corridors' via points and their distinct best paths: a via point is a live point whose
//! through-length is the least within a small radius of its plane (one per way through the
//! plane), and the best path through each is kept when it is far enough from every path kept
//! before it. Reads only the two sweeps' answers ([`Swept::through`], [`Swept::path_through`]).

use super::Swept;
use crate::grid::Grid;
use heapless::Vec;

/// Via points examined per call of [`Corridors::distinct`] (the shortest first).
pub const MAX_VIA: usize = 96;

/// How [`Corridors::distinct`] picks corridors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CorridorConfig {
    /// A via point's through-length is the least of its plane within this Chebyshev radius
    /// (cross-section cells).
    pub radius: u32,
    /// Only via points whose through-length is at most `(1 + slack)` × the optimum.
    pub slack: f64,
    /// A kept path is at least this many cells (Chebyshev, in the cross-section) from every
    /// earlier kept path at some plane.
    pub apart: u32,
}

impl CorridorConfig {
    /// The project's default (measured on the random tuning scenes, README).
    pub const fn new() -> Self {
        CorridorConfig {
            radius: 1,
            slack: 0.06,
            apart: 3,
        }
    }
}

impl Default for CorridorConfig {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const P: usize, const L: usize, const W: usize, const S: usize, const B: usize>
    Swept<'_, N, P, L, W, S, B>
{
    /// The via points: live points of the interior planes whose through-length is within
    /// `config.slack` of the optimum and the least within `config.radius` of them in their
    /// plane (ties to the lowest index), the shortest [`MAX_VIA`] by through-length (ties:
    /// lowest index).
    pub fn via_points(&self, config: &CorridorConfig) -> Vec<(f64, u32), MAX_VIA> {
        let grid = self.grid;
        let mut out: Vec<(f64, u32), MAX_VIA> = Vec::new();
        let Some(frame) = grid.frame() else {
            return out;
        };
        let limit = self.optimum * (1.0 + config.slack);
        for i in 1..frame.dims()[0].saturating_sub(1) {
            for g in frame.plane_range(i) {
                let Some(t) = self.through(g).filter(|t| *t <= limit) else {
                    continue;
                };
                if !self.least_near(g, t, config.radius) {
                    continue;
                }
                let pos = out.iter().position(|(u, _)| t < *u).unwrap_or(out.len());
                if pos < MAX_VIA {
                    if out.is_full() {
                        out.pop();
                    }
                    let _ = out.insert(pos, (t, g));
                }
            }
        }
        out
    }

    /// Whether no live point of `g`'s plane within `radius` cells is strictly shorter
    /// through, or as short with a lower index.
    fn least_near(&self, g: u32, t: f64, radius: u32) -> bool {
        let Some(frame) = self.grid.frame() else {
            return false;
        };
        let [i, row, col] = frame.coord(g);
        let r = radius as i64;
        for dr in -r..=r {
            for dc in -r..=r {
                let (Ok(rr), Ok(cc)) = (
                    u32::try_from(row as i64 + dr),
                    u32::try_from(col as i64 + dc),
                ) else {
                    continue;
                };
                let Some(h) = frame.index([i, rr, cc]) else {
                    continue;
                };
                if h == g {
                    continue;
                }
                if let Some(u) = self.through(h) {
                    if u < t || (u == t && h < g) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Up to `K` distinct corridors' best paths (moves), shortest first: the best path
    /// through each via point, kept when it is at least `config.apart` cells from every path
    /// kept before it at some plane. The first is a grid optimum.
    pub fn distinct<const K: usize, const M: usize>(
        &self,
        config: &CorridorConfig,
    ) -> Vec<Vec<u8, M>, K> {
        let mut kept: Vec<Vec<u8, M>, K> = Vec::new();
        for (_, g) in self.via_points(config) {
            if kept.is_full() {
                break;
            }
            let Ok(path) = self.path_through::<M>(g) else {
                continue;
            };
            if kept
                .iter()
                .all(|k| farthest_apart(self.grid, k, &path) >= config.apart)
            {
                let _ = kept.push(path);
            }
        }
        kept
    }
}

/// The largest cross-section Chebyshev distance, in cells, between two move sequences'
/// points on the same plane.
pub(super) fn farthest_apart<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    grid: &Grid<P, L, W, S, B>,
    a: &[u8],
    b: &[u8],
) -> u32 {
    let (mut pa, mut pb) = (grid.start(), grid.start());
    let mut far = 0;
    for (oa, ob) in a.iter().zip(b) {
        pa = grid.target(pa, usize::from(*oa));
        pb = grid.target(pb, usize::from(*ob));
        let (ca, cb) = (grid.coord(pa), grid.coord(pb));
        far = far.max(ca[1].abs_diff(cb[1]).max(ca[2].abs_diff(cb[2])));
    }
    far
}
