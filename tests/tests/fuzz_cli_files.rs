//! Fuzzing the CLI's other file loaders (issue 16): model files
//! (`host_sim::model_file::parse_model`), golden files (`host_sim::commands::verify::Golden`,
//! parsed and compared with the runs' real lines), and the byte path every loader shares
//! (`host_sim::files::read_text` through `SceneFile::load` and `load_model_file`, on
//! byte-mutated files: invalid UTF-8, NUL bytes, truncation). Never a panic; every refusal is
//! one line, exit code 2 for a bad file, 1 for a golden file whose results differ.
//!
//! Seeds: `models/srs7.toml`, `tests/golden/*.txt`, `scenes/*.toml` and the corpus
//! (`tests/fuzz-corpus/model-toml/*.toml`, `tests/fuzz-corpus/golden/*.txt`), replayed by
//! `corpus_model_and_golden_files_load_or_fail_cleanly`. Budget and seed:
//! `spacearm_tests::fuzz` (`SPACEARM_FUZZ_SECS`, `SPACEARM_FUZZ_SEED`).

use std::path::{Path, PathBuf};

use host_sim::commands::verify::Golden;
use host_sim::error::CliError;
use host_sim::model_file::{load_model_file, parse_model};
use host_sim::scene_file::SceneFile;
use spacearm_tests::cli::root;
use spacearm_tests::fuzz::{self, Budget, Report, Rng};

fn texts(dir: &str, ext: &str, corpus: &str) -> Vec<String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == ext))
                .collect()
        })
        .unwrap_or_default();
    files.extend(fuzz::corpus_files(corpus, ext));
    files.sort();
    let texts: Vec<String> = files
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .collect();
    assert!(!texts.is_empty(), "no seed files in {dir}");
    texts
}

fn model_seeds() -> Vec<String> {
    texts("models", "toml", "model-toml")
}

fn golden_seeds() -> Vec<String> {
    texts("tests/golden", "txt", "golden")
}

fn one_line(message: &str) -> Result<(), String> {
    if message.is_empty() || message.contains(['\n', '\r']) {
        return Err(format!("message is not one line: {message:?}"));
    }
    Ok(())
}

fn check(e: &CliError, codes: &[u8]) -> Result<(), String> {
    if !codes.contains(&e.code) {
        return Err(format!("exit code {} for {:?}", e.code, e.message));
    }
    one_line(&e.message)
}

fn mutated(rng: &mut Rng, seeds: &[String]) -> String {
    let mut text = rng.pick(seeds).clone();
    for _ in 0..1 + rng.below(6) {
        fuzz::mutate_text(rng, &mut text);
    }
    text
}

fn model_case(text: &str, report: &mut Report) -> Result<(), String> {
    match parse_model(text, "fuzz.toml") {
        Ok(m) => {
            report.count("model-ok");
            // A model that loads evaluates at its home pose without panicking (an error is
            // fine: the state may be singular).
            let q = spacearm_core::kinematics::JointVector::zeros();
            let _ = m
                .model
                .evaluate(&spacearm_core::kinematics::BasePose::identity(), &q);
        }
        Err(e) => {
            one_line(&e)?;
            report.count("model-refused");
        }
    }
    Ok(())
}

/// The data lines of a golden text: what the runs produced when it was blessed.
fn lines_of(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(str::to_string)
        .collect()
}

fn golden_case(text: &str, runs: &[String], seeds: u64, report: &mut Report) -> Result<(), String> {
    match Golden::parse(Path::new("fuzz.txt"), text) {
        Ok(g) => match g.compare(runs, seeds) {
            Ok(_) => report.count("golden-match"),
            Err(e) => {
                check(&e, &[1])?;
                report.count("golden-differs");
            }
        },
        Err(e) => {
            check(&e, &[2])?;
            report.count("golden-refused");
        }
    }
    Ok(())
}

