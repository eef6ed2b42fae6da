//! Scene layer: world bounds, grid parameters, start, goal and obstacles, validated once.
//!
//! A [`Scene`] can only be made by [`Scene::new_checked`], so everything downstream (frame,
//! grid, colonies) may rely on finite numbers, a non-empty box, positive spacing, a usable
//! window and closed convex obstacles. Capacity is in the type (`O` obstacles), as in heapless.

use crate::geometry::{Aabb, ConvexPolyhedron, HullError, Vec3, is_finite3, vec3};
use core::fmt;
use heapless::Vec;

/// Default obstacle capacity of a [`Scene`].
pub const MAX_OBSTACLES: usize = 16;

/// Which axis the grid's planes are stacked along (SPEC §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MainAxis {
    /// Planes `x = const`: the paper's experiment.
    X,
    /// Planes perpendicular to S→G: the paper's eq. (2).
    StartGoal,
}

/// The numbers of a scene, as read from a scene file (SPEC §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneParams {
    /// Plane orientation.
    pub main_axis: MainAxis,
    /// World box, lowest corner.
    pub bounds_min: [f64; 3],
    /// World box, highest corner.
    pub bounds_max: [f64; 3],
    /// Plane spacing along the main axis, then the two cross-section spacings.
    pub spacing: [f64; 3],
    /// Largest step per plane in the two cross-section axes.
    pub window: [u16; 2],
    /// Distance every obstacle face is pushed out by.
    pub clearance: f64,
    /// Start point S.
    pub start: [f64; 3],
    /// Goal point G.
    pub goal: [f64; 3],
}

/// Which scene field an error is about; lets a file loader point at the right line.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneField {
    /// `grid.bounds`.
    Bounds,
    /// `grid.spacing`.
    Spacing,
    /// `grid.window`.
    Window,
    /// `grid.clearance`.
    Clearance,
    /// `grid.start`.
    Start,
    /// `grid.goal`.
    Goal,
    /// `obstacle[i]`.
    Obstacle(u8),
}

impl fmt::Display for SceneField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneField::Bounds => write!(f, "grid.bounds"),
            SceneField::Spacing => write!(f, "grid.spacing"),
            SceneField::Window => write!(f, "grid.window"),
            SceneField::Clearance => write!(f, "grid.clearance"),
            SceneField::Start => write!(f, "grid.start"),
            SceneField::Goal => write!(f, "grid.goal"),
            SceneField::Obstacle(i) => write!(f, "obstacle[{i}]"),
        }
    }
}

/// Why a scene was refused.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneError {
    /// A number is NaN or infinite.
    NonFinite(SceneField),
    /// `bounds.min` is not strictly below `bounds.max` on some axis.
    InvertedBounds,
    /// A spacing is not strictly positive.
    BadSpacing,
    /// A window component is zero: every component must allow at least one step.
    EmptyWindow,
    /// The window has more offsets than a move mask holds ([`crate::grid::MAX_OFFSETS`]).
    WindowTooLarge,
    /// Clearance is negative.
    NegativeClearance,
    /// Start lies outside the world bounds.
    StartOutOfBounds,
    /// Goal lies outside the world bounds.
    GoalOutOfBounds,
    /// Start and goal coincide.
    StartIsGoal,
    /// Start is not on plane 0 / a grid point (frame `"x"`).
    StartOffGrid,
    /// Goal is not on the last plane / a grid point (frame `"x"`).
    GoalOffGrid,
    /// Start lies inside (or on) the given inflated obstacle.
    StartInObstacle(u8),
    /// Goal lies inside (or on) the given inflated obstacle.
    GoalInObstacle(u8),
    /// More obstacles than the scene's capacity.
    TooManyObstacles,
    /// The given obstacle's vertex list is degenerate.
    Obstacle(u8, HullError),
    /// The grid would have more than 2³² points: no capacity could hold it.
    GridTooLarge,
}

