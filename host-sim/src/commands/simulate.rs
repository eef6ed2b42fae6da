//! `host-sim simulate`: the closed loop of SPEC §8 against the true obstacle motion, or with
//! `--no-replan` the plan made at `t = 0` executed as it is (the baseline). The work is
//! [`crate::simulate`]'s; this module parses, reports (SPEC §8's keys and more) and draws
//! ([`crate::plot::motion`]).

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;
use spacearm_core::colony::{Fixed, Float};
use spacearm_core::params::{Algorithm, KernelKind};
use spacearm_core::replan::LogHash;

use crate::choice::parser;
use crate::cli::CommonFlags;
use crate::commands::ColonyFlags;
use crate::commands::plot::{ImageFormat, add_images, file_stem};
use crate::error::CliError;
use crate::files::{self, Outputs};
use crate::output::{Finished, Report};
use crate::planner::{Prepared, config_for};
use crate::plot::motion::MotionFigure;
use crate::simulate::planner::{ColonyPlanner, OptimalPlanner, TimedPlanner};
use crate::simulate::{SimRun, simulate, time_limit};

/// Arguments of `simulate`.
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// Scene file (TOML, SPEC §1 and §8).
    pub scene: PathBuf,
    /// Planner: a timed colony, or the time-expanded optimum at every plan.
    #[arg(long, value_parser = parser::<Algorithm>(), default_value_t = Algorithm::Improved)]
    pub algorithm: Algorithm,
    /// Seed; default: the scene file's `[aco] seed` (else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Plan once at t = 0 and execute that plan (the baseline).
    #[arg(long)]
    pub no_replan: bool,
    /// Colony options.
    #[command(flatten)]
    pub colony: ColonyFlags,
    /// Draw the executed motion into this directory (`<scene>-motion.{svg,png}`).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Image formats of `--plot`.
    #[arg(long, value_enum, default_value_t = ImageFormat::Both, requires = "plot")]
    pub format: ImageFormat,
    /// Output flags.
    #[command(flatten)]
    pub common: CommonFlags,
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs) -> Result<Finished<SimReport>, CliError> {
    if let Some(dir) = &a.plot {
        files::check_output_dir(dir)?;
    }
    let mut file = crate::scene_file::SceneFile::load(&a.scene)?;
    a.colony.apply(&mut file);
    let heuristic = a.colony.heuristic_for(&file);
    let p = Prepared::with_motion(file, heuristic)?;
    let seed = a.seed.unwrap_or(p.file.seed);
    let mut motion = p.file.motion.clone();
    motion.loop_config = loop_config(a, &p);
    let motion = &motion;
    let per = motion.ants_per_period;
    let mut planner: Box<dyn TimedPlanner> = match (a.algorithm, a.colony.kernel) {
        (Algorithm::Optimal, _) => {
            let timing = crate::simulate::timing_of(&p.grid, motion)
                .ok_or_else(|| CliError::internal("the grid has no timing"))?;
            let horizon = timing
                .bucket_at_or_after(time_limit(&p.grid, motion))
                .saturating_add(timing.longest());
            Box::new(OptimalPlanner::new(p.stats.live, horizon))
        }
        (m, KernelKind::Float) => Box::new(ColonyPlanner::<Float>::new(
            config_for(&p.file, m),
            seed,
            motion.iterations,
            per,
        )),
        (m, _) => Box::new(ColonyPlanner::<Fixed>::new(
            config_for(&p.file, m),
            seed,
            motion.iterations,
            per,
        )),
    };
    let updates = if a.no_replan {
        0
    } else {
        (time_limit(&p.grid, motion) / motion.loop_config.period).ceil() as u64
    };
    let bar = a.common.mode().progress(updates, "updates");
    let sim = simulate(
        &p.grid,
        &p.file.scene,
        motion,
        planner.as_mut(),
        !a.no_replan,
        &bar,
    )?;
    let mut files = Outputs::new();
    if let Some(dir) = &a.plot {
        add_plots(&mut files, a, dir, &p, &sim)?;
    }
    let names: Vec<String> = files.paths().map(|p| p.display().to_string()).collect();
    Ok(Finished {
        report: report(a, &p, seed, &sim, names),
        files,
    })
}

