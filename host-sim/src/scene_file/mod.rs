//! Scene files (SPEC §1): TOML through serde, validated by the core, with errors that name
//! the file, the line and the field.
//!
//! What the file format itself must refuse is refused here (issue 16): a file larger than
//! [`MAX_INPUT_BYTES`] (before parsing), an array longer or shorter than its fixed length
//! ([`Exact`]), and a `name` that is not a plain identifier (it names golden and plot files
//! and is printed in one-line reports, so `../x` or a line break must not get through).

use crate::armplan::ArmWeights;
use crate::error::CliError;
use crate::exact::Exact;
use crate::files::read_text;
use crate::limits::MAX_INPUT_BYTES;
use crate::scene_motion::{FileChange, FileMotion, FileReplan, Motion, MovingKeys};
use serde::Deserialize;
use spacearm_core::colony::ColonyConfig;
use spacearm_core::geometry::vec3;
use spacearm_core::params::{Choice, MainAxis, Objective, Preset, SceneParams};
use spacearm_core::scene::{Scene, SceneError, SceneField};
use std::path::{Path, PathBuf};
use toml::Spanned;

mod locate;
mod objective;
mod workspace;

use locate::{FieldSpans, Locator, key_on_line, line_of, located};
use objective::{FileObjective, arm_weights};
use workspace::FileWorkspace;
pub use workspace::Workspace;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileScene {
    name: Spanned<String>,
    grid: Spanned<FileGrid>,
    #[serde(default, rename = "obstacle")]
    obstacles: Vec<Spanned<FileObstacle>>,
    #[serde(default)]
    aco: Option<Spanned<FileAco>>,
    #[serde(default)]
    workspace: Option<Spanned<FileWorkspace>>,
    #[serde(default)]
    objective: Option<Spanned<FileObjective>>,
    #[serde(default)]
    motion: Option<Spanned<FileMotion>>,
    #[serde(default)]
    replan: Option<Spanned<FileReplan>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileGrid {
    main_axis: Spanned<String>,
    bounds: Spanned<FileBounds>,
    spacing: Spanned<Exact<f64, 3>>,
    window: Spanned<Exact<u16, 2>>,
    clearance: Spanned<f64>,
    start: Spanned<Exact<f64, 3>>,
    goal: Spanned<Exact<f64, 3>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileBounds {
    min: Exact<f64, 3>,
    max: Exact<f64, 3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileObstacle {
    vertices: Vec<Exact<f64, 3>>,
    #[serde(default)]
    velocity: Option<Spanned<Exact<f64, 3>>>,
    #[serde(default)]
    changes: Option<Spanned<Vec<Spanned<FileChange>>>>,
}

impl FileObstacle {
    fn moving(&self) -> MovingKeys<'_> {
        MovingKeys {
            velocity: self.velocity.as_ref(),
            changes: self.changes.as_ref(),
        }
    }
}

/// The optional `[aco]` table: a preset, a seed, and overrides of the improved colony.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileAco {
    preset: Option<Spanned<String>>,
    seed: Option<u64>,
    ants: Option<u16>,
    iterations: Option<u16>,
    q0: Option<f64>,
    local_decay: Option<f64>,
    rho: Option<f64>,
    k: Option<f64>,
    tau0_ratio: Option<f64>,
    tau_min_ratio: Option<f64>,
    restart_after: Option<u16>,
    stop_after: Option<u16>,
}

/// A loaded scene: the validated core scene plus what the file says about the colony.
#[derive(Clone, Debug)]
pub struct SceneFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The scene's `name`.
    pub name: String,
    /// The validated scene.
    pub scene: Scene,
    /// The improved colony's preset (`[aco] preset`, default [`Preset::default`]: `robust`).
    pub preset: Preset,
    /// The improved colony's configuration: the preset with the file's overrides.
    pub improved: ColonyConfig,
    /// `[aco] seed`, default 1.
    pub seed: u64,
    /// `[workspace]`, if the file has one.
    pub workspace: Option<Workspace>,
    /// `[objective] kind`, if the file has one.
    pub objective: Option<Objective>,
    /// The moving obstacles and the `[motion]` and `[replan]` settings (SPEC §8); the
    /// static `scene` holds the other obstacles.
    pub motion: Motion,
    /// The arm objective's weights: `[objective]`'s, else the defaults.
    pub arm_weights: ArmWeights,
    /// Points errors found later (grid build, reachability) at the right line.
    locator: Locator,
}

