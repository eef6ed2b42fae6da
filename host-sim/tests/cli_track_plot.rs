//! Runs the real `host-sim` binary: `track --plot DIR` draws joint angles, end-effector error,
//! base attitude and link clearance over time (issues 6, 13, 14; the other objective's run
//! dashed for comparison) as a valid PNG and an SVG with the expected elements,
//! deterministically; `--format` picks the files and needs `--plot`.

mod common;

use common::{count, paper, run};
use std::path::{Path, PathBuf};
use std::process::Output;

fn ok(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

fn plots_of(v: &serde_json::Value) -> Vec<PathBuf> {
    v["plots"]
        .as_array()
        .expect("plots is a list")
        .iter()
        .map(|f| PathBuf::from(f.as_str().unwrap()))
        .collect()
}

/// The colours of plot/track.rs, as the SVG backend writes them.
const JOINTS: [&str; 7] = [
    "#1F77B4", "#FF7F0E", "#2CA02C", "#D62728", "#9467BD", "#8C564B", "#E377C2",
];
const ERROR: &str = "#17BECF";
const ATTITUDE: &str = "#1E1E1E";
const LIMIT: &str = "#7F7F7F";

/// Longest `points` list (as number of points) among the `<polyline>`s with `attr`.
fn longest(svg: &str, attr: &str) -> usize {
    svg.split("<polyline ")
        .skip(1)
        .filter_map(|rest| rest.split('>').next())
        .filter(|a| a.contains(attr))
        .filter_map(|a| a.split("points=\"").nth(1)?.split('"').next())
        .map(|p| p.split_whitespace().count())
        .max()
        .unwrap_or(0)
}

/// Text contents of the SVG's `<text>` elements.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|rest| rest.split_once('>')?.1.split("</text>").next())
        .map(|t| t.trim().to_string())
        .collect()
}

#[test]
fn track_plot_writes_a_png_and_an_svg_with_every_curve_axis_and_legend() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("plots");
    let v = ok(&run(&[
        "track",
        &paper(),
        "--plot",
        out_dir.to_str().unwrap(),
        "--json",
        "--quiet",
    ]));
    let files = plots_of(&v);
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["paper-track.svg", "paper-track.png"]);
    assert!(files.iter().all(|f| f.starts_with(&out_dir) && f.is_file()));

    // PNG: signature, IHDR size, IEND, plausible byte count.
    let png = std::fs::read(&files[1]).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&png[12..16], b"IHDR");
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((w, h), (1100, 1520));
    assert_eq!(&png[png.len() - 8..png.len() - 4], b"IEND");
    assert!(
        (10_000..200_000).contains(&png.len()),
        "{} bytes",
        png.len()
    );

    // SVG: one curve per joint, the error curve, the attitude curve (each colour once in
    // the plot and once in its legend), thinned but long; the limit drawn dashed.
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("width=\"1100\"") && svg.contains("height=\"1520\""));
    let samples = v["samples"].as_u64().unwrap() as usize;
    for (j, c) in JOINTS.iter().enumerate() {
        let stroke = format!("stroke=\"{c}\"");
        assert_eq!(count(&svg, "polyline", &stroke), 2, "q{}: {c}", j + 1);
        let n = longest(&svg, &stroke);
        assert!(
            (500..=2000.min(2 * samples)).contains(&n),
            "q{}: {n}",
            j + 1
        );
    }
    for (what, c) in [("error", ERROR), ("attitude", ATTITUDE)] {
        let stroke = format!("stroke=\"{c}\"");
        assert_eq!(count(&svg, "polyline", &stroke), 2, "{what}");
        assert!(longest(&svg, &stroke) >= 500, "{what}");
    }
    // Dashes of the +120° pitch limit (and of its legend entry).
    assert!(count(&svg, "polyline", &format!("stroke=\"{LIMIT}\"")) > 10);

    let t = texts(&svg);
    let has = |s: &str| t.iter().any(|x| x == s);
    let contains = |s: &str| t.iter().any(|x| x.contains(s));
    for q in ["q1", "q2", "q3", "q4", "q5", "q6", "q7"] {
        assert!(has(q), "legend {q}: {t:?}");
    }
    for s in [
        "joint limit",
        "|x_ref − x|",
        "drift angle",
        "rotation vector x",
        "rotation vector y",
        "rotation vector z",
        "joint angles",
        "time (s)",
        "joint angle (deg)",
        "position error (m, log)",
        "base attitude (deg)",
        "hold",
        "clearance (mm)",
        "this run",
        "length law",
        "required",
    ] {
        assert!(has(s), "text {s:?}: {t:?}");
    }
    assert_eq!(t.iter().filter(|x| *x == "time (s)").count(), 4);
    for s in [
        "limit +120° (q2, q4, q6)",
        "end-effector position error (max ",
        "base attitude drift from the initial attitude (max ",
        "paper: tracking the improved path (seed 1) with the arm law",
        "smallest link-to-obstacle clearance (min ",
        "length law (max ",
        "1e-7",
    ] {
        assert!(contains(s), "text containing {s:?}: {t:?}");
    }
}

/// `track --plot DIR --format FORMAT` at a 0.05 s control period (5x fewer samples: keeps
/// the debug-built runs short); the files written.
fn coarse_plot(dir: &Path, format: &str) -> Vec<PathBuf> {
    plots_of(&ok(&run(&[
        "track",
        &paper(),
        "--dt",
        "0.05",
        "--plot",
        dir.to_str().unwrap(),
        "--format",
        format,
        "--json",
        "-q",
    ])))
}

#[test]
fn track_plot_format_picks_the_files_needs_plot_and_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let files = coarse_plot(dir.path(), "png");
    assert_eq!(files.len(), 1);
    assert!(files[0].ends_with("paper-track.png"));
    assert!(!dir.path().join("paper-track.svg").exists());

    // The same run draws the same SVG bytes.
    let svgs: Vec<Vec<u8>> = ["a", "b"]
        .iter()
        .map(|sub| {
            let files = coarse_plot(&dir.path().join(sub), "svg");
            assert_eq!(files.len(), 1);
            assert!(files[0].ends_with("paper-track.svg"));
            std::fs::read(&files[0]).unwrap()
        })
        .collect();
    assert!(svgs[0].len() > 10_000);
    assert_eq!(svgs[0], svgs[1], "same input, same SVG bytes");

    let out = run(&["track", &paper(), "--format", "svg"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.contains("--plot"), "{err:?}");
}

#[test]
fn track_plot_into_an_unwritable_place_is_bad_input() {
    let file = tempfile::NamedTempFile::new().unwrap();
    // A directory path below a regular file cannot be created.
    let dir = file.path().join("sub");
    let out = run(&["track", &paper(), "--plot", dir.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON error object");
    assert!(v["error"].as_str().unwrap().contains("cannot create"));
}
