//! The moving part of a scene file (SPEC §8): `velocity` and `changes` on an `[[obstacle]]`,
//! `[motion] speed` and `[replan] period`, plus this project's `[replan] iterations` (the
//! warm replan's colony iterations) and `[replan] surprise` (the largest velocity change an
//! obstacle may make between updates without notice, which the committed units are guarded
//! against), each checked by the core ([`spacearm_core::motion`]) and reported at its line.
//!
//! An obstacle with `velocity` or `changes` is a moving obstacle: it is not in the static
//! scene (nor its grid), and the commands that plan without time refuse a scene that has one.

use crate::error::CliError;
use crate::exact::Exact;
use serde::Deserialize;
use spacearm_core::geometry::{ConvexPolyhedron, vec3};
use spacearm_core::motion::{Change, MotionError, Track};
use spacearm_core::reference::HOST_ITERATIONS;
use spacearm_core::replan::LoopConfig;
use spacearm_core::scene::SceneError;
use std::ops::Range;
use toml::Spanned;

/// Default `[motion] speed` (SPEC §8).
pub const DEFAULT_SPEED: f64 = 1.0;
/// Default `[replan] period` (SPEC §8).
pub const DEFAULT_PERIOD: f64 = 1.0;
/// Default `[replan] iterations`: warm replans of 20 colony iterations.
pub const DEFAULT_ITERATIONS: u16 = 20;
/// Seconds per slice of a replan: the firmware's control period (one bounded slice per
/// 10 ms period: a colony iteration, or `[replan] ants_per_period` ants of one), so a replan
/// of `n` iterations of `a` ants is ready `n · ⌈a / ants_per_period⌉ · 10 ms` after its update
/// (`spacearm_core::replan::latency`).
pub const ITERATION_SECONDS: f64 = 0.01;

/// `[motion]`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileMotion {
    speed: Option<Spanned<f64>>,
}

/// `[replan]`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileReplan {
    period: Option<Spanned<f64>>,
    iterations: Option<Spanned<u16>>,
    surprise: Option<Spanned<f64>>,
    ants_per_period: Option<Spanned<u8>>,
}

/// One entry of an obstacle's `changes`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileChange {
    at: f64,
    velocity: Exact<f64, 3>,
}

/// The moving keys of one `[[obstacle]]` (fields of its table in `scene_file`).
pub(crate) struct MovingKeys<'a> {
    /// `velocity`.
    pub(crate) velocity: Option<&'a Spanned<Exact<f64, 3>>>,
    /// `changes`.
    pub(crate) changes: Option<&'a Spanned<Vec<Spanned<FileChange>>>>,
}

impl MovingKeys<'_> {
    /// Whether the obstacle moves (has either key).
    pub(crate) fn is_moving(&self) -> bool {
        self.velocity.is_some() || self.changes.is_some()
    }
}

/// One moving obstacle of a scene file.
#[derive(Clone, Debug)]
pub struct MovingObstacle {
    /// Its index among the file's `[[obstacle]]`s.
    pub index: usize,
    /// Its vertices at `t = 0`.
    pub vertices: Vec<[f64; 3]>,
    /// Its hull at `t = 0`.
    pub shape: ConvexPolyhedron,
    /// The hull inflated by the clearance: what planning avoids.
    pub inflated: ConvexPolyhedron,
    /// Its true motion.
    pub track: Track,
}

/// The moving part of a scene.
#[derive(Clone, Debug)]
pub struct Motion {
    /// `[motion] speed` (scene units per second).
    pub speed: f64,
    /// `[replan] period`, `[replan] surprise` and the warm replan's latency.
    pub loop_config: LoopConfig,
    /// `[replan] iterations`.
    pub iterations: u16,
    /// `[replan] ants_per_period`: ants a control period walks (0, the default: a whole
    /// colony iteration a period).
    pub ants_per_period: u8,
    /// The moving obstacles, in file order.
    pub movers: Vec<MovingObstacle>,
}

impl Motion {
    /// The loop's numbers for a colony of `ants` ants: the latency of a warm replan
    /// (`spacearm_core::replan::latency`; 0 ants: one slice an iteration, the optimum's).
    pub fn loop_config_for(&self, ants: u16) -> LoopConfig {
        let c = self.loop_config;
        let latency = spacearm_core::replan::latency(
            self.iterations,
            ants,
            self.ants_per_period,
            ITERATION_SECONDS,
        );
        LoopConfig { latency, ..c }
    }
}

/// Where a moving key is, to report an error at its line: `(byte offset, message)`.
pub(crate) type Locate<'a> = &'a dyn Fn(usize, &str) -> CliError;

