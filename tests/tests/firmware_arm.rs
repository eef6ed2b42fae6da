//! The arm objective on the target (issue 13's last item, docs/armplan.md "On the target"):
//! the M4F's `arm` image (`firmware-example/src/bin/arm.rs`) receives the ground's arm table
//! of `scenes/paper.toml` (compiled in by its build script from host-sim's library), checks it
//! against its own grid, recomputes the start solution and six entries on board, and prints
//! the arm colony's `PLAN … objective=arm` line (preset paper, seed 1).
//!
//! - That line must carry `host-sim plan scenes/paper.toml --json`'s `arm_planner.colony`
//!   (the first portfolio run's own result, before the tracker's screening): hash (it covers
//!   the path and the exact length bits), length to 9 decimals, waypoints, seed; the image's
//!   table must have one entry per live point of host-sim's grid.
//! - Every recomputed entry must have the received entry's bits (`ARMCHECK … mismatches=0`),
//!   so the board's own kinematics, solve and distances give the ground's numbers.
//! - The M3 (64 KiB of RAM) image refuses the objective with one `REFUSED` line.
//!
//! Needs `qemu-system-arm` and both thumb targets; without them the test fails when `CI` is set
//! and otherwise passes after printing why it skipped.

use spacearm_tests::qemu::{
    TARGETS, available, build_host_sim, build_image, fields, root, run_semihosting,
};

fn line<'a>(out: &'a str, prefix: &str) -> &'a str {
    let found: Vec<&str> = out.lines().filter(|l| l.starts_with(prefix)).collect();
    assert_eq!(found.len(), 1, "one `{prefix}` line expected in:\n{out}");
    found[0]
}

#[test]
fn the_m4f_arm_plan_is_host_sims_and_the_m3_refuses_it() {
    if !available("firmware_arm") {
        return;
    }
    let host_sim = build_host_sim();
    let out = std::process::Command::new(&host_sim)
        .current_dir(root())
        .args(["plan", "scenes/paper.toml", "--json"])
        .output()
        .expect("run host-sim");
    assert!(out.status.success(), "host-sim plan failed");
    let host: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(host["objective"], "arm");
    let colony = &host["arm_planner"]["colony"];
    let host_length = colony["length"].as_f64().expect("colony length");

    let m4 = &TARGETS[0];
    let elf = build_image(m4, "arm");
    let (code, out) = run_semihosting(&elf, m4);
    assert_eq!(
        code,
        Some(0),
        "arm image: exit status {code:?}, output:\n{out}"
    );
    let plan = line(&out, "PLAN ");
    let f = fields(plan);
    assert_eq!(f["objective"], "arm", "{plan}");
    assert_eq!(f["scene"], "paper", "{plan}");
    assert_eq!(f["preset"], "paper", "{plan}");
    assert_eq!(f["kernel"], "fixed", "{plan}");
    assert_eq!(f["seed"], colony["seed"].to_string(), "{plan}");
    assert_eq!(f["hash"], colony["hash"].as_str().expect("hash"), "{plan}");
    assert_eq!(f["length"], format!("{host_length:.9}"), "{plan}");
    assert_eq!(f["waypoints"], colony["waypoints"].to_string(), "{plan}");
    // The arm plan is the arm colony's own, not the length objective's.
    assert_ne!(
        f["hash"],
        host["arm_planner"]["length_plan_hash"]
            .as_str()
            .expect("hash")
    );

    let table = fields(line(&out, "ARMTABLE "));
    assert_eq!(table["live"], host["live_points"].to_string());
    assert_eq!(table["entries"], table["live"]);
    let check = fields(line(&out, "ARMCHECK "));
    assert_eq!(check["start_solve"], "same", "{out}");
    assert_eq!(check["entries"], "6", "{out}");
    assert_eq!(check["mismatches"], "0", "{out}");
    assert_eq!(
        out.lines().filter(|l| l.starts_with("ARMENTRY ")).count(),
        6
    );
    assert!(out.lines().any(|l| l == "DONE ok"), "{out}");

    let m3 = &TARGETS[1];
    let elf = build_image(m3, "arm");
    let (code, out) = run_semihosting(&elf, m3);
    assert_eq!(
        code,
        Some(0),
        "M3 arm image: exit status {code:?}, output:\n{out}"
    );
    let refused = line(&out, "REFUSED ");
    assert!(refused.contains("objective=arm"), "{refused}");
    assert!(
        !out.contains("PLAN "),
        "the M3 must not plan the arm objective:\n{out}"
    );
    eprintln!("firmware_arm: {plan}");
}
