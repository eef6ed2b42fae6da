//! Subcommands, each a library function returning its stdout text or a one-line error.

pub mod kinematics;
pub mod model;

use std::process::ExitCode;

use nalgebra::SMatrix;

/// Prints a command's result and turns it into the exit code of SPEC section 7: output on
/// stdout and 0, or a one-line reason on stderr (plus `{"error": ...}` on stdout under
/// `--json`) and 2.
pub fn emit(json: bool, result: Result<String, String>) -> ExitCode {
    match result {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(reason) => {
            let line = reason.lines().next().unwrap_or("error").to_string();
            eprintln!("error: {line}");
            if json {
                println!("{}", serde_json::json!({ "error": line }));
            }
            ExitCode::from(2)
        }
    }
}

/// A matrix as a list of rows, the JSON form of SPEC section 7.
pub fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// A matrix as aligned text, one row per line, each line indented by `indent`.
pub fn pretty<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, indent: &str) -> String {
    m.row_iter()
        .map(|r| {
            // `+ 0.0` prints -0.0 as 0.
            let cells: Vec<String> = r.iter().map(|x| format!("{:>11.6}", x + 0.0)).collect();
            format!("{indent}{}", cells.join(" "))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Parses `N` comma-separated finite numbers given to option `--name`.
pub fn parse_list<const N: usize>(text: &str, name: &str) -> Result<[f64; N], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("--{name}: '{s}' is not a finite number"))
        })
        .collect::<Result<_, _>>()?;
    let n = values.len();
    values
        .try_into()
        .map_err(|_| format!("--{name} needs {N} comma-separated values, got {n}"))
}
