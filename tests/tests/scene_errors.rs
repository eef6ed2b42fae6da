//! Scene and grid validation: every refusal of `Scene::new_checked` named in SPEC §2 and
//! issue 2 (NaN, inverted bounds, zero spacing, empty window, start or goal off the grid,
//! start or goal inside an obstacle, degenerate obstacles, too many obstacles, absurd grids)
//! gives its own `SceneError` variant, and a grid too large for the capacity gives
//! `GridError::TooManyPoints` with the point count computed here.

use spacearm_core::geometry::HullError;
use spacearm_core::grid::{GridError, Heuristic};
use spacearm_core::reference::{PAPER_OBSTACLES, PAPER_PARAMS, SmallGrid, paper_scene};
use spacearm_core::scene::{Scene, SceneError, SceneField, SceneParams};

type P3 = [f64; 3];

fn paper_obstacles() -> Vec<&'static [P3]> {
    PAPER_OBSTACLES.iter().map(|o| o.as_slice()).collect()
}

fn with(f: impl FnOnce(&mut SceneParams)) -> Result<Scene, SceneError> {
    let mut p = PAPER_PARAMS;
    f(&mut p);
    Scene::new_checked(p, &paper_obstacles())
}

fn with_obstacles(extra: &[&[P3]]) -> Result<Scene, SceneError> {
    let mut obs = paper_obstacles();
    obs.extend_from_slice(extra);
    Scene::new_checked(PAPER_PARAMS, &obs)
}

#[test]
fn the_paper_scene_is_accepted() {
    assert!(paper_scene().is_ok());
    assert!(with(|_| {}).is_ok());
}

#[test]
fn non_finite_numbers_name_their_field() {
    use SceneField::*;
    type Edit = fn(&mut SceneParams);
    let cases: [(Edit, SceneField); 6] = [
        (|p| p.bounds_min[1] = f64::NAN, Bounds),
        (|p| p.bounds_max[2] = f64::INFINITY, Bounds),
        (|p| p.spacing[0] = f64::NAN, Spacing),
        (|p| p.clearance = f64::NAN, Clearance),
        (|p| p.start[2] = f64::NEG_INFINITY, Start),
        (|p| p.goal[0] = f64::NAN, Goal),
    ];
    for (f, field) in cases {
        assert_eq!(with(f).err(), Some(SceneError::NonFinite(field)));
    }
    let nan_vertex: [P3; 4] = [[0., 0., 5.], [1., 0., 5.], [0., f64::NAN, 5.], [0., 0., 6.]];
    assert_eq!(
        with_obstacles(&[&nan_vertex]).err(),
        Some(SceneError::Obstacle(3, HullError::NonFinite))
    );
}

#[test]
fn inverted_or_flat_bounds_are_refused() {
    assert_eq!(
        with(|p| p.bounds_max[0] = 0.5).err(),
        Some(SceneError::InvertedBounds)
    );
    assert_eq!(
        with(|p| p.bounds_max[1] = p.bounds_min[1]).err(),
        Some(SceneError::InvertedBounds)
    );
}

#[test]
fn zero_or_negative_spacing_is_refused() {
    assert_eq!(
        with(|p| p.spacing[1] = 0.0).err(),
        Some(SceneError::BadSpacing)
    );
    assert_eq!(
        with(|p| p.spacing[2] = -1.0).err(),
        Some(SceneError::BadSpacing)
    );
}

#[test]
fn empty_or_oversized_window_is_refused() {
    assert_eq!(
        with(|p| p.window = [0, 3]).err(),
        Some(SceneError::EmptyWindow)
    );
    assert_eq!(
        with(|p| p.window = [3, 0]).err(),
        Some(SceneError::EmptyWindow)
    );
    // (2·8+1)² = 289 offsets: more than a byte per move numbers (255).
    assert_eq!(
        with(|p| p.window = [8, 8]).err(),
        Some(SceneError::WindowTooLarge)
    );
}

#[test]
fn negative_clearance_is_refused() {
    assert_eq!(
        with(|p| p.clearance = -0.1).err(),
        Some(SceneError::NegativeClearance)
    );
}

#[test]
fn start_or_goal_off_the_grid_is_refused() {
    // Between two rows.
    assert_eq!(
        with(|p| p.start[1] = 4.5).err(),
        Some(SceneError::StartOffGrid)
    );
    // On a grid point, but not on plane 0.
    assert_eq!(
        with(|p| p.start[0] = 2.0).err(),
        Some(SceneError::StartOffGrid)
    );
    assert_eq!(
        with(|p| p.goal[2] = 1.5).err(),
        Some(SceneError::GoalOffGrid)
    );
    assert_eq!(
        with(|p| p.goal[0] = 20.0).err(),
        Some(SceneError::GoalOffGrid)
    );
    assert_eq!(
        with(|p| p.start[1] = 25.0).err(),
        Some(SceneError::StartOutOfBounds)
    );
    assert_eq!(
        with(|p| p.goal[2] = 0.0).err(),
        Some(SceneError::GoalOutOfBounds)
    );
}

