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

/// Floating-point values that break careless code.
pub const NASTY_F64: [f64; 22] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    1e-300,
    1e-12,
    1e-9,
    0.5,
    1.0,
    -1.0,
    3.0,
    1e6,
    1e9,
    4.294967296e9,
    1e18,
    1e300,
    f64::MAX,
    f64::MIN,
];

/// Textual tokens that break careless parsers (TOML values and structure).
pub const NASTY_TOKENS: [&str; 34] = [
    "nan",
    "inf",
    "-inf",
    "+inf",
    "-nan",
    "0",
    "-0.0",
    "1e308",
    "1e309",
    "-1e308",
    "5e-324",
    "1e-320",
    "18446744073709551615",
    "18446744073709551616",
    "-1",
    "65535",
    "65536",
    "4294967296",
    "[]",
    "[[]]",
    "[1.0, 2.0]",
    "[1.0, 2.0, 3.0, 4.0]",
    "\"x\"",
    "\"start-goal\"",
    "true",
    "{}",
    "[grid]",
    "[[obstacle]]",
    "[aco]",
    "[workspace]",
    "\n",
    "=",
    "#",
    "\u{0}",
];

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

/// One random edit of a byte string: flip, set, insert, delete, duplicate or truncate.
pub fn mutate_bytes(rng: &mut Rng, data: &mut Vec<u8>) {
    let n = data.len();
    match rng.below(8) {
        0 if n > 0 => {
            let i = rng.below(n);
            data[i] ^= 1 << rng.below(8);
        }
        1 if n > 0 => {
            let i = rng.below(n);
            data[i] = *rng.pick(&[0x00, 0x01, 0x7f, 0x80, 0xfe, 0xff]);
        }
        2 => {
            let i = rng.below(n + 1);
            let b = rng.byte();
            data.insert(i, b);
        }
        3 if n > 0 => {
            let i = rng.below(n);
            let len = 1 + rng.below((n - i).min(16));
            data.drain(i..i + len);
        }
        4 if n > 0 => {
            let i = rng.below(n);
            let len = 1 + rng.below((n - i).min(64));
            let chunk: Vec<u8> = data[i..i + len].to_vec();
            let at = rng.below(n + 1);
            data.splice(at..at, chunk);
        }
        5 if n > 0 => {
            let len = rng.below(n);
            data.truncate(len);
        }
        6 if n > 0 => {
            let i = rng.below(n);
            data[i] = rng.byte();
        }
        _ => {
            let i = rng.below(n + 1);
            data.insert(i, 0);
        }
    }
}

/// One random edit of a text: replace a number or word with a nasty token, insert a token,
/// delete or duplicate a line, or a byte-level edit (kept valid UTF-8).
pub fn mutate_text(rng: &mut Rng, text: &mut String) {
    match rng.below(6) {
        0 | 1 => {
            // Replace the k-th numeric/word token.
            let spans = token_spans(text);
            if !spans.is_empty() {
                let (a, b) = *rng.pick(&spans);
                let tok = if rng.one_in(3) {
                    format!("{:e}", rng.pick(&NASTY_F64)).replace("NaN", "nan")
                } else {
                    rng.pick(&NASTY_TOKENS).to_string()
                };
                text.replace_range(a..b, &tok);
            }
        }
        2 => {
            let at = char_boundary(text, rng.below(text.len() + 1));
            let tok = NASTY_TOKENS[rng.below(NASTY_TOKENS.len())];
            text.insert_str(at, tok);
        }
        3 => {
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let k = rng.below(lines.len());
                let mut out: Vec<&str> = lines.clone();
                if rng.one_in(2) {
                    out.remove(k);
                } else {
                    out.insert(rng.below(lines.len() + 1), lines[k]);
                }
                *text = out.join("\n");
            }
        }
        _ => {
            let mut bytes = std::mem::take(text).into_bytes();
            mutate_bytes(rng, &mut bytes);
            *text = String::from_utf8_lossy(&bytes).into_owned();
        }
    }
}

fn char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte ranges of maximal runs of `[A-Za-z0-9_.+-]` (numbers, keys, bare words).
fn token_spans(s: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = None;
    for (i, c) in s.char_indices() {
        let tok = c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '+' | '-');
        match (tok, start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                spans.push((a, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        spans.push((a, s.len()));
    }
    spans
}

/// `tests/fuzz-corpus/<sub>`.
pub fn corpus_dir(sub: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz-corpus")
        .join(sub)
}

/// Every file of `tests/fuzz-corpus/<sub>` with extension `ext`, sorted by name.
pub fn corpus_files(sub: &str, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus_dir(sub))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == ext))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// Parses a corpus frame file: hex bytes, whitespace-separated, `#` starts a comment.
pub fn parse_hex(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("");
        for tok in line.split_whitespace() {
            let mut t = tok;
            while !t.is_empty() {
                let (h, rest) = t.split_at(t.len().min(2));
                out.push(u8::from_str_radix(h, 16).map_err(|e| format!("bad hex {tok:?}: {e}"))?);
                t = rest;
            }
        }
    }
    Ok(out)
}

/// Formats bytes as corpus hex (32 bytes a line).
pub fn to_hex(bytes: &[u8]) -> String {
    bytes
        .chunks(32)
        .map(|c| {
            c.iter()
                .map(|b| format!("{b:02x}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}
