//! The firmware's replanning loop over its link, on the host, against `host-sim simulate`.
//!
//! `firmware_example::crossing::run` is the `replan` image's scenario: a loopback ground
//! station sends the crossing scene's mover updates as frames through the control loop
//! (`Controller`) to the `ReplanPlanner`, which replans one colony iteration per control
//! period. For the same scene (`scenes/moving/crossing-fw.toml`) its executed motion must be
//! `host-sim simulate`'s to the bit (the digest covers every executed waypoint's times and
//! coordinates), with the same counts. `tests/tests/firmware_qemu.rs` checks the same on the
//! M4F in QEMU; this check is the one that runs in seconds (and covers what the M3 image runs:
//! the same library code).

use firmware_example::app::{AppBuffers, Controller, NoBusyPin};
use firmware_example::core_planner::CorePlanner;
use firmware_example::crossing::{self, CrossingLink, Ground, Hooks};
use firmware_example::paper::paper_scene;
use firmware_example::planner::StepPlanner;
use firmware_example::protocol::Preset;
use firmware_example::replan_planner::{ReplanPlanner, ReplanState};
use spacearm_tests::cli::{host_sim_release, root};
use std::process::Command;

/// Counts what the loop reports (the hooks see every update).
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

#[test]
fn the_link_loop_executes_host_sims_motion_on_the_crossing_scene() {
    let scene = root().join("scenes/moving/crossing-fw.toml");
    let out = Command::new(host_sim_release())
        .arg("simulate")
        .arg(&scene)
        .arg("--json")
        .output()
        .expect("run host-sim");
    assert!(out.status.success(), "host-sim simulate failed");
    let host: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");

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
    crossing::run(&mut ctl, &mut ground, &mut count).expect("the loop runs");

    let p = ctl.planner();
    let mut last = None;
    let mut executed = 0;
    let hash = p.executed(|w| {
        last = Some(*w);
        executed += 1;
    });
    let s = p.stats();
    assert_eq!(count.cold, Some(true));
    assert_eq!(
        format!("{hash:016x}"),
        host["executed_hash"].as_str().expect("hash")
    );
    assert_eq!(host["reached"], serde_json::Value::Bool(true));
    assert_eq!(last.map(|w| w.point), Some(p.grid().goal()));
    assert_eq!(
        last.map(|w| w.arrive),
        host["time_s"].as_f64(),
        "arrival time"
    );
    assert_eq!(
        u64::from(s.replans),
        host["replans"].as_u64().expect("replans")
    );
    assert_eq!(u64::from(s.held), host["held"].as_u64().expect("held"));
    assert_eq!(
        u64::from(s.late),
        host["late_replans"].as_u64().expect("late")
    );
    assert_eq!(p.unfinished(), 0, "every replan ran its periods");
    assert_eq!(count.updates, s.replans);
    assert_eq!(ctl.stats().commands_rejected, 0);
    eprintln!(
        "replan_link: {} replans over the link, executed_hash {hash:016x} = host-sim's \
         ({executed} waypoints of the current plan at the end)",
        s.replans
    );
}
