//! The tuning and evaluation harness (issue 19): one colony configuration over a set of
//! generated scenes ([`crate::scene_sets`]) and seeds, measured against each scene's grid optimum
//! (the DP), with every best path checked by the independent [`Checker`].
//!
//! Runs are spread over threads with rayon and collected in (scene, seed) order, so every
//! figure but the times is a pure function of the configuration, the scenes and the seeds.

use crate::Checker;
use crate::bridge;
use crate::scene_sets::Generated;
use rayon::prelude::*;
use spacearm_core::colony::{Colony, ColonyConfig, Fixed, Float, Kernel, Preset};
use spacearm_core::grid::{DETOUR_LAMBDA, Heuristic};
use spacearm_core::params::Choice;
use spacearm_core::path::GridPath;
use spacearm_core::reference::{
    HOST_ANTS, HOST_ITERATIONS, HOST_MOVES, HOST_POINTS, HostGrid, HostOptimum, HostPath,
};
use std::time::Instant;

type HostColonyOf<K> = Colony<K, HOST_POINTS, HOST_MOVES, HOST_ANTS, HOST_ITERATIONS>;

/// What to run: the grid's heuristic and the colony.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// The grid heuristic.
    pub heuristic: Heuristic,
    /// λ of a [`Heuristic::Detour`] grid.
    pub lambda: f64,
    /// The colony.
    pub config: ColonyConfig,
    /// `f32` kernel instead of the fixed-point one.
    pub float: bool,
}

impl Setup {
    /// A preset on its own grid.
    pub fn preset(p: Preset) -> Setup {
        Setup {
            heuristic: p.heuristic(),
            lambda: DETOUR_LAMBDA,
            config: ColonyConfig::improved(p),
            float: false,
        }
    }

    /// Applies `key=value` overrides (`preset`, `heuristic`, `lambda`, `kernel`, `ants`,
    /// `iterations`, `q0`, `decay`, `rho`, `k`, `tau0`, `tau_min`, `beta`), left to right.
    pub fn apply(&mut self, arg: &str) -> Result<(), String> {
        let (k, v) = arg
            .split_once('=')
            .ok_or(format!("expected key=value, got {arg}"))?;
        let num = || {
            v.parse::<f64>()
                .map_err(|_| format!("{k}: not a number: {v}"))
        };
        let c = &mut self.config;
        match k {
            "preset" => {
                *self = Setup::preset(Preset::from_name(v).ok_or(format!("unknown preset {v}"))?)
            }
            "heuristic" => {
                self.heuristic = match v {
                    "ratio" => Heuristic::Ratio,
                    "product" => Heuristic::Product,
                    "detour" => Heuristic::Detour,
                    _ => return Err(format!("unknown heuristic {v}")),
                }
            }
            "kernel" => self.float = v == "f32",
            "lambda" => self.lambda = num()?,
            "restart_after" => c.restart_after = num()? as u16,
            "stop_after" => c.stop_after = num()? as u16,
            "ants" => c.ants = num()? as u16,
            "iterations" => c.iterations = num()? as u16,
            "q0" => c.q0 = num()?,
            "decay" => c.local_decay = num()?,
            "rho" => c.rho = num()?,
            "k" => c.deposit = num()?,
            "tau0" => c.tau0_ratio = num()?,
            "tau_min" => c.tau_min_ratio = num()?,
            "beta" => c.beta = num()? as u8,
            _ => return Err(format!("unknown key {k}")),
        }
        Ok(())
    }
}

/// One run's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    /// Best exact length.
    pub length: f64,
    /// Iteration that found it.
    pub found_at: u32,
    /// Iterations run.
    pub iterations: u32,
    /// Wall time, ms.
    pub ms: f64,
}

/// One scene's results over all seeds.
#[derive(Clone, Debug)]
pub struct SceneResult {
    /// The scene's name.
    pub name: String,
    /// Its grid optimum.
    pub optimum: f64,
    /// One entry per seed, in seed order.
    pub runs: Vec<Run>,
}

impl SceneResult {
    /// Mean length over the optimum.
    pub fn mean_ratio(&self) -> f64 {
        self.runs.iter().map(|r| r.length).sum::<f64>() / self.runs.len() as f64 / self.optimum
    }

    /// Worst length over the optimum.
    pub fn worst_ratio(&self) -> f64 {
        self.runs.iter().map(|r| r.length).fold(0.0, f64::max) / self.optimum
    }

    /// Runs that reached the optimum (within 1e-9 relative, as `host-sim bench`).
    pub fn optimal_runs(&self) -> usize {
        self.runs
            .iter()
            .filter(|r| (r.length - self.optimum).abs() <= 1e-9 * self.optimum)
            .count()
    }