/// The `[motion]` and `[replan]` tables (`None` and `None`: the defaults).
pub(crate) fn load(
    motion: Option<&Spanned<FileMotion>>,
    replan: Option<&Spanned<FileReplan>>,
    movers: Vec<MovingObstacle>,
    locate: Locate<'_>,
) -> Result<Motion, CliError> {
    let m = motion.map(Spanned::get_ref);
    let r = replan.map(Spanned::get_ref);
    let speed_at = m.and_then(|m| m.speed.as_ref());
    let speed = speed_at.map_or(DEFAULT_SPEED, |s| *s.get_ref());
    if !(speed.is_finite() && speed > 0.0) {
        let at = speed_at.map_or(0, |s| s.span().start);
        return Err(locate(at, &MotionError::BadSpeed.to_string()));
    }
    let its = r.and_then(|r| r.iterations.as_ref());
    let iterations = its.map_or(DEFAULT_ITERATIONS, |i| *i.get_ref());
    if iterations == 0 || usize::from(iterations) > HOST_ITERATIONS {
        let at = its.map_or(0, |i| i.span().start);
        let msg = format!("replan.iterations: must be in 1..={HOST_ITERATIONS}");
        return Err(locate(at, &msg));
    }
    let period_at = r.and_then(|r| r.period.as_ref());
    let surprise_at = r.and_then(|r| r.surprise.as_ref());
    let period = period_at.map_or(DEFAULT_PERIOD, |p| *p.get_ref());
    let surprise = surprise_at.map_or(0.0, |s| *s.get_ref());
    let latency = f64::from(iterations) * ITERATION_SECONDS;
    let loop_config = LoopConfig::new_checked(period, latency, surprise).map_err(|e| {
        let at = match e {
            MotionError::BadSurprise => surprise_at.map(Spanned::span),
            _ => period_at.map(Spanned::span),
        };
        locate(at.map_or(0, |s| s.start), &e.to_string())
    })?;
    let ants_per_period = r
        .and_then(|r| r.ants_per_period.as_ref())
        .map_or(0, |k| *k.get_ref());
    Ok(Motion {
        speed,
        loop_config,
        iterations,
        ants_per_period,
        movers,
    })
}

/// A moving obstacle: its hull, its inflated hull and its checked track.
pub(crate) fn mover(
    index: usize,
    vertices: &[[f64; 3]],
    keys: &MovingKeys<'_>,
    span: Range<usize>,
    clearance: f64,
    locate: Locate<'_>,
) -> Result<MovingObstacle, CliError> {
    let name = format!("obstacle[{index}]");
    let shape = ConvexPolyhedron::from_vertices(vertices)
        .map_err(|e| locate(span.start, &format!("{name}: {e}")))?;
    let inflated = shape.inflated(clearance);
    let velocity = keys.velocity.map_or([0.0; 3], |v| v.get_ref().into_inner());
    let entries = keys.changes.map_or(&[][..], |c| c.get_ref().as_slice());
    let changes: Vec<Change> = entries
        .iter()
        .map(|c| Change {
            at: c.get_ref().at,
            velocity: c.get_ref().velocity.into_inner(),
        })
        .collect();
    let track = Track::new_checked(velocity, &changes).map_err(|e| {
        let (field, at) = match e {
            MotionError::ChangeTime(i) | MotionError::ChangeBackwards(i) => (
                format!("{name}."),
                entries.get(usize::from(i)).map(Spanned::span),
            ),
            MotionError::NonFiniteVelocity => {
                let bad = entries
                    .iter()
                    .find(|c| !c.get_ref().velocity.0.iter().all(|x| x.is_finite()));
                let at = match bad {
                    Some(c) => Some(c.span()),
                    None => keys.velocity.map(Spanned::span),
                };
                (format!("{name}.velocity: "), at)
            }
            _ => (format!("{name}.changes: "), keys.changes.map(Spanned::span)),
        };
        let msg = match e {
            MotionError::NonFiniteVelocity => format!("{field}a number is NaN or infinite"),
            other => format!("{field}{other}"),
        };
        locate(at.map_or(span.start, |s| s.start), &msg)
    })?;
    Ok(MovingObstacle {
        index,
        vertices: vertices.to_vec(),
        shape,
        inflated,
        track,
    })
}

/// Refuses a moving obstacle that holds the start at `t = 0` (the arm is there then).
pub(crate) fn check_start(
    movers: &[MovingObstacle],
    start: [f64; 3],
    spans: &[Range<usize>],
    locate: Locate<'_>,
) -> Result<(), CliError> {
    let s = vec3(start);
    match movers.iter().find(|m| m.inflated.contains(&s)) {
        Some(m) => {
            let at = spans.get(m.index).map_or(0, |r| r.start);
            let msg = format!(
                "obstacle[{}]: contains the start at t = 0 (inflated by the clearance)",
                m.index
            );
            Err(locate(at, &msg))
        }
        None => Ok(()),
    }
}

/// A static scene's error with its obstacle index mapped to the file's (`files[i]` is the
/// file index of static obstacle `i`).
pub(crate) fn remap(e: SceneError, files: &[usize]) -> SceneError {
    let f = |i: u8| {
        files
            .get(usize::from(i))
            .and_then(|&j| u8::try_from(j).ok())
            .unwrap_or(i)
    };
    match e {
        SceneError::Obstacle(i, h) => SceneError::Obstacle(f(i), h),
        SceneError::StartInObstacle(i) => SceneError::StartInObstacle(f(i)),
        SceneError::GoalInObstacle(i) => SceneError::GoalInObstacle(f(i)),
        other => other,
    }
}
