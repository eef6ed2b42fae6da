//! No `unsafe` in the core or in host-sim (issue 7): both crate roots forbid it (so the
//! compiler refuses any `unsafe` block, function or attribute), and no source file mentions
//! `unsafe` outside comments.

use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("source dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn core_and_host_sim_forbid_unsafe_code() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    for krate_root in [
        "core/src/lib.rs",
        "host-sim/src/lib.rs",
        "host-sim/src/main.rs",
    ] {
        let text = std::fs::read_to_string(root.join(krate_root)).expect("crate root");
        assert!(
            text.lines().any(|l| l.trim() == "#![forbid(unsafe_code)]"),
            "{krate_root} does not forbid unsafe code"
        );
    }
    let mut files = Vec::new();
    sources(&root.join("core/src"), &mut files);
    sources(&root.join("host-sim/src"), &mut files);
    assert!(files.len() > 20);
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let code = code.replace("forbid(unsafe_code)", "");
            assert!(
                !has_unsafe_keyword(&code),
                "{}:{}: {line}",
                f.display(),
                n + 1
            );
        }
    }
}

/// Whether `code` (one line, comments already cut) holds `unsafe` as a word outside string
/// literals: the keyword, not a name such as `unsafe_units` or a word of a message.
fn has_unsafe_keyword(code: &str) -> bool {
    let mut outside = String::new();
    let mut in_string = false;
    let mut escaped = false;
    for c in code.chars() {
        if in_string {
            match (escaped, c) {
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => escaped = false,
            }
        } else if c == '"' {
            in_string = true;
            outside.push(' ');
        } else {
            outside.push(c);
        }
    }
    outside
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|word| word == "unsafe")
}

#[test]
fn the_keyword_check_tells_the_keyword_from_names_and_messages() {
    assert!(has_unsafe_keyword("    unsafe { core::ptr::read(p) }"));
    assert!(has_unsafe_keyword("pub unsafe fn f() {}"));
    assert!(!has_unsafe_keyword("    pub unsafe_units: u32,"));
    assert!(!has_unsafe_keyword("fn an_unsafe_plan_is_refused() {"));
    assert!(!has_unsafe_keyword(r#"    "held {}, unsafe {}", a, b"#));
}