    /// Mean of a run figure.
    pub fn mean_of(&self, f: impl Fn(&Run) -> f64) -> f64 {
        self.runs.iter().map(f).sum::<f64>() / self.runs.len() as f64
    }
}

/// A scene prepared for many runs: its grid, optimum and independent checker.
pub struct Bench {
    /// The scene.
    pub scene: Generated,
    /// Its grid, built with the setup's heuristic.
    pub grid: Box<HostGrid>,
    /// The grid optimum.
    pub optimum: HostPath,
    /// The independent checker.
    pub checker: Checker,
}

impl Bench {
    /// Builds the grid and solves the DP.
    pub fn new(scene: &Generated, setup: &Setup) -> Result<Bench, String> {
        let core = bridge::scene(&scene.raw).map_err(|e| format!("{}: {e}", scene.name))?;
        let mut grid = Box::new(HostGrid::new());
        match setup.heuristic {
            Heuristic::Detour => grid.build_detour(&core, setup.lambda),
            h => grid.build(&core, h),
        }
        .map_err(|e| format!("{}: {e}", scene.name))?;
        let mut dp = Box::new(HostOptimum::new());
        let optimum = dp
            .solve(&grid)
            .map_err(|e| format!("{}: {e}", scene.name))?;
        let checker = Checker::new(&scene.raw).map_err(|e| format!("{}: {e:?}", scene.name))?;
        Ok(Bench {
            scene: scene.clone(),
            grid,
            optimum,
            checker,
        })
    }

    /// One run of `setup`, its best path checked by the independent checker.
    pub fn run(&self, setup: &Setup, seed: u64) -> Result<Run, String> {
        if setup.float {
            self.run_with::<Float>(setup, seed)
        } else {
            self.run_with::<Fixed>(setup, seed)
        }
    }

    fn run_with<K: Kernel>(&self, setup: &Setup, seed: u64) -> Result<Run, String> {
        let name = &self.scene.name;
        let mut colony = Box::new(HostColonyOf::<K>::new());
        let t = Instant::now();
        colony
            .start(&self.grid, &setup.config, seed)
            .map_err(|e| format!("{name}: {e}"))?;
        let progress = colony.run(&self.grid).map_err(|e| format!("{name}: {e}"))?;
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let best = colony.best().ok_or(format!("{name}: no best path"))?;
        let path: GridPath<{ HOST_MOVES + 1 }> = colony
            .best_path(&self.grid)
            .ok_or(format!("{name}: best path is not a grid path"))?;
        let pts = bridge::world_points(&self.grid, &path);
        self.checker
            .check_path(&pts, best.length)
            .map_err(|f| format!("{name} seed {seed}: invalid path: {f:?}"))?;
        Ok(Run {
            length: best.length,
            found_at: best.iteration,
            iterations: progress.iteration,
            ms,
        })
    }
}

/// Builds every scene's [`Bench`] for `setup` (in parallel, in order).
pub fn benches(scenes: &[Generated], setup: &Setup) -> Result<Vec<Bench>, String> {
    crate::on_big_stacks(|| {
        scenes
            .par_iter()
            .map(|s| Bench::new(s, setup))
            .collect::<Result<Vec<_>, _>>()
    })?
}

/// Runs `setup` on every scene for `seeds`; one [`SceneResult`] per scene, in order.
pub fn colony(
    scenes: &[Generated],
    setup: &Setup,
    seeds: std::ops::RangeInclusive<u64>,
) -> Result<Vec<SceneResult>, String> {
    colony_on(&benches(scenes, setup)?, setup, seeds)
}

/// [`colony`] on benches already built (with `setup`'s heuristic).
pub fn colony_on(
    benches: &[Bench],
    setup: &Setup,
    seeds: std::ops::RangeInclusive<u64>,
) -> Result<Vec<SceneResult>, String> {
    let jobs: Vec<(usize, u64)> = (0..benches.len())
        .flat_map(|i| seeds.clone().map(move |s| (i, s)))
        .collect();
    let runs: Vec<Run> = crate::on_big_stacks(|| {
        jobs.par_iter()
            .map(|&(i, s)| benches[i].run(setup, s))
            .collect::<Result<Vec<_>, _>>()
    })??;
    let per = runs.len() / benches.len().max(1);
    Ok(benches
        .iter()
        .zip(runs.chunks(per.max(1)))
        .map(|(b, r)| SceneResult {
            name: b.scene.name.clone(),
            optimum: b.optimum.length(),
            runs: r.to_vec(),
        })
        .collect())
}
