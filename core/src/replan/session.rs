//! The closed loop as a whole, step-wise: the one sequence of updates, cuts, warm restarts,
//! slices and adoptions that `host-sim simulate` and the firmware's replanning planner both
//! drive, so that for the same updates they execute the same motion to the bit.
//!
//! A [`Session`] holds the [`Closed`] loop, where the planning is, and the digest of what
//! the loop has committed. The caller owns the grid, the moving obstacles and the planner
//! (a [`SlicePlanner`]: a colony a bounded slice at a time, or anything that plans in one)
//! and lends them to each call:
//!
//! - [`Session::update`] before the first plan: the prediction, with its surprise guard up to
//!   the next update; [`Session::start`] then starts the cold plan and [`Session::step`] runs
//!   it a slice per call;
//! - [`Session::update`] after it: the cut (the unit in progress and what departs before the
//!   replan is ready is committed and enters the digest), the warm restart from the cut's
//!   end (a cold start there if the planner cannot restart), then a slice per
//!   [`Session::step`]; the last slice's result is adopted ([`Closed::adopt`]: the new plan,
//!   the previous one, or a hold);
//! - an update that comes before the replan of the previous one is done abandons it: the loop
//!   falls back as if it had found nothing ([`Outcome::Unfinished`], counted in
//!   [`Session::unfinished`]); then the new update is taken as usual.
//!
//! A refused update ([`SessionError`]) changes nothing.

use super::slice::{Outcome, Phase, SessionError, Slice, SlicePlanner, Update};
use super::{Closed, LogHash, LoopConfig, LoopStats};
use crate::grid::Grid;
use crate::motion::{Dynamic, MotionError, MoverState, Movers, TimedPlan, Timing, Waypoint};

/// The closed loop over plans of up to `N` moves, step-wise.
#[derive(Clone, Debug)]
pub struct Session<const N: usize> {
    config: LoopConfig,
    closed: Option<Closed<N>>,
    phase: Phase,
    /// The cold plan's origin.
    origin: u32,
    /// The planner could start neither warm nor cold: the next step ends with nothing.
    starved: bool,
    last_update: Option<f64>,
    log: LogHash,
    outcome: Option<Outcome>,
    unfinished: u32,
}

impl<const N: usize> Session<N> {
    /// A session with nothing predicted or planned.
    pub fn new(config: LoopConfig) -> Self {
        Session {
            config,
            closed: None,
            phase: Phase::Priming,
            origin: 0,
            starved: false,
            last_update: None,
            log: LogHash::new(),
            outcome: None,
            unfinished: 0,
        }
    }

    /// The loop's numbers.
    pub fn config(&self) -> &LoopConfig {
        &self.config
    }

    /// Where the session is.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Whether a plan or replan is running (steps are due).
    pub fn is_planning(&self) -> bool {
        matches!(self.phase, Phase::Cold | Phase::Replanning)
    }

    /// The closed loop (`None` before the cold plan has finished).
    pub fn closed(&self) -> Option<&Closed<N>> {
        self.closed.as_ref()
    }

    /// The closed loop's counts.
    pub fn stats(&self) -> LoopStats {
        self.closed.as_ref().map(Closed::stats).unwrap_or_default()
    }

    /// What the latest finished plan or replan did (`None` before the cold plan).
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// Replans abandoned because the next update came first.
    pub fn unfinished(&self) -> u32 {
        self.unfinished
    }

    /// Time of the latest accepted update.
    pub fn last_update(&self) -> Option<f64> {
        self.last_update
    }

    /// The digest ([`LogHash`]) of the executed motion so far (what the cuts committed, start
    /// first) and the rest of the current plan; each waypoint of the current plan is given to
    /// `each`.
    pub fn executed<const P: usize, const L: usize, const W: usize>(
        &self,
        grid: &Grid<P, L, W>,
        timing: &Timing,
        mut each: impl FnMut(&Waypoint),
    ) -> u64 {
        let mut hash = self.log.clone();
        if let Some(c) = &self.closed {
            for w in c.waypoints(grid, timing) {
                add(&mut hash, grid, &w);
                each(&w);
            }
        }
        hash.finish()
    }

    /// The update at time `t` with the moving obstacles' `states` (in `movers`' order).
    pub fn update<
        const P: usize,
        const L: usize,
        const W: usize,
        const M: usize,
        const F: usize,
        S,
    >(
        &mut self,
        grid: &Grid<P, L, W>,
        movers: &mut Movers<M, F>,
        planner: &mut S,
        t: f64,
        states: &[MoverState],
    ) -> Result<Update, SessionError>
    where
        S: SlicePlanner<Grid<P, L, W>, Movers<M, F>, N> + ?Sized,
    {
        self.check(movers, t, states)?;
        let done = if self.closed.is_none() {
            let before = movers.timing().bucket_at_or_after(t + self.config.period);
            self.predict(movers, t, states, before)?;
            Update::Predicted
        } else if self.phase == Phase::Finished {
            Update::Finished
        } else {
            self.replan_at(grid, movers, planner, t, states)?
        };
        self.last_update = Some(t);
        Ok(done)
    }

    /// The update's checks, before anything changes.
    fn check<const M: usize, const F: usize>(
        &self,
        movers: &Movers<M, F>,
        t: f64,
        states: &[MoverState],
    ) -> Result<(), SessionError> {
        if self.phase == Phase::Cold {
            return Err(SessionError::NotRunning);
        }
        if states.len() != movers.len() {
            return Err(SessionError::Motion(MotionError::StateCount));
        }
        if self.last_update.is_some_and(|last| t <= last) {
            return Err(SessionError::Motion(MotionError::BadTime));
        }
        movers.check_update(t, states).map_err(SessionError::Motion)
    }

