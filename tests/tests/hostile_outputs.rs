//! Hostile input, issue 16: outputs that cannot be written. A full or closed stdout, a
//! `--csv`, `--markdown`, `--plot`, `--out` or golden file that cannot be written is exit
//! code 1 with one line (before: a panic, exit 101), and a command writes all its files or
//! none (before: a CSV written before a later output failed, plot files of a failed run,
//! goldens of earlier scenes). Problems visible before the work are exit code 2.

use std::fs::File;
use std::process::Stdio;

use spacearm_tests::cli::{Sandbox, assert_refused, command};

// The `track` runs that must get as far as writing use `--hold 0 --dt 0.05`: 520 control
// periods on the gate scene, under a second in a debug build.

fn dev_full() -> Stdio {
    Stdio::from(
        File::options()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full"),
    )
}

#[test]
fn a_full_stdout_is_exit_1_and_leaves_no_file() {
    let sb = Sandbox::new();
    let gate = sb.scene("gate.toml", "gate", &[]);
    let q = "0,0.5,0,1,0,0.5,0";
    let cases: [&[&str]; 7] = [
        &["plan", &gate],
        &["plan", &gate, "--json"],
        &["model"],
        &["kinematics", "--q", q, "--json"],
        &[
            "bench",
            &gate,
            "--runs",
            "1",
            "-q",
            "--csv",
            "t.csv",
            "--markdown",
            "t.md",
        ],
        &[
            "track", &gate, "--csv", "t.csv", "--plot", "plots", "--format", "svg", "--hold", "0",
            "--dt", "0.05",
        ],
        &["--help"],
    ];
    for args in cases {
        refused_on_stdout(&sb, args, dev_full(), "No space left");
    }
}

#[test]
fn a_closed_stdout_pipe_is_exit_1_and_leaves_no_file() {
    let sb = Sandbox::new();
    let gate = sb.scene("gate.toml", "gate", &[]);
    for args in [
        &["plan", gate.as_str(), "--json"][..],
        &[
            "track", &gate, "--csv", "t.csv", "--hold", "0", "--dt", "0.05",
        ],
        &["model"],
    ] {
        // The reader is gone before the command starts: every write to stdout is a broken
        // pipe, however fast the command prints (a reader dropped after the spawn races with
        // a command as quick as `model`).
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        refused_on_stdout(&sb, args, Stdio::from(writer), "Broken pipe");
    }
}

/// Runs `args` with `stdout` as its standard output: it must exit 1 naming the failed write
/// and `reason`, and leave the sandbox as it was.
fn refused_on_stdout(sb: &Sandbox, args: &[&str], stdout: Stdio, reason: &str) {
    let before = sb.tree();
    let out = command(sb.dir(), args)
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .expect("run host-sim");
    assert_refused(&out, 1, &["cannot write to stdout", reason], &args);
    assert_eq!(sb.tree(), before, "{args:?} left files behind");
}

#[test]
fn a_closed_stderr_does_not_panic() {
    let sb = Sandbox::new();
    let out = command(sb.dir(), &["plan", "missing.toml"])
        .stderr(dev_full())
        .output()
        .expect("run host-sim");
    assert_eq!(out.status.code(), Some(2), "bad input, reported nowhere");
}

