//! Fuzzing the scene TOML loader (issue 7): `host_sim::scene_file::SceneFile::parse` on
//! mutated scene files must never panic (the model and golden loaders and the byte path of
//! every loader are fuzzed by `fuzz_cli_files.rs`); every refusal is a bad-input error (exit code 2)
//! with a one-line message. A share of the accepted files also gets its grid built and its
//! optimum planned through `host_sim::planner`, which must not panic either.
//!
//! Seeds: `scenes/*.toml`, `tests/bad-input/*.toml` and `tests/fuzz-corpus/scene-toml/*.toml`.
//! The corpus is replayed by `corpus_scene_files_load_or_fail_cleanly`. Budget and seed:
//! `spacearm_tests::fuzz` (`SPACEARM_FUZZ_SECS`, `SPACEARM_FUZZ_SEED`).

use std::path::{Path, PathBuf};

use host_sim::error::CliError;
use host_sim::planner::{self, Prepared, Request};
use host_sim::scene_file::SceneFile;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::params::{Algorithm, Heuristic, KernelKind};
use spacearm_tests::fuzz::{self, Budget, Report, Rng};

fn seed_texts() -> Vec<String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in [root.join("../scenes"), root.join("bad-input")] {
        if let Ok(d) = std::fs::read_dir(dir) {
            files.extend(
                d.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "toml")),
            );
        }
    }
    files.extend(fuzz::corpus_files("scene-toml", "toml"));
    files.sort();
    let texts: Vec<String> = files
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .collect();
    assert!(texts.len() >= 3, "no seed scene files found");
    texts
}

/// The mutated text of one case: a seed file with 1–6 edits, sometimes spliced with
/// another seed's lines.
fn generate(rng: &mut Rng, seeds: &[String]) -> String {
    let mut text = rng.pick(seeds).clone();
    if rng.one_in(8) {
        let other = rng.pick(seeds);
        let lines: Vec<&str> = other.lines().collect();
        if !lines.is_empty() {
            let a = rng.below(lines.len());
            let b = (a + 1 + rng.below(6)).min(lines.len());
            text.push('\n');
            text.push_str(&lines[a..b].join("\n"));
        }
    }
    for _ in 0..1 + rng.below(6) {
        fuzz::mutate_text(rng, &mut text);
    }
    text
}

fn check_input_error(e: &CliError) -> Result<(), String> {
    if e.code != 2 {
        return Err(format!("exit code {} for bad input: {}", e.code, e.message));
    }
    if e.message.contains('\n') || e.message.contains('\r') || e.message.is_empty() {
        return Err(format!("message is not one line: {:?}", e.message));
    }
    Ok(())
}

/// A coarse label for an error message, for the outcome counts.
fn classify(message: &str) -> &'static str {
    const KINDS: [(&str, &str); 25] = [
        ("invalid length", "array-length"),
        ("name: must be", "bad-name"),
        ("larger than", "too-large"),
        ("NaN or infinite", "non-finite"),
        ("min must be below max", "inverted-bounds"),
        ("spacing must be positive", "bad-spacing"),
        ("window is empty", "empty-window"),
        ("at most 56 offsets", "window-too-large"),
        ("must not be negative", "negative-clearance"),
        ("outside the world bounds", "out-of-bounds"),
        ("equals the goal", "start-is-goal"),
        ("not a grid point", "off-grid"),
        ("inside inflated obstacle", "in-obstacle"),
        ("exceed 2^32", "grid-too-large"),
        ("grid too large", "grid-capacity"),
        ("unreachable", "unreachable"),
        ("obstacle[", "obstacle"),
        ("aco", "aco"),
        ("workspace", "workspace"),
        ("missing field", "toml-missing-field"),
        ("unknown field", "toml-unknown-field"),
        ("invalid type", "toml-type"),
        ("duplicate key", "toml-duplicate"),
        ("expected", "toml-syntax"),
        ("invalid", "toml-invalid"),
    ];
    KINDS
        .iter()
        .find(|(needle, _)| message.contains(needle))
        .map_or("other", |(_, kind)| kind)
}

/// Loads (and sometimes plans) one text; `Ok` unless a contract is broken.
fn exercise(text: String, plan: bool, report: &mut Report) -> Result<(), String> {
    match SceneFile::parse(Path::new("fuzz.toml"), text) {
        Err(e) => {
            check_input_error(&e)?;
            let kind = classify(&e.message);
            report.count(format!("err:{kind}"));
        }
        Ok(file) => {
            report.count("parsed");
            if plan {
                match Prepared::new(file, Heuristic::Ratio) {
                    Err(e) => {
                        check_input_error(&e)?;
                        report.count("grid-refused");
                    }
                    Ok(p) => {
                        let req = Request {
                            method: Algorithm::Optimal,
                            config: ColonyConfig::classic(),
                            kernel: KernelKind::Fixed,
                            seed: 1,
                        };
                        match planner::run(&p, &req) {
                            Ok(o) if planner::path_is_valid(&p, &o) => report.count("planned"),
                            Ok(_) => return Err("optimum path is not valid".into()),
                            Err(e) => return Err(format!("optimum failed: {}", e.message)),
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

#[test]
fn fuzz_scene_toml_loader_never_panics() {
    let budget = Budget::from_env();
    let seeds = seed_texts();
    let report = fuzz::run(
        "scene-toml",
        &budget,
        |rng, report| {
            let text = generate(rng, &seeds);
            // Grid builds are far slower than parsing: plan one accepted file in 16.
            let plan = rng.one_in(16);
            exercise(text, plan, report)
        },
        |seed| generate(&mut Rng::new(seed), &seeds).into_bytes(),
    );
    report.finish("scene-toml", &budget);
}

#[test]
fn corpus_scene_files_load_or_fail_cleanly() {
    let files = fuzz::corpus_files("scene-toml", "toml");
    assert!(files.len() >= 5, "corpus too small: {files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).expect("corpus file is UTF-8");
        let mut report = Report::default();
        exercise(text, true, &mut report).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}
