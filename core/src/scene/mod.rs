//! Scene layer: world bounds, grid parameters, start, goal and obstacles, validated once.
//!
//! A [`Scene`] can only be made by [`Scene::new_checked`], so everything downstream (frame,
//! grid, colonies) may rely on finite numbers, a non-empty box, positive spacing, a usable
//! window and closed convex obstacles. Capacity is in the type, as in heapless: `O` obstacles
//! of at most `V` vertices and `F` faces (an obstacle of `V` vertices never needs more than
//! [`faces_for`]`(V)`; a firmware that uploads 8-vertex obstacles keeps 12 faces each).

mod error;
mod validate;

pub use crate::params::{MAX_OBSTACLES, MainAxis, SceneParams};
pub use error::{SceneError, SceneField};

use crate::frame::Frame;
pub use crate::geometry::faces_for;
use crate::geometry::{Aabb, ConvexPolyhedron, HullError, MAX_FACES, MAX_VERTICES, Solid, Vec3};
use heapless::Vec;

/// One obstacle: its hull and the hull inflated by the scene's clearance.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle<const V: usize = MAX_VERTICES, const F: usize = MAX_FACES> {
    /// The convex hull of the given vertices.
    pub shape: ConvexPolyhedron<V, F>,
    /// `shape`'s solid with every face pushed out by the clearance: what planning avoids
    /// (faces and box only: planning needs no vertices).
    pub inflated: Solid<F>,
}

impl<const V: usize, const F: usize> Obstacle<V, F> {
    /// An obstacle with empty solids, filled in place by [`Scene::rebuild`].
    const EMPTY: Self = Obstacle {
        shape: ConvexPolyhedron::empty(),
        inflated: Solid::empty(),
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

/// A validated scene with capacity for `O` obstacles of at most `V` vertices and `F` faces.
///
/// Invariant: every scene is valid; [`Scene::new`] is the trivial one, and the only ways to
/// change a scene ([`Scene::new_checked`], [`Scene::rebuild`]) validate everything.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene<
    const O: usize = MAX_OBSTACLES,
    const V: usize = MAX_VERTICES,
    const F: usize = MAX_FACES,
> {
    params: SceneParams,
    bounds: Aabb,
    obstacles: Vec<Obstacle<V, F>, O>,
}

impl<const O: usize, const V: usize, const F: usize> Scene<O, V, F> {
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
        let result = self.fill(params, obstacles.len(), |i, shape| {
            shape.rebuild(obstacles.get(i).copied().unwrap_or(&[]))
        });
        self.reset_on_error(result)
    }

    /// [`Scene::rebuild`] with the obstacles' vertices made one at a time: `vertices(i)` is
    /// obstacle `i`'s list, for `i` in `0..count`. The same scene as [`Scene::rebuild`] of
    /// the same lists, but only one obstacle's vertices exist at a time (a firmware widening
    /// `f32` uploads keeps one list on its stack instead of all of them).
    pub fn rebuild_each(
        &mut self,
        params: SceneParams,
        count: usize,
        mut vertices: impl FnMut(usize) -> Vec<[f64; 3], V>,
    ) -> Result<(), SceneError> {
        let result = self.fill(params, count, |i, shape| shape.rebuild(&vertices(i)));
        self.reset_on_error(result)
    }

    /// On error, resets the scene to [`Scene::new`]; passes `result` on.
    fn reset_on_error(&mut self, result: Result<(), SceneError>) -> Result<(), SceneError> {
        if result.is_err() {
            self.params = TRIVIAL;
            self.bounds = Self::new().bounds;
            self.obstacles.clear();
        }
        result
    }

    /// Validates `params` and builds `count` obstacles, obstacle `i`'s hull by `hull(i, shape)`.
    fn fill(
        &mut self,
        params: SceneParams,
        count: usize,
        mut hull: impl FnMut(usize, &mut ConvexPolyhedron<V, F>) -> Result<(), HullError>,
    ) -> Result<(), SceneError> {
        validate::check_numbers(&params)?;
        self.obstacles.clear();
        for i in 0..count {
            let idx = u8::try_from(i).unwrap_or(u8::MAX);
            self.obstacles
                .push(Obstacle::EMPTY)
                .map_err(|_| SceneError::TooManyObstacles)?;
            let Some(o) = self.obstacles.last_mut() else {
                return Err(SceneError::TooManyObstacles);
            };
            hull(i, &mut o.shape).map_err(|e| SceneError::Obstacle(idx, e))?;
            o.inflated.clone_from(o.shape.solid());
            o.inflated.inflate(params.clearance);
        }
        self.params = params;
        self.bounds = Aabb::spanning(params.bounds_min, params.bounds_max);
        self.check_endpoints()?;
        Frame::new(&self.params)?;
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
    pub fn obstacles(&self) -> &[Obstacle<V, F>] {
        &self.obstacles
    }

    /// Absolute tolerance for "on a grid point" and "inside the bounds".
    pub fn tolerance(&self) -> f64 {
        self.bounds.tolerance()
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
}

impl<const O: usize, const V: usize, const F: usize> Default for Scene<O, V, F> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::vec3;
    use crate::reference::{PAPER_PARAMS, paper_scene};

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
