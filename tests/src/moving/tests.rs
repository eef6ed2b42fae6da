//! The check's distance against closed forms, the movers' displacement, the scenarios'
//! determinism and clear ends.

use super::*;
use crate::{Hull, Verdict, dist};

#[test]
fn distance_to_a_unit_cube_matches_the_closed_form() {
    let c = cuboid([0.0; 3], [1.0; 3]);
    let h = Hull::new(&c, 0.0).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert!(close(distance(&h, &c, [0.5, 0.5, 0.5]), 0.0));
    assert!(close(distance(&h, &c, [2.0, 0.5, 0.5]), 1.0));
    assert!(close(distance(&h, &c, [2.0, 2.0, 0.5]), 2f64.sqrt()));
    assert!(close(distance(&h, &c, [2.0, 2.0, 2.0]), 3f64.sqrt()));
    assert!(close(distance(&h, &c, [-0.5, 0.5, 1.5]), 0.5f64.sqrt()));
}

#[test]
fn displacement_integrates_the_velocity_changes() {
    let m = Mover {
        vertices: cuboid([0.0; 3], [1.0; 3]),
        velocity: [1.0, 0.0, 0.0],
        changes: vec![(2.0, [0.0, -1.0, 0.0]), (3.0, [0.0, 0.0, 0.5])],
    };
    assert_eq!(m.displacement(1.0), [1.0, 0.0, 0.0]);
    assert_eq!(m.displacement(2.5), [2.0, -0.5, 0.0]);
    assert_eq!(m.displacement(5.0), [2.0, -1.0, 1.0]);
}

#[test]
fn scenarios_are_deterministic_and_keep_the_ends_clear() {
    for seed in 0..200 {
        let (a, b) = (scenario(seed), scenario(seed));
        assert_eq!(a.toml(4), b.toml(4));
        assert!((2..=4).contains(&a.movers.len()));
        for m in &a.movers {
            let h = Hull::new(&m.vertices, a.clearance).unwrap();
            assert_eq!(h.point(a.start, 1e-9), Verdict::Clear);
            assert!(
                m.changes
                    .iter()
                    .all(|(_, w)| { dist(*w, m.velocity) <= a.surprise + 1e-12 })
            );
        }
    }
}
