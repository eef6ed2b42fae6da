//! Runs the real `host-sim` binary: `plan`, `bench` and `verify` output contracts (SPEC §7),
//! and the bad-input cases of issue 2 (exit code 2, one line naming file, line and field).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn paper() -> PathBuf {
    root().join("scenes/paper.toml")
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run host-sim")
}

fn json_of(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[test]
fn plan_json_has_the_spec_keys_and_a_valid_path() {
    let out = run(&[
        "plan",
        paper().to_str().unwrap(),
        "--objective",
        "length",
        "--seed",
        "3",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    for key in [
        "scene",
        "algorithm",
        "seed",
        "path",
        "length",
        "valid",
        "best_iteration",
        "history",
        "hash",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["scene"], "paper");
    assert_eq!(v["algorithm"], "improved");
    assert_eq!(v["seed"], 3);
    assert_eq!(v["valid"], true);
    let path = v["path"].as_array().unwrap();
    assert_eq!(path.len(), 21);
    assert_eq!(path[0], serde_json::json!([1.0, 4.0, 2.0]));
    assert_eq!(path[20], serde_json::json!([21.0, 14.0, 1.0]));
    let hist = v["history"].as_array().unwrap();
    assert_eq!(hist.len(), 100);
    let last = hist.last().unwrap().as_f64().unwrap();
    assert_eq!(last, v["length"].as_f64().unwrap());
    assert!(hist.windows(2).all(|w| w[1].as_f64() <= w[0].as_f64()));
    assert_eq!(v["hash"].as_str().unwrap().len(), 16);
    assert_eq!(v["objective"], "length");
    assert!(v.get("arm_prediction").is_none());
}

#[test]
fn plan_defaults_to_the_arm_objective_on_a_placed_scene_and_says_it_predicts() {
    // scenes/paper.toml has a [workspace] table: SPEC §7's default is the arm objective.
    let out = run(&["plan", paper().to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    assert_eq!(v["objective"], "arm");
    assert_eq!(v["valid"], true);
    let p = &v["arm_prediction"];
    assert_eq!(p["predicted"], true);
    for key in [
        "base_attitude_drift_deg",
        "max_base_attitude_drift_deg",
        "min_link_clearance_m",
    ] {
        assert!(p[key].is_f64(), "{key}: {p}");
    }
    let axis: Vec<f64> = p["base_attitude_drift_axis_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let norm = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    let drift = p["base_attitude_drift_deg"].as_f64().unwrap();
    assert!(
        (norm - drift).abs() < 1e-6 * (1.0 + drift),
        "{axis:?} vs {drift}"
    );
    // Within the length bound of the shortest path (the grid optimum, which the comparison
    // reports on its own: the DP there is solved again, apart from the planner's).
    let bound = v["arm_weights"]["length_bound"].as_f64().unwrap();
    let length_m = v["length"].as_f64().unwrap() * 0.05;
    let shortest_m = v["arm_planner"]["shortest_length_m"].as_f64().unwrap();
    assert!(
        length_m <= bound * shortest_m + 1e-12,
        "{length_m} vs {shortest_m}"
    );
    let rows = v["arm_comparison"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let optimum = rows
        .iter()
        .find(|r| r["planner"] == "shortest (grid optimum)")
        .and_then(|r| r["length_m"].as_f64())
        .unwrap();
    assert!(
        (optimum - shortest_m).abs() < 1e-9,
        "{optimum} vs {shortest_m}"
    );
    let ratio = v["arm_planner"]["length_ratio_to_shortest"]
        .as_f64()
        .unwrap();
    assert!((ratio - length_m / shortest_m).abs() < 1e-9, "{ratio}");
    assert!(rows.iter().any(|r| r["planner"] == "additive DP"));
    // --smooth is a length-objective option.
    let out = run(&["plan", paper().to_str().unwrap(), "--smooth"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn plan_optimal_is_the_grid_optimum_and_plans_are_repeatable() {
    let out = run(&[
        "plan",
        paper().to_str().unwrap(),
        "--objective",
        "length",
        "--algorithm",
        "optimal",
        "--json",
    ]);
    let v = json_of(&out);
    let len = v["length"].as_f64().unwrap();
    assert_eq!((len * 1e4).round(), 244_600.0);
    assert_eq!(v["history"], serde_json::json!([]));
    assert_eq!(v["best_iteration"], 0);
    // The same command twice: the same bits.
    let scene = paper();
    let args = [
        "plan",
        scene.to_str().unwrap(),
        "--objective",
        "length",
        "--algorithm",
        "classic",
        "--seed",
        "9",
        "--json",
    ];
    let (a, b) = (run(&args), run(&args));
    assert_eq!(json_of(&a)["hash"], json_of(&b)["hash"]);
    assert!(json_of(&a)["length"].as_f64().unwrap() >= len);
}

#[test]
fn readable_plan_prints_path_length_and_hash() {
    let out = run(&["plan", paper().to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for word in ["length", "hash", "path", "(1, 4, 2)", "(21, 14, 1)"] {
        assert!(text.contains(word), "missing {word} in\n{text}");
    }
}

#[test]
fn bench_json_has_the_spec_keys() {
    let out = run(&["bench", paper().to_str().unwrap(), "--runs", "4", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    assert_eq!(v["runs"], 4);
    let opt = v["optimum"].as_f64().unwrap();
    for alg in ["improved", "classic"] {
        let s = &v["algorithms"][alg];
        for key in ["mean", "min", "max", "std", "optimal_share", "mean_time_ms"] {
            assert!(s.get(key).is_some(), "{alg} misses {key}");
        }
        assert!(s["min"].as_f64().unwrap() >= opt - 1e-9);
        assert!(s["min"].as_f64() <= s["mean"].as_f64() && s["mean"].as_f64() <= s["max"].as_f64());
    }
}

/// `bench` reports iterations run and time to best; the robust preset's stopping rule ends
/// runs early (its best is found at once on the paper scene), and `--stop-after 0` runs them
/// to the end with the same lengths.
#[test]
fn bench_reports_convergence_and_the_stopping_rule_stops() {
    let scene = paper();
    let scene = scene.to_str().unwrap();
    let bench = |extra: &[&str]| {
        let mut args = vec![
            "bench", scene, "--runs", "3", "--preset", "robust", "--json",
        ];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        json_of(&out)
    };
    let stop = bench(&[]);
    let full = bench(&["--stop-after", "0"]);
    let c = &stop["convergence"]["improved"];
    let (its, found) = (
        c["mean_iterations"].as_f64().unwrap(),
        c["mean_best_iteration"].as_f64().unwrap(),
    );
    assert_eq!(
        its,
        found + 61.0,
        "the stop comes 60 iterations after the best"
    );
    assert!(c["mean_time_to_best_ms"].as_f64().unwrap() > 0.0);
    assert!(c["mean_restarts"].as_f64().unwrap() >= 1.0);
    assert_eq!(full["convergence"]["improved"]["mean_iterations"], 100.0);
    assert_eq!(full["convergence"]["classic"]["mean_iterations"], 100.0);
    assert_eq!(
        stop["algorithms"]["improved"]["mean"],
        full["algorithms"]["improved"]["mean"]
    );
}

/// The paper scene with one line replaced (or removed when `to` is empty).
fn variant(from: &str, to: &str) -> tempfile::NamedTempFile {
    let text = std::fs::read_to_string(paper()).unwrap();
    assert!(
        text.contains(from),
        "fixture line {from:?} not in paper.toml"
    );
    let f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    std::fs::write(f.path(), text.replacen(from, to, 1)).unwrap();
    f
}

fn line_of(file: &Path, needle: &str) -> usize {
    let text = std::fs::read_to_string(file).unwrap();
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle")
        + 1
}

/// Exit code 2, one line on stderr that names the file, and contains every `words`.
fn assert_bad(file: &Path, words: &[&str]) {
    for json in [false, true] {
        let mut args = vec!["plan", file.to_str().unwrap()];
        if json {
            args.push("--json");
        }
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "exit code for {words:?}");
        let err = String::from_utf8(out.stderr.clone()).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        assert!(
            err.contains(file.file_name().unwrap().to_str().unwrap()),
            "{err}"
        );
        for w in words {
            assert!(err.contains(w), "{err:?} should contain {w:?}");
        }
        if json {
            assert!(json_of(&out)["error"].is_string());
        } else {
            assert!(out.stdout.is_empty());
        }
    }
}

#[test]
fn bad_scene_files_exit_2_with_a_located_one_line_message() {
    let f = variant("goal = [21.0, 14.0, 1.0]\n", "");
    let l = line_of(f.path(), "[grid]");
    assert_bad(f.path(), &["missing field `goal`", &format!(":{l}:")]);
    let f = variant("start = [1.0, 4.0, 2.0]", "start = [1.5, 4.0, 2.0]");
    let l = line_of(f.path(), "start =");
    assert_bad(f.path(), &["grid.start", &format!(":{l}:"), "grid point"]);
    let f = variant("goal = [21.0, 14.0, 1.0]", "goal = [21.0, 14.0, 30.0]");
    assert_bad(f.path(), &["grid.goal", "outside the world bounds"]);
    let f = variant(
        "vertices = [[4,4,1],[4,8,1],[8,4,1],[8,8,1],[5,5,4],[7,5,4],[5,7,4],[7,7,4]]",
        "vertices = [[4,4,1],[4,8,1],[8,4,1]]",
    );
    let l = line_of(f.path(), "vertices = [[4,4,1],[4,8,1],[8,4,1]]");
    assert_bad(
        f.path(),
        &[
            "obstacle[0]",
            "fewer than 4 vertices",
            &format!(":{}:", l - 1),
        ],
    );
    let f = variant("clearance = 0.3", "clearance = nan");
    assert_bad(f.path(), &["grid.clearance", "NaN"]);
    let f = variant("window = [3, 3]", "window = [0, 3]");
    assert_bad(f.path(), &["grid.window", "empty"]);
    let f = variant("window = [3, 3]", "window = []");
    assert_bad(f.path(), &["window"]);
    let f = variant("spacing = [1.0, 1.0, 1.0]", "spacing = [0.05, 0.05, 0.05]");
    assert_bad(f.path(), &["grid too large", "grid.spacing"]);
    let f = variant("main_axis = \"x\"", "main_axis = \"y\"");
    assert_bad(f.path(), &["main_axis"]);
}

#[test]
fn start_inside_an_obstacle_and_an_unreachable_goal_are_refused() {
    // Start inside an obstacle: put an obstacle around the start.
    let text = std::fs::read_to_string(paper()).unwrap()
        + "[[obstacle]]\nvertices = [[0.5,3.5,1.5],[1.5,3.5,1.5],[0.5,4.5,1.5],[1.5,4.5,1.5],[0.5,3.5,2.5],[1.5,3.5,2.5],[0.5,4.5,2.5],[1.5,4.5,2.5]]\n";
    let f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    std::fs::write(f.path(), text).unwrap();
    assert_bad(f.path(), &["grid.start", "obstacle[3]"]);
    // A wall across the whole box in front of the goal: unreachable.
    let text = std::fs::read_to_string(paper()).unwrap()
        + "[[obstacle]]\nvertices = [[19.5,-1,0],[20.5,-1,0],[19.5,21,0],[20.5,21,0],[19.5,-1,12],[20.5,-1,12],[19.5,21,12],[20.5,21,12]]\n";
    let f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    std::fs::write(f.path(), text).unwrap();
    assert_bad(f.path(), &["grid.goal", "unreachable"]);
}

#[test]
fn verify_blesses_then_detects_a_changed_result() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    std::fs::copy(root().join("scenes/gate.toml"), scenes.join("gate.toml")).unwrap();
    let golden = dir.path().join("golden");
    let args = |extra: &[&str]| {
        let mut v = vec![
            "verify".to_string(),
            "--scenes".into(),
            scenes.to_str().unwrap().into(),
            "--golden".into(),
            golden.to_str().unwrap().into(),
            "--seeds".into(),
            "2".into(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let missing = bin().args(args(&[])).output().unwrap();
    assert_eq!(missing.status.code(), Some(1), "no golden file yet");
    assert!(bin().args(args(&["--bless"])).status().unwrap().success());
    assert!(bin().args(args(&[])).status().unwrap().success());
    let file = golden.join("gate.txt");
    let text = std::fs::read_to_string(&file).unwrap();
    let line = text
        .lines()
        .find(|l| l.contains(" classic "))
        .unwrap()
        .to_string();
    let mut parts: Vec<&str> = line.split(' ').collect();
    let bad_hash = "0000000000000000";
    *parts.last_mut().unwrap() = bad_hash;
    std::fs::write(&file, text.replacen(&line, &parts.join(" "), 1)).unwrap();
    let changed = bin().args(args(&[])).output().unwrap();
    assert_eq!(changed.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&changed.stderr).contains("result changed"));
}
