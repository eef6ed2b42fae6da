//! The `[workspace]` table: where the scene sits in the arm's inertial frame.

use crate::exact::Exact;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use spacearm_core::tracking::{Placement, TrackError};

/// The optional `[workspace]` table: where the scene sits in the arm's inertial frame.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileWorkspace {
    pub(super) scale: f64,
    pub(super) origin: Exact<f64, 3>,
    #[serde(default)]
    pub(super) rotation: Option<Exact<Exact<f64, 3>, 3>>,
}

/// Scale and placement of a scene in the arm's workspace (`[workspace]`, issue 5): a scene
/// point `p` is at `origin + scale · rotation · p` in the inertial frame (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// Metres per scene unit.
    pub scale: f64,
    /// Inertial position of the scene origin (m).
    pub origin: [f64; 3],
    /// Rotation from scene axes to inertial axes, as rows (default: identity).
    pub rotation: [[f64; 3]; 3],
}

impl Workspace {
    /// The core's checked placement of this table: what `track` uses, and what the loader
    /// checks so that a bad table is refused by every command, at its line.
    pub fn placement(&self) -> Result<Placement<f64>, TrackError> {
        let rotation = Matrix3::from_fn(|i, j| self.rotation[i][j]);
        Placement::new_checked(self.scale, Vector3::from(self.origin), rotation)
    }

    /// The placement of the paper scene (`scenes/paper.toml`), also used by a scene without
    /// a `[workspace]` table: 0.05 m per unit; scene x → inertial y, scene y → inertial z,
    /// scene z → inertial x; scene origin at (2.05, −0.55, 0.55) m. The paper's planned paths
    /// then lie 2.1–2.3 m from the shoulder (reach 3.16 m) and the whole box within 2.83 m,
    /// with the elbow bent 85–93° (docs/tracking.md).
    pub const PAPER: Workspace = Workspace {
        scale: 0.05,
        origin: [2.05, -0.55, 0.55],
        rotation: [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    };
}
