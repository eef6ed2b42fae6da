//! Unit tests of the parent module (moved out of it to keep it short).

use super::*;

#[test]
fn a_frustum_has_twelve_edges_and_a_tetrahedron_six() {
    // The paper's first obstacle: a square frustum (its numbers are the core's, the code
    // under test is the plot's edge finder).
    let frustum =
        ConvexPolyhedron::from_vertices(&spacearm_core::reference::PAPER_OBSTACLES[0]).unwrap();
    let edges = hull_edges(&frustum);
    assert_eq!(edges.len(), 12);
    // No diagonal of a face: every edge is axis-aligned in x or y, or a slanted side.
    let tet =
        ConvexPolyhedron::from_vertices(&[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]])
            .unwrap();
    assert_eq!(hull_edges(&tet).len(), 6);
}

#[test]
fn an_interior_point_makes_no_edge() {
    let cube_and_centre: Vec<[f64; 3]> = (0..8)
        .map(|i| [f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2)])
        .chain(std::iter::once([0.5, 0.5, 0.5]))
        .collect();
    let cube = ConvexPolyhedron::from_vertices(&cube_and_centre).unwrap();
    assert_eq!(hull_edges(&cube).len(), 12);
}

#[test]
fn the_2d_hull_of_a_square_with_its_centre_is_the_square() {
    let h = hull_2d(vec![(0., 0.), (1., 0.), (0.5, 0.5), (1., 1.), (0., 1.)]);
    assert_eq!(h.len(), 4);
    assert!(!h.contains(&(0.5, 0.5)));
}
