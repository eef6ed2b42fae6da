//! The arm objective on the paper scene (issues 13–14), checked against things the tracker
//! did not compute: the real `host-sim track` binary writes its CSV, and
//! `spacearm_tests::arm_ref` recomputes every row with its own forward kinematics (standard
//! DH from the model file read with `toml`), its own geometry (brute-force distances) and its
//! own momentum model and integrator.

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_tests::arm_ref::{ArmFile, SceneRef};
use spacearm_tests::arm_run::{
    RunCheck, check_length_bound, check_run, independent_shortest, read_csv,
};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs `host-sim track SCENE ARGS --json --csv TMP` and returns (JSON, CSV text).
pub fn track(scene: &Path, args: &[&str]) -> (serde_json::Value, String) {
    let dir = std::env::temp_dir().join(format!("spacearm-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join(format!(
        "{}-{}.csv",
        scene.file_stem().unwrap().to_string_lossy(),
        args.join("_")
    ));
    let out = Command::new(spacearm_tests::arm_run::host_sim())
        .arg("track")
        .arg(scene)
        .args(args)
        .args(["--json", "--csv"])
        .arg(&csv)
        .output()
        .expect("run host-sim");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::remove_file(&csv).ok();
    (json, text)
}

fn recompute(scene: &Path, csv: &str) -> (RunCheck, f64) {
    let arm = ArmFile::load(&root().join("models/srs7.toml"));
    let s = SceneRef::load(scene);
    let rows = read_csv(csv);
    (check_run(&arm, &s, &rows, 0.01, 2, true), s.clearance)
}

fn f(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", v[k]))
}

#[test]
fn paper_scene_default_objective_keeps_every_link_clear_checked_independently() {
    let scene = root().join("scenes/paper.toml");
    let (json, csv) = track(&scene, &[]);
    assert_eq!(
        json["objective"], "arm",
        "paper.toml has a [workspace]: arm by default"
    );
    let (c, required) = recompute(&scene, &csv);
    println!(
        "paper (arm): {} rows; independent min clearance {:.3} mm (body {}, obstacle {}, t = {:.2} s), \
         required {:.1} mm; tracker's {:.3} mm; tool vs reference {:.2e} m; FK vs CSV {:.1e} m; \
         base step error {:.1e} rad / {:.1e} m; drift {:.4} deg (tracker {:.4}); CoM drift {:.1e} m",
        c.rows,
        c.min_clearance.0 * 1e3,
        c.min_clearance.1,
        c.min_clearance.2,
        c.min_clearance.3,
        required * 1e3,
        f(&json, "min_link_clearance_m") * 1e3,
        c.max_tracking_error,
        c.max_fk_disagreement,
        c.max_attitude_step_error,
        c.max_position_step_error,
        c.integrated_drift_deg,
        f(&json, "base_attitude_drift_deg"),
        c.com_drift
    );
    // (a) Every capsule and the base at least the scene clearance from every obstacle.
    assert!((required - 0.015).abs() < 1e-12);
    assert!(c.min_clearance.0 >= required, "{:?}", c.min_clearance);
    // The tracker's own figure agrees with the independent one (both at the samples).
    assert!((c.min_clearance.0 - f(&json, "min_link_clearance_m")).abs() < 1e-6);
    // (b) The base motion is the zero-momentum motion of the CSV's joint rates, to
    // integration accuracy, step by step and over the whole run; the CoM stays put.
    assert!(
        c.max_attitude_step_error < 1e-10,
        "{}",
        c.max_attitude_step_error
    );
    assert!(c.max_position_step_error < 1e-10);
    let drift = f(&json, "base_attitude_drift_deg");
    assert!(
        (c.integrated_drift_deg - drift).abs() < 1e-6,
        "{} vs {drift}",
        c.integrated_drift_deg
    );
    assert!(c.com_drift < 1e-9);
    // (c) The end-effector follows the path within 1 mm.
    assert!(c.max_tracking_error <= 1e-3, "{}", c.max_tracking_error);
    assert!(c.max_fk_disagreement < 1e-9);
    // The drift is split by axis and the split adds up to the angle.
    let axis: Vec<f64> = json["base_attitude_drift_axis_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let norm = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - drift).abs() < 1e-9 * (1.0 + drift));
    assert!(f(&json, "max_base_attitude_drift_deg") >= drift);
    // (d) Issue 14's targets on the paper scene: the drift, integrated independently, at
    // most 1.0°; the path at most 1.10 × the shortest (the checker's own shortest path on
    // the paper's numbers typed in again, at the scene's 0.05 m per unit).
    assert!(c.integrated_drift_deg <= 1.0, "{}", c.integrated_drift_deg);
    let shortest = independent_shortest(&spacearm_tests::paper_raw()) * 0.05;
    let ratio = check_length_bound(&c, f(&json, "path_length_m"), shortest, 1.10);
    println!("paper (arm): path {ratio:.4} x the shortest {shortest:.4} m");
}

#[test]
fn the_same_check_finds_the_length_law_through_the_obstacles() {
    // Negative control: the length law tracks the same path with the point only, and the
    // independent check must see its forearm inside an obstacle (issue 13's finding).
    let scene = root().join("scenes/paper.toml");
    let (json, csv) = track(&scene, &["--objective", "length"]);
    assert_eq!(json["objective"], "length");
    let (c, required) = recompute(&scene, &csv);
    println!(
        "paper (length): independent min clearance {:.2} mm (body {}, obstacle {}, t = {:.2} s); \
         drift {:.4} deg (integrated independently {:.4})",
        c.min_clearance.0 * 1e3,
        c.min_clearance.1,
        c.min_clearance.2,
        c.min_clearance.3,
        f(&json, "base_attitude_drift_deg"),
        c.integrated_drift_deg
    );
    assert!(c.min_clearance.0 < 0.0 && c.min_clearance.0 < required);
    // The tracker reports an overlap as −radius (GJK stops at contact; the depth is not
    // needed to refuse), the reference gives the depth: both see the collision.
    let tracker = f(&json, "min_link_clearance_m");
    assert!(
        tracker < 0.0 && tracker >= c.min_clearance.0 - 1e-9,
        "{tracker}"
    );
    assert!(c.max_tracking_error <= 1e-3);
    assert!((c.integrated_drift_deg - f(&json, "base_attitude_drift_deg")).abs() < 1e-6);
}
