//! The replanning scenario of `bin/replan.rs` (SPEC §8, issue 18) on the target: the
//! loopback ground station of [`crate::crossing`] sends the mover updates of
//! `scenes/moving/crossing-fw.toml` as frames to the control loop over the
//! [`ReplanPlanner`], which replans warm one colony iteration per control period. It prints
//! the executed motion's digest, which `tests/tests/firmware_qemu.rs` compares with
//! `host-sim simulate scenes/moving/crossing-fw.toml`'s `executed_hash`.
//!
//! Measured between the instruction-count markers (`scripts/fw-insn-count.sh m4 --replan`):
//! segment 0 the start frame and the cold plan's periods, 1 the first update's frame and
//! its replan's periods, 2 the same for the first update after the surprise.

use cortex_m_semihosting::hprintln;
use spacearm_core::colony::Fixed;
use spacearm_core::params::Preset;
use spacearm_core::replan::Adopted;

use super::FwError;
use super::measure::{spacearm_mark_begin, spacearm_mark_end};
use super::plan::load_paper_scene;
#[cfg(not(feature = "replan-periods"))]
use crate::app::NoBusyPin;
use crate::app::{AppBuffers, Controller};
use crate::core_planner::{CorePlanner, PlanError};
use crate::crossing::{self, CrossingLink, Ground, Hooks};
use crate::decimal::Decimal9;
use crate::replan_planner::{Outcome, ReplanPlanner, ReplanState};

/// The update after which segment 2 is measured: the first after the change at 22 s.
const SURPRISE_UPDATE: u32 = 23;
/// The last update sent: all of them, or with `replan-short` the one of t = 2 s.
#[cfg(not(feature = "replan-short"))]
const LAST_UPDATE: u32 = u32::MAX;
#[cfg(feature = "replan-short")]
const LAST_UPDATE: u32 = crossing::SHORT_UPDATES;

/// What the loop needs besides the planner and its state: the controller's buffers, the
/// link and the ground's encoder (about 4 KB, in statics).
pub struct LinkState {
    bufs: AppBuffers,
    link: CrossingLink,
    ground: Ground,
}

impl LinkState {
    /// Empty; build it inside a `static`.
    pub const fn new() -> Self {
        LinkState {
            bufs: AppBuffers::new(),
            link: CrossingLink::new(),
            ground: Ground::new(),
        }
    }
}

impl Default for LinkState {
    fn default() -> Self {
        Self::new()
    }
}

/// The image's hooks: the markers around segments 0, 1 and 2, and the `REPLAN` lines.
struct Lines {
    measured: bool,
}

impl Lines {
    fn marks(&self, n: u32) -> bool {
        // With `replan-periods` the busy pin marks every period's slice instead.
        !cfg!(feature = "replan-periods") && (n <= 1 || (!self.measured && n >= SURPRISE_UPDATE))
    }
}

/// The busy pin as the instruction-count markers: each control period's planning slice is a
/// measured segment (feature `replan-periods`).
#[cfg(feature = "replan-periods")]
struct MarkPin;

#[cfg(feature = "replan-periods")]
impl embedded_hal::digital::ErrorType for MarkPin {
    type Error = core::convert::Infallible;
}

#[cfg(feature = "replan-periods")]
impl embedded_hal::digital::OutputPin for MarkPin {
    fn set_low(&mut self) -> Result<(), Self::Error> {
        spacearm_mark_end();
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Self::Error> {
        spacearm_mark_begin();
        Ok(())
    }
}

impl Hooks for Lines {
    fn begin(&mut self, n: u32) {
        if self.marks(n) {
            spacearm_mark_begin();
        }
    }

    fn end(&mut self, n: u32) {
        if self.marks(n) {
            spacearm_mark_end();
            if n >= 1 {
                self.measured |= n >= SURPRISE_UPDATE;
                hprintln!("REPLAN t={} warm measured", n);
            }
        }
    }

    fn cold(&mut self, found: bool) {
        hprintln!("REPLAN t=0 cold plan={}", found);
    }

    fn replanned(&mut self, n: u32, planner: &ReplanPlanner<'_>) {
        let (what, late) = match planner.outcome() {
            Some(Outcome::Replan(a)) => (a, ""),
            Some(Outcome::Unfinished(a)) => (a, " (replan unfinished)"),
            _ => return,
        };
        match what {
            Adopted::Replanned => {}
            Adopted::KeptOld => hprintln!("REPLAN t={} kept the previous plan{}", n, late),
            Adopted::Held => hprintln!("REPLAN t={} no safe plan: holding{}", n, late),
        }
    }
}

/// Any failure of the scripted scenario (it is fixed, so none is expected).
fn fail<E>(_: E) -> FwError {
    FwError::Planner(PlanError::Grid)
}

/// Runs the scenario, printing `REPLAN` lines and the summary.
pub fn run(
    planner: &mut CorePlanner<Fixed>,
    state: &mut ReplanState,
    link: &mut LinkState,
) -> Result<(), FwError> {
    load(planner)?;
    closed_loop(planner, state, link)
}

/// The loop over the link. Not inlined: its locals are not above the grid build's frames.
#[inline(never)]
fn closed_loop(
    planner: &mut CorePlanner<Fixed>,
    state: &mut ReplanState,
    link: &mut LinkState,
) -> Result<(), FwError> {
    let config = crossing::config().map_err(FwError::Planner)?;
    link.ground.observe().map_err(FwError::Planner)?;
    let mut replan = ReplanPlanner::new(planner, state, config);
    crossing::bind(&mut replan).map_err(FwError::Planner)?;
    #[cfg(not(feature = "replan-periods"))]
    let pin = NoBusyPin;
    #[cfg(feature = "replan-periods")]
    let pin = MarkPin;
    let mut ctl = Controller::new(&mut replan, &mut link.bufs, pin, &mut link.link);
    let mut lines = Lines { measured: false };
    crossing::run(&mut ctl, &mut link.ground, &mut lines, LAST_UPDATE).map_err(fail)?;
    summary(ctl.planner())
}

/// Loads the paper scene on its detour grid. Not inlined: the deepest call (the grid build)
/// is then not below the loop's frame.
#[inline(never)]
fn load(planner: &mut CorePlanner<Fixed>) -> Result<(), FwError> {
    load_paper_scene(planner, Preset::Tuned.heuristic()).map_err(FwError::Planner)
}

/// The summary line (host-sim's keys). Not inlined: its formatting is not on the loop's stack.
#[inline(never)]
fn summary(planner: &ReplanPlanner<'_>) -> Result<(), FwError> {
    let mut last = None;
    let hash = planner.executed(|w| last = Some(*w));
    let goal = planner.grid().goal();
    let reached = last.is_some_and(|w| w.point == goal);
    let arrival = last.map_or(0.0, |w| w.arrive);
    let s = planner.stats();
    hprintln!(
        "REPLAN scene=crossing-fw seed={} reached={} time_s={} replans={} late={} held={} unfinished={} executed_hash={:016x}",
        crossing::SEED,
        reached,
        Decimal9(arrival),
        s.replans,
        s.late,
        s.held,
        planner.unfinished(),
        hash
    );
    if reached || LAST_UPDATE != u32::MAX {
        Ok(())
    } else {
        Err(FwError::PlanFailed(crossing::SEED))
    }
}
