//! Scenes with many obstacles (issue 17: at least 64 on the host), generated
//! deterministically: scene `seed` is a function of the seed alone.

use crate::fuzz::Rng;
use crate::{Axis, P3, RawScene};

/// Obstacles of a [`field`].
pub const FIELD_OBSTACLES: usize = 64;

/// A 24 × 16 × 8 box crossed along x by a window of [4, 4] (81 offsets: a wide grid),
/// holding [`FIELD_OBSTACLES`] boxes of 0.6-1.6 per side, each turned about the vertical by
/// its own angle (every other one near the start-goal line), none within 2 of the start or
/// the goal. Whether the goal is reachable is
/// the test's question, not the generator's.
pub fn field(seed: u64) -> RawScene {
    let mut rng = Rng::new(seed ^ 0x6464_6464);
    let (start, goal) = ([0.0, 8.0, 4.0], [24.0, 8.0, 4.0]);
    let mut obstacles = Vec::new();
    while obstacles.len() < FIELD_OBSTACLES {
        // Every other box near the start-goal line, so that the straight line is blocked.
        let near_line = obstacles.len() % 2 == 0;
        let c = if near_line {
            [
                rng.range(2.0, 22.0),
                rng.range(6.5, 9.5),
                rng.range(2.5, 5.5),
            ]
        } else {
            [
                rng.range(1.0, 23.0),
                rng.range(0.5, 15.5),
                rng.range(0.5, 7.5),
            ]
        };
        if crate::dist(c, start) < 2.0 || crate::dist(c, goal) < 2.0 {
            continue;
        }
        let h = [
            rng.range(0.3, 0.8),
            rng.range(0.3, 0.8),
            rng.range(0.3, 0.8),
        ];
        let (s, co) = rng.range(0.0, std::f64::consts::FRAC_PI_2).sin_cos();
        let corners: Vec<P3> = (0..8)
            .map(|m| {
                let x = if m & 1 == 0 { -h[0] } else { h[0] };
                let y = if m & 2 == 0 { -h[1] } else { h[1] };
                let z = if m & 4 == 0 { -h[2] } else { h[2] };
                [c[0] + co * x - s * y, c[1] + s * x + co * y, c[2] + z]
            })
            .collect();
        obstacles.push(corners);
    }
    RawScene {
        axis: Axis::X,
        min: [0.0, 0.0, 0.0],
        max: [24.0, 16.0, 8.0],
        spacing: [1.0, 1.0, 1.0],
        window: [4, 4],
        clearance: 0.1,
        start,
        goal,
        obstacles,
    }
}
