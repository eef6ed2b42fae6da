//! The inputs that break careless code, and the mutators that make them from a seed.

use super::Rng;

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
