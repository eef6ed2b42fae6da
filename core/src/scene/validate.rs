//! The checks of [`Scene::new_checked`]: numbers first (before any obstacle is built), then
//! the endpoints against the bounds and the inflated obstacles.

use super::{Scene, SceneError, SceneField};
use crate::geometry::{Aabb, MAX_COORDINATE, in_range3, is_finite3, vec3};
use crate::params::{MAX_WINDOW_OFFSETS, MIN_SPACING_TOLERANCES, SceneParams};

/// Every number finite and in range, the window within [`MAX_WINDOW_OFFSETS`].
pub(super) fn check_numbers(p: &SceneParams) -> Result<(), SceneError> {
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
    let ranged = [
        (
            in_range3(&p.bounds_min) && in_range3(&p.bounds_max),
            SceneField::Bounds,
        ),
        (in_range3(&p.spacing), SceneField::Spacing),
        (p.clearance.abs() <= MAX_COORDINATE, SceneField::Clearance),
        (in_range3(&p.start), SceneField::Start),
        (in_range3(&p.goal), SceneField::Goal),
    ];
    if let Some((_, field)) = ranged.iter().find(|(ok, _)| !ok) {
        return Err(OutOfRange(*field));
    }
    if p.bounds_min.iter().zip(&p.bounds_max).any(|(a, b)| a >= b) {
        return Err(InvertedBounds);
    }
    // Finite was checked above, so `<=` also catches nothing-but-zero and negatives.
    if p.spacing.iter().any(|h| *h <= 0.0) {
        return Err(BadSpacing);
    }
    let tol = Aabb::spanning(p.bounds_min, p.bounds_max).tolerance();
    if p.spacing.iter().any(|h| *h < MIN_SPACING_TOLERANCES * tol) {
        return Err(SpacingBelowResolution);
    }
    if p.window.contains(&0) {
        return Err(EmptyWindow);
    }
    // In u64: (2·65535 + 1)² does not fit u32, and a wrapped product could pass the check
    // (window [30875, 34776] wraps to 7 offsets).
    let offsets = (2 * u64::from(p.window[0]) + 1) * (2 * u64::from(p.window[1]) + 1);
    if offsets > MAX_WINDOW_OFFSETS as u64 {
        return Err(WindowTooLarge);
    }
    if p.clearance < 0.0 {
        return Err(NegativeClearance);
    }
    Ok(())
}

impl<const O: usize, const V: usize, const F: usize> Scene<O, V, F> {
    /// Start and goal inside the bounds, apart, and outside every inflated obstacle.
    pub(super) fn check_endpoints(&self) -> Result<(), SceneError> {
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