impl SceneFile {
    /// Reads and validates a scene file; every failure is a bad-input error (exit code 2).
    pub fn load(path: &Path) -> Result<SceneFile, CliError> {
        let text = read_text(path, MAX_INPUT_BYTES, "a scene file")?;
        Self::parse(path, text)
    }

    /// Parses scene text (`path` is used in messages only).
    pub fn parse(path: &Path, text: String) -> Result<SceneFile, CliError> {
        let file: FileScene = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|s| line_of(&text, s.start));
            let key = line.and_then(|l| key_on_line(&text, l));
            let msg = match key {
                Some(k) => format!("{k}: {}", e.message().trim()),
                None => e.message().trim().to_string(),
            };
            located(path, line, &msg)
        })?;
        let spans = FieldSpans {
            grid: file.grid.span(),
            bounds: file.grid.get_ref().bounds.span(),
            spacing: file.grid.get_ref().spacing.span(),
            window: file.grid.get_ref().window.span(),
            clearance: file.grid.get_ref().clearance.span(),
            start: file.grid.get_ref().start.span(),
            goal: file.grid.get_ref().goal.span(),
            obstacles: file.obstacles.iter().map(Spanned::span).collect(),
            workspace: file.workspace.as_ref().map(Spanned::span),
        };
        let g = file.grid.get_ref();
        let main_axis = named::<MainAxis>(path, &text, "grid.main_axis", &g.main_axis)?;
        let params = SceneParams {
            main_axis,
            bounds_min: g.bounds.get_ref().min.into_inner(),
            bounds_max: g.bounds.get_ref().max.into_inner(),
            spacing: g.spacing.get_ref().into_inner(),
            window: g.window.get_ref().into_inner(),
            clearance: *g.clearance.get_ref(),
            start: g.start.get_ref().into_inner(),
            goal: g.goal.get_ref().into_inner(),
        };
        let statics: Vec<usize> = (0..file.obstacles.len())
            .filter(|&i| !file.obstacles[i].get_ref().moving().is_moving())
            .collect();
        let vertex_lists: Vec<Vec<[f64; 3]>> = statics
            .iter()
            .map(|&i| {
                file.obstacles[i]
                    .get_ref()
                    .vertices
                    .iter()
                    .map(|v| v.into_inner())
                    .collect()
            })
            .collect();
        let verts: Vec<&[[f64; 3]]> = vertex_lists.iter().map(Vec::as_slice).collect();
        let (preset, improved, seed) = colony_settings(path, &text, file.aco.as_ref())?;
        let aco_span = file.aco.as_ref().map(Spanned::span);
        let name = file.name.get_ref().clone();
        if let Err(why) = check_name(&name) {
            let line = line_of(&text, file.name.span().start);
            return Err(located(path, Some(line), &format!("name: {why}")));
        }
        let workspace = file.workspace.as_ref().map(|w| {
            let w = w.get_ref();
            Workspace {
                scale: w.scale,
                origin: w.origin.into_inner(),
                rotation: w.rotation.map_or(
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    Exact::rows,
                ),
            }
        });
        let arm_weights = arm_weights(path, &text, file.objective.as_ref().map(Spanned::get_ref))?;
        let objective = match file
            .objective
            .as_ref()
            .and_then(|o| o.get_ref().kind.as_ref())
        {
            None => None,
            Some(k) => Some(Objective::from_name(k.get_ref()).ok_or_else(|| {
                located(
                    path,
                    Some(line_of(&text, k.span().start)),
                    &format!(
                        "objective.kind: expected \"length\" or \"arm\", found {:?}",
                        k.get_ref()
                    ),
                )
            })?),
        };
        let locator = Locator {
            path: path.to_path_buf(),
            text,
            spans,
            statics,
        };
        if let Some(e) = workspace.as_ref().and_then(|w| w.placement().err()) {
            let span = locator
                .spans
                .workspace
                .as_ref()
                .unwrap_or(&locator.spans.grid);
            let line = line_of(&locator.text, span.start);
            return Err(located(path, Some(line), &e.to_string()));
        }
        let scene = Scene::new_checked(params, &verts).map_err(|e| locator.scene_error(e))?;
        // Once the scene is valid: the pheromone scale depends on |SG| (the grid's start and
        // goal are these points, snapped within the scene tolerance).
        let straight = (vec3(params.goal) - vec3(params.start)).norm();
        if let Err(e) = improved.check_scale(straight) {
            let line = aco_span.map(|span| line_of(&locator.text, span.start));
            return Err(located(path, line, &format!("aco: {e}")));
        }
        let motion = locator.motion(&file, params.clearance, params.start)?;
        Ok(SceneFile {
            path: path.to_path_buf(),
            name,
            scene,
            preset,
            improved,
            seed,
            workspace,
            objective,
            motion,
            arm_weights,
            locator,
        })
    }

    /// The objective of SPEC §7 when the command line names none: `[objective] kind`, else
    /// `arm` when the scene is placed in the arm's workspace (`[workspace]`), else `length`.
    pub fn default_objective(&self) -> Objective {
        self.objective.unwrap_or(if self.workspace.is_some() {
            Objective::Arm
        } else {
            Objective::Length
        })
    }

    /// A scene error, located at the line of the field it is about.
    pub fn scene_error(&self, e: &SceneError) -> CliError {
        self.locator.scene_error(*e)
    }

    /// Refuses a scene with moving obstacles, for the commands that plan without time.
    pub fn require_static(&self) -> Result<(), CliError> {
        match self.motion.movers.first() {
            Some(m) => Err(self.field_error(
                SceneField::Obstacle(u8::try_from(m.index).unwrap_or(u8::MAX)),
                &format!(
                    "obstacle[{}] moves: this command plans without time (use host-sim simulate)",
                    m.index
                ),
            )),
            None => Ok(()),
        }
    }

    /// An error about the `[workspace]` table, located at its line (at the `[grid]` table
    /// when the file has none).
    pub fn workspace_error(&self, message: &str) -> CliError {
        let l = &self.locator;
        let span = l.spans.workspace.as_ref().unwrap_or(&l.spans.grid);
        located(&l.path, Some(line_of(&l.text, span.start)), message)
    }

    /// An error about `field`, located at its line.
    pub fn field_error(&self, field: SceneField, message: &str) -> CliError {
        self.locator.field_error(field, message)
    }
}