#[test]
fn start_or_goal_inside_an_inflated_obstacle_is_refused() {
    // A box around the start; a box whose inflation (0.3) just reaches the goal.
    let around_start: [P3; 8] = core::array::from_fn(|c| {
        [
            if c & 1 == 0 { 0.5 } else { 1.5 },
            if c & 2 == 0 { 3.5 } else { 4.5 },
            if c & 4 == 0 { 1.5 } else { 2.5 },
        ]
    });
    assert_eq!(
        with_obstacles(&[&around_start]).err(),
        Some(SceneError::StartInObstacle(3))
    );
    let near_goal: [P3; 8] = core::array::from_fn(|c| {
        [
            if c & 1 == 0 { 19.0 } else { 20.8 },
            if c & 2 == 0 { 13.0 } else { 15.0 },
            if c & 4 == 0 { 1.0 } else { 2.0 },
        ]
    });
    assert_eq!(
        with_obstacles(&[&near_goal]).err(),
        Some(SceneError::GoalInObstacle(3))
    );
    // Without clearance the goal (x = 21) is 0.2 outside that box.
    let mut p = PAPER_PARAMS;
    p.clearance = 0.0;
    let mut obs = paper_obstacles();
    obs.push(&near_goal);
    assert!(Scene::<16>::new_checked(p, &obs).is_ok());
}

#[test]
fn degenerate_obstacles_are_typed_errors() {
    let three: [P3; 3] = [[2., 2., 8.], [3., 2., 8.], [2., 3., 8.]];
    assert_eq!(
        with_obstacles(&[&three]).err(),
        Some(SceneError::Obstacle(3, HullError::TooFewVertices))
    );
    let flat: [P3; 5] = [
        [2., 2., 8.],
        [3., 2., 8.],
        [2., 3., 8.],
        [3., 3., 8.],
        [2.5, 2.5, 8.],
    ];
    assert_eq!(
        with_obstacles(&[&flat]).err(),
        Some(SceneError::Obstacle(3, HullError::Coplanar))
    );
    let dup: [P3; 5] = [
        [2., 2., 8.],
        [3., 2., 8.],
        [2., 3., 8.],
        [2., 2., 9.],
        [3., 2., 8.],
    ];
    assert_eq!(
        with_obstacles(&[&dup]).err(),
        Some(SceneError::Obstacle(3, HullError::DuplicateVertex(4)))
    );
    // The error names the offending obstacle, not just the first.
    let good: [P3; 4] = [[2., 2., 8.], [3., 2., 8.], [2., 3., 8.], [2., 2., 9.]];
    let obs: Vec<&[P3]> = vec![&good, &good, &three];
    assert_eq!(
        Scene::<16>::new_checked(PAPER_PARAMS, &obs).err(),
        Some(SceneError::Obstacle(2, HullError::TooFewVertices))
    );
}

#[test]
fn too_many_obstacles_are_refused() {
    // 17 small tetrahedra high above the floor, away from the start and the goal.
    let tets: Vec<[P3; 4]> = (0..17)
        .map(|i| {
            let x = 2.0 + f64::from(i);
            [
                [x, 18., 9.],
                [x + 0.5, 18., 9.],
                [x, 18.5, 9.],
                [x, 18., 9.5],
            ]
        })
        .collect();
    let slices: Vec<&[P3]> = tets.iter().map(|t| t.as_slice()).collect();
    assert!(Scene::<16>::new_checked(PAPER_PARAMS, &slices[..16]).is_ok());
    assert_eq!(
        Scene::<16>::new_checked(PAPER_PARAMS, &slices).err(),
        Some(SceneError::TooManyObstacles)
    );
    // A smaller capacity refuses earlier.
    assert_eq!(
        Scene::<2>::new_checked(PAPER_PARAMS, &paper_obstacles()).err(),
        Some(SceneError::TooManyObstacles)
    );
}

#[test]
fn start_equal_to_goal_is_refused() {
    let r = with(|p| {
        p.main_axis = spacearm_core::scene::MainAxis::StartGoal;
        p.goal = p.start;
    });
    assert_eq!(r.err(), Some(SceneError::StartIsGoal));
}

#[test]
fn a_grid_beyond_u32_points_is_refused_by_the_scene() {
    assert_eq!(
        with(|p| p.spacing = [1e-3, 1e-3, 1e-3]).err(),
        Some(SceneError::GridTooLarge)
    );
}

#[test]
fn a_grid_too_large_for_the_capacity_is_a_typed_error() {
    let scene = with(|p| p.spacing = [0.5, 0.5, 0.5]).expect("a valid scene");
    let mut grid = Box::new(SmallGrid::new());
    // 41 planes × 41 rows × 21 columns.
    assert_eq!(
        grid.build(&scene, Heuristic::Ratio),
        Err(GridError::TooManyPoints {
            needed: 41 * 41 * 21,
            capacity: spacearm_core::reference::SMALL_POINTS as u32,
        })
    );
    assert!(grid.frame().is_none() && !grid.is_reachable());
    // The same grid object still builds a scene that fits.
    let paper = paper_scene().unwrap();
    assert!(grid.build(&paper, Heuristic::Ratio).is_ok());
    assert!(grid.is_reachable());
}

