//! Running the real `host-sim` binary from the cross-crate tests (ripgrep-style).
//!
//! [`host_sim`] builds the binary once per test process with the outer cargo (dev profile,
//! the outer target directory), so a test never runs a stale binary left by an older build.
//! [`tree`] lists a directory recursively, so a test can assert that a refused command left
//! nothing behind and wrote nothing elsewhere.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

pub use crate::qemu::{cargo, root, target_dir};

/// The `host-sim` binary, built (or found up to date) by cargo on first use.
pub fn host_sim() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| build(false))
}

/// The release `host-sim` binary (for the suites that run hundreds of closed loops, about
/// thirty times faster than the dev build), built by cargo on first use.
pub fn host_sim_release() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| build(true))
}

fn build(release: bool) -> PathBuf {
    let mut args = vec!["build", "-q", "-p", "host-sim", "--bin", "host-sim"];
    if release {
        args.push("--release");
    }
    let status = cargo()
        .args(&args)
        .stdout(Stdio::null())
        .status()
        .expect("run cargo build -p host-sim");
    assert!(status.success(), "cargo build -p host-sim failed");
    let bin = target_dir()
        .join(if release { "release" } else { "debug" })
        .join(format!("host-sim{}", std::env::consts::EXE_SUFFIX));
    assert!(bin.is_file(), "{} was not built", bin.display());
    bin
}

/// A `host-sim` command with `args`, run in `cwd` (so that relative outputs land there).
pub fn command(cwd: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(host_sim());
    c.current_dir(cwd).args(args);
    c
}

/// Runs `host-sim` with `args` in `cwd` and waits for it.
pub fn run(cwd: &Path, args: &[&str]) -> Output {
    command(cwd, args).output().expect("run host-sim")
}

/// Every path below `dir` (relative to it), directories included.
pub fn tree(dir: &Path) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if let Ok(rel) = p.strip_prefix(dir) {
                out.insert(rel.to_path_buf());
            }
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            }
        }
    }
    out
}

/// A temporary directory that is a command's working directory and holds its inputs: what a
/// refused command left there (or anywhere in it) shows in [`Sandbox::tree`].
pub struct Sandbox {
    dir: tempfile::TempDir,
}

impl Default for Sandbox {
    fn default() -> Self {
        Self::new()
    }
}

impl Sandbox {
    /// An empty sandbox.
    pub fn new() -> Sandbox {
        Sandbox {
            dir: tempfile::tempdir().expect("temporary directory"),
        }
    }

    /// The sandbox directory.
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    /// `rel` inside the sandbox, as a string argument.
    pub fn arg(&self, rel: &str) -> String {
        self.dir.path().join(rel).display().to_string()
    }

    /// Writes `text` to `rel` (creating its directory) and returns its path as an argument.
    pub fn write(&self, rel: &str, text: &str) -> String {
        let p = self.dir.path().join(rel);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).expect("create directory");
        }
        std::fs::write(&p, text).expect("write input");
        p.display().to_string()
    }

    /// The repository's `scenes/NAME.toml` with each `(from, to)` replaced once (every `from`
    /// must occur), written to `rel`.
    pub fn scene(&self, rel: &str, name: &str, edits: &[(&str, &str)]) -> String {
        let path = root().join("scenes").join(format!("{name}.toml"));
        let mut text = std::fs::read_to_string(&path).expect("scene file");
        for (from, to) in edits {
            assert!(text.contains(from), "{name}.toml has no {from:?}");
            text = text.replacen(from, to, 1);
        }
        self.write(rel, &text)
    }

    /// The repository's model file with each `(from, to)` replaced once, written to `rel`.
    pub fn model(&self, rel: &str, edits: &[(&str, &str)]) -> String {
        let mut text =
            std::fs::read_to_string(root().join("models/srs7.toml")).expect("model file");
        for (from, to) in edits {
            assert!(text.contains(from), "srs7.toml has no {from:?}");
            text = text.replacen(from, to, 1);
        }
        self.write(rel, &text)
    }

    /// Every path in the sandbox.
    pub fn tree(&self) -> BTreeSet<PathBuf> {
        tree(self.dir.path())
    }

    /// Runs `host-sim` in the sandbox.
    pub fn run(&self, args: &[&str]) -> Output {
        run(self.dir.path(), args)
    }

    /// Runs `host-sim` in the sandbox, asserts it was refused with `code` and one line on
    /// stderr containing every needle (and, under `--json`, one `{"error"}` object on stdout,
    /// else nothing there), and that the sandbox is unchanged: nothing written, nothing left.
    pub fn refused(&self, args: &[&str], code: i32, needles: &[&str]) -> String {
        let before = self.tree();
        let out = self.run(args);
        let stderr = assert_refused(&out, code, needles, &args);
        if args.contains(&"--json") {
            let v: serde_json::Value = serde_json::from_slice(&out.stdout)
                .unwrap_or_else(|e| panic!("{args:?}: stdout is not one JSON object: {e}"));
            let msg = v["error"].as_str().unwrap_or_default();
            assert!(
                needles.iter().all(|n| msg.contains(n)),
                "{args:?}: JSON error {msg:?}"
            );
        } else {
            assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
        }
        assert_eq!(self.tree(), before, "{args:?}: the sandbox changed");
        stderr
    }
}

/// Asserts exit code `code`, exactly one stderr line, no panic, and every needle in it.
pub fn assert_refused(
    out: &Output,
    code: i32,
    needles: &[&str],
    what: &dyn std::fmt::Debug,
) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(code),
        "{what:?}: exit {:?}, stderr {stderr}",
        out.status.code()
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "{what:?}: {stderr:?}");
    assert!(!stderr.contains("panicked"), "{what:?}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{what:?}: {stderr:?} lacks {n:?}");
    }
    stderr
}
