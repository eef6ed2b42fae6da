//! Host tests of the control loop with embedded-hal-mock: the busy pin around every slice,
//! the fixed-rate schedule and its overrun count, the link's input budget, and the commands'
//! effects. The state the controller reports is the planner's own. Rejected frames are
//! app_rejects.rs.

mod common;

use common::controller::{
    PAPER_SLICES, busy_pin_per_slice, loaded, new_ctl, paper, run_until_drained,
};
use common::{drain, frame, req};
use embedded_hal_mock::eh1::digital::Mock as PinMock;
use firmware_example::app::{AppBuffers, Monotonic, RX_BUDGET, Schedule};
use firmware_example::planner::{DummyPlanner, StepPlanner};
use firmware_example::protocol::{
    CommandRef, MAX_OBSTACLES, ObstacleMsg, ObstacleUpdate, PlanState,
};

/// A clock whose work costs what the test says: each period's work takes `work` ticks (read
/// when the schedule asks the time), waiting jumps to the deadline.
struct WorkClock {
    t: u32,
    work: u32,
    wakes: Vec<u32>,
}

impl Monotonic for WorkClock {
    fn now(&mut self) -> u32 {
        self.t += self.work;
        self.t
    }
    fn wait_until(&mut self, deadline: u32) {
        self.t = self.t.max(deadline);
        self.wakes.push(self.t);
    }
}

#[test]
fn busy_pin_brackets_every_slice_and_the_loop_keeps_its_rate() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let scene = paper();
    let upload = frame(&CommandRef::SceneUpload(&scene));
    let upload_periods = upload.len().div_ceil(RX_BUDGET);
    let pin_tx = busy_pin_per_slice();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&pin_tx));
    let period = 10;
    let mut clock = WorkClock {
        t: 1000,
        work: 3,
        wakes: vec![],
    };
    let mut schedule = Schedule::new(clock.t, period);
    ctl.link_mut().inject(&upload);
    for _ in 0..upload_periods {
        let r = ctl.run_scheduled(&mut schedule, &mut clock).unwrap();
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(7))));

    let mut finished_at = None;
    for i in 0..PAPER_SLICES + 1 {
        // Period 4's work takes 2.5 periods: one overrun, two deadlines skipped.
        clock.work = if i == 4 { 25 } else { 3 };
        let r = ctl.run_scheduled(&mut schedule, &mut clock).unwrap();
        assert_eq!(r.stepped, i < PAPER_SLICES, "slice in period {i}");
        if r.finished {
            finished_at = Some(i);
        }
    }
    assert_eq!(finished_at, Some(PAPER_SLICES - 1));
    assert_eq!(ctl.state(), PlanState::Done);
    assert_eq!(schedule.overruns(), 1);
    // Every wake is on the 10-tick grid from the start (not 10 + work apart), and the overrun
    // skipped the grid points it ran past.
    assert!(
        clock.wakes.iter().all(|t| (t - 1000) % period == 0),
        "{:?}",
        clock.wakes
    );
    let n = upload_periods + 4;
    assert_eq!(
        clock.wakes[n] - clock.wakes[n - 1],
        3 * period,
        "{:?}",
        clock.wakes
    );

    let (mut pin, mut link) = ctl.release();
    pin.done();
    let d = drain(&mut link);
    assert_eq!(d.bad, 0);
    // Upload ack, start ack, then the final status after the waypoints.
    assert_eq!(d.statuses.len(), 3);
    assert_eq!(d.statuses[0].state, PlanState::SceneLoaded);
    assert_eq!(d.statuses[1].state, PlanState::Planning);
    assert_eq!(d.statuses[1].overruns, 0);
    let last = d.statuses[2];
    assert_eq!(last.state, PlanState::Done);
    assert_eq!(last.steps, PAPER_SLICES as u32);
    assert_eq!(last.overruns, 1, "the overrun is reported");
    assert_eq!(d.waypoints.len(), 1);
    let w = &d.waypoints[0];
    assert_eq!(w.seed, 7);
    assert_eq!(w.points.len(), PAPER_SLICES + 1);
    assert_eq!(w.points[0], scene.start);
    assert_eq!(w.points[PAPER_SLICES], scene.goal);
    // Straight line (1,4,2) -> (21,14,1): sqrt(400 + 100 + 1).
    assert!(
        (w.length - 501f32.sqrt()).abs() < 1e-4,
        "length {}",
        w.length
    );
    assert_eq!(last.best_length.map(f32::to_bits), Some(w.length.to_bits()));
}

