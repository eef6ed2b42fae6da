//! Errors at their line: the file's text, the spans of its fields, and the line helpers.

use super::FileScene;
use crate::error::CliError;
use crate::scene_motion::Motion;
use spacearm_core::scene::{SceneError, SceneField};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The file's text and the spans of its fields.
#[derive(Clone, Debug)]
pub(super) struct Locator {
    pub(super) path: PathBuf,
    pub(super) text: String,
    pub(super) spans: FieldSpans,
    /// The file index of each static obstacle (moving ones are not in the static scene).
    pub(super) statics: Vec<usize>,
}

#[derive(Clone, Debug, Default)]
pub(super) struct FieldSpans {
    pub(super) grid: Range<usize>,
    pub(super) bounds: Range<usize>,
    pub(super) spacing: Range<usize>,
    pub(super) window: Range<usize>,
    pub(super) clearance: Range<usize>,
    pub(super) start: Range<usize>,
    pub(super) goal: Range<usize>,
    pub(super) obstacles: Vec<Range<usize>>,
    pub(super) workspace: Option<Range<usize>>,
}

impl Locator {
    /// A static scene's error, its obstacle index the file's.
    pub(super) fn scene_error(&self, e: SceneError) -> CliError {
        let e = crate::scene_motion::remap(e, &self.statics);
        self.field_error(e.field(), &e.to_string())
    }

    /// The moving obstacles and the `[motion]` and `[replan]` tables.
    pub(super) fn motion(
        &self,
        file: &FileScene,
        clearance: f64,
        start: [f64; 3],
    ) -> Result<Motion, CliError> {
        let locate = |at: usize, msg: &str| located(&self.path, Some(line_of(&self.text, at)), msg);
        let mut movers = Vec::new();
        for (i, o) in file.obstacles.iter().enumerate() {
            let keys = o.get_ref().moving();
            if keys.is_moving() {
                let v: Vec<[f64; 3]> = o
                    .get_ref()
                    .vertices
                    .iter()
                    .map(|v| v.into_inner())
                    .collect();
                movers.push(crate::scene_motion::mover(
                    i,
                    &v,
                    &keys,
                    o.span(),
                    clearance,
                    &locate,
                )?);
            }
        }
        crate::scene_motion::check_start(&movers, start, &self.spans.obstacles, &locate)?;
        crate::scene_motion::load(file.motion.as_ref(), file.replan.as_ref(), movers, &locate)
    }

    pub(super) fn field_error(&self, field: SceneField, message: &str) -> CliError {
        let s = &self.spans;
        let span = match field {
            SceneField::Bounds => &s.bounds,
            SceneField::Spacing => &s.spacing,
            SceneField::Window => &s.window,
            SceneField::Clearance => &s.clearance,
            SceneField::Start => &s.start,
            SceneField::Goal => &s.goal,
            SceneField::Obstacle(i) => s.obstacles.get(usize::from(i)).unwrap_or(&s.grid),
            _ => &s.grid,
        };
        located(&self.path, Some(line_of(&self.text, span.start)), message)
    }
}

/// The key assigned on a 1-based line (`key = ...`), to name the field of a parse error.
pub(super) fn key_on_line(text: &str, line: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let (key, _) = l.split_once('=')?;
    let key = key.trim();
    (!key.is_empty() && !key.starts_with('#')).then(|| key.to_string())
}

/// 1-based line of byte offset `at`.
pub(super) fn line_of(text: &str, at: usize) -> usize {
    text.get(..at).map_or(1, |s| s.matches('\n').count() + 1)
}

pub(super) fn located(path: &Path, line: Option<usize>, message: &str) -> CliError {
    let msg = message.replace('\n', " ");
    match line {
        Some(l) => CliError::input(format!("{}:{l}: {msg}", path.display())),
        None => CliError::input(format!("{}: {msg}", path.display())),
    }
}
