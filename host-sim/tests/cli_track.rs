//! Runs the real `host-sim` binary: `track` output contract (SPEC §7, issue 5), the CSV
//! trajectory, and bad input (a scene beyond reach, a bad `[workspace]` table): exit code 2
//! with one line.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn paper() -> PathBuf {
    root().join("scenes/paper.toml")
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .args(args)
        .output()
        .expect("run host-sim")
}

fn paper_with_workspace(table: &str) -> tempfile::NamedTempFile {
    let text = std::fs::read_to_string(paper()).unwrap();
    let cut = text
        .find("[workspace]")
        .expect("paper.toml has [workspace]");
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    write!(f, "{}{table}", &text[..cut]).unwrap();
    f
}

fn assert_bad_input(out: &Output, needle: &str) {
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(err.contains(needle), "{err:?} should mention {needle:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON error object");
    assert!(v["error"].as_str().unwrap().contains(needle));
}

#[test]
fn track_json_has_the_spec_keys_meets_the_targets_and_writes_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("track.csv");
    let out = run(&[
        "track",
        paper().to_str().unwrap(),
        "--algorithm",
        "optimal",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim_end().lines().count(), 1, "one JSON object");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "max_position_error_m",
        "final_position_error_m",
        "base_attitude_drift_deg",
        "min_joint_limit_margin_deg",
        "max_momentum_residual",
    ] {
        assert!(v[key].is_f64(), "{key}: {}", v[key]);
    }
    let samples = v["samples"].as_u64().expect("samples is an integer");
    assert!(v["max_position_error_m"].as_f64().unwrap() <= 1e-3);
    assert!(v["final_position_error_m"].as_f64().unwrap() <= 1e-4);
    assert!(v["max_momentum_residual"].as_f64().unwrap() <= 1e-9);
    assert!(v["min_joint_limit_margin_deg"].as_f64().unwrap() > 0.0);
    assert!(v["base_attitude_drift_deg"].as_f64().unwrap() > 0.0);
    assert_eq!(v["workspace"]["explicit"], true);
    assert_eq!(v["waypoints"].as_array().unwrap().len(), 21);
    let rows = std::fs::read_to_string(&csv).unwrap();
    let mut lines = rows.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    // SPEC §7: the fixed columns first; columns may be added after them.
    let fixed = 1 + 7 + 7 + 7 + 3 + 3 + 3;
    assert!(header.len() >= fixed, "{header:?}");
    assert_eq!(
        header.get(fixed - 3..fixed),
        Some(&["error", "manipulability", "lambda2"][..])
    );
    assert!(header.contains(&"base_qw") && header.contains(&"ref_x") && header.contains(&"ee_z"));
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len() as u64, samples);
    assert!(body.iter().all(|l| {
        l.split(',').count() == header.len()
            && l.split(',')
                .all(|x| x.parse::<f64>().is_ok_and(f64::is_finite))
    }));
}

#[test]
fn track_text_names_every_figure() {
    let out = run(&[
        "track",
        paper().to_str().unwrap(),
        "--algorithm",
        "optimal",
        "--speed",
        "0.2",
        "--hold",
        "0.2",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for word in [
        "workspace",
        "initial q",
        "error",
        "limit margin",
        "attitude drift",
        "momentum",
    ] {
        assert!(text.contains(word), "{word} missing from:\n{text}");
    }
}

#[test]
fn scene_beyond_reach_is_refused_with_exit_2() {
    // The paper scene at 1 m per unit: the path is ~20 m long, far beyond the 3.16 m reach.
    let f = paper_with_workspace("[workspace]\nscale = 1.0\norigin = [0.0, 0.0, 0.0]\n");
    let out = run(&["track", f.path().to_str().unwrap(), "--json"]);
    assert_bad_input(&out, "beyond reach");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("{}:", f.path().display())), "{err}");
}

#[test]
fn bad_workspace_tables_are_refused_with_exit_2() {
    let mirror = "[workspace]\nscale = 0.05\norigin = [2.05, -0.55, 0.55]\n\
                  rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]\n";
    let f = paper_with_workspace(mirror);
    assert_bad_input(
        &run(&["track", f.path().to_str().unwrap(), "--json"]),
        "rotation",
    );
    let f = paper_with_workspace("[workspace]\nscale = -0.05\norigin = [2.05, -0.55, 0.55]\n");
    assert_bad_input(
        &run(&["track", f.path().to_str().unwrap(), "--json"]),
        "scale",
    );
    let f =
        paper_with_workspace("[workspace]\nscale = 0.05\norigin = [2.05, -0.55, 0.55]\nspin = 1\n");
    assert_bad_input(
        &run(&["track", f.path().to_str().unwrap(), "--json"]),
        "spin",
    );
    // A scene without [workspace] still plans and tracks (default placement).
    let f = paper_with_workspace("");
    let out = run(&["plan", f.path().to_str().unwrap(), "--algorithm", "optimal"]);
    assert!(out.status.success());
}

#[test]
fn bad_tracking_options_are_refused_with_exit_2() {
    let p = paper();
    let scene = p.to_str().unwrap();
    assert_bad_input(&run(&["track", scene, "--speed", "0", "--json"]), "--speed");
    assert_bad_input(
        &run(&["track", scene, "--reach-fraction", "1.5", "--json"]),
        "--reach-fraction",
    );
}
