//! Unit tests of the parent module (moved out of it to keep it short).

use super::*;
use crate::scene::Scene;

fn params(main_axis: MainAxis, start: [f64; 3], goal: [f64; 3], h: f64) -> SceneParams {
    SceneParams {
        main_axis,
        bounds_min: [0.0, 0.0, 0.0],
        bounds_max: [10.0, 6.0, 4.0],
        spacing: [h, 1.0, 1.0],
        window: [1, 1],
        clearance: 0.0,
        start,
        goal,
    }
}

fn frame(p: SceneParams) -> Frame {
    Frame::new(Scene::<1>::new_checked(p, &[]).unwrap().params()).unwrap()
}

#[test]
fn the_short_form_is_the_general_one() {
    let cases = [
        ([-0.0, -0.0, -0.0], [0.1, 0.3, 0.7]),
        ([-3.7, 1e-3, -0.0], [0.37, 1.1, 0.013]),
        ([1e6 + 0.1, -2.5e-7, 12.0], [0.25, 0.5, 3.0]),
    ];
    for (min, h) in cases {
        let p = SceneParams {
            main_axis: MainAxis::X,
            bounds_min: min,
            bounds_max: [
                min[0] + 20.0 * h[0],
                min[1] + 9.0 * h[1],
                min[2] + 5.0 * h[2],
            ],
            spacing: h,
            window: [1, 1],
            clearance: 0.0,
            start: min,
            goal: [min[0] + 20.0 * h[0], min[1], min[2]],
        };
        let f = frame(p);
        assert!(f.aligned == 1 && f.is_world_aligned());
        for g in 0..f.len() {
            let c = f.coord(g);
            let (a, b) = (f.world(c), f.world_general(c));
            for k in 0..3 {
                assert_eq!(
                    a[k].to_bits(),
                    b[k].to_bits(),
                    "{min:?} {h:?} {c:?} axis {k}"
                );
            }
        }
    }
}

#[test]
fn x_frame_index_and_coordinates_round_trip() {
    let f = frame(params(MainAxis::X, [0., 2., 1.], [10., 5., 3.], 2.0));
    assert_eq!(f.dims(), [6, 7, 5]);
    assert_eq!((f.start(), f.goal()), ([0, 2, 1], [5, 5, 3]));
    for g in 0..f.len() {
        let c = f.coord(g);
        assert_eq!(f.index(c), Some(g));
        let w = f.world(c);
        assert_eq!(
            [w.x, w.y, w.z],
            [2.0 * f64::from(c[0]), f64::from(c[1]), f64::from(c[2])]
        );
    }
    // Planes are contiguous in the dense order.
    assert_eq!(f.plane_range(1), 35..70);
    assert_eq!(f.index([6, 0, 0]), None);
}

#[test]
fn start_goal_plane_count_is_the_ceiling_unless_exact() {
    // |SG| = 10.
    let exact = frame(params(
        MainAxis::StartGoal,
        [0., 3., 2.],
        [10., 3., 2.],
        2.5,
    ));
    assert_eq!(exact.dims()[0], 5);
    assert!((exact.step()[0] - 2.5).abs() < 1e-12);
    let ceil = frame(params(
        MainAxis::StartGoal,
        [0., 3., 2.],
        [10., 3., 2.],
        3.0,
    ));
    assert_eq!(ceil.dims()[0], 5, "ceil(10 / 3) = 4 planes after the start");
    assert!((ceil.step()[0] - 2.5).abs() < 1e-12);
    let g = ceil.world(ceil.goal());
    assert!((g - Vec3::new(10., 3., 2.)).norm() < 1e-12);
}

#[test]
fn start_goal_axes_are_orthonormal_right_handed_and_least_aligned() {
    for (s, g, least) in [
        ([0., 0., 0.], [10., 6., 1.], Vec3::z()),
        ([1., 0., 0.], [1.5, 6., 4.], Vec3::x()),
        ([0., 0., 0.], [10., 0.5, 4.], Vec3::y()),
        // Ties go to the lower axis: S->G along (0, 1, 1) has x = 0 least aligned, and
        // (1, 1, 1)/sqrt(3) ties on all three: x.
        ([0., 0., 0.], [4., 4., 4.], Vec3::x()),
    ] {
        let f = frame(params(MainAxis::StartGoal, s, g, 1.0));
        let [e0, e1, e2] = f.axes();
        let sg = (vec3(g) - vec3(s)).normalize();
        assert!((e0 - sg).norm() < 1e-12);
        for (a, b, want) in [(e0, e1, 0.0), (e0, e2, 0.0), (e1, e2, 0.0), (e1, e1, 1.0)] {
            assert!((a.dot(&b) - want).abs() < 1e-12);
        }
        assert!((e0.cross(&e1) - e2).norm() < 1e-12, "right-handed");
        // e1 is the least-aligned world axis, Gram-Schmidt'ed: it lies in span(e0, axis)
        // and leans toward the axis.
        assert!(e1.dot(&least) > 0.0);
        assert!(e0.cross(&least).dot(&e1).abs() < 1e-12);
        // Start and goal are grid points on the centre line.
        assert!((f.world(f.start()) - vec3(s)).norm() < 1e-12);
        assert!((f.world(f.goal()) - vec3(g)).norm() < 1e-9);
        assert_eq!(f.start()[1..], f.goal()[1..]);
        for i in 0..f.len() {
            assert_eq!(f.index(f.coord(i)), Some(i));
        }
    }
}

#[test]
fn start_goal_cross_section_covers_the_bounds() {
    let p = params(MainAxis::StartGoal, [0., 0., 0.], [10., 6., 4.], 1.0);
    let f = frame(p);
    // Every corner of the world box projects into the cross-section's index range.
    let [_, e1, e2] = f.axes();
    let centre = f.start();
    for m in 0..8u8 {
        let c = Vec3::new(
            if m & 1 == 0 { 0.0 } else { 10.0 },
            if m & 2 == 0 { 0.0 } else { 6.0 },
            if m & 4 == 0 { 0.0 } else { 4.0 },
        );
        let j = c.dot(&e1) + f64::from(centre[1]);
        let k = c.dot(&e2) + f64::from(centre[2]);
        assert!(
            j >= -1e-9 && j <= f64::from(f.dims()[1] - 1) + 1e-9,
            "row {j}"
        );
        assert!(
            k >= -1e-9 && k <= f64::from(f.dims()[2] - 1) + 1e-9,
            "col {k}"
        );
    }
}