/// One golden case: a mutated golden file against the runs of the original with 1..=5
/// seeds.
fn golden_mutant(rng: &mut Rng, seeds: &[String], report: &mut Report) -> Result<(), String> {
    let original = rng.pick(seeds).clone();
    let mut text = original.clone();
    for _ in 0..1 + rng.below(6) {
        fuzz::mutate_text(rng, &mut text);
    }
    let n = 1 + rng.below(5) as u64;
    let seed_of = |l: &String| l.split(' ').nth(4).and_then(|s| s.parse::<u64>().ok());
    let runs: Vec<String> = lines_of(&original)
        .into_iter()
        .filter(|l| seed_of(l).is_some_and(|s| s <= n))
        .collect();
    golden_case(&text, &runs, n, report)
}

/// Byte-level mutants of a scene or model file (`true` for a model).
fn byte_mutant(rng: &mut Rng, scenes: &[String], models: &[String]) -> (bool, Vec<u8>) {
    let model = rng.one_in(2);
    let mut data = rng
        .pick(if model { models } else { scenes })
        .clone()
        .into_bytes();
    for _ in 0..1 + rng.below(8) {
        fuzz::mutate_bytes(rng, &mut data);
    }
    (model, data)
}

/// The byte path: the scene and model loaders read the bytes themselves (size bound,
/// UTF-8), so these cases go through a real file.
fn bytes_case(path: &Path, model: bool, data: &[u8], report: &mut Report) -> Result<(), String> {
    std::fs::write(path, data).map_err(|e| e.to_string())?;
    if model {
        match load_model_file(path) {
            Ok(_) => report.count("bytes-model-ok"),
            Err(e) => {
                one_line(&e)?;
                report.count("bytes-model-refused");
            }
        }
    } else {
        match SceneFile::load(path) {
            Ok(_) => report.count("bytes-scene-ok"),
            Err(e) => {
                check(&e, &[2])?;
                let utf8 = e.message.contains("not UTF-8");
                report.count(if utf8 {
                    "bytes-not-utf8"
                } else {
                    "bytes-scene-refused"
                });
            }
        }
    }
    Ok(())
}

/// Which loader case `rng` picks: 0 model text, 1 golden text, 2 raw bytes.
fn kind(rng: &mut Rng) -> usize {
    rng.below(3)
}

#[test]
fn fuzz_cli_file_loaders_never_panic() {
    let budget = Budget::from_env();
    let (models, goldens) = (model_seeds(), golden_seeds());
    let scenes = texts("scenes", "toml", "scene-toml");
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("case.toml");
    let report = fuzz::run(
        "cli-files",
        &budget,
        |rng, report| match kind(rng) {
            0 => model_case(&mutated(rng, &models), report),
            1 => golden_mutant(rng, &goldens, report),
            _ => {
                let (model, data) = byte_mutant(rng, &scenes, &models);
                bytes_case(&path, model, &data, report)
            }
        },
        |seed| {
            let rng = &mut Rng::new(seed);
            match kind(rng) {
                0 => mutated(rng, &models).into_bytes(),
                1 => mutated(rng, &goldens).into_bytes(),
                _ => byte_mutant(rng, &scenes, &models).1,
            }
        },
    );
    report.finish("cli-files", &budget);
}

#[test]
fn corpus_model_and_golden_files_load_or_fail_cleanly() {
    let models = fuzz::corpus_files("model-toml", "toml");
    let goldens = fuzz::corpus_files("golden", "txt");
    assert!(models.len() >= 4 && goldens.len() >= 3, "corpus too small");
    let mut report = Report::default();
    for f in models {
        let text = std::fs::read_to_string(&f).expect("corpus file is UTF-8");
        model_case(&text, &mut report).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    let runs = lines_of(&std::fs::read_to_string(root().join("tests/golden/gate.txt")).unwrap());
    for f in goldens {
        let text = std::fs::read_to_string(&f).expect("corpus file is UTF-8");
        golden_case(&text, &runs, 5, &mut report)
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}
