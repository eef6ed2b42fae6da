//! Runs the real `host-sim` binary: JSON keys and shapes of `model` and `kinematics`
//! (SPEC section 7), and exit code 2 with one-line errors for bad input.

use std::process::{Command, Output};

use serde_json::Value;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .args(args)
        .current_dir(std::env::temp_dir())
        .output()
        .expect("host-sim runs")
}

fn json_ok(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "one JSON object on one line"
    );
    serde_json::from_str(&text).expect("stdout is JSON")
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
    k.sort();
    k
}

fn shape(v: &Value) -> (usize, usize) {
    let rows = v.as_array().expect("rows");
    let cols = rows[0].as_array().expect("row").len();
    assert!(
        rows.iter()
            .all(|r| r.as_array().map(Vec::len) == Some(cols))
    );
    assert!(
        rows.iter()
            .flat_map(|r| r.as_array().unwrap())
            .all(Value::is_f64)
    );
    (rows.len(), cols)
}

fn assert_bad_input(args: &[&str], needle: &str) {
    let out = run(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8(out.stderr).expect("utf-8");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one-line reason, got {err:?}"
    );
    assert!(err.contains(needle), "{err:?} should mention {needle:?}");
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    if args.contains(&"--json") {
        let v: Value = serde_json::from_str(&stdout).expect("error JSON");
        assert_eq!(keys(&v), ["error"]);
    } else {
        assert!(stdout.is_empty());
    }
}

#[test]
fn kinematics_json_has_the_spec_keys_and_shapes() {
    let v = json_ok(&[
        "kinematics",
        "--q",
        "0.3,-0.7,0.5,1.1,-0.4,0.9,0.2",
        "--base-pos",
        "1,-2,0.5",
        "--base-quat",
        "0.9238795,0,0.3826834,0",
        "--json",
    ]);
    assert_eq!(
        keys(&v),
        [
            "Hb",
            "Hbm",
            "Jb",
            "Jm",
            "Jstar",
            "R_e",
            "base_twist_per_qdot",
            "r_e"
        ]
    );
    assert_eq!(v["r_e"].as_array().map(Vec::len), Some(3));
    assert_eq!(shape(&v["R_e"]), (3, 3));
    assert_eq!(shape(&v["Jm"]), (6, 7));
    assert_eq!(shape(&v["Jb"]), (6, 6));
    assert_eq!(shape(&v["Hb"]), (6, 6));
    assert_eq!(shape(&v["Hbm"]), (6, 7));
    assert_eq!(shape(&v["Jstar"]), (6, 7));
    assert_eq!(shape(&v["base_twist_per_qdot"]), (6, 7));
    // Hb's top-left block is the total mass (Table 2 sums to 1255.981 kg).
    assert!((v["Hb"][0][0].as_f64().unwrap() - 1255.981).abs() < 1e-9);
}

#[test]
fn kinematics_at_zero_stretches_the_arm_along_the_base_z_axis() {
    let v = json_ok(&["kinematics", "--q", "0,0,0,0,0,0,0", "--json"]);
    let r: Vec<f64> = v["r_e"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // 0.425 (mount) + 0.13 + 1.62 + 1.46 + 0.08 along z.
    assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12);
    assert!((r[2] - 3.715).abs() < 1e-12, "r_e = {r:?}");
}

#[test]
fn model_json_has_the_spec_schema() {
    let v = json_ok(&["model", "--json"]);
    for k in ["dh", "base_to_joint1", "base", "links", "tool"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let dh = v["dh"].as_array().unwrap();
    assert_eq!(dh.len(), 7);
    for row in dh {
        assert_eq!(keys(row), ["a", "alpha", "d", "theta_offset"]);
    }
    let alpha: Vec<f64> = dh.iter().map(|r| r["alpha"].as_f64().unwrap()).collect();
    let h = core::f64::consts::FRAC_PI_2;
    for (a, want) in alpha.iter().zip([0.0, -h, h, -h, h, -h, h]) {
        assert!((a - want).abs() < 1e-15);
    }
    assert_eq!(keys(&v["base_to_joint1"]), ["position", "rotation"]);
    assert_eq!(shape(&v["base_to_joint1"]["rotation"]), (3, 3));
    assert_eq!(keys(&v["base"]), ["inertia", "mass"]);
    assert_eq!(shape(&v["base"]["inertia"]), (3, 3));
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 7);
    for l in links {
        assert_eq!(keys(l), ["com", "inertia", "mass"]);
        assert_eq!(shape(&l["inertia"]), (3, 3));
        assert_eq!(l["com"].as_array().map(Vec::len), Some(3));
    }
    assert_eq!(v["tool"].as_array().map(Vec::len), Some(3));
}

#[test]
fn readable_output_without_json() {
    let out = run(&["kinematics", "--q", "0.1,0.2,0.3,0.4,0.5,0.6,0.7"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for label in ["r_e", "Jm", "Hb", "Hbm", "Jstar", "base twist per qdot"] {
        assert!(text.contains(label), "missing {label}");
    }
    let out = run(&["model"]);
    assert!(out.status.success());
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("modified DH")
    );
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_bad_input(
        &["kinematics", "--q", "1,2,3", "--json"],
        "7 comma-separated values, got 3",
    );
    assert_bad_input(&["kinematics", "--q", "1,2,3"], "got 3");
    assert_bad_input(
        &["kinematics", "--q", "0,0,0,nan,0,0,0", "--json"],
        "not a finite number",
    );
    assert_bad_input(
        &[
            "kinematics",
            "--q",
            "0,0,0,0,0,0,0",
            "--base-quat",
            "1,1,0,0",
        ],
        "unit",
    );
    assert_bad_input(&["kinematics", "--json"], "--q");
    assert_bad_input(
        &["model", "--model", "/nonexistent/x.toml", "--json"],
        "cannot read",
    );
}

#[test]
fn bad_model_files_exit_2_with_one_line() {
    let reference = include_str!("../../models/srs7.toml");
    let dir = std::env::temp_dir().join(format!("host-sim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "negative_mass",
            reference.replacen("mass = 3.692", "mass = -3.692", 1),
            "mass of link 1",
        ),
        (
            "paper_b6",
            reference.replacen(
                "inertia = [0.046, 0.024, 0.024]",
                "inertia = [0.066, 0.004, 0.004]",
                1,
            ),
            "inertia of link 6 is not physical",
        ),
        ("syntax", reference.replacen("[base]", "[base", 1), "line "),
        (
            "six_joints",
            reference.replacen("[[joint]] # 7", "[[ignored]] # 7", 1),
            "unknown field",
        ),
        (
            "bad_limits",
            reference.replacen("lower_deg = -120.0", "lower_deg = 130.0", 1),
            "limits",
        ),
    ];
    for (name, text, needle) in cases {
        assert_ne!(text, reference, "case {name} must change the file");
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap();
        assert_bad_input(&["model", "--model", p, "--json"], needle);
        assert_bad_input(
            &["kinematics", "--q", "0,0,0,0,0,0,0", "--model", p],
            needle,
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
