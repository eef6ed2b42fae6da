//! The arm law's predictions of a candidate path: the quick screen (the look-ahead from the
//! nearest solution only) and the full start-posture look-ahead ([`choose_start`]), both
//! the arm-law tracker itself at [`StartConfig::look_dt`].

use nalgebra::Vector3;
use spacearm_core::kinematics::{BasePose, JointVector};
use spacearm_core::reference::HostPath;
use spacearm_core::tracking::{InitialConfig, StartConfig, choose_start, solve_initial};

use super::ArmContext;
use crate::planner::Prepared;
use crate::tracking::home_pose;

impl ArmContext<'_> {
    /// The path's waypoints in the inertial frame and the nearest start solution.
    fn start_of(&self, world: &[[f64; 3]]) -> Option<(Vec<Vector3<f64>>, JointVector<f64>)> {
        let waypoints: Vec<Vector3<f64>> = world
            .iter()
            .map(|p| self.placement.to_inertial(&Vector3::from(*p)))
            .collect();
        let near = solve_initial(
            self.model,
            &BasePose::identity(),
            &home_pose(),
            waypoints.first()?,
            &InitialConfig::reference(),
        )
        .ok()?;
        Some((waypoints, near.q))
    }

    /// The quick screen: the arm law's look-ahead from the nearest solution only (no swivel
    /// search), predicted final drift (rad), `None` when it does not reach the goal clear.
    pub fn screen(&self, world: &[[f64; 3]]) -> Option<f64> {
        let (waypoints, q) = self.start_of(world)?;
        let mut look = self.config;
        look.dt = StartConfig::<f64>::reference().look_dt;
        look.gain = look.gain.min(1.0 / look.dt);
        let base = BasePose::identity();
        let law = (&self.law, &self.scene);
        spacearm_core::tracking::look_ahead(
            self.model, &look, law.0, law.1, &base, &q, &waypoints, self.hold,
        )
        .ok()
        .map(|(drift, _)| drift)
    }

    /// The look-ahead's predicted final drift (rad) of a path, `None` when no start posture
    /// follows it clear.
    pub fn look_ahead(&self, world: &[[f64; 3]]) -> Option<f64> {
        self.look_and_track(world, false).map(|(d, _)| d)
    }

    /// The look-ahead's predicted final drift (rad) and, when `track`, the final drift of
    /// the tracker itself at the tracking period from the start posture the look-ahead chose
    /// (what `track` will run; `None` when that run does not reach the goal clear).
    pub fn look_and_track(&self, world: &[[f64; 3]], track: bool) -> Option<(f64, Option<f64>)> {
        let (waypoints, q) = self.start_of(world)?;
        let base = BasePose::identity();
        let choice = choose_start(
            self.model,
            &self.config,
            &self.law,
            &self.scene,
            &base,
            &q,
            &waypoints,
            self.hold,
            &StartConfig::reference(),
        )
        .ok()?;
        if !choice.feasible {
            return None;
        }
        let tracked = track.then(|| {
            spacearm_core::tracking::look_ahead(
                self.model,
                &self.config,
                &self.law,
                &self.scene,
                &base,
                &choice.q,
                &waypoints,
                self.hold,
            )
            .ok()
            .map(|(drift, _)| drift)
        });
        Some((choice.predicted_drift, tracked.flatten()))
    }
}

impl ArmContext<'_> {
    pub(super) fn world_screen(&self, p: &Prepared, moves: &[u8]) -> Option<f64> {
        self.screen(&world_of(p, moves)?)
    }

    pub(super) fn world_look_ahead(&self, p: &Prepared, moves: &[u8]) -> Option<f64> {
        self.look_ahead(&world_of(p, moves)?)
    }

    pub(super) fn world_look_and_track(
        &self,
        p: &Prepared,
        moves: &[u8],
    ) -> Option<(f64, Option<f64>)> {
        self.look_and_track(&world_of(p, moves)?, true)
    }
}

/// The world points of a path given by its moves.
fn world_of(p: &Prepared, moves: &[u8]) -> Option<Vec<[f64; 3]>> {
    let path = HostPath::from_moves(&p.grid, moves)?;
    Some(
        path.points()
            .iter()
            .map(|&g| {
                let w = p.grid.world(g);
                [w.x, w.y, w.z]
            })
            .collect(),
    )
}
