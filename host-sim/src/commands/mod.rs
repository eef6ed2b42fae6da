//! One module per subcommand: its arguments, its work and its report. Every command returns
//! a [`crate::output::Finished`] report (a type deriving `Serialize`, which is its `--json`
//! object, and its text) with the files it wants written; [`crate::output::finish`] does the
//! rest.

pub mod bench;
pub mod kinematics;
pub mod model;
pub mod plan;
pub mod plot;
pub mod simulate;
pub mod track;
pub mod verify;

use crate::choice::parser;
use spacearm_core::params::{Heuristic, KernelKind, Preset};

/// Colony options shared by `plan` and `bench`.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ColonyFlags {
    /// Improved-colony preset; default: the scene file's `[aco] preset` (else `robust`).
    #[arg(long, value_parser = parser::<Preset>())]
    pub preset: Option<Preset>,
    /// Reinitialise the pheromone after K iterations without a shorter path since the last
    /// (re)initialisation (0: never); default: the preset's (robust: 10) or `[aco] restart_after`.
    #[arg(long, value_name = "K")]
    pub restart_after: Option<u16>,
    /// Stop after K iterations without a shorter path (0: run every iteration); default: the
    /// preset's (robust: 60) or `[aco] stop_after`.
    #[arg(long, value_name = "K")]
    pub stop_after: Option<u16>,
    /// Colony arithmetic.
    #[arg(long, value_parser = parser::<KernelKind>(), default_value_t = KernelKind::Fixed)]
    pub kernel: KernelKind,
    /// Heuristic held by the grid; default: the preset's (paper: ratio, tuned: detour). Both
    /// colonies of a run share the grid.
    #[arg(long, value_parser = parser::<Heuristic>())]
    pub heuristic: Option<Heuristic>,
}

impl ColonyFlags {
    /// The grid heuristic: `--heuristic`, else the preset's.
    pub fn heuristic_for(&self, file: &crate::scene_file::SceneFile) -> Heuristic {
        self.heuristic.unwrap_or_else(|| file.preset.heuristic())
    }

    /// Applies `--preset` to a loaded scene file (replacing its `[aco]` settings), then
    /// `--restart-after` and `--stop-after`.
    pub fn apply(&self, file: &mut crate::scene_file::SceneFile) {
        if let Some(p) = self.preset {
            file.preset = p;
            file.improved = spacearm_core::colony::ColonyConfig::improved(file.preset);
        }
        let c = &mut file.improved;
        c.restart_after = self.restart_after.unwrap_or(c.restart_after);
        c.stop_after = self.stop_after.unwrap_or(c.stop_after);
    }
}

use nalgebra::SMatrix;

/// A vector as `[x, y, z]`, the JSON form of SPEC section 7.
pub fn v3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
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
