//! Self-tests of the independent checkers.

use crate::*;

#[test]
fn frustum_hull_has_six_faces_and_cube_six() {
    let raw = paper_raw();
    let h = Hull::new(&raw.obstacles[0], 0.0).unwrap();
    assert_eq!(h.faces.len(), 6);
    let cube = unit_cube();
    let h = Hull::new(&cube, 0.5).unwrap();
    assert_eq!(h.faces.len(), 6);
    assert_eq!(h.point([1.4, 0.5, 0.5], 1e-9), Verdict::Hit);
    assert_eq!(h.point([1.5, 0.5, 0.5], 1e-9), Verdict::Ambiguous);
    assert_eq!(h.point([1.6, 0.5, 0.5], 1e-9), Verdict::Clear);
    // The inflated cube is a box (faces pushed out), not a rounded one: its corner moves
    // diagonally.
    assert_eq!(h.point([1.45, 1.45, 1.45], 1e-9), Verdict::Hit);
}

#[test]
fn degenerate_hulls_are_refused() {
    let flat = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [1., 1., 0.]];
    assert_eq!(Hull::new(&flat, 0.0).err(), Some(HullFault::Flat));
    assert_eq!(Hull::new(&flat[..3], 0.0).err(), Some(HullFault::TooFew));
    let dup = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 0.]];
    assert_eq!(Hull::new(&dup, 0.0).err(), Some(HullFault::Duplicate));
}

#[test]
fn segment_clip_handles_touching_and_parallel_segments() {
    let cube = unit_cube();
    let h = Hull::new(&cube, 0.0).unwrap();
    use Verdict::{Ambiguous, Clear, Hit};
    #[rustfmt::skip]
    let cases = [
        ("through the middle", [-1., 0.5, 0.5], [2., 0.5, 0.5], Hit),
        ("along a face: touching", [1.0, -1., 0.5], [1.0, 2., 0.5], Ambiguous),
        ("parallel, outside", [1.1, -1., 0.5], [1.1, 2., 0.5], Clear),
        ("stops short of the cube", [-2., 0.5, 0.5], [-0.1, 0.5, 0.5], Clear),
        ("diagonal past a corner, missing it", [1.2, -0.5, 0.5], [2.0, 0.3, 0.5], Clear),
        ("diagonal through the edge at (1, 0): touching", [0.5, -0.5, 0.5], [1.5, 0.5, 0.5], Ambiguous),
        ("diagonal cutting the corner, ends outside", [0.5, -0.4, 0.5], [1.5, 0.6, 0.5], Hit),
    ];
    for (what, a, b, want) in cases {
        assert_eq!(h.segment(a, b, 1e-9), want, "{what}");
    }
}

#[test]
fn start_goal_lattice_is_orthonormal_and_hits_both_ends() {
    let mut raw = paper_raw();
    raw.axis = Axis::StartGoal;
    let l = Lattice::new(&raw);
    for a in 0..3 {
        for b in 0..3 {
            let want = if a == b { 1.0 } else { 0.0 };
            assert!((dot(l.axes[a], l.axes[b]) - want).abs() < 1e-12);
        }
    }
    assert!(dist(l.world(0, 0, 0), raw.start) < 1e-12);
    assert!(dist(l.world(l.last_plane, 0, 0), raw.goal) < 1e-9);
}

/// The corners of the unit cube, corner `c` at the bits of `c` (x: bit 0, y: 1, z: 2).
fn unit_cube() -> Vec<P3> {
    (0..8)
        .map(|c| {
            [
                f64::from(c & 1),
                f64::from((c >> 1) & 1),
                f64::from((c >> 2) & 1),
            ]
        })
        .collect()
}
