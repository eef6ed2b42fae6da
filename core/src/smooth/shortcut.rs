//! Shortcutting: the shortest path through a subsequence of the waypoints.
//!
//! Forward dynamic programme over the waypoints in order: `cost[j]` is the length of the
//! shortest valid chain from waypoint 0 to waypoint `j` that visits an increasing
//! subsequence of the waypoints. Consecutive waypoints are always connected (the caller's
//! invariant: every segment of the current path is valid); any other pair `i < j` is
//! connected when its segment passes the checker. A pair is only tested when it could
//! improve `cost[j]`, so the O(n²) tests are an upper bound. Ties (within 1e-12 relative) keep the lowest `i`, so
//! collinear waypoints are dropped.

use super::Checker;
use crate::geometry::Vec3;
use heapless::Vec;

/// Replaces `pts` by the shortest valid subsequence from its first to its last point.
pub(super) fn shortcut<const O: usize, const V: usize, const F: usize, const N: usize>(
    checker: &Checker<'_, O, V, F>,
    pts: &mut Vec<Vec3, N>,
) {
    let n = pts.len();
    if n <= 2 {
        return;
    }
    let mut cost = [f64::INFINITY; N];
    let mut from = [0u16; N];
    if let Some(c) = cost.first_mut() {
        *c = 0.0;
    }
    for j in 1..n {
        let Some(&pj) = pts.get(j) else { return };
        let mut best = f64::INFINITY;
        let mut arg = j - 1;
        for i in 0..j {
            let (Some(&pi), Some(&ci)) = (pts.get(i), cost.get(i)) else {
                return;
            };
            let c = ci + (pj - pi).norm();
            // Earlier (longer) shortcuts win unless a later one is shorter by more than
            // rounding: collinear waypoints must not survive by 1e-16.
            let bar = if best.is_finite() {
                best - 1e-12 * best
            } else {
                best
            };
            if c.is_nan() || c >= bar {
                continue;
            }
            if i + 1 == j || checker.segment_ok(&pi, &pj) {
                best = c;
                arg = i;
            }
        }
        if let (Some(c), Some(f)) = (cost.get_mut(j), from.get_mut(j)) {
            *c = best;
            *f = u16::try_from(arg).unwrap_or(0);
        }
    }
    // Walk back from the goal, then write the kept points in order.
    let mut keep = [false; N];
    let mut at = n - 1;
    for _ in 0..n {
        if let Some(k) = keep.get_mut(at) {
            *k = true;
        }
        if at == 0 {
            break;
        }
        at = from.get(at).map_or(0, |&f| usize::from(f));
    }
    let mut w = 0;
    for r in 0..n {
        if keep.get(r).copied().unwrap_or(false) {
            if let Some(&p) = pts.get(r) {
                if let Some(slot) = pts.get_mut(w) {
                    *slot = p;
                }
                w += 1;
            }
        }
    }
    pts.truncate(w);
}
