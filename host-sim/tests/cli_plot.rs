//! Runs the real `host-sim` binary: `plot` renders the paper scene into a temporary
//! directory (valid PNG and SVG with the expected elements), `bench --csv/--markdown`
//! write the Table-5 table, and every subcommand shares `--help` examples, `--json` and
//! `--quiet` (issue 6).

mod common;

use common::{count, paper, run};
use std::path::{Path, PathBuf};
use std::process::Output;

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn json_of(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// The colours of plot/mod.rs, as the SVG backend writes them.
const IMPROVED: &str = "#1F77B4";
const CLASSIC: &str = "#D62728";
const OPTIMAL: &str = "#2CA02C";
const SMOOTHED: &str = "#9467BD";
const OBSTACLE: &str = "#505050";

/// Checks the PNG signature and IHDR, returns (width, height).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert!(
        (5_000..1_000_000).contains(&bytes.len()),
        "{}: implausible size {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
    (w, h)
}

fn files_of(v: &serde_json::Value) -> Vec<PathBuf> {
    v["files"]
        .as_array()
        .expect("files is a list")
        .iter()
        .map(|f| PathBuf::from(f.as_str().unwrap()))
        .collect()
}

#[test]
fn plot_renders_the_paper_scene_and_convergence_as_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("plots");
    let out = run(&[
        "plot",
        &paper(),
        "--runs",
        "2",
        "--out",
        out_dir.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    ok(&out);
    let v = json_of(&out);
    let files = files_of(&v);
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "paper-scene.svg",
            "paper-scene.png",
            "paper-convergence.svg",
            "paper-convergence.png"
        ]
    );
    assert!(files.iter().all(|f| f.starts_with(&out_dir) && f.is_file()));
    assert_eq!(v["scene"], "paper");
    assert_eq!(v["runs"], 2);
    for alg in ["improved", "classic", "optimal"] {
        assert_eq!(v["paths"][alg]["valid"], true, "{alg}");
    }
    let smoothed = v["paths"]["smoothed"]["length"].as_f64().unwrap();
    assert!(smoothed <= v["paths"]["optimal"]["length"].as_f64().unwrap());
    assert!(
        v["convergence"]["improved"]["final_min"].as_f64().unwrap()
            >= v["optimum"].as_f64().unwrap() - 1e-9
    );

    // PNGs: valid, of the figures' sizes.
    let (w, h) = png_size(&out_dir.join("paper-scene.png"));
    assert_eq!(w, 1200);
    assert!((560..1200).contains(&h), "scene height {h}");
    assert_eq!(png_size(&out_dir.join("paper-convergence.png")), (900, 560));

    // Scene SVG: each path is one polyline in each of the three panels plus its legend
    // sample; each obstacle edge (3 frustums x 12) is drawn in each panel.
    let svg = std::fs::read_to_string(out_dir.join("paper-scene.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for color in [IMPROVED, CLASSIC, OPTIMAL, SMOOTHED] {
        let stroke = format!("stroke=\"{color}\"");
        assert_eq!(count(&svg, "polyline", &stroke), 3 + 1, "paths in {color}");
    }
    let edges = count(&svg, "polyline", &format!("stroke=\"{OBSTACLE}\""));
    assert_eq!(edges, 3 * 12 * 3);
    for text in [
        "improved  L =",
        "classic  L =",
        "optimal  L =",
        "smoothed  L =",
        "oblique view",
        "top view (x–y)",
        "side view (x–z)",
    ] {
        assert!(svg.contains(text), "scene SVG lacks {text:?}");
    }
    // Start and goal letters, once per panel.
    assert_eq!(svg.matches("\nS\n</text>").count(), 3);
    assert_eq!(svg.matches("\nG\n</text>").count(), 3);

    // Convergence SVG: a mean line and a legend sample per colony, a min-max band
    // (filled polygon) per colony, the optimum as a line with its legend sample.
    let svg = std::fs::read_to_string(out_dir.join("paper-convergence.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    for color in [IMPROVED, CLASSIC, OPTIMAL] {
        let stroke = format!("stroke=\"{color}\"");
        assert_eq!(count(&svg, "polyline", &stroke), 2, "lines in {color}");
    }
    for color in [IMPROVED, CLASSIC] {
        assert!(
            count(&svg, "polygon", &format!("fill=\"{color}\"")) >= 1,
            "band in {color}"
        );
    }
    for text in [
        "improved (mean, min–max)",
        "classic (mean, min–max)",
        "optimal  L =",
        "iteration",
        "best path length",
        "2 runs (seeds 1..=2)",
    ] {
        assert!(svg.contains(text), "convergence SVG lacks {text:?}");
    }
}

#[test]
fn plot_optimal_only_as_svg_writes_one_file_without_colonies() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(&[
        "plot",
        &paper(),
        "--algorithm",
        "optimal",
        "--format",
        "svg",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    ok(&out);
    let files = files_of(&json_of(&out));
    assert_eq!(files, [dir.path().join("paper-scene.svg")]);
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert_eq!(count(&svg, "polyline", &format!("stroke=\"{OPTIMAL}\"")), 4);
    assert_eq!(
        count(&svg, "polyline", &format!("stroke=\"{IMPROVED}\"")),
        0
    );
    assert!(!svg.contains("improved"));
}

#[test]
fn plot_text_output_lists_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(&[
        "plot",
        &paper(),
        "--algorithm",
        "improved",
        "--runs",
        "1",
        "--format",
        "png",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    ok(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("improved  length "), "{text}");
    for f in ["paper-scene.png", "paper-convergence.png"] {
        assert!(
            text.contains(&format!("wrote {}", dir.path().join(f).display())),
            "{text}"
        );
        png_size(&dir.path().join(f));
    }
    assert!(!dir.path().join("paper-scene.svg").exists());
}

#[test]
fn plot_into_a_file_is_bad_input() {
    let file = tempfile::NamedTempFile::new().unwrap();
    let out = run(&[
        "plot",
        &paper(),
        "--algorithm",
        "optimal",
        "--out",
        file.path().to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr.clone()).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("cannot create"), "{err}");
    assert!(json_of(&out)["error"].is_string());
}

#[test]
fn plot_of_a_missing_scene_is_bad_input() {
    let out = run(&["plot", "no/such/scene.toml", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        json_of(&out)["error"]
            .as_str()
            .unwrap()
            .contains("cannot read")
    );
}

#[test]
fn bench_writes_the_table_as_csv_and_markdown() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t5.csv");
    let md = dir.path().join("t5.md");
    let out = run(&[
        "bench",
        &paper(),
        "--runs",
        "2",
        "--quiet",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--markdown",
        md.to_str().unwrap(),
    ]);
    ok(&out);
    let v = json_of(&out);
    let csv = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "algorithm,mean,best,worst,std,optimal_share,ms_per_run"
    );
    assert_eq!(lines.len(), 4, "{csv}");
    let row = |name: &str| -> Vec<f64> {
        let l = lines
            .iter()
            .find(|l| l.starts_with(&format!("{name},")))
            .unwrap();
        l.split(',').skip(1).map(|x| x.parse().unwrap()).collect()
    };
    // CSV numbers are the JSON numbers, in full precision.
    let improved = row("improved");
    assert_eq!(
        improved[0],
        v["algorithms"]["improved"]["mean"].as_f64().unwrap()
    );
    assert_eq!(
        improved[1],
        v["algorithms"]["improved"]["min"].as_f64().unwrap()
    );
    assert_eq!(
        improved[4],
        v["algorithms"]["improved"]["optimal_share"]
            .as_f64()
            .unwrap()
    );
    assert_eq!(
        row("classic")[2],
        v["algorithms"]["classic"]["max"].as_f64().unwrap()
    );
    assert_eq!(row("optimum")[0], v["optimum"].as_f64().unwrap());

    let md = std::fs::read_to_string(&md).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    assert_eq!(lines.len(), 5, "{md}");
    assert_eq!(
        lines[0],
        "| algorithm | mean | best | worst | std | optimal | ms/run |"
    );
    assert_eq!(lines[1], "|:--|--:|--:|--:|--:|--:|--:|");
    for (l, name) in lines[2..].iter().zip(["improved", "classic", "optimum"]) {
        assert!(
            l.starts_with(&format!("| {name} | ")) && l.ends_with(" |"),
            "{l}"
        );
    }
}

#[test]
fn bench_into_an_unwritable_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("missing-dir/t5.csv");
    let out = run(&[
        "bench",
        &paper(),
        "--runs",
        "1",
        "-q",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
}

#[test]
fn every_subcommand_has_help_with_examples() {
    for cmd in ["plan", "bench", "plot", "verify", "model", "kinematics"] {
        let out = run(&[cmd, "--help"]);
        ok(&out);
        let help = String::from_utf8(out.stdout).unwrap();
        assert!(help.contains("Examples:"), "{cmd} --help has no examples");
        assert!(help.contains(&format!("host-sim {cmd}")), "{cmd} examples");
        assert!(
            help.contains("--json") && help.contains("--quiet"),
            "{cmd}: --json/--quiet"
        );
    }
    let out = run(&["--help"]);
    ok(&out);
    let help = String::from_utf8(out.stdout).unwrap();
    assert!(help.contains("Exit codes") && help.contains("plot"));
}

#[test]
fn json_and_quiet_work_on_the_model_commands() {
    let out = run(&["model", "--json", "--quiet"]);
    ok(&out);
    assert_eq!(json_of(&out)["dh"].as_array().unwrap().len(), 7);
    let out = run(&["kinematics", "--q", "0,0.5,0,1,0,0.5,0", "-q", "--json"]);
    ok(&out);
    assert!(json_of(&out)["Jstar"].is_array());
    // A usage error is bad input, with the JSON error object under --json.
    let out = run(&["kinematics", "--q", "1,2", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(json_of(&out)["error"].is_string());
}