#[test]
fn idle_period_does_not_touch_the_busy_pin() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    for _ in 0..2 {
        let r = ctl.run_period().unwrap();
        assert!(!r.stepped);
    }
    assert_eq!(ctl.state(), PlanState::Idle);
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn commands_without_scene_or_with_bad_index_are_refused() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    let fresh = DummyPlanner::new();
    ctl.link_mut()
        .inject(&frame(&CommandRef::StartPlan(req(1))));
    ctl.run_period().unwrap();
    assert_eq!(ctl.state(), PlanState::Idle);
    assert_eq!(ctl.stats().commands_rejected, 1);
    assert_eq!(ctl.stats().frames_ok, 1);
    assert_eq!(ctl.planner(), &fresh);
    assert_eq!(ctl.scene(), None);
    let d = drain(ctl.link_mut());
    assert_eq!(d.statuses.len(), 1, "a refused command is still answered");
    assert_eq!(d.statuses[0].last_error, 0x10);

    let scene = paper();
    ctl.link_mut()
        .inject(&frame(&CommandRef::SceneUpload(&scene)));
    run_until_drained(&mut ctl);
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    let loaded = ctl.planner().clone();
    let update = ObstacleUpdate {
        index: 9,
        obstacle: scene.obstacles[0].clone(),
    };
    ctl.link_mut()
        .inject(&frame(&CommandRef::ObstacleUpdate(&update)));
    ctl.run_period().unwrap();
    assert_eq!(ctl.stats().commands_rejected, 2);
    assert_eq!(ctl.stats().last_error, 0x11);
    assert_eq!(ctl.planner(), &loaded);
    assert_eq!(ctl.scene(), Some(&scene));
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn obstacle_update_replaces_and_appends_up_to_the_capacity() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = loaded(&mut planner, &mut bufs);
    let mut o = ObstacleMsg::new();
    for v in [
        [2.0, 2.0, 1.0],
        [3.0, 2.0, 1.0],
        [2.0, 3.0, 1.0],
        [2.0, 2.0, 2.0],
    ] {
        o.vertices.push(v).unwrap();
    }
    let at = |index| ObstacleUpdate {
        index,
        obstacle: o.clone(),
    };
    // Replace 1, append 3.. up to the capacity (the paper scene has 3), then one past it.
    let cap = u8::try_from(MAX_OBSTACLES).unwrap();
    let indices: Vec<u8> = core::iter::once(1).chain(3..=cap).collect();
    for &index in &indices {
        ctl.link_mut()
            .inject(&frame(&CommandRef::ObstacleUpdate(&at(index))));
    }
    run_until_drained(&mut ctl);
    assert_eq!(ctl.stats().frames_ok, 1 + indices.len() as u32);
    assert_eq!(ctl.stats().commands_rejected, 1);
    let s = ctl.scene().unwrap();
    assert_eq!(s.obstacles.len(), MAX_OBSTACLES);
    assert_eq!(s.obstacles[1], o);
    for k in 3..MAX_OBSTACLES {
        assert_eq!(s.obstacles[k], o, "obstacle {k}");
    }
    assert_eq!(s.obstacles[0], paper().obstacles[0]);
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn link_input_is_bounded_per_period() {
    let mut planner = DummyPlanner::new();
    let mut bufs = AppBuffers::new();
    let mut ctl = new_ctl(&mut planner, &mut bufs, PinMock::new(&[]));
    let f = frame(&CommandRef::SceneUpload(&paper()));
    assert!(f.len() > RX_BUDGET, "scene frame spans periods");
    ctl.link_mut().inject(&f);
    let r = ctl.run_period().unwrap();
    assert_eq!(r.bytes_in, RX_BUDGET);
    assert_eq!(ctl.state(), PlanState::Idle, "frame not complete yet");
    let mut periods = 1;
    while ctl.link_mut().rx_pending() > 0 {
        ctl.run_period().unwrap();
        periods += 1;
    }
    assert_eq!(periods, f.len().div_ceil(RX_BUDGET));
    assert_eq!(ctl.state(), PlanState::SceneLoaded);
    let (mut pin, _) = ctl.release();
    pin.done();
}

#[test]
fn same_seed_gives_the_same_bits() {
    let run = |seed| {
        let mut p = DummyPlanner::new();
        p.load_scene(&paper()).unwrap();
        p.start(&req(seed)).unwrap();
        let mut steps = 0;
        while !p.step().unwrap() {
            steps += 1;
            assert!(steps < 100);
        }
        let mut path = heapless::Vec::new();
        (p.best(&mut path).map(f32::to_bits), p.hash(), path)
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1).1, run(2).1, "the seed enters the (placeholder) hash");
}