impl SceneError {
    /// The field the error is about, for pointing at a line of a scene file.
    pub fn field(&self) -> SceneField {
        use SceneError::*;
        match *self {
            NonFinite(f) => f,
            InvertedBounds => SceneField::Bounds,
            BadSpacing => SceneField::Spacing,
            EmptyWindow | WindowTooLarge => SceneField::Window,
            NegativeClearance => SceneField::Clearance,
            StartOutOfBounds | StartIsGoal | StartOffGrid | StartInObstacle(_) => SceneField::Start,
            GoalOutOfBounds | GoalOffGrid | GoalInObstacle(_) => SceneField::Goal,
            TooManyObstacles => SceneField::Obstacle(MAX_OBSTACLES as u8),
            GridTooLarge => SceneField::Spacing,
            Obstacle(i, _) => SceneField::Obstacle(i),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use SceneError::*;
        match self {
            NonFinite(field) => write!(f, "{field}: a number is NaN or infinite"),
            InvertedBounds => write!(f, "grid.bounds: min must be below max on every axis"),
            BadSpacing => write!(f, "grid.spacing: every spacing must be positive"),
            EmptyWindow => write!(f, "grid.window: the window is empty (a component is 0)"),
            WindowTooLarge => write!(
                f,
                "grid.window: (2a+1)*(2b+1) must be at most 56 offsets (the move-mask width)"
            ),
            NegativeClearance => write!(f, "grid.clearance: must not be negative"),
            StartOutOfBounds => write!(f, "grid.start: outside the world bounds"),
            GoalOutOfBounds => write!(f, "grid.goal: outside the world bounds"),
            StartIsGoal => write!(f, "grid.start: equals the goal"),
            StartOffGrid => write!(f, "grid.start: not a grid point of plane 0"),
            GoalOffGrid => write!(f, "grid.goal: not a grid point of the last plane"),
            StartInObstacle(i) => write!(f, "grid.start: inside inflated obstacle[{i}]"),
            GoalInObstacle(i) => write!(f, "grid.goal: inside inflated obstacle[{i}]"),
            TooManyObstacles => write!(f, "obstacle: more than the scene capacity"),
            Obstacle(i, e) => write!(f, "obstacle[{i}]: {e}"),
            GridTooLarge => write!(f, "grid.spacing: the grid would exceed 2^32 points"),
        }
    }
}

impl core::error::Error for SceneError {}

/// One obstacle: its hull and the hull inflated by the scene's clearance.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// The convex hull of the given vertices.
    pub shape: ConvexPolyhedron,
    /// `shape` with every face pushed out by the clearance: what planning avoids.
    pub inflated: ConvexPolyhedron,
}

impl Obstacle {
    /// An obstacle with empty solids, filled in place by [`Scene::rebuild`].
    const EMPTY: Obstacle = Obstacle {
        shape: ConvexPolyhedron::empty(),
        inflated: ConvexPolyhedron::empty(),
    };
}

/// The parameters of [`Scene::new`].
const TRIVIAL: SceneParams = SceneParams {
    main_axis: MainAxis::X,
    bounds_min: [0.0; 3],
    bounds_max: [1.0; 3],
    spacing: [1.0; 3],
    window: [1, 1],
    clearance: 0.0,
    start: [0.0; 3],
    goal: [1.0, 0.0, 0.0],
};

/// A validated scene with capacity for `O` obstacles.
///
/// Invariant: every scene is valid; [`Scene::new`] is the trivial one, and the only ways to
/// change a scene ([`Scene::new_checked`], [`Scene::rebuild`]) validate everything.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene<const O: usize = MAX_OBSTACLES> {
    params: SceneParams,
    bounds: Aabb,
    obstacles: Vec<Obstacle, O>,
}

