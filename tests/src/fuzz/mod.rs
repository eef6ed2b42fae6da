//! A small, deterministic fuzz harness for stable Rust (issue 7): a seeded generator, byte
//! and text mutators, a time budget, and the corpus directory.
//!
//! Every case `i` of a run is generated from `case_seed(base, i)` alone, so a finding is
//! reproduced by its printed seed (`SPACEARM_FUZZ_SEED=<base>` and the case number, or by
//! the input file the harness writes). The number of cases depends on the time budget, the
//! sequence of cases does not.
//!
//! Environment:
//! - `SPACEARM_FUZZ_SECS`: time budget per fuzz target in seconds (default 1, so that
//!   `cargo test` stays quick; `scripts/fuzz.sh` sets it for the CI run).
//! - `SPACEARM_FUZZ_SEED`: base seed (default 0x5eed).
//! - `SPACEARM_FUZZ_MAX_CASES`: optional cap on the number of cases.
//! - `SPACEARM_FUZZ_OUT`: where failing inputs are written (default the system temp dir).

mod corpus;
mod mutate;

pub use corpus::{corpus_dir, corpus_files, parse_hex, to_hex};
pub use mutate::{NASTY_F64, NASTY_TOKENS, mutate_bytes, mutate_text};

use std::path::PathBuf;
use std::time::{Duration, Instant};

/// SplitMix64: tiny, seeded, reproducible.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64 random bits.
    pub fn u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (0 when `n == 0`).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.u64() % n as u64) as usize
        }
    }

    /// True with probability `1/n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// A random element of a non-empty slice.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A random byte.
    pub fn byte(&mut self) -> u8 {
        self.u64() as u8
    }
}

/// The seed of case `i` of a run with base seed `base`.
pub fn case_seed(base: u64, i: u64) -> u64 {
    Rng::new(base ^ i.wrapping_mul(0xA24B_AED4_963E_E407)).u64()
}

/// How long a fuzz target runs and how many cases it may take.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Time budget.
    pub time: Duration,
    /// Optional case cap.
    pub max_cases: Option<u64>,
    /// Base seed.
    pub seed: u64,
}

impl Budget {
    /// The budget from the environment (module docs).
    pub fn from_env() -> Budget {
        let var = |k: &str| std::env::var(k).ok();
        let secs = var("SPACEARM_FUZZ_SECS")
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(1.0);
        let seed = var("SPACEARM_FUZZ_SEED")
            .and_then(|s| {
                let s = s.trim_start_matches("0x");
                u64::from_str_radix(s, 16).ok()
            })
            .unwrap_or(0x5eed);
        Budget {
            time: Duration::from_secs_f64(secs),
            max_cases: var("SPACEARM_FUZZ_MAX_CASES").and_then(|s| s.parse().ok()),
            seed,
        }
    }
}

/// What a fuzz run did.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Cases run.
    pub cases: u64,
    /// Wall time.
    pub elapsed: Duration,
    /// Failures: (case seed, message, file the input was written to).
    pub findings: Vec<(u64, String, Option<PathBuf>)>,
    /// Named counters of outcomes (accepted, each error kind, ...).
    pub outcomes: std::collections::BTreeMap<String, u64>,
}

impl Report {
    /// Counts one outcome.
    pub fn count(&mut self, what: impl Into<String>) {
        *self.outcomes.entry(what.into()).or_insert(0) += 1;
    }

    /// Prints the run's summary on stderr (visible with `--nocapture`) and panics if any
    /// case failed.
    pub fn finish(&self, name: &str, budget: &Budget) {
        let secs = self.elapsed.as_secs_f64();
        eprintln!(
            "FUZZ {name}: {} cases in {:.1} s ({:.0}/s), seed {:#x}, {} findings",
            self.cases,
            secs,
            self.cases as f64 / secs.max(1e-9),
            budget.seed,
            self.findings.len()
        );
        let outcomes: Vec<String> = self
            .outcomes
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        eprintln!("FUZZ {name}: outcomes {}", outcomes.join(" "));
        for (seed, msg, file) in &self.findings {
            eprintln!("FUZZ {name}: FINDING case seed {seed:#x}: {msg} (input: {file:?})");
        }
        assert!(
            self.findings.is_empty(),
            "{name}: {} fuzz findings (see stderr)",
            self.findings.len()
        );
    }
}

/// Runs `case(rng, report)` on fresh case seeds until the budget is spent (at least one
/// case). A panic inside a case is a finding: the input returned by `input_of` for the same
/// seed is written to `SPACEARM_FUZZ_OUT` so it can be added to the corpus.
pub fn run<F, G>(name: &str, budget: &Budget, mut case: F, input_of: G) -> Report
where
    F: FnMut(&mut Rng, &mut Report) -> Result<(), String>,
    G: Fn(u64) -> Vec<u8>,
{
    let start = Instant::now();
    let mut report = Report::default();
    loop {
        let i = report.cases;
        if i > 0 && (start.elapsed() >= budget.time || budget.max_cases.is_some_and(|m| i >= m)) {
            break;
        }
        let seed = case_seed(budget.seed, i);
        let mut rng = Rng::new(seed);
        let result =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| case(&mut rng, &mut report)));
        let failure = match result {
            Ok(Ok(())) => None,
            Ok(Err(msg)) => Some(msg),
            Err(p) => Some(format!(
                "panic: {}",
                p.downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| p.downcast_ref::<&str>().copied())
                    .unwrap_or("?")
            )),
        };
        if let Some(msg) = failure {
            let dir = std::env::var_os("SPACEARM_FUZZ_OUT")
                .map(PathBuf::from)
                .unwrap_or_else(std::env::temp_dir);
            let file = dir.join(format!("{name}-{seed:016x}.bin"));
            let saved = std::fs::write(&file, input_of(seed)).ok().map(|_| file);
            if report.findings.len() < 20 {
                report.findings.push((seed, msg, saved));
            }
        }
        report.cases += 1;
    }
    report.elapsed = start.elapsed();
    report
}
