//! Runs the real `host-sim` binary: the arm objective's command line (issues 13–14):
//! `--objective` and its default, the new report keys, a path the arm cannot follow clear
//! (exit 2, one line naming link, obstacle and time), bad `[objective]` tables, and model
//! files with bad collision shapes (exit 2, one line).

mod common;

use common::{paper, run};
use std::io::Write as _;
use std::process::Output;

fn json_ok(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn assert_bad(out: &Output, needles: &[&str]) -> String {
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr).trim_end().to_string();
    assert_eq!(err.lines().count(), 1, "one line: {err:?}");
    for n in needles {
        assert!(err.contains(n), "{err:?} should mention {n:?}");
    }
    err
}

fn scene_with(extra: &str, cut_workspace: bool) -> tempfile::NamedTempFile {
    let text = std::fs::read_to_string(paper()).unwrap();
    let text = if cut_workspace {
        text[..text.find("[workspace]").unwrap()].to_string()
    } else {
        text
    };
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    write!(f, "{text}\n{extra}").unwrap();
    f
}

#[test]
fn objective_defaults_follow_spec_7_and_the_arm_keys_are_reported() {
    // paper.toml has a [workspace]: arm by default.
    let v = json_ok(&run(&["track", &paper(), "--json", "--dt", "0.05"]));
    assert_eq!(v["objective"], "arm");
    for key in [
        "min_link_clearance_m",
        "required_clearance_m",
        "base_attitude_drift_deg",
        "max_base_attitude_drift_deg",
        "min_link_clearance_time_s",
    ] {
        assert!(v[key].is_f64(), "{key}: {}", v[key]);
    }
    assert!(
        v["min_link_clearance_m"].as_f64().unwrap() >= v["required_clearance_m"].as_f64().unwrap()
    );
    assert!(
        v["min_link_clearance_body"]
            .as_str()
            .unwrap()
            .starts_with("link ")
    );
    assert!(v["min_link_clearance_obstacle"].as_u64().unwrap() >= 1);
    assert_eq!(
        v["base_attitude_drift_axis_deg"].as_array().unwrap().len(),
        3
    );
    assert_eq!(v["start_posture"]["feasible"], true);
    // Without a [workspace]: length; [objective] kind overrides both ways; the flag wins.
    let bare = scene_with("", true);
    let p = bare.path().to_str().unwrap();
    let v = json_ok(&run(&["track", p, "--json", "--dt", "0.05"]));
    assert_eq!(v["objective"], "length");
    assert!(v["start_posture"].is_null() && v["arm_law"].is_null());
    let kind = scene_with("[objective]\nkind = \"length\"\n", false);
    let v = json_ok(&run(&[
        "track",
        kind.path().to_str().unwrap(),
        "--json",
        "--dt",
        "0.05",
    ]));
    assert_eq!(v["objective"], "length");
    let v = json_ok(&run(&[
        "track",
        kind.path().to_str().unwrap(),
        "--objective",
        "arm",
        "--json",
        "--dt",
        "0.05",
    ]));
    assert_eq!(v["objective"], "arm");
}

#[test]
fn a_path_the_arm_cannot_follow_clear_is_refused_naming_link_obstacle_and_time() {
    // scenes/gate.toml at the default placement: the arm law stops in front of the gate.
    let gate = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/gate.toml");
    let out = run(&[
        "track",
        gate.to_str().unwrap(),
        "--objective",
        "arm",
        "--json",
    ]);
    let err = assert_bad(
        &out,
        &["cannot stay clear of obstacle", " at t = ", "gate.toml"],
    );
    assert!(err.contains("link ") || err.contains("base "), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["error"].as_str().unwrap().contains("cannot stay clear"));
    // The length law follows the same path (and reports its links inside the obstacles).
    let v = json_ok(&run(&[
        "track",
        gate.to_str().unwrap(),
        "--objective",
        "length",
        "--json",
    ]));
    assert!(v["min_link_clearance_m"].as_f64().unwrap() < 0.0);
}

#[test]
fn bad_objective_tables_and_flags_are_refused() {
    let f = scene_with("[objective]\nkind = \"fastest\"\n", false);
    assert_bad(
        &run(&["track", f.path().to_str().unwrap()]),
        &["objective.kind", "fastest"],
    );
    let f = scene_with("[objective]\nweight = 2.0\n", false);
    assert_bad(&run(&["track", f.path().to_str().unwrap()]), &["weight"]);
    let out = run(&["track", &paper(), "--objective", "both"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn model_files_with_bad_collision_shapes_exit_2_with_one_line() {
    let reference = include_str!("../../models/srs7.toml");
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "negative_radius",
            reference.replacen("radius = 0.04 }", "radius = -0.04 }", 1),
            "collision radius of link 2 must be positive",
        ),
        (
            "nan_radius",
            reference.replacen("radius = 0.05 }", "radius = nan }", 1),
            "non-finite number in the collision shape of link 1",
        ),
        (
            "flat_base",
            reference.replacen(
                "half_extents = [1.1, 0.75, 0.425]",
                "half_extents = [1.1, 0.0, 0.425]",
                1,
            ),
            "collision box of the base",
        ),
        (
            "missing_radius",
            reference.replacen(", radius = 0.035 }", " }", 1),
            "radius",
        ),
        (
            "missing_collision",
            reference.replacen(
                "collision = { from = [0.0, 0.0, -0.04], to = [0.0, 0.0, -0.03], radius = 0.02 }\n",
                "",
                1,
            ),
            "collision",
        ),
    ];
    for (name, text, needle) in cases {
        assert_ne!(text, reference, "case {name} must change the file");
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap();
        assert_bad(&run(&["model", "--model", p, "--json"]), &[needle]);
        assert_bad(&run(&["track", &paper(), "--model", p]), &[needle]);
    }
    // And `model` prints the shapes of the reference file.
    let v = json_ok(&run(&["model", "--json"]));
    assert_eq!(v["collision"]["links"].as_array().unwrap().len(), 7);
    assert_eq!(v["collision"]["links"][1]["capsule"]["radius"], 0.04);
    assert_eq!(v["collision"]["base"]["box"]["half_extents"][0], 1.1);
    let out = run(&["model"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("collision shapes"));
}
