//! What each accepted command does to the planner and the stored scene, and how a refusal
//! is undone.

use embedded_hal::digital::OutputPin;
use embedded_io::{Read, ReadReady, Write};

use super::{CommandError, Controller};
use crate::planner::StepPlanner;
use crate::protocol::{Command, ObstacleUpdate, PlanRequest, PlanState};

/// What the planner was doing before a command touched it (to put it back after a refusal).
#[derive(Clone, Copy)]
pub(super) struct Before {
    state: PlanState,
    request: Option<PlanRequest>,
}

impl<P, B, L> Controller<'_, P, B, L>
where
    P: StepPlanner,
    B: OutputPin,
    L: Read + ReadReady + Write,
{
    fn before(&self) -> Before {
        Before {
            state: self.planner.state(),
            request: self.planner.request(),
        }
    }

    // Not inlined (nor are the senders below): the planner's `load_scene` is the deepest
    // call of the image, made from here, so the locals of the reply encoders must not sit in
    // the frames above it.
    #[inline(never)]
    pub(super) fn handle(&mut self, cmd: Command) -> Result<(), CommandError> {
        match cmd {
            Command::SceneUpload => {
                let before = self.before();
                if self.planner.load_scene(&self.bufs.staging).is_err() {
                    self.recover_scene(before);
                    return Err(CommandError::PlannerRefused);
                }
                core::mem::swap(&mut self.bufs.scene, &mut self.bufs.staging);
                Ok(())
            }
            Command::ObstacleUpdate(update) => self.update_obstacle(update),
            Command::StartPlan(req) => {
                if !self.planner.has_scene() {
                    return Err(CommandError::NoScene);
                }
                self.planner
                    .start(&req)
                    .map_err(|_| CommandError::PlannerRefused)?;
                self.steps = 0;
                Ok(())
            }
            Command::MoverUpdate(update) => {
                if !self.planner.has_scene() {
                    return Err(CommandError::NoScene);
                }
                // A replanning planner starts a replan: its slices are counted afresh.
                self.planner
                    .update_movers(&update)
                    .map_err(|_| CommandError::PlannerRefused)?;
                if self.planner.state() == PlanState::Planning {
                    self.steps = 0;
                }
                Ok(())
            }
            Command::StatusRequest => Ok(()),
        }
    }

    /// Replaces (or appends) one obstacle of the stored scene and loads it; a running plan
    /// starts again with the same request on the changed world. A refused update leaves the
    /// stored scene as it was.
    #[inline(never)]
    fn update_obstacle(&mut self, update: ObstacleUpdate) -> Result<(), CommandError> {
        if !self.planner.has_scene() {
            return Err(CommandError::NoScene);
        }
        let before = self.before();
        let scene = &mut self.bufs.scene;
        let i = usize::from(update.index);
        let count = scene.obstacles.len();
        let old = match scene.obstacles.get_mut(i) {
            Some(slot) => Some(core::mem::replace(slot, update.obstacle)),
            None if i == count => {
                scene
                    .obstacles
                    .push(update.obstacle)
                    .map_err(|_| CommandError::BadObstacleIndex)?;
                None
            }
            None => return Err(CommandError::BadObstacleIndex),
        };
        if self.planner.load_scene(scene).is_err() {
            // Put the stored scene back as it was: it must keep describing what the planner
            // holds.
            match (old, scene.obstacles.get_mut(i)) {
                (Some(o), Some(slot)) => *slot = o,
                _ => {
                    scene.obstacles.pop();
                }
            }
            self.recover_scene(before);
            return Err(CommandError::PlannerRefused);
        }
        // The world changed under a running plan: plan again with the same request.
        if let (PlanState::Planning, Some(req)) = (before.state, before.request) {
            self.planner
                .start(&req)
                .map_err(|_| CommandError::PlannerRefused)?;
            self.steps = 0;
        }
        Ok(())
    }

    /// After the planner refused a scene: if the refusal cost it the scene it held (the one
    /// exception of [`StepPlanner`]'s contract: a scene that only its grid build can refuse),
    /// loads the stored scene again and restarts a running plan with the same request, so
    /// that the refused command changes nothing but time (the planner is deterministic: the
    /// restarted plan ends with the same result). A finished plan's result is gone with the
    /// grid: the planner is then `SceneLoaded`.
    #[inline(never)]
    fn recover_scene(&mut self, before: Before) {
        if self.planner.has_scene() || before.state == PlanState::Idle {
            return;
        }
        // It loaded before; if it no longer does, the planner stays without a scene and says
        // so (state Idle).
        if self.planner.load_scene(&self.bufs.scene).is_err() {
            return;
        }
        if let (PlanState::Planning, Some(req)) = (before.state, before.request) {
            if self.planner.start(&req).is_ok() {
                self.steps = 0;
            }
        }
    }
}
