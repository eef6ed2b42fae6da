//! Cross-target determinism (issue 4, SPEC sections 5 and 7): the firmware's QEMU images run on
//! both Cortex-M targets and every result they print must be `host-sim plan`'s for the same
//! scene, algorithm, preset, kernel and seed.
//!
//! - `scenario` (fixed point, through the control loop) and `f32-reference` (the `f32` kernel,
//!   called directly) print 6 `PLAN` lines each; each must carry host-sim's hash (which covers
//!   the path and the exact length bits) and its length to the 9 printed decimals.
//! - After each `PLAN` line the image smooths that plan's best path on the target and prints a
//!   `SMOOTH` line. `host-sim plan --smooth` smooths the best 4 distinct ant paths and keeps the
//!   shortest, so it is not the firmware's computation; each `SMOOTH` line is compared instead
//!   with `spacearm_core::smooth::smooth` run here on the host, on the same single path
//!   (host-sim's JSON `path`, whose hash matched), at the firmware's capacity and with the
//!   default configuration. When host-sim's best-of-4 came from rank 0 (that same path), its
//!   `smoothed_length` must match too. The smoothed length never exceeds the grid length.
//! - `bench` and `f32-reference` print one `MEASURED` line per measured run (seed 1, each
//!   preset, robust included): hash and length must be host-sim's.
//! - Every image's result lines (`PLAN`, `SMOOTH`, `MEASURED`, `LOOP`, `DONE`) must equal its
//!   checked-in expected output, `firmware-example/expected/<image>.txt`, on both targets: so
//!   the expected files are themselves checked against host-sim here, and
//!   `scripts/fw-run-all.sh` compares the scenario with its file RTIC-style.
//!
//! Needs `qemu-system-arm` and both thumb targets; without them the test fails when `CI` is set
//! and otherwise passes after printing why it skipped.

use std::collections::BTreeMap;
use std::time::Instant;

use spacearm_core::smooth::{SmoothConfig, Smoothed, smooth};
use spacearm_tests::qemu::{
    HostPlan, TARGETS, available, build_host_sim, build_image, build_image_with, fields, host_plan,
    root, run_semihosting,
};

/// Image, its `kernel=`, its PLAN lines (each followed by a SMOOTH line), its MEASURED runs.
const IMAGES: [(&str, &str, usize, usize); 3] = [
    ("f32-reference", "f32", 6, 3),
    ("bench", "fixed", 0, 3),
    ("scenario", "fixed", 6, 0),
];

/// The lines an image's expected output holds.
fn result_lines(out: &str) -> Vec<&str> {
    out.lines()
        .filter(|l| {
            ["PLAN ", "SMOOTH ", "MEASURED ", "LOOP ", "DONE "]
                .iter()
                .any(|p| l.starts_with(p))
        })
        .collect()
}

