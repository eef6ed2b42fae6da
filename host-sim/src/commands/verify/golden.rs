//! Golden files: one line per run, `heuristic method kernel preset seed length hash`,
//! matched by what ran (the first five fields), not by position.

use crate::error::CliError;
use crate::files;
use crate::limits::MAX_GOLDEN_BYTES;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A golden line split into its key (the first five fields: what ran), its result (length
/// and hash) and its seed.
fn split_line(line: &str) -> Option<(String, String, u64)> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    let [h, m, k, p, seed, length, hash] = fields.as_slice() else {
        return None;
    };
    let seed: u64 = seed.parse().ok()?;
    Some((
        format!("{h} {m} {k} {p} {seed}"),
        format!("{length} {hash}"),
        seed,
    ))
}

/// A parsed golden file: each run's key with its line number, result and seed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Golden {
    path: PathBuf,
    entries: BTreeMap<String, (usize, String, u64)>,
}

impl Golden {
    /// Reads the golden file at `path` (at most [`MAX_GOLDEN_BYTES`]); a missing file is a
    /// failed check (exit code 1, bless first), an unreadable one bad input.
    pub fn load(path: &Path) -> Result<Golden, CliError> {
        if !path.is_file() {
            return Err(CliError::failed(format!(
                "{}: cannot read golden file (no such file); run host-sim verify --bless",
                path.display()
            )));
        }
        Golden::parse(
            path,
            &files::read_text(path, MAX_GOLDEN_BYTES, "a golden file")?,
        )
    }

    /// Parses golden text (`path` is used in messages): `#` comments, blank lines, and lines
    /// `heuristic method kernel preset seed length hash`, one per run. A malformed or
    /// repeated line is bad input (exit code 2).
    pub fn parse(path: &Path, text: &str) -> Result<Golden, CliError> {
        let mut entries = BTreeMap::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.starts_with('#') || line.is_empty() {
                continue;
            }
            let (key, result, seed) = split_line(line).ok_or_else(|| {
                CliError::input(format!(
                    "{}:{}: not a golden line `heuristic method kernel preset seed length hash`",
                    path.display(),
                    n + 1
                ))
            })?;
            if entries.contains_key(&key) {
                return Err(CliError::input(format!(
                    "{}:{}: a second golden line for `{key}`",
                    path.display(),
                    n + 1
                )));
            }
            entries.insert(key, (n + 1, result, seed));
        }
        Ok(Golden {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// Compares the runs' `lines` (of seeds 1..=`seeds`) with the file: every run needs its
    /// golden line with the same result (else a failed check, exit code 1); golden lines of
    /// higher seeds are not checked (their count is returned); any other golden line must
    /// belong to a run.
    pub fn compare(&self, lines: &[String], seeds: u64) -> Result<usize, CliError> {
        let path = self.path.display();
        let mut left = self.entries.clone();
        for line in lines {
            let (key, result, _) = split_line(line)
                .ok_or_else(|| CliError::internal(format!("golden line `{line}`")))?;
            match left.remove(&key) {
                Some((_, g, _)) if g == result => {}
                Some((n, g, _)) => {
                    return Err(CliError::failed(format!(
                        "{path}:{n}: result changed: expected `{key} {g}`, got `{line}`"
                    )));
                }
                None => {
                    return Err(CliError::failed(format!(
                        "{path}: missing golden line for `{line}`; run host-sim verify --bless"
                    )));
                }
            }
        }
        // What is left matched no run: lines of higher seeds are fine, anything else is not.
        if let Some((key, (n, _, _))) = left.iter().find(|(_, (_, _, seed))| *seed <= seeds) {
            return Err(CliError::failed(format!(
                "{path}:{n}: golden line `{key}` matches no run"
            )));
        }
        Ok(left.len())
    }
}
