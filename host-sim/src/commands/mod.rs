//! One module per subcommand: its arguments and its work.

pub mod bench;
pub mod plan;
pub mod verify;

use crate::planner::{HeuristicChoice, KernelChoice};
use spacearm_core::colony::Preset;

/// Colony options shared by `plan` and `bench`.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ColonyFlags {
    /// Improved-colony preset; default: the scene file's `[aco] preset` (else `tuned`).
    #[arg(long, value_enum)]
    pub preset: Option<PresetChoice>,
    /// Colony arithmetic.
    #[arg(long, value_enum, default_value_t = KernelChoice::Fixed)]
    pub kernel: KernelChoice,
    /// Heuristic held by the grid.
    #[arg(long, value_enum, default_value_t = HeuristicChoice::Ratio)]
    pub heuristic: HeuristicChoice,
}

/// `--preset` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PresetChoice {
    /// The paper's Table 4.
    Paper,
    /// The project's measured best.
    Tuned,
}

impl From<PresetChoice> for Preset {
    fn from(p: PresetChoice) -> Preset {
        match p {
            PresetChoice::Paper => Preset::Paper,
            PresetChoice::Tuned => Preset::Tuned,
        }
    }
}

impl ColonyFlags {
    /// Applies `--preset` to a loaded scene file (replacing its `[aco]` settings).
    pub fn apply(&self, file: &mut crate::scene_file::SceneFile) {
        if let Some(p) = self.preset {
            file.preset = p.into();
            file.improved = spacearm_core::colony::ColonyConfig::improved(file.preset);
        }
    }
}