fn colony_settings(
    path: &Path,
    text: &str,
    aco: Option<&Spanned<FileAco>>,
) -> Result<(Preset, ColonyConfig, u64), CliError> {
    let empty = FileAco::default();
    let a = aco.map_or(&empty, |s| s.get_ref());
    let preset = match &a.preset {
        Some(p) => named::<Preset>(path, text, "aco.preset", p)?,
        None => Preset::default(),
    };
    let mut c = ColonyConfig::improved(preset);
    c.ants = a.ants.unwrap_or(c.ants);
    c.iterations = a.iterations.unwrap_or(c.iterations);
    c.q0 = a.q0.unwrap_or(c.q0);
    c.local_decay = a.local_decay.unwrap_or(c.local_decay);
    c.rho = a.rho.unwrap_or(c.rho);
    c.deposit = a.k.unwrap_or(c.deposit);
    c.tau0_ratio = a.tau0_ratio.unwrap_or(c.tau0_ratio);
    c.tau_min_ratio = a.tau_min_ratio.unwrap_or(c.tau_min_ratio);
    c.restart_after = a.restart_after.unwrap_or(c.restart_after);
    c.stop_after = a.stop_after.unwrap_or(c.stop_after);
    if let Err(e) = c.validate() {
        let line = aco.map(|s| line_of(text, s.span().start));
        return Err(located(path, line, &format!("aco: {e}")));
    }
    Ok((preset, c, a.seed.unwrap_or(1)))
}

/// The choice a string field names (the core's spelling), or an error at its line.
fn named<T: Choice>(
    path: &Path,
    text: &str,
    key: &str,
    field: &Spanned<String>,
) -> Result<T, CliError> {
    let name = field.get_ref();
    T::from_name(name).ok_or_else(|| {
        let expected = crate::choice::expected::<T>();
        let line = Some(line_of(text, field.span().start));
        located(
            path,
            line,
            &format!("{key}: expected {expected}, found {name:?}"),
        )
    })
}

/// Longest scene name.
pub const MAX_NAME: usize = 64;

/// A scene name is a plain identifier: 1 to [`MAX_NAME`] ASCII letters, digits, `_`, `-`
/// and `.`, not starting with `.`. It becomes a file name (`verify`'s golden file, `plot`'s
/// images) and a word of one-line reports and of the firmware's `PLAN` lines.
pub fn check_name(name: &str) -> Result<(), String> {
    let ok_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    if name.is_empty()
        || name.len() > MAX_NAME
        || name.starts_with('.')
        || !name.chars().all(ok_char)
    {
        return Err(format!(
            "must be 1 to {MAX_NAME} of the characters A-Z a-z 0-9 _ - . and not start with \
             '.', found {name:?}"
        ));
    }
    Ok(())
}
