//! Summary statistics of a batch of runs (the columns of Table 5).

/// Mean, extremes, population standard deviation, share of optimal runs, mean time: the
/// SPEC §7 STATS object as it serialises.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Mean length.
    pub mean: f64,
    /// Shortest length.
    pub min: f64,
    /// Longest length.
    pub max: f64,
    /// Population standard deviation of the lengths.
    pub std: f64,
    /// Share of runs within 1e-9 relative of the optimum.
    pub optimal_share: f64,
    /// Mean wall time per run, milliseconds.
    pub mean_time_ms: f64,
}

impl Summary {
    /// Summarises `(length, millis)` pairs against `optimum`. `None` for no runs.
    pub fn of(runs: &[(f64, f64)], optimum: f64) -> Option<Summary> {
        if runs.is_empty() {
            return None;
        }
        let n = runs.len() as f64;
        let mean = runs.iter().map(|r| r.0).sum::<f64>() / n;
        let var = runs.iter().map(|r| (r.0 - mean).powi(2)).sum::<f64>() / n;
        let optimal = runs
            .iter()
            .filter(|r| (r.0 - optimum).abs() <= 1e-9 * optimum.abs())
            .count();
        Some(Summary {
            mean,
            min: runs.iter().map(|r| r.0).fold(f64::INFINITY, f64::min),
            max: runs.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max),
            std: var.sqrt(),
            optimal_share: optimal as f64 / n,
            mean_time_ms: runs.iter().map(|r| r.1).sum::<f64>() / n,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_known_values() {
        let s = Summary::of(&[(1.0, 2.0), (3.0, 4.0)], 1.0).unwrap();
        assert_eq!((s.mean, s.min, s.max, s.std), (2.0, 1.0, 3.0, 1.0));
        assert_eq!((s.optimal_share, s.mean_time_ms), (0.5, 3.0));
        assert!(Summary::of(&[], 1.0).is_none());
    }
}
