//! How a batch of colony runs converged: iterations run (the stopping rule ends runs
//! early), the iteration and the wall time at which each found its best path, and the
//! pheromone reinitialisations (issue 19). `bench` reports it beside Table 5.

use crate::planner::Outcome;
use serde::Serialize;

/// One run's figures, or their means over a batch of runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// Iterations run.
    #[serde(rename = "mean_iterations")]
    pub iterations: f64,
    /// Iteration (0-based) that found the best path.
    #[serde(rename = "mean_best_iteration")]
    pub best_iteration: f64,
    /// Milliseconds from the start of a run to the end of the iteration that found its best.
    #[serde(rename = "mean_time_to_best_ms")]
    pub ms_to_best: f64,
    /// Pheromone reinitialisations.
    #[serde(rename = "mean_restarts")]
    pub restarts: f64,
}

impl Convergence {
    /// The figures of one run.
    pub fn of_run(o: &Outcome) -> Convergence {
        Convergence {
            iterations: f64::from(o.iterations),
            best_iteration: f64::from(o.best_iteration),
            ms_to_best: o.millis_to_best,
            restarts: f64::from(o.restarts),
        }
    }

    /// The means of `runs`; `None` for no runs.
    pub fn mean(runs: impl ExactSizeIterator<Item = Convergence>) -> Option<Convergence> {
        let n = runs.len();
        if n == 0 {
            return None;
        }
        let mut c = Convergence {
            iterations: 0.0,
            best_iteration: 0.0,
            ms_to_best: 0.0,
            restarts: 0.0,
        };
        for r in runs {
            c.iterations += r.iterations;
            c.best_iteration += r.best_iteration;
            c.ms_to_best += r.ms_to_best;
            c.restarts += r.restarts;
        }
        let n = n as f64;
        Some(Convergence {
            iterations: c.iterations / n,
            best_iteration: c.best_iteration / n,
            ms_to_best: c.ms_to_best / n,
            restarts: c.restarts / n,
        })
    }

    /// One row of the text table (see [`Convergence::HEADER`]).
    pub fn row(&self, name: &str) -> String {
        format!(
            "{name:<10} {:>10.1} {:>10.1} {:>12.3} {:>9.2}",
            self.iterations, self.best_iteration, self.ms_to_best, self.restarts
        )
    }

    /// The text table's header.
    pub const HEADER: &'static str = "algorithm  iterations best found@ ms to best  restarts";

    /// The text table's title.
    pub const TITLE: &'static str = "convergence (means per run; times include thread contention)";
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(iterations: u32, best_iteration: u32, ms: f64, restarts: u32) -> Outcome {
        Outcome {
            points: Vec::new(),
            world: Vec::new(),
            length: 1.0,
            best_iteration,
            history: Vec::new(),
            hash: 0,
            iterations,
            restarts,
            millis: 2.0 * ms,
            millis_to_best: ms,
        }
    }

    #[test]
    fn means_of_known_runs() {
        let runs = [outcome(61, 0, 1.0, 5), outcome(100, 30, 3.0, 2)];
        let c = Convergence::mean(runs.iter().map(Convergence::of_run)).unwrap();
        assert_eq!(
            (c.iterations, c.best_iteration, c.ms_to_best, c.restarts),
            (80.5, 15.0, 2.0, 3.5)
        );
        assert!(Convergence::mean([].into_iter()).is_none());
    }
}
