//! A controller on the loopback link with the dummy planner, and the paper scene loaded
//! into it: the set-up the controller tests (app_layer.rs, app_rejects.rs) start from.

use super::{Link, drain, frame};
use embedded_hal::digital::OutputPin;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as PinTx};
use firmware_example::app::{AppBuffers, Controller};
use firmware_example::paper::paper_scene;
use firmware_example::planner::DummyPlanner;
use firmware_example::protocol::{CommandRef, Heuristic, PlanState, SceneMsg};

/// The paper scene as the ground uploads it.
pub fn paper() -> SceneMsg {
    paper_scene(Heuristic::Ratio)
}

/// A controller over `planner` on a fresh loopback link, with `pin` as its busy pin.
pub fn new_ctl<'a, B: OutputPin>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
    pin: B,
) -> Controller<'a, DummyPlanner, B, Link> {
    Controller::new(planner, bufs, pin, Link::new())
}

/// Runs periods until the link's input is consumed; returns how many.
pub fn run_until_drained<B: OutputPin>(ctl: &mut Controller<'_, DummyPlanner, B, Link>) -> usize {
    let mut n = 0;
    while ctl.link_mut().rx_pending() > 0 {
        ctl.run_period().unwrap();
        n += 1;
        assert!(n < 100, "link never drained");
    }
    n
}

/// Number of slices the dummy needs for the paper scene (x from 1 to 21, spacing 1).
pub const PAPER_SLICES: usize = 20;

/// The busy pin's expected transactions for a plan of `PAPER_SLICES` slices: high, then low,
/// around each.
pub fn busy_pin_per_slice() -> Vec<PinTx> {
    (0..PAPER_SLICES)
        .flat_map(|_| [PinTx::set(State::High), PinTx::set(State::Low)])
        .collect()
}

/// A controller with the paper scene loaded and no plan running.
pub fn loaded<'a>(
    planner: &'a mut DummyPlanner,
    bufs: &'a mut AppBuffers,
) -> Controller<'a, DummyPlanner, PinMock, Link> {
    let mut ctl = new_ctl(planner, bufs, PinMock::new(&[]));
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&paper())));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    assert_eq!(ctl.stats().frames_ok, 1);
    let _ = drain(ctl.link_mut());
    ctl
}