fn expected(image: &str) -> String {
    let path = root().join(format!("firmware-example/expected/{image}.txt"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

type Key = (String, String, String, String);

/// Checks one `PLAN` line and the `SMOOTH` line after it against the host.
fn check_plan(label: &str, line: &str, smooth_line: &str, kernel: &str, h: &HostPlan) -> bool {
    let f = fields(line);
    let get = |k: &str| {
        *f.get(k)
            .unwrap_or_else(|| panic!("{label}: no `{k}=` in `{line}`"))
    };
    assert_eq!(get("algorithm"), "improved", "{label}: {line}");
    assert_eq!(get("kernel"), kernel, "{label}: {line}");
    assert_eq!(
        get("hash"),
        h.hash,
        "{label}: hash differs from host-sim: {line}"
    );
    assert_eq!(
        get("length"),
        h.length,
        "{label}: length differs from host-sim: {line}"
    );

    let sf = fields(smooth_line);
    let sget = |k: &str| {
        *sf.get(k)
            .unwrap_or_else(|| panic!("{label}: no `{k}=` in `{smooth_line}`"))
    };
    for k in ["scene", "seed", "preset", "kernel"] {
        assert_eq!(sget(k), get(k), "{label}: {smooth_line} after {line}");
    }
    assert_eq!(sget("grid_length"), get("length"), "{label}: {smooth_line}");
    let fw_len: f64 = sget("length").parse().expect("SMOOTH length");
    let grid_len: f64 = get("length").parse().expect("PLAN length");
    assert!(
        fw_len <= grid_len,
        "{label}: smoothed longer than the grid path: {smooth_line}"
    );
    // The core's smoother on the host, on the same single path, at the firmware's capacity.
    let file = root().join(format!("scenes/{}.toml", get("scene")));
    let loaded = host_sim::scene_file::SceneFile::load(&file).expect("scene file");
    const N: usize = firmware_example::capacity::SMOOTH_WAYPOINTS;
    let single: Smoothed<N> =
        smooth(&loaded.scene, &h.path, &SmoothConfig::new()).expect("smooth the best path");
    assert_eq!(
        (sget("length"), sget("waypoints")),
        (
            format!("{:.9}", single.length()).as_str(),
            single.points().len().to_string().as_str()
        ),
        "{label}: differs from the core's smoother on the host (same path): {smooth_line}"
    );
    let rank0 = h.smoothed_best_of.1 == 0;
    if rank0 {
        assert_eq!(
            sget("length"),
            h.smoothed_best_of.0,
            "{label}: host-sim --smooth came from the same path (rank 0) but differs: {smooth_line}"
        );
    }
    rank0
}

#[test]
fn firmware_results_match_host_sim_and_the_expected_output_on_both_targets() {
    if !available("firmware_qemu") {
        return;
    }
    let t0 = Instant::now();
    let host_sim = build_host_sim();
    let mut host: BTreeMap<Key, HostPlan> = BTreeMap::new();
    let mut plan = |scene: &str, preset: &str, kernel: &str, seed: &str| -> HostPlan {
        let key = (scene.into(), preset.into(), kernel.into(), seed.into());
        let h = host
            .entry(key)
            .or_insert_with(|| host_plan(&host_sim, scene, preset, kernel, seed));
        h.clone()
    };
    let (mut plans, mut measured, mut rank0) = (0, 0, 0);
    for target in TARGETS {
        for (image, kernel, n_plans, n_measured) in IMAGES {
            let label = format!("{} {image}", target.triple);
            let elf = build_image(&target, image);
            let (code, out) = run_semihosting(&elf, &target);
            assert_eq!(
                code,
                Some(0),
                "{label}: exit status {code:?}, output:\n{out}"
            );
            assert!(
                out.lines().any(|l| l == "DONE ok"),
                "{label}: no `DONE ok`:\n{out}"
            );
            let want = expected(image);
            assert_eq!(
                result_lines(&out),
                want.lines().collect::<Vec<_>>(),
                "{label}: result lines differ from firmware-example/expected/{image}.txt \
                 (after a deliberate change: scripts/fw-run-all.sh --bless)"
            );

            let lines: Vec<&str> = out.lines().collect();
            let plan_lines: Vec<&str> = lines
                .iter()
                .copied()
                .filter(|l| l.starts_with("PLAN "))
                .collect();
            let smooth_lines: Vec<&str> = lines
                .iter()
                .copied()
                .filter(|l| l.starts_with("SMOOTH "))
                .collect();
            assert_eq!(plan_lines.len(), n_plans, "{label}: PLAN lines:\n{out}");
            assert_eq!(smooth_lines.len(), n_plans, "{label}: SMOOTH lines:\n{out}");
            for (line, smooth_line) in plan_lines.into_iter().zip(smooth_lines) {
                let f = fields(line);
                let h = plan(f["scene"], f["preset"], kernel, f["seed"]);
                rank0 += usize::from(check_plan(&label, line, smooth_line, kernel, &h));
                plans += 1;
            }
            let runs: Vec<&str> = lines
                .iter()
                .copied()
                .filter(|l| l.starts_with("MEASURED ") && l.contains(" what=run "))
                .collect();
            assert_eq!(runs.len(), n_measured, "{label}: MEASURED runs:\n{out}");
            for line in runs {
                let f = fields(line);
                let h = plan("paper", f["preset"], kernel, f["seed"]);
                assert_eq!(f["hash"], h.hash, "{label}: measured run differs: {line}");
                assert_eq!(
                    f["length"], h.length,
                    "{label}: measured run differs: {line}"
                );
                assert_eq!(f["waypoints"], h.path.len().to_string(), "{label}: {line}");
                measured += 1;
            }
            eprintln!(
                "firmware_qemu: {label}: {n_plans} PLAN + SMOOTH lines and {n_measured} measured \
                 runs match the host, result lines match expected/{image}.txt"
            );
        }
    }
    assert_eq!(plans, 2 * 12);
    assert_eq!(measured, 2 * 6);
    eprintln!(
        "firmware_qemu: {plans} PLAN and SMOOTH lines ({rank0} SMOOTH also equal to host-sim \
         --smooth, rank 0) and {measured} measured runs match the host in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}

/// The replanning scenario (`bin/replan.rs`, SPEC §8) on the M4F: the closed loop against
/// moving obstacles with a surprise, replanned warm every second on the target, must execute
/// `host-sim simulate scenes/moving/crossing-fw.toml`'s motion bit for bit (its digest covers
/// every executed waypoint's times and coordinates), and its lines must equal
/// `firmware-example/expected/replan.txt`. (The whole M3 run, `cargo fw-replan-m3`, takes
/// about 80 s of QEMU: the M3 runs the shortened scenario below.)
#[test]
fn the_replan_image_executes_host_sims_motion_on_the_m4f() {
    if !available("firmware_qemu") {
        return;
    }
    let host = spacearm_tests::fw_replan::host_sim_crossing(&build_host_sim());
    let target = &TARGETS[0];
    let elf = build_image(target, "replan");
    let (code, out) = run_semihosting(&elf, target);
    assert_eq!(
        code,
        Some(0),
        "replan: exit status {code:?}, output:\n{out}"
    );
    let lines: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("REPLAN ") || l.starts_with("DONE "))
        .collect();
    assert_eq!(
        lines,
        expected("replan").lines().collect::<Vec<_>>(),
        "replan: lines differ from firmware-example/expected/replan.txt"
    );
    let summary = lines
        .iter()
        .find(|l| l.contains(" executed_hash="))
        .expect("a summary line");
    let f = fields(summary);
    assert_eq!(
        f["executed_hash"],
        host["executed_hash"].as_str().expect("hash")
    );
    assert_eq!(f["reached"], "true");
    assert_eq!(host["collided"], serde_json::Value::Bool(false));
    assert_eq!(f["replans"], host["replans"].to_string());
    assert_eq!(f["held"], host["held"].to_string());
    assert!(lines.iter().any(|l| l.contains("no safe plan: holding")));
    eprintln!("firmware_qemu: replan on the M4F executes host-sim's motion ({summary})");
}

/// The replanning scenario on the Cortex-M3 (no FPU: every `f32` certificate and `f64` test in
/// software), shortened to the cold plan and the updates of 1 s and 2 s (`replan-short`;
/// the whole run is about 80 s of QEMU): its executed motion, the committed part and the rest
/// of the current plan, must be the host's for the same shortened run over the link
/// (`spacearm_tests::fw_replan`, whose whole run `tests/tests/replan_link.rs` checks
/// against `host-sim simulate`).
#[test]
fn the_shortened_replan_image_executes_the_hosts_motion_on_the_m3() {
    if !available("firmware_qemu") {
        return;
    }
    let t0 = Instant::now();
    let target = &TARGETS[1];
    let elf = build_image_with(target, "replan", &["replan-short"]);
    let (code, out) = run_semihosting(&elf, target);
    assert_eq!(
        code,
        Some(0),
        "replan (M3): exit status {code:?}, output:\n{out}"
    );
    let summary = out
        .lines()
        .find(|l| l.starts_with("REPLAN ") && l.contains(" executed_hash="))
        .expect("a summary line");
    let f = fields(summary);
    let host =
        spacearm_tests::fw_replan::crossing_on_host(firmware_example::crossing::SHORT_UPDATES);
    assert_eq!(f["executed_hash"], format!("{:016x}", host.hash));
    assert_eq!(f["replans"], host.stats.replans.to_string());
    assert_eq!(
        f["replans"],
        firmware_example::crossing::SHORT_UPDATES.to_string()
    );
    assert_eq!(f["held"], host.stats.held.to_string());
    assert_eq!(f["unfinished"], "0");
    eprintln!(
        "firmware_qemu: the shortened replan on the M3 executes the host's motion ({summary}) in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}
