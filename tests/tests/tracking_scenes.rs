//! The arm objective on random frustum fields at the paper placement (issues 13–14): for
//! every scene of two fixed sets (`spacearm_tests::scenes`: the tuning set and a held-out
//! set), the real `host-sim track` runs with `--objective length` and `--objective arm`;
//! every arm run either keeps every link clear — checked row by row with the independent
//! kinematics and geometry of `spacearm_tests::arm_ref` — with the end-effector within 1 mm
//! of its path, or is refused cleanly (exit 2, one line naming what could not stay clear).
//!
//! Issue 14's targets, on every clear arm run: the path followed at most 1.10 × the shortest
//! (the independent checker's own shortest path of the scene's numbers); over a whole set of
//! 20 (`SPACEARM_SCENES_PER_SET=20`), the geometric mean of arm drift over length drift (over
//! the clear runs) at most 0.2, both drifts taken from the CSVs' base attitudes (each step
//! checked against the independent integration).
//!
//! Prints one table row per scene (length / arm drift, path length, clearances, time) and
//! each set's geometric mean of arm drift over length drift. By default (CI, debug build)
//! the first [`CI_PER_SET`] scenes of each set; the full sets of docs/armplan.md:
//! `SPACEARM_SCENES_PER_SET=20 cargo test -p spacearm-tests --test tracking_scenes -- --nocapture`.

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_tests::arm_ref::{ArmFile, SceneRef};
use spacearm_tests::arm_run::{
    check_length_bound, check_run, host_sim, independent_shortest, read_csv,
};
use spacearm_tests::scenes::{HELD_OUT_SEED, RandomScene, TUNING_SEED};

/// Scenes per set unless `SPACEARM_SCENES_PER_SET` says otherwise: a fixed subset, the first
/// of each set, so that `cargo test --workspace` (debug) stays short.
const CI_PER_SET: u32 = 3;

/// Scenes per set at which the set's geometric-mean target is asserted (the whole set).
const FULL_SET: u32 = 20;

/// Scenes per set: [`CI_PER_SET`] unless `SPACEARM_SCENES_PER_SET` says otherwise (the
/// tables of docs/armplan.md use 20 per set).
fn per_set() -> u32 {
    std::env::var("SPACEARM_SCENES_PER_SET")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CI_PER_SET)
}

/// Angle between the first and the last row's base attitude (deg).
fn csv_drift(csv: &str) -> f64 {
    let rows = read_csv(csv);
    let (first, last) = (rows.first().unwrap(), rows.last().unwrap());
    last.quat.angle_to(&first.quat).to_degrees()
}

struct Outcome {
    json: Option<serde_json::Value>,
    csv: String,
    error: String,
}

fn run(scene: &Path, objective: &str, dir: &Path) -> Outcome {
    let csv = dir.join(format!(
        "{}-{objective}.csv",
        scene.file_stem().unwrap().to_string_lossy()
    ));
    let out = Command::new(host_sim())
        .arg("track")
        .arg(scene)
        .args(["--objective", objective, "--json", "--csv"])
        .arg(&csv)
        .output()
        .expect("run host-sim");
    let stderr = String::from_utf8_lossy(&out.stderr).trim_end().to_string();
    if out.status.success() {
        Outcome {
            json: Some(serde_json::from_slice(&out.stdout).unwrap()),
            csv: std::fs::read_to_string(&csv).unwrap(),
            error: stderr,
        }
    } else {
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", scene.display());
        assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
        Outcome {
            json: None,
            csv: String::new(),
            error: stderr,
        }
    }
}

fn f(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or(f64::NAN)
}

