//! The firmware's replanning loop over its link (`firmware_example::crossing::run`, the
//! `replan` image's scenario) run on the host, for the tests that compare it with
//! `host-sim simulate` (`tests/tests/replan_link.rs`) and with the image in QEMU
//! (`tests/tests/firmware_qemu.rs`).

use firmware_example::app::{AppBuffers, Controller, NoBusyPin};
use firmware_example::core_planner::CorePlanner;
use firmware_example::crossing::{self, CrossingLink, Ground, Hooks};
use firmware_example::paper::paper_scene;
use firmware_example::planner::StepPlanner;
use firmware_example::protocol::Preset;
use firmware_example::replan_planner::{ReplanPlanner, ReplanState};
use spacearm_core::motion::Waypoint;
use spacearm_core::replan::LoopStats;

/// What a run on the host ended with.
#[derive(Debug)]
pub struct HostRun {
    /// The rest of the current plan at the end (its origin first).
    pub executed: Vec<Waypoint>,
    /// The digest of the executed motion with that rest (`LogHash`: host-sim's `executed_hash`).
    pub hash: u64,
    /// The closed loop's counts.
    pub stats: LoopStats,
    /// Replans abandoned for the next update.
    pub unfinished: u32,
    /// The cold plan found a plan.
    pub cold: Option<bool>,
    /// Updates whose replan ended (the hooks' count).
    pub updates: u32,
    /// Commands the controller refused.
    pub rejected: u32,
    /// The grid's goal.
    pub goal: u32,
}

#[derive(Default)]
struct Count {
    cold: Option<bool>,
    updates: u32,
}

impl Hooks for Count {
    fn cold(&mut self, found: bool) {
        self.cold = Some(found);
    }
    fn replanned(&mut self, _n: u32, _p: &ReplanPlanner<'_>) {
        self.updates += 1;
    }
}

/// `host-sim simulate scenes/moving/crossing-fw.toml --json` with the binary `host_sim`.
pub fn host_sim_crossing(host_sim: &std::path::Path) -> serde_json::Value {
    let scene = crate::qemu::root().join("scenes/moving/crossing-fw.toml");
    let out = std::process::Command::new(host_sim)
        .arg("simulate")
        .arg(&scene)
        .arg("--json")
        .output()
        .expect("run host-sim");
    assert!(out.status.success(), "host-sim simulate failed");
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// `crossing-fw` over the link on the host, up to update `last` (`u32::MAX`: all).
pub fn crossing_on_host(last: u32) -> HostRun {
    let mut core = Box::new(CorePlanner::new());
    core.load_scene(&paper_scene(Preset::Tuned.heuristic()))
        .expect("paper scene");
    let mut state = Box::new(ReplanState::new());
    let config = crossing::config().expect("config");
    let mut rp = ReplanPlanner::new(&mut core, &mut state, config);
    crossing::bind(&mut rp).expect("bind");
    let mut bufs = Box::new(AppBuffers::new());
    let mut link = CrossingLink::new();
    let mut ctl = Controller::new(&mut rp, &mut bufs, NoBusyPin, &mut link);
    let mut ground = Box::new(Ground::new());
    ground.observe().expect("tracks");
    let mut count = Count::default();
    crossing::run(&mut ctl, &mut ground, &mut count, last).expect("the loop runs");
    let rejected = ctl.stats().commands_rejected;
    let p = ctl.planner();
    let mut executed = Vec::new();
    let hash = p.executed(|w| executed.push(*w));
    HostRun {
        executed,
        hash,
        stats: p.stats(),
        unfinished: p.unfinished(),
        cold: count.cold,
        updates: count.updates,
        rejected,
        goal: p.grid().goal(),
    }
}
