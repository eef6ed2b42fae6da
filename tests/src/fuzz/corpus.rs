//! The corpus directory and the hex form of its binary inputs.

use std::path::PathBuf;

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