    /// The prediction from time `t`, guarded against surprises before bucket `before`.
    fn predict<const M: usize, const F: usize>(
        &self,
        movers: &mut Movers<M, F>,
        t: f64,
        states: &[MoverState],
        before: u32,
    ) -> Result<(), SessionError> {
        let c = &self.config;
        movers.predict(t, states).map_err(SessionError::Motion)?;
        movers
            .guard(c.surprise, before, c.period)
            .map_err(SessionError::Motion)
    }

    /// A cut at an update after the first plan: commits, logs, restarts warm.
    fn replan_at<
        const P: usize,
        const L: usize,
        const W: usize,
        const M: usize,
        const F: usize,
        S,
    >(
        &mut self,
        grid: &Grid<P, L, W>,
        movers: &mut Movers<M, F>,
        planner: &mut S,
        t: f64,
        states: &[MoverState],
    ) -> Result<Update, SessionError>
    where
        S: SlicePlanner<Grid<P, L, W>, Movers<M, F>, N> + ?Sized,
    {
        let timing = *movers.timing();
        let Some(closed) = self.closed.as_mut() else {
            return Err(SessionError::NotRunning);
        };
        if self.phase == Phase::Replanning {
            self.unfinished += 1;
            self.outcome = Some(Outcome::Unfinished(closed.adopt(grid, movers, None)));
            self.phase = Phase::Executing;
        }
        if closed.is_final(grid, &timing, t) {
            self.phase = Phase::Finished;
            return Ok(Update::Finished);
        }
        let before = closed.guard_before(&timing, t);
        self.predict(movers, t, states, before)?;
        let Some(closed) = self.closed.as_mut() else {
            return Err(SessionError::NotRunning);
        };
        let Some(req) = closed.cut(grid, movers, t) else {
            self.phase = Phase::Finished;
            return Ok(Update::Finished);
        };
        for w in closed.committed(grid, &timing) {
            add(&mut self.log, grid, &w);
        }
        self.phase = Phase::Replanning;
        self.starved = planner.start_warm(grid, req.origin, req.start).is_err()
            && planner.start_cold(grid, req.origin, req.start).is_err();
        Ok(Update::Replanning(req))
    }

    /// Starts the cold plan from `origin` at `t = 0` against `movers`' prediction (after the
    /// updates that predict for it). A planner that cannot start leaves the session
    /// [`Phase::Failed`]; the outer result is the session's refusal, the inner the planner's.
    pub fn start<
        const P: usize,
        const L: usize,
        const W: usize,
        const M: usize,
        const F: usize,
        S,
    >(
        &mut self,
        grid: &Grid<P, L, W>,
        _movers: &Movers<M, F>,
        planner: &mut S,
        origin: u32,
    ) -> Result<Result<(), S::Error>, SessionError>
    where
        S: SlicePlanner<Grid<P, L, W>, Movers<M, F>, N> + ?Sized,
    {
        if !matches!(self.phase, Phase::Priming | Phase::Failed) {
            return Err(SessionError::NotRunning);
        }
        self.origin = origin;
        self.starved = false;
        let started = planner.start_cold(grid, origin, 0);
        self.phase = if started.is_ok() {
            Phase::Cold
        } else {
            Phase::Failed
        };
        Ok(started)
    }

    /// Gives up the cold plan that could not start: the loop holds at `origin` from
    /// `t = 0` (and replans at the updates to come).
    pub fn hold(&mut self, origin: u32) {
        if self.closed.is_none() {
            self.closed = Some(Closed::new(None, origin, self.config));
            self.outcome = Some(Outcome::Cold(false));
            self.phase = Phase::Executing;
        }
    }

    /// One slice of the running plan or replan; `true` when this one ended it (the cold plan
    /// starts the loop, a replan is adopted).
    pub fn step<const P: usize, const L: usize, const W: usize, const M: usize, const F: usize, S>(
        &mut self,
        grid: &Grid<P, L, W>,
        movers: &Movers<M, F>,
        planner: &mut S,
    ) -> Result<bool, SessionError>
    where
        S: SlicePlanner<Grid<P, L, W>, Movers<M, F>, N> + ?Sized,
    {
        if !self.is_planning() {
            return Err(SessionError::NotRunning);
        }
        let plan = if self.starved {
            None
        } else {
            match planner.slice(grid, movers) {
                Slice::Running => return Ok(false),
                Slice::Done(plan) => plan,
            }
        };
        self.starved = false;
        self.finish(grid, movers, plan);
        Ok(true)
    }

    /// Ends the running plan with `plan`.
    fn finish<const P: usize, const L: usize, const W: usize, D: Dynamic>(
        &mut self,
        grid: &Grid<P, L, W>,
        dynamic: &D,
        plan: Option<TimedPlan<N>>,
    ) {
        match self.closed.as_mut() {
            None => {
                let found = plan.is_some();
                self.closed = Some(Closed::new(plan, self.origin, self.config));
                self.outcome = Some(Outcome::Cold(found));
            }
            Some(c) => {
                let adopted = c.adopt(grid, dynamic, plan.as_ref());
                self.outcome = Some(Outcome::Replan(adopted));
            }
        }
        self.phase = Phase::Executing;
    }
}

fn add<const P: usize, const L: usize, const W: usize>(
    hash: &mut LogHash,
    grid: &Grid<P, L, W>,
    w: &Waypoint,
) {
    let p = grid.world(w.point);
    hash.add(w.arrive, w.depart, [p.x, p.y, p.z]);
}
