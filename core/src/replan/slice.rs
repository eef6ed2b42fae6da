//! What a [`super::Session`] and its planner say to each other: the planner's side
//! ([`SlicePlanner`], one bounded [`Slice`] a call), the session's phase, the outcome of a
//! replan, what an update did, and why an update was refused.

use core::fmt;

use super::{Adopted, Request};
use crate::motion::{MotionError, TimedPlan};

/// What one slice of planning came to.
#[derive(Clone, Debug, PartialEq)]
pub enum Slice<const N: usize> {
    /// More slices to go.
    Running,
    /// Finished: the plan found, if any.
    Done(Option<TimedPlan<N>>),
}

/// A planner the loop runs a bounded slice at a time, over a grid `G` against the moving
/// obstacles `D`, with plans of up to `N` moves.
pub trait SlicePlanner<G, D, const N: usize> {
    /// Why a plan could not start.
    type Error;
    /// Starts a plan from scratch from `origin` at rest from bucket `start`.
    fn start_cold(&mut self, grid: &G, origin: u32, start: u32) -> Result<(), Self::Error>;
    /// Starts a warm replan from `origin` at bucket `start`, reusing what the planner has
    /// (an error if it has nothing: the loop then starts cold).
    fn start_warm(&mut self, grid: &G, origin: u32, start: u32) -> Result<(), Self::Error>;
    /// One bounded slice of the plan started last.
    fn slice(&mut self, grid: &G, dynamic: &D) -> Slice<N>;
}

/// Where the session is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// No plan yet: updates are predictions for the cold plan.
    Priming,
    /// The cold plan is running.
    Cold,
    /// A warm replan is running.
    Replanning,
    /// A plan is being executed, nothing is being planned.
    Executing,
    /// The arm is on its last move: nothing is left to replan.
    Finished,
    /// The cold plan could not start (updates are predictions again).
    Failed,
}

/// What the latest finished plan or replan did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The cold plan: found a plan, or none (the arm holds at the start).
    Cold(bool),
    /// A replan adopted as [`Closed::adopt`] says.
    Replan(Adopted),
    /// A replan not done when the next update came: abandoned, and the loop fell back as
    /// [`Closed::adopt`] says (kept the previous plan or held).
    Unfinished(Adopted),
}

/// What an update did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Update {
    /// Before the first plan: the prediction the cold plan starts from.
    Predicted,
    /// A cut: the replan of this request is running.
    Replanning(Request),
    /// The arm is on its last move: nothing changed.
    Finished,
}

/// Why the session refused a call. Small and `Copy`.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SessionError {
    /// The update's numbers (count, time, states) or the loop's.
    Motion(MotionError),
    /// An update while the cold plan runs, a start that is not the first, or a step with
    /// nothing running.
    NotRunning,
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SessionError::Motion(e) => write!(f, "{e}"),
            SessionError::NotRunning => f.write_str("the loop is not in a state for that"),
        }
    }
}

impl core::error::Error for SessionError {}
