//! Errors with exit codes: 2 for bad input (SPEC §7), 1 for failed checks, outputs that
//! could not be written and internal errors. Every error is one line.

use std::fmt;

/// A command's failure: what to print and which exit code to return.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Process exit code.
    pub code: u8,
    /// One-line reason.
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            code: 2,
            message: one_line(message.into()),
        }
    }

    /// A check that failed (for example `verify`): exit code 1.
    pub fn failed(message: impl Into<String>) -> Self {
        CliError {
            code: 1,
            message: one_line(message.into()),
        }
    }

    /// An output (stdout, a file) that could not be written: exit code 1. The input was fine;
    /// the place it was to go was not.
    pub fn write(message: impl Into<String>) -> Self {
        CliError {
            code: 1,
            message: one_line(message.into()),
        }
    }

    /// Something that should not happen: exit code 1.
    pub fn internal(message: impl Into<String>) -> Self {
        CliError {
            code: 1,
            message: one_line(format!("internal error: {}", message.into())),
        }
    }
}

fn one_line(s: String) -> String {
    s.replace(['\n', '\r'], " ")
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}