/// Issue 16: numbers whose arithmetic overflows or loses the tolerances are refused as what
/// they are (before: "start equals the goal" when |S − G| overflowed to infinity, "coplanar"
/// when the hull's cross products did, "duplicates" for vertices below the hull's floor).
#[test]
fn huge_and_tiny_numbers_are_refused_for_what_they_are() {
    use SceneField::*;
    type Edit = fn(&mut SceneParams);
    let cases: [(Edit, SceneError); 7] = [
        (|p| p.bounds_min[0] = -1e13, SceneError::OutOfRange(Bounds)),
        (
            |p| p.bounds_max = [1e308; 3],
            SceneError::OutOfRange(Bounds),
        ),
        (|p| p.spacing[1] = 1e13, SceneError::OutOfRange(Spacing)),
        (|p| p.clearance = 1e300, SceneError::OutOfRange(Clearance)),
        (|p| p.start[0] = -1e300, SceneError::OutOfRange(Start)),
        (|p| p.goal[2] = 1e13, SceneError::OutOfRange(Goal)),
        // 1e-8 of (1 + 20) is the smallest spacing of the paper's box.
        (|p| p.spacing[2] = 2e-7, SceneError::SpacingBelowResolution),
    ];
    for (f, want) in cases {
        assert_eq!(with(f).err(), Some(want));
    }
    // A fine spacing well above the resolution is still a scene (its grid is another matter).
    assert!(with(|p| p.spacing[2] = 1e-3).is_ok());
    // The whole scene at the scale 1e308 (spacing 1e307): refused for its range, not as
    // "start equals the goal".
    let e = Scene::<1>::new_checked(
        SceneParams {
            bounds_min: [-1e308; 3],
            bounds_max: [1e308; 3],
            spacing: [1e307; 3],
            start: [-1e308, 0.0, 0.0],
            goal: [1e308, 0.0, 0.0],
            clearance: 0.0,
            ..PAPER_PARAMS
        },
        &[],
    );
    assert_eq!(e.err(), Some(SceneError::OutOfRange(Bounds)));
    // A box of 1e-300 with a spacing of 1e-301: below the resolution.
    let e = Scene::<1>::new_checked(
        SceneParams {
            bounds_min: [0.0; 3],
            bounds_max: [1e-300; 3],
            spacing: [1e-301; 3],
            start: [0.0; 3],
            goal: [1e-300, 0.0, 0.0],
            clearance: 0.0,
            ..PAPER_PARAMS
        },
        &[],
    );
    assert_eq!(e.err(), Some(SceneError::SpacingBelowResolution));
    // Obstacles: 1e300 vertices and a tetrahedron of side 1e-14.
    let far: [P3; 4] = [
        [1e300, 1e300, 1e300],
        [-1e300, 1e300, 1e300],
        [1e300, -1e300, 1e300],
        [1e300, 1e300, -1e300],
    ];
    let d = 1e-14;
    let tiny: [P3; 4] = [
        [5., 5., 5.],
        [5. + d, 5., 5.],
        [5., 5. + d, 5.],
        [5., 5., 5. + d],
    ];
    assert_eq!(
        with_obstacles(&[&far]).err(),
        Some(SceneError::Obstacle(3, HullError::OutOfRange))
    );
    assert_eq!(
        with_obstacles(&[&tiny]).err(),
        Some(SceneError::Obstacle(3, HullError::TooSmall))
    );
}

/// Issue 16: a main axis of one plane (start and goal on it) was reported as an unreachable
/// goal by the grid build.
#[test]
fn a_single_plane_is_refused_as_such() {
    let e = Scene::<1>::new_checked(
        SceneParams {
            bounds_min: [0.0; 3],
            bounds_max: [10.0; 3],
            spacing: [100.0, 1.0, 1.0],
            start: [0.0; 3],
            goal: [0.0, 5.0, 0.0],
            clearance: 0.0,
            ..PAPER_PARAMS
        },
        &[],
    );
    assert_eq!(e.err(), Some(SceneError::SinglePlane));
    assert_eq!(SceneError::SinglePlane.field(), SceneField::Spacing);
}

/// The messages spell the bounds as text (formatting floats would add kilobytes to the
/// flight image): the text must be the constants'.
#[test]
fn messages_name_the_bounds_the_checks_use() {
    use spacearm_core::geometry::{MAX_COORDINATE, MIN_EXTENT};
    use spacearm_core::params::MIN_SPACING_TOLERANCES;
    let has = |e: &dyn std::fmt::Display, text: String| {
        let msg = e.to_string();
        assert!(msg.contains(&text), "{msg:?} lacks {text:?}");
    };
    has(
        &SceneError::OutOfRange(SceneField::Goal),
        format!("±{MAX_COORDINATE:e}"),
    );
    has(&HullError::OutOfRange, format!("±{MAX_COORDINATE:e}"));
    has(&HullError::TooSmall, format!("less than {MIN_EXTENT:e}"));
    has(
        &SceneError::SpacingBelowResolution,
        format!("{MIN_SPACING_TOLERANCES} times"),
    );
}
