//! The core's capsule-to-hull distance (GJK, `geometry::capsule`) against an independent
//! reference (`spacearm_tests::clearance_ref`: brute force over vertex triangles, golden
//! section along the segment) on random hulls and segments: separated, touching,
//! intersecting, zero-length, in `f64` and `f32`.

use nalgebra::Vector3;
use spacearm_core::geometry::{Capsule, hull_distance};
use spacearm_tests::clearance_ref::SegmentHull;
use spacearm_tests::kinematics_ref::Rng;

type V = Vector3<f64>;

/// A random solid: `n` points on a squashed sphere of radius ~`size` around `c` (a frustum
/// now and then, like the scenes').
fn random_hull(rng: &mut Rng, c: V, size: f64) -> Vec<V> {
    if rng.next_u64().is_multiple_of(3) {
        let (b, t, h) = (
            size,
            size * rng.uniform(0.2, 0.8),
            size * rng.uniform(0.5, 2.0),
        );
        let mut v = Vec::new();
        for (s, z) in [(b, 0.0), (t, h)] {
            for (x, y) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
                v.push(c + V::new(x * s, y * s, z));
            }
        }
        return v;
    }
    let n = 4 + (rng.next_u64() % 13) as usize;
    let squash = V::new(
        rng.uniform(0.3, 1.0),
        rng.uniform(0.3, 1.0),
        rng.uniform(0.3, 1.0),
    );
    loop {
        let v: Vec<V> = (0..n)
            .map(|_| c + rng.unit().component_mul(&squash) * size * rng.uniform(0.6, 1.0))
            .collect();
        // Keep solids (no flat or duplicate sets): the reference needs faces.
        let raw: Vec<[f64; 3]> = v.iter().map(|p| [p.x, p.y, p.z]).collect();
        if spacearm_tests::Hull::new(&raw, 0.0).is_ok() {
            return v;
        }
    }
}

/// `a`–`b` moved along the normal so that it just touches the hull at its closest point.
fn touching(hull: &[V], a: V, b: V) -> (V, V) {
    let c = hull_distance(&[a, b], hull).unwrap();
    let shift = c.on_b - c.on_a;
    (a + shift, b + shift)
}

#[test]
fn gjk_matches_the_brute_force_reference_on_random_cases() {
    let mut rng = Rng::new(0xcab5);
    let (mut worst, mut cases, mut kinds) = (0.0f64, 0, [0usize; 4]);
    for case in 0..600 {
        let c = rng.unit() * rng.uniform(0.0, 3.0);
        let size = rng.uniform(0.05, 1.0);
        let hull = random_hull(&mut rng, c, size);
        let reference = SegmentHull::new(&hull);
        let kind = case % 4;
        let (a, b) = match kind {
            // Separated, any direction.
            0 => {
                let a = c + rng.unit() * size * rng.uniform(1.2, 4.0);
                (a, a + rng.unit() * rng.uniform(0.0, 2.0))
            }
            // Through the hull (both ends outside, the middle inside).
            1 => {
                let d = rng.unit() * size * 3.0;
                (c - d, c + d)
            }
            // Zero length, outside or inside.
            2 => {
                let p = c + rng.unit() * size * rng.uniform(0.0, 3.0);
                (p, p)
            }
            // Just touching: a separated segment shifted onto the surface.
            _ => {
                let a = c + rng.unit() * size * rng.uniform(1.5, 3.0);
                touching(&hull, a, a + rng.unit() * rng.uniform(0.1, 1.0))
            }
        };
        kinds[kind] += 1;
        let radius = rng.uniform(0.0, 0.1);
        let got = Capsule { a, b, radius }.distance_to_hull(&hull).unwrap();
        let want = reference.segment_distance(&a, &b);
        let scale = 1.0 + c.norm() + size;
        if want > 1e-9 * scale {
            let err = (got.axis_distance - want).abs();
            worst = worst.max(err / scale);
            assert!(
                err <= 1e-9 * scale,
                "case {case} kind {kind}: gjk {} ref {want}",
                got.axis_distance
            );
            // The witnesses: on the segment, on the hull, as far apart as the distance.
            assert!((got.on_axis - got.on_obstacle).norm() - got.axis_distance < 1e-9 * scale);
            assert!(reference.signed_distance(&got.on_obstacle) < 1e-9 * scale);
            let t = got.t;
            assert!((-1e-12..=1.0 + 1e-12).contains(&t));
            assert!((a + (b - a) * t - got.on_axis).norm() < 1e-9 * scale);
            assert!((got.clearance - (want - radius)).abs() < 1e-9 * scale);
        } else {
            // Touching or intersecting: the reference says 0 or inside, GJK says 0.
            assert!(
                got.axis_distance <= 1e-9 * scale,
                "case {case} kind {kind}: {got:?} ref {want}"
            );
            assert!((got.clearance + radius).abs() <= 1e-9 * scale);
        }
        cases += 1;
    }
    println!(
        "{cases} cases (separated/through/zero-length/touching: {kinds:?}), worst relative error {worst:.2e}"
    );
    assert!(kinds.iter().all(|&k| k >= 100));
}

#[test]
fn gjk_in_f32_agrees_with_the_reference_to_single_precision() {
    let mut rng = Rng::new(0xf32);
    let mut worst = 0.0f64;
    for case in 0..300 {
        let c = V::new(2.2, 0.0, 0.8) + rng.unit() * rng.uniform(0.0, 0.5);
        let size = rng.uniform(0.05, 0.2);
        let hull = random_hull(&mut rng, c, size);
        let reference = SegmentHull::new(&hull);
        let a = c + rng.unit() * size * rng.uniform(1.1, 3.0);
        let b = a + rng.unit() * rng.uniform(0.0, 1.5);
        let h32: Vec<Vector3<f32>> = hull.iter().map(|v| v.cast()).collect();
        let cap = Capsule {
            a: a.cast::<f32>(),
            b: b.cast::<f32>(),
            radius: 0.03f32,
        };
        let got = f64::from(cap.distance_to_hull(&h32).unwrap().axis_distance);
        // The segment may cross the hull: then both say so (the reference by a depth).
        let want = reference.segment_distance(&a, &b).max(0.0);
        let err = (got - want).abs();
        worst = worst.max(err);
        // Coordinates of ~2.5 m in f32 are good to ~2.4e-7 m.
        assert!(err <= 2e-6, "case {case}: f32 {got} ref {want}");
    }
    println!("f32: worst absolute error {worst:.2e} m over 300 cases");
}

#[test]
fn bad_sets_are_refused_not_panicked_on() {
    let hull = [V::zeros(), V::x(), V::y(), V::z()];
    assert!(hull_distance::<f64>(&[], &hull).is_none());
    assert!(hull_distance(&[V::new(f64::NAN, 0.0, 0.0)], &hull).is_none());
    assert!(hull_distance(&[V::new(f64::INFINITY, 0.0, 0.0)], &hull).is_none());
    let neg = Capsule {
        a: V::zeros(),
        b: V::x(),
        radius: -1.0,
    };
    assert!(neg.distance_to_hull(&hull).is_none());
    // Degenerate but finite sets are fine: a flat "hull" and a repeated point.
    let flat = [V::zeros(), V::x(), V::y(), V::x() + V::y()];
    let d = hull_distance(&[V::new(0.5, 0.5, 2.0)], &flat).unwrap();
    assert!((d.distance - 2.0).abs() < 1e-12);
    let d = hull_distance(&[V::new(0.5, 0.5, 2.0); 3], &[V::zeros(); 5]).unwrap();
    assert!((d.distance - 4.5f64.sqrt()).abs() < 1e-12);
}