/// Runs one set; returns (clear runs, refusals, the log of arm/length drift ratios).
fn run_set(label: &str, seed: u64, arm: &ArmFile, dir: &Path) -> (usize, usize, Vec<f64>) {
    println!("\n{label} set (seed {seed:#x}):");
    println!(
        "| scene | length: path (m) | length: drift (deg) | length: min link clearance (mm) | arm: path (m) | arm: path / shortest | arm: drift (deg) | arm: max drift (deg) | arm: min link clearance (mm) | arm: duration (s) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let (mut clear, mut refused, mut ratios) = (0, 0, Vec::new());
    for i in 0..per_set() {
        let sc = RandomScene::generate(seed, i);
        let path: PathBuf = dir.join(format!("random-{}.toml", sc.name));
        std::fs::write(&path, sc.toml()).unwrap();
        let length = run(&path, "length", dir);
        let Some(lj) = &length.json else {
            // The planner or the length law refuses the scene (e.g. beyond reach): not an
            // arm-objective case.
            println!(
                "| {} | – | refused: {} | | | | | | | |",
                sc.name, length.error
            );
            continue;
        };
        let armrun = run(&path, "arm", dir);
        let reference = SceneRef::load(&path);
        match &armrun.json {
            Some(aj) => {
                let rows = read_csv(&armrun.csv);
                let c = check_run(arm, &reference, &rows, 0.01, 1, false);
                assert!(
                    c.min_clearance.0 >= reference.clearance,
                    "{}: independent clearance {:?} below {}",
                    sc.name,
                    c.min_clearance,
                    reference.clearance
                );
                assert!(
                    c.max_tracking_error <= 1e-3,
                    "{}: {}",
                    sc.name,
                    c.max_tracking_error
                );
                assert!(c.max_attitude_step_error < 1e-9, "{}", sc.name);
                // Issue 14: at most 1.10 × the shortest path, by the checker's own sweep.
                let shortest = independent_shortest(&sc.raw()) * 0.05;
                let arm_m = f(aj, "path_length_m");
                let ratio = check_length_bound(&c, arm_m, shortest, 1.10);
                // Both drifts from the CSVs (the tracker's JSON agrees).
                let (ld, ad) = (csv_drift(&length.csv), c.csv_drift_deg);
                for (csv, json) in [(ld, lj), (ad, aj)] {
                    let reported = f(json, "base_attitude_drift_deg");
                    assert!(
                        (csv - reported).abs() < 1e-3,
                        "{}: {csv} vs {reported}",
                        sc.name
                    );
                }
                ratios.push((ad / ld).ln());
                clear += 1;
                println!(
                    "| {} | {:.3} | {ld:.2} | {:.1} | {arm_m:.3} | {ratio:.3} | {ad:.2} | {:.2} | {:.2} | {:.1} |",
                    sc.name,
                    f(lj, "path_length_m"),
                    f(lj, "min_link_clearance_m") * 1e3,
                    f(aj, "max_base_attitude_drift_deg"),
                    c.min_clearance.0 * 1e3,
                    f(aj, "duration_s")
                );
            }
            None => {
                // A clean refusal names the link, the obstacle and the time.
                let e = &armrun.error;
                assert!(
                    e.contains("cannot stay clear of obstacle") && e.contains(" at t = "),
                    "{}: unexpected refusal {e}",
                    sc.name
                );
                assert!(e.contains("link ") || e.contains("base "), "{e}");
                refused += 1;
                println!(
                    "| {} | {:.3} | {:.2} | {:.1} | refused: {} | | | | | |",
                    sc.name,
                    f(lj, "path_length_m"),
                    f(lj, "base_attitude_drift_deg"),
                    f(lj, "min_link_clearance_m") * 1e3,
                    e.trim_start_matches("host-sim: ")
                );
            }
        }
    }
    let gm = (ratios.iter().sum::<f64>() / ratios.len().max(1) as f64).exp();
    println!(
        "{label}: {clear} clear, {refused} refused of {}; geometric mean of arm/length drift over the clear ones {gm:.3}",
        per_set()
    );
    (clear, refused, ratios)
}

#[test]
fn random_frustum_fields_are_tracked_clear_or_refused_cleanly() {
    let dir = std::env::temp_dir().join(format!("spacearm-scenes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arm = ArmFile::load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/srs7.toml"));
    let (c1, r1, l1) = run_set("tuning", TUNING_SEED, &arm, &dir);
    let (c2, r2, l2) = run_set("held-out", HELD_OUT_SEED, &arm, &dir);
    std::fs::remove_dir_all(&dir).ok();
    // Issue 14: over a whole set, the geometric mean of arm / length drift over the clear
    // runs at most 0.2 (a clean refusal is issue 13's other allowed outcome; counted above).
    if per_set() >= FULL_SET {
        for (label, logs) in [("tuning", &l1), ("held-out", &l2)] {
            let gm = (logs.iter().sum::<f64>() / logs.len().max(1) as f64).exp();
            assert!(
                !logs.is_empty() && gm <= 0.2,
                "{label}: geometric mean {gm:.4}"
            );
        }
    }
    // Every scene ended in one of the two allowed ways, and the check did real work.
    assert!(
        c1 + r1 + c2 + r2 >= 2 * per_set() as usize * 3 / 4,
        "too many scenes refused by the planner"
    );
    assert!(c1 + c2 > 0, "no arm run to check");
}