impl<const O: usize> Scene<O> {
    /// The trivial valid scene (unit box, no obstacles, S = origin, G = (1, 0, 0));
    /// `const` so that a scene can live in a `static` and be [`Scene::rebuild`]t in place.
    pub const fn new() -> Self {
        Scene {
            params: TRIVIAL,
            bounds: Aabb {
                min: Vec3::new(0.0, 0.0, 0.0),
                max: Vec3::new(1.0, 1.0, 1.0),
            },
            obstacles: Vec::new(),
        }
    }

    /// Validates `params` and builds every obstacle from its vertex list.
    ///
    /// Frame-specific checks (start and goal on grid points for `"x"`) happen here too, so a
    /// scene that passes can always be turned into a grid frame.
    pub fn new_checked(params: SceneParams, obstacles: &[&[[f64; 3]]]) -> Result<Self, SceneError> {
        let mut scene = Self::new();
        scene.rebuild(params, obstacles)?;
        Ok(scene)
    }

    /// [`Scene::new_checked`] in place: a scene of a few kilobytes never passes through the
    /// stack. On error the scene is reset to [`Scene::new`], so it is always valid.
    pub fn rebuild(
        &mut self,
        params: SceneParams,
        obstacles: &[&[[f64; 3]]],
    ) -> Result<(), SceneError> {
        let result = self.fill(params, obstacles);
        if result.is_err() {
            self.params = TRIVIAL;
            self.bounds = Scene::<O>::new().bounds;
            self.obstacles.clear();
        }
        result
    }

    fn fill(&mut self, params: SceneParams, obstacles: &[&[[f64; 3]]]) -> Result<(), SceneError> {
        check_numbers(&params)?;
        self.obstacles.clear();
        for (i, verts) in obstacles.iter().enumerate() {
            let idx = u8::try_from(i).unwrap_or(u8::MAX);
            self.obstacles
                .push(Obstacle::EMPTY)
                .map_err(|_| SceneError::TooManyObstacles)?;
            let Some(o) = self.obstacles.last_mut() else {
                return Err(SceneError::TooManyObstacles);
            };
            o.shape
                .rebuild(verts)
                .map_err(|e| SceneError::Obstacle(idx, e))?;
            o.inflated.clone_from(&o.shape);
            o.inflated.inflate(params.clearance);
        }
        self.params = params;
        self.bounds = Aabb {
            min: vec3(params.bounds_min),
            max: vec3(params.bounds_max),
        };
        self.check_endpoints()?;
        crate::frame::Frame::new(self)?;
        Ok(())
    }

    /// The validated numbers.
    pub fn params(&self) -> &SceneParams {
        &self.params
    }

    /// The world box.
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// The obstacles, in file order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Absolute tolerance for "on a grid point" and "inside the bounds".
    pub fn tolerance(&self) -> f64 {
        1e-9 * (1.0 + self.bounds.extent())
    }

    /// A point is free when it is inside the bounds and outside every inflated obstacle.
    pub fn is_free(&self, p: &Vec3) -> bool {
        self.bounds.contains(p, self.tolerance())
            && !self.obstacles.iter().any(|o| o.inflated.contains(p))
    }

    /// A move is valid when the closed segment misses every inflated obstacle.
    pub fn segment_is_clear(&self, a: &Vec3, b: &Vec3) -> bool {
        !self
            .obstacles
            .iter()
            .any(|o| o.inflated.intersects_segment(a, b))
    }

    fn check_endpoints(&self) -> Result<(), SceneError> {
        let tol = self.tolerance();
        let (s, g) = (vec3(self.params.start), vec3(self.params.goal));
        if !self.bounds.contains(&s, tol) {
            return Err(SceneError::StartOutOfBounds);
        }
        if !self.bounds.contains(&g, tol) {
            return Err(SceneError::GoalOutOfBounds);
        }
        if (s - g).norm() <= tol {
            return Err(SceneError::StartIsGoal);
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            let idx = u8::try_from(i).unwrap_or(u8::MAX);
            if o.inflated.contains(&s) {
                return Err(SceneError::StartInObstacle(idx));
            }
            if o.inflated.contains(&g) {
                return Err(SceneError::GoalInObstacle(idx));
            }
        }
        Ok(())
    }
}