#[test]
fn one_unwritable_file_means_no_file_at_all() {
    let sb = Sandbox::new();
    let gate = sb.scene("gate.toml", "gate", &[]);
    // The CSV would be fine; the Markdown table cannot be written.
    sb.refused(
        &[
            "bench",
            &gate,
            "--runs",
            "1",
            "-q",
            "--csv",
            "t.csv",
            "--markdown",
            "/dev/full",
        ],
        1,
        &["/dev/full: cannot write", "No space left"],
    );
    // The CSV cannot be written: no plot, and no new plot directories.
    sb.refused(
        &[
            "track",
            &gate,
            "--csv",
            "/dev/full",
            "--plot",
            "new/plots",
            "--json",
            "--hold",
            "0",
            "--dt",
            "0.05",
        ],
        1,
        &["/dev/full: cannot write"],
    );
    // A symbolic link to /dev/full as the Markdown file.
    std::os::unix::fs::symlink("/dev/full", sb.dir().join("full.md")).unwrap();
    sb.refused(
        &[
            "bench",
            &gate,
            "--runs",
            "1",
            "-q",
            "--markdown",
            "full.md",
            "--csv",
            "t.csv",
        ],
        1,
        &["full.md: cannot write"],
    );
    // The convergence PNG's place is taken by a directory: no scene figure either.
    std::fs::create_dir_all(sb.dir().join("plots/gate-convergence.png")).unwrap();
    sb.refused(
        &[
            "plot", &gate, "--runs", "1", "--format", "png", "--out", "plots", "-q",
        ],
        1,
        &["gate-convergence.png: cannot write", "is a directory"],
    );
    // The second scene's golden file is a link to /dev/full: the first scene's golden file
    // is not written either.
    std::fs::create_dir(sb.dir().join("scenes")).unwrap();
    sb.scene(
        "scenes/a.toml",
        "gate",
        &[("name = \"gate\"", "name = \"a\"")],
    );
    sb.scene(
        "scenes/b.toml",
        "gate",
        &[("name = \"gate\"", "name = \"b\"")],
    );
    std::fs::create_dir(sb.dir().join("golden")).unwrap();
    std::os::unix::fs::symlink("/dev/full", sb.dir().join("golden/b.txt")).unwrap();
    let (s, g) = (sb.arg("scenes"), sb.arg("golden"));
    sb.refused(
        &[
            "verify", "--scenes", &s, "--golden", &g, "--seeds", "1", "--bless",
        ],
        1,
        &["b.txt: cannot write"],
    );
}

#[test]
fn outputs_that_cannot_be_written_are_refused_before_the_work() {
    let sb = Sandbox::new();
    let gate = sb.scene("gate.toml", "gate", &[]);
    sb.write("file", "not a directory");
    std::fs::create_dir(sb.dir().join("dir")).unwrap();
    let model = sb.model("m.toml", &[]);
    for (args, needles) in [
        (
            &["plot", gate.as_str(), "--out", "file", "--json"][..],
            &["file: cannot create", "not a directory"][..],
        ),
        (&["plot", &gate, "--out", "file/sub"], &["cannot create"]),
        (&["plot", &gate, "--out", "/dev/full/x"], &["cannot create"]),
        (&["track", &gate, "--plot", "file/sub"], &["cannot create"]),
        (
            &["bench", &gate, "--csv", "dir"],
            &["dir: cannot write", "is a directory"],
        ),
        (
            &["bench", &gate, "--markdown", "no/such/t.md"],
            &["does not exist"],
        ),
        (
            &["track", &gate, "--csv", "no/such/t.csv"],
            &["does not exist"],
        ),
        // Outputs that name an input or each other.
        (
            &["bench", &gate, "--csv", &gate],
            &["--csv", "the scene file"],
        ),
        (
            &["bench", &gate, "--csv", "t", "--markdown", "./t"],
            &["--markdown", "same file as --csv"],
        ),
        (
            &["track", &gate, "--model", &model, "--csv", &model],
            &["the model file"],
        ),
    ] {
        sb.refused(args, 2, needles);
    }
    // The golden file of a scene is a directory: refused before any run.
    std::fs::create_dir(sb.dir().join("scenes")).unwrap();
    sb.scene("scenes/gate.toml", "gate", &[]);
    std::fs::create_dir_all(sb.dir().join("golden/gate.txt")).unwrap();
    let (s, g) = (sb.arg("scenes"), sb.arg("golden"));
    sb.refused(
        &["verify", "--scenes", &s, "--golden", &g, "--bless"],
        2,
        &["gate.txt: cannot write", "is a directory"],
    );
    sb.refused(
        &["verify", "--scenes", &s, "--golden", "file", "--bless"],
        2,
        &["cannot create"],
    );
}

#[test]
fn devices_are_written_in_place_and_files_replaced_whole() {
    let sb = Sandbox::new();
    let gate = sb.scene("gate.toml", "gate", &[]);
    sb.write("t.csv", "old contents\n");
    let out = sb.run(&[
        "bench",
        &gate,
        "--runs",
        "1",
        "-q",
        "--csv",
        "t.csv",
        "--markdown",
        "/dev/null",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(sb.dir().join("t.csv")).unwrap();
    assert!(csv.starts_with("algorithm,mean,"), "{csv}");
    // Only the inputs and the replaced CSV: no temporary file left beside it.
    let names: Vec<_> = sb.tree().into_iter().collect();
    assert_eq!(names.len(), 2, "{names:?}");
}