/// The loop's numbers for the run's planner: a colony's replan latency counts its ants'
/// slices (`[replan] ants_per_period`).
fn loop_config(a: &SimulateArgs, p: &Prepared) -> spacearm_core::replan::LoopConfig {
    let ants = match a.algorithm {
        Algorithm::Optimal => 0,
        m => config_for(&p.file, m).ants,
    };
    p.file.motion.loop_config_for(ants)
}

/// The executed motion's digest (see [`LogHash`]).
pub fn executed_hash(sim: &SimRun) -> u64 {
    let mut h = LogHash::new();
    for w in &sim.executed {
        h.add(w.arrive, w.depart, w.point);
    }
    h.finish()
}

/// The report of `simulate`: SPEC §8's keys first, then SPEC §7's `objective`, then the
/// run's details.
#[derive(Clone, Debug, Serialize)]
pub struct SimReport {
    /// Scene name.
    pub scene: String,
    /// Seed of the colony.
    pub seed: u64,
    /// Whether the arm arrived at the goal.
    pub reached: bool,
    /// Whether the end-effector came closer than the clearance to an obstacle.
    pub collided: bool,
    /// Least end-effector-to-obstacle distance along the executed motion (clearance not
    /// subtracted); `null` without obstacles.
    pub min_clearance: Option<f64>,
    /// Arrival at the goal (s), or when the run stopped.
    pub time_s: f64,
    /// Updates that replanned.
    pub replans: u32,
    /// Every waypoint passed: `[t_arrive, t_depart, x, y, z]`, start first.
    pub executed: Vec<[f64; 5]>,
    /// What the planner minimises (SPEC §7).
    pub objective: &'static str,
    /// Planner.
    pub algorithm: &'static str,
    /// Colony arithmetic.
    pub kernel: &'static str,
    /// Whether the loop replanned (false with `--no-replan`).
    pub replanning: bool,
    /// The scene clearance.
    pub clearance: f64,
    /// Whether the end-effector touched an obstacle (distance 0).
    pub contact: bool,
    /// Time of the least clearance (s).
    pub min_clearance_at: f64,
    /// File index of its obstacle.
    pub min_clearance_obstacle: Option<usize>,
    /// Samples of the clearance check.
    pub samples: usize,
    /// Replans not ready in time: the arm held for them.
    pub late_replans: u32,
    /// Updates that kept the previous plan.
    pub kept_plans: u32,
    /// Updates where no safe plan was found: the arm held.
    pub held: u32,
    /// Committed units an update found unsafe.
    pub unsafe_units: u32,
    /// Ants dropped (no safe continuation).
    pub dropped_ants: u64,
    /// Wall time of the plan before t = 0 (ms).
    pub first_plan_ms: f64,
    /// Mean wall time of a replan (ms).
    pub replan_ms_mean: f64,
    /// Longest replan (ms).
    pub replan_ms_max: f64,
    /// What the arm did that a reader should know, one line each.
    pub events: Vec<String>,
    /// Digest of the executed motion ([`LogHash`]), hex.
    pub executed_hash: String,
    /// Plot files written.
    pub files: Vec<String>,
    /// The text's mode line.
    #[serde(skip)]
    mode_line: String,
}

