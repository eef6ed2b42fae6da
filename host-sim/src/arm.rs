//! The whole-arm side of tracking on the host: the scene's obstacles placed in the arm's
//! workspace, as the vertex sets the core's clearance checks take.

use nalgebra::Vector3;
use spacearm_core::tracking::{Obstacle, Placement};

use crate::scene_file::SceneFile;

/// Every obstacle of `scene` (its own vertices, not inflated) in the inertial frame.
pub fn place_obstacles(scene: &SceneFile, placement: &Placement<f64>) -> Vec<Obstacle<f64>> {
    scene
        .scene
        .obstacles()
        .iter()
        .filter_map(|o| {
            let v: Vec<Vector3<f64>> = o
                .shape
                .vertices()
                .iter()
                .map(|p| placement.to_inertial(p))
                .collect();
            Obstacle::new_checked(&v)
        })
        .collect()
}
