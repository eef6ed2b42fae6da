//! Printing results: one JSON object on stdout with `--json`, readable text otherwise, and
//! one-line errors on stderr (plus `{"error": ...}` on stdout under `--json`).

use crate::error::CliError;
use serde_json::Value;
use std::process::ExitCode;

/// How a command reports.
#[derive(Clone, Copy, Debug, Default)]
pub struct Mode {
    /// One JSON object on stdout, nothing else there.
    pub json: bool,
    /// No progress bars and no informational lines.
    pub quiet: bool,
}

/// Prints a command's result and turns it into the process exit code.
pub fn finish(mode: Mode, result: Result<Report, CliError>) -> ExitCode {
    finish_text(
        mode,
        result.map(|r| {
            if mode.json {
                r.json.to_string()
            } else {
                r.text.trim_end().to_string()
            }
        }),
    )
}

/// Prints finished output (a line break is added), or the one-line error.
pub fn finish_text(mode: Mode, result: Result<String, CliError>) -> ExitCode {
    match result {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => fail(mode, &e),
    }
}

/// Reports an error: one line on stderr, and `{"error": ...}` on stdout under `--json`.
pub fn fail(mode: Mode, e: &CliError) -> ExitCode {
    eprintln!("host-sim: {}", e.message);
    if mode.json {
        println!("{}", serde_json::json!({ "error": e.message }));
    }
    ExitCode::from(e.code)
}

/// A command's result in both forms.
pub struct Report {
    /// The JSON object.
    pub json: Value,
    /// The readable text (ends with a newline).
    pub text: String,
}

/// `[x, y, z]` with every coordinate as a JSON number.
pub fn points_json(points: &[[f64; 3]]) -> Value {
    Value::from(points.iter().map(|p| p.to_vec()).collect::<Vec<_>>())
}