fn report(
    a: &SimulateArgs,
    p: &Prepared,
    seed: u64,
    sim: &SimRun,
    files: Vec<String>,
) -> SimReport {
    let clearance = p.file.scene.params().clearance;
    let c = &sim.clearance;
    let scale = 1.0 + clearance;
    let collided = c.distance < clearance - 1e-9 * scale;
    let finite = c.distance.is_finite();
    let mean = if sim.replan_ms.is_empty() {
        0.0
    } else {
        sim.replan_ms.iter().sum::<f64>() / sim.replan_ms.len() as f64
    };
    let max = sim.replan_ms.iter().copied().fold(0.0, f64::max);
    let s = &sim.stats;
    let mode_line = if a.no_replan {
        "planned once at t = 0 (no replanning)".to_string()
    } else {
        let l = loop_config(a, p);
        format!(
            "replanning every {} s ({} iterations, ready {} s after each update)",
            l.period, p.file.motion.iterations, l.latency
        )
    };
    SimReport {
        scene: p.file.name.clone(),
        seed,
        reached: sim.reached,
        collided,
        min_clearance: finite.then_some(c.distance),
        time_s: sim.time_s,
        replans: s.replans,
        executed: sim
            .executed
            .iter()
            .map(|w| [w.arrive, w.depart, w.point[0], w.point[1], w.point[2]])
            .collect(),
        objective: "length",
        algorithm: a.algorithm.name(),
        kernel: a.colony.kernel.name(),
        replanning: !a.no_replan,
        clearance,
        contact: finite && c.distance <= 0.0,
        min_clearance_at: c.at,
        min_clearance_obstacle: c.obstacle,
        samples: c.samples,
        late_replans: s.late,
        kept_plans: s.kept,
        held: s.held,
        unsafe_units: s.unsafe_units,
        dropped_ants: sim.dropped,
        first_plan_ms: sim.first_ms,
        replan_ms_mean: mean,
        replan_ms_max: max,
        events: sim.events.clone(),
        executed_hash: format!("{:016x}", executed_hash(sim)),
        files,
        mode_line,
    }
}

impl Report for SimReport {
    fn text(&self) -> String {
        let mut text = String::new();
        let _ = writeln!(
            text,
            "simulate {}: {} seed {}, {}",
            self.scene, self.algorithm, self.seed, self.mode_line
        );
        let end = if self.reached {
            "reached the goal"
        } else {
            "did not reach the goal; stopped"
        };
        let _ = writeln!(
            text,
            "{end} at {:.3} s, {} waypoints",
            self.time_s,
            self.executed.len()
        );
        if let Some(d) = self.min_clearance {
            let verdict = if self.collided {
                "COLLIDED (closer than the clearance)"
            } else {
                "safe"
            };
            let at = self
                .min_clearance_obstacle
                .map_or(String::new(), |i| format!(" (obstacle[{i}])"));
            let _ = writeln!(
                text,
                "min clearance {d:.4} (clearance {}) at t = {:.2} s{at}: {verdict}",
                self.clearance, self.min_clearance_at
            );
        }
        let _ = writeln!(
            text,
            "replans {} (late {}, kept {}, held {}, unsafe {}), dropped ants {}, replan {:.2} ms mean, {:.2} ms max",
            self.replans,
            self.late_replans,
            self.kept_plans,
            self.held,
            self.unsafe_units,
            self.dropped_ants,
            self.replan_ms_mean,
            self.replan_ms_max
        );
        for e in &self.events {
            let _ = writeln!(text, "  {e}");
        }
        let _ = writeln!(text, "executed hash {}", self.executed_hash);
        for f in &self.files {
            let _ = writeln!(text, "wrote {f}");
        }
        text
    }
}

/// Draws the run as `DIR/STEM-motion.{svg,png}` (as `--format` asks) into `files`.
fn add_plots(
    files: &mut Outputs,
    a: &SimulateArgs,
    dir: &std::path::Path,
    p: &Prepared,
    sim: &SimRun,
) -> Result<(), CliError> {
    let what = "motion figure";
    let fig = MotionFigure::of(p, sim, a.no_replan);
    let stem = format!("{}-motion", file_stem(&p.file.name));
    add_images(files, a.format, dir, &stem, what, &fig)
}
