//! The one output path of every command (issue 15): a command returns a [`Finished`] report
//! and its staged files; [`finish`] writes the files to temporary files ([`crate::files`]),
//! prints the report on stdout (one JSON object with `--json`, readable text otherwise), only
//! then renames the files into place, and turns the outcome into the exit code: 0 ok, 1
//! failed check, internal or write error, 2 bad input. Errors are one line on stderr, plus
//! `{"error": ...}` on stdout under `--json` (SPEC §7). Nothing here panics on a closed or
//! full stdout or stderr: every write returns its error.

use crate::error::CliError;
use crate::files::Outputs;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::io::Write;
use std::process::ExitCode;

/// How a command reports.
#[derive(Clone, Copy, Debug, Default)]
pub struct Mode {
    /// One JSON object on stdout, nothing else there.
    pub json: bool,
    /// No progress bars.
    pub quiet: bool,
}

impl Mode {
    /// A progress bar over `total` steps of `unit` on stderr (drawn only when stderr is a
    /// terminal), hidden under `--quiet` and `--json`.
    pub fn progress(&self, total: u64, unit: &str) -> ProgressBar {
        if self.quiet || self.json || total == 0 {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(total);
        let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        bar
    }
}

/// A command's report: serialised as the `--json` object, rendered as text otherwise.
pub trait Report: Serialize {
    /// The readable form, one line per item (trailing line breaks are trimmed).
    fn text(&self) -> String;
}

/// What a command hands to [`finish`]: its report and the files it wants written.
#[derive(Debug)]
pub struct Finished<R> {
    /// The report.
    pub report: R,
    /// Files written by [`finish`] before the report is printed.
    pub files: Outputs,
}

impl<R> Finished<R> {
    /// A report without files.
    pub fn report(report: R) -> Finished<R> {
        Finished {
            report,
            files: Outputs::new(),
        }
    }
}

/// Writes a command's files, prints its report, and returns the process exit code.
pub fn finish<R: Report>(mode: Mode, result: Result<Finished<R>, CliError>) -> ExitCode {
    match result.and_then(|done| deliver(mode, done)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(mode, &e),
    }
}

fn deliver<R: Report>(mode: Mode, done: Finished<R>) -> Result<(), CliError> {
    let body = if mode.json {
        serde_json::to_string(&done.report)
            .map_err(|e| CliError::internal(format!("serialising the report: {e}")))?
    } else {
        done.report.text().trim_end().to_string()
    };
    // Files to temporaries, then the report, then the renames: a report that cannot be
    // printed (a full disk, a closed pipe) leaves no file behind either.
    let staged = done.files.stage()?;
    print_line(&body)?;
    staged.publish()
}

/// Writes `text` and a line break to stdout and flushes: a full disk or a closed pipe is an
/// error (exit code 1), not a panic.
pub fn print_line(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush())
        .map_err(|e| CliError::write(format!("cannot write to stdout: {e}")))
}

/// Reports an error: one line on stderr, and `{"error": ...}` on stdout under `--json`.
/// Write errors while reporting are ignored: there is nowhere left to report them.
pub fn fail(mode: Mode, e: &CliError) -> ExitCode {
    let _ = writeln!(std::io::stderr(), "host-sim: {}", e.message);
    if mode.json {
        let _ = print_line(&serde_json::json!({ "error": e.message }).to_string());
    }
    ExitCode::from(e.code)
}
