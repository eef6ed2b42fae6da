//! Tuning probe: runs one colony configuration on the paper scene (SPEC §1) over seeds
//! `1..=runs` and prints mean, best and worst length, the share of runs that reach the grid
//! optimum (within 1e-9 relative, as `host-sim bench`), the mean of the first iteration's best
//! and of the iteration that found the final best, and the wall time per run.
//!
//! ```text
//! cargo run --release -p spacearm-core --example tune -- [key=value ...]
//!   algo=improved|classic   preset=tuned|paper|robust   kernel=fixed|f32
//!   heuristic=ratio|product|detour   lambda=3.0 (detour sharpness)
//!   ants= iterations= q0= decay= rho= tau0= tau_min= beta= restart_after= stop_after= runs=100
//!   memory=1 (print the paper-scene planner's RAM: grid + fixed colony, and stop)
//! ```
//!
//! Unset keys keep the preset's values (improved) or the standard ones (classic); the grid
//! heuristic defaults to the preset's ([`Preset::heuristic`]). Runs are sequential on one
//! thread, so the time per run is comparable with `host-sim bench`'s `mean_time_ms`.

use spacearm_core::colony::{Colony, ColonyConfig, Fixed, Float, Kernel};
use spacearm_core::grid::DETOUR_LAMBDA;
use spacearm_core::params::{Algorithm, Choice, Heuristic, KernelKind, Preset};
use spacearm_core::reference::{
    SMALL_ANTS, SMALL_ITERATIONS, SMALL_MOVES, SMALL_POINTS, SmallGrid, SmallOptimum, SmallPath,
    paper_scene,
};
use std::process::ExitCode;
use std::time::Instant;

type Col<K> = Colony<K, SMALL_POINTS, SMALL_MOVES, SMALL_ANTS, SMALL_ITERATIONS>;

struct Stats {
    mean: f64,
    best: f64,
    worst: f64,
    optimal: usize,
    first: f64,
    found_at: f64,
    ms: f64,
}

fn bench<K: Kernel>(
    grid: &SmallGrid,
    cfg: &ColonyConfig,
    runs: u64,
    opt: f64,
) -> Result<Stats, String> {
    let mut colony: Box<Col<K>> = Box::new(Col::<K>::new());
    let (mut sum, mut best, mut worst, mut optimal, mut first, mut found) =
        (0.0, f64::INFINITY, 0.0_f64, 0, 0.0, 0.0);
    let t = Instant::now();
    for seed in 1..=runs {
        colony.start(grid, cfg, seed).map_err(|e| e.to_string())?;
        colony.run(grid).map_err(|e| e.to_string())?;
        let b = colony.best().ok_or("no best path")?;
        let l = b.length;
        sum += l;
        best = best.min(l);
        worst = worst.max(l);
        optimal += usize::from((l - opt).abs() <= 1e-9 * opt);
        first += colony.history().first().copied().unwrap_or(l);
        found += f64::from(b.iteration);
    }
    let n = runs as f64;
    Ok(Stats {
        mean: sum / n,
        best,
        worst,
        optimal,
        first: first / n,
        found_at: found / n,
        ms: t.elapsed().as_secs_f64() * 1e3 / n,
    })
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tune: {e}");
            ExitCode::from(2)
        }
    }
}

/// The choice called `v`, for key `k`.
fn named<T: Choice>(k: &str, v: &str) -> Result<T, String> {
    T::from_name(v).ok_or_else(|| format!("{k}: unknown name {v}"))
}

fn run() -> Result<(), String> {
    let mut preset = Preset::Tuned;
    let mut algo = Algorithm::Improved;
    let mut kernel = KernelKind::Fixed;
    let mut heuristic: Option<Heuristic> = None;
    let mut lambda = DETOUR_LAMBDA;
    let mut runs = 100u64;
    let mut overrides: Vec<(String, f64)> = Vec::new();
    for arg in std::env::args().skip(1) {
        let (k, v) = arg
            .split_once('=')
            .ok_or(format!("expected key=value, got {arg}"))?;
        match k {
            "preset" => preset = named(k, v)?,
            "algo" => algo = named(k, v)?,
            "kernel" => kernel = named(k, v)?,
            "heuristic" => heuristic = Some(named(k, v)?),
            _ => {
                let x: f64 = v.parse().map_err(|_| format!("{k}: not a number: {v}"))?;
                match k {
                    "lambda" => lambda = x,
                    "runs" => runs = x as u64,
                    _ => overrides.push((k.to_string(), x)),
                }
            }
        }
    }
    let mut cfg = ColonyConfig::for_algorithm(algo, preset);
    for (k, x) in &overrides {
        match k.as_str() {
            "ants" => cfg.ants = *x as u16,
            "iterations" => cfg.iterations = *x as u16,
            "q0" => cfg.q0 = *x,
            "decay" => cfg.local_decay = *x,
            "rho" => cfg.rho = *x,
            "tau0" => cfg.tau0_ratio = *x,
            "tau_min" => cfg.tau_min_ratio = *x,
            "beta" => cfg.beta = *x as u8,
            "restart_after" => cfg.restart_after = *x as u16,
            "stop_after" => cfg.stop_after = *x as u16,
            "memory" => println!(
                "memory: grid {} B, fixed colony {} B, total {} B",
                SmallGrid::memory_bytes(),
                Col::<Fixed>::memory_bytes(),
                SmallGrid::memory_bytes() + Col::<Fixed>::memory_bytes()
            ),
            _ => return Err(format!("unknown key {k}")),
        }
    }
    let heuristic = heuristic.unwrap_or(match algo {
        Algorithm::Classic => Heuristic::Ratio,
        _ => preset.heuristic(),
    });
    let scene = paper_scene().map_err(|e| e.to_string())?;
    let mut grid = Box::new(SmallGrid::new());
    match heuristic {
        Heuristic::Detour => grid.build_detour(&scene, lambda),
        h => grid.build(&scene, h),
    }
    .map_err(|e| e.to_string())?;
    let mut dp = Box::new(SmallOptimum::new());
    let path: SmallPath = dp.solve(&grid).map_err(|e| e.to_string())?;
    let opt = path.length();
    let s = match kernel {
        KernelKind::Float => bench::<Float>(&grid, &cfg, runs, opt)?,
        KernelKind::Fixed => bench::<Fixed>(&grid, &cfg, runs, opt)?,
    };
    if overrides.iter().any(|(k, _)| k == "memory") {
        return Ok(());
    }
    let label: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "{:<58} mean {:.4} ({:+.2}%) best {:.4} worst {:.4} optimal {:>3.0}% it1 {:.3} found@ {:>5.1} {:.2} ms/run",
        label.join(" "),
        s.mean,
        (s.mean / opt - 1.0) * 100.0,
        s.best,
        s.worst,
        100.0 * s.optimal as f64 / runs as f64,
        s.first,
        s.found_at,
        s.ms
    );
    Ok(())
}
