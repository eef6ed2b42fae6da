//! The firmware's replanning loop over its link, on the host, against `host-sim simulate`.
//!
//! `firmware_example::crossing::run` is the `replan` image's scenario: a loopback ground
//! station sends the crossing scene's mover updates as frames through the control loop
//! (`Controller`) to the `ReplanPlanner`, which replans one colony iteration per control
//! period. For the same scene (`scenes/moving/crossing-fw.toml`) its executed motion must be
//! `host-sim simulate`'s to the bit (the digest covers every executed waypoint's times and
//! coordinates), with the same counts. `tests/tests/firmware_qemu.rs` checks the same on the
//! M4F in QEMU; this check runs in seconds.

use spacearm_tests::cli::host_sim_release;
use spacearm_tests::fw_replan::{crossing_on_host, host_sim_crossing};

#[test]
fn the_link_loop_executes_host_sims_motion_on_the_crossing_scene() {
    let host = host_sim_crossing(host_sim_release());

    let run = crossing_on_host(u32::MAX);
    let s = run.stats;
    let last = run.executed.last();
    assert_eq!(run.cold, Some(true));
    assert_eq!(
        format!("{:016x}", run.hash),
        host["executed_hash"].as_str().expect("hash")
    );
    assert_eq!(host["reached"], serde_json::Value::Bool(true));
    assert_eq!(last.map(|w| w.point), Some(run.goal));
    assert_eq!(last.map(|w| w.arrive), host["time_s"].as_f64(), "arrival");
    let count = |k: &str| host[k].as_u64().unwrap_or_else(|| panic!("{k}"));
    assert_eq!(u64::from(s.replans), count("replans"));
    assert_eq!(u64::from(s.held), count("held"));
    assert_eq!(u64::from(s.late), count("late_replans"));
    assert_eq!(u64::from(s.kept), count("kept_plans"));
    assert_eq!(run.unfinished, 0, "every replan ran its periods");
    assert_eq!(run.updates, s.replans);
    assert_eq!(run.rejected, 0);
    eprintln!(
        "replan_link: {} replans over the link, executed_hash {:016x} = host-sim's",
        s.replans, run.hash
    );
}