impl<const O: usize> Default for Scene<O> {
    fn default() -> Self {
        Self::new()
    }
}

fn check_numbers(p: &SceneParams) -> Result<(), SceneError> {
    use SceneError::*;
    if !is_finite3(&p.bounds_min) || !is_finite3(&p.bounds_max) {
        return Err(NonFinite(SceneField::Bounds));
    }
    if !is_finite3(&p.spacing) {
        return Err(NonFinite(SceneField::Spacing));
    }
    if !p.clearance.is_finite() {
        return Err(NonFinite(SceneField::Clearance));
    }
    if !is_finite3(&p.start) {
        return Err(NonFinite(SceneField::Start));
    }
    if !is_finite3(&p.goal) {
        return Err(NonFinite(SceneField::Goal));
    }
    if p.bounds_min.iter().zip(&p.bounds_max).any(|(a, b)| a >= b) {
        return Err(InvertedBounds);
    }
    // Finite was checked above, so `<=` also catches nothing-but-zero and negatives.
    if p.spacing.iter().any(|h| *h <= 0.0) {
        return Err(BadSpacing);
    }
    if p.window.contains(&0) {
        return Err(EmptyWindow);
    }
    // In u64: (2·65535 + 1)² does not fit u32, and a wrapped product could pass the check
    // (window [30875, 34776] wraps to 7 offsets).
    let offsets = (2 * u64::from(p.window[0]) + 1) * (2 * u64::from(p.window[1]) + 1);
    if offsets > crate::grid::MAX_OFFSETS as u64 {
        return Err(WindowTooLarge);
    }
    if p.clearance < 0.0 {
        return Err(NegativeClearance);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{PAPER_PARAMS, paper_scene};

    #[test]
    fn every_error_points_at_its_field() {
        use SceneError::*;
        let cases = [
            (NonFinite(SceneField::Goal), SceneField::Goal),
            (InvertedBounds, SceneField::Bounds),
            (BadSpacing, SceneField::Spacing),
            (EmptyWindow, SceneField::Window),
            (WindowTooLarge, SceneField::Window),
            (NegativeClearance, SceneField::Clearance),
            (StartOutOfBounds, SceneField::Start),
            (StartOffGrid, SceneField::Start),
            (StartInObstacle(2), SceneField::Start),
            (StartIsGoal, SceneField::Start),
            (GoalOffGrid, SceneField::Goal),
            (GoalInObstacle(1), SceneField::Goal),
            (Obstacle(4, HullError::Coplanar), SceneField::Obstacle(4)),
        ];
        for (e, f) in cases {
            assert_eq!(e.field(), f, "{e:?}");
        }
    }

    #[test]
    fn free_points_and_clear_segments_follow_the_inflated_obstacles() {
        let s = paper_scene().unwrap();
        assert_eq!(s.obstacles().len(), 3);
        assert_eq!(s.params(), &PAPER_PARAMS);
        // Centre of the first frustum's base, and 0.2 outside its inflated top (z = 4.3).
        assert!(!s.is_free(&vec3([6.0, 6.0, 1.5])));
        assert!(!s.is_free(&vec3([6.0, 6.0, 4.3])));
        assert!(s.is_free(&vec3([6.0, 6.0, 4.5])));
        // Outside the bounds is never free.
        assert!(!s.is_free(&vec3([0.0, 4.0, 2.0])));
        assert!(s.is_free(&vec3([1.0, 4.0, 2.0])));
        // Over the top: clear at z = 4.5, blocked at z = 4.2.
        assert!(s.segment_is_clear(&vec3([3.0, 6.0, 4.5]), &vec3([9.0, 6.0, 4.5])));
        assert!(!s.segment_is_clear(&vec3([3.0, 6.0, 4.2]), &vec3([9.0, 6.0, 4.2])));
    }
}
