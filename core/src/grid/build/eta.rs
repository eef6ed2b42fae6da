//! The η entry of a live point for each heuristic (pass 5), with what repeats between points
//! computed once: the lower bound's multipliers ([`LowerBounds`]) and `ln S`.

use crate::frame::{Frame, GridCoord};
use crate::geometry::Vec3;
use crate::grid::lower_bound::LowerBounds;
use crate::grid::offsets::{detour_code, quantize_ratio};
use crate::grid::{Heuristic, Offsets};

/// The η of live points of one build.
pub(super) struct Eta {
    heuristic: Heuristic,
    lambda: f64,
    goal: GridCoord,
    goal_w: Vec3,
    h0: f64,
    q_max: f64,
    bounds: LowerBounds,
    /// The last safety factor below 1 and its logarithm (points beside one obstacle share
    /// their few values of S).
    logs: [(u64, f64); 4],
    next_log: usize,
}

impl Eta {
    pub(super) fn new(frame: &Frame, heuristic: Heuristic, lambda: f64) -> Eta {
        let goal = frame.goal();
        let goal_w = frame.world(goal);
        let h0 = frame.step()[0];
        Eta {
            heuristic,
            lambda,
            goal,
            goal_w,
            h0,
            q_max: farthest_corner(frame, &goal_w).max(h0),
            bounds: LowerBounds::new(),
            logs: [(u64::MAX, 0.0); 4],
            next_log: 0,
        }
    }

    /// The η entry of live point `c` with safety factor `safety` (1 at the goal).
    pub(super) fn of<const S: usize>(
        &mut self,
        frame: &Frame,
        offsets: &Offsets<S>,
        c: GridCoord,
        safety: f64,
    ) -> u16 {
        let at_goal = c == self.goal;
        let q = || (frame.world(c) - self.goal_w).norm();
        match (self.heuristic, at_goal) {
            (Heuristic::Ratio, true) => u16::MAX,
            (Heuristic::Product, true) => 1,
            (Heuristic::Ratio, false) => quantize_ratio(safety / q() * self.h0),
            (Heuristic::Product, false) => quantize_ratio(safety * q() / self.q_max),
            // Q* = 0 and S = 1 at the goal: the smallest code.
            (Heuristic::Detour, true) => detour_code(0.0),
            (Heuristic::Detour, false) => {
                let n = self.goal[0].saturating_sub(c[0]);
                let (dj, dk) = (self.goal[1].abs_diff(c[1]), self.goal[2].abs_diff(c[2]));
                let lb = self.bounds.bound(offsets, n, dj, dk, frame.step());
                let x = self.lambda * lb / self.h0;
                // ln 1 = +0 exactly, and x − (+0) = x: the same bits without the logarithm.
                let x = if safety == 1.0 {
                    x
                } else {
                    x - self.ln(safety)
                };
                detour_code(x)
            }
        }
    }

    fn ln(&mut self, s: f64) -> f64 {
        let key = s.to_bits();
        if let Some((_, v)) = self.logs.iter().find(|(k, _)| *k == key) {
            return *v;
        }
        let v = libm::log(s);
        if let Some(slot) = self.logs.get_mut(self.next_log % 4) {
            *slot = (key, v);
        }
        self.next_log = self.next_log.wrapping_add(1);
        v
    }
}

/// Largest distance from `p` to a corner of the frame's index box: bounds Q for η = S·Q.
fn farthest_corner(frame: &Frame, p: &Vec3) -> f64 {
    let [a, b, c] = frame.dims();
    let mut m = 0.0_f64;
    for corner in 0..8u32 {
        let q = [
            if corner & 1 == 0 { 0 } else { a - 1 },
            if corner & 2 == 0 { 0 } else { b - 1 },
            if corner & 4 == 0 { 0 } else { c - 1 },
        ];
        m = m.max((frame.world(q) - p).norm());
    }
    m
}
