//! Hostile input, issue 16: one argument or file must not make `host-sim` run for hours or
//! fill the memory. Each case runs the real binary in a sandbox and asserts exit code 2, the
//! one-line message naming the bound, and that nothing was written (no CSV, no plot, no
//! golden file, no directory). Before: `track --dt 1e-9` ran for minutes growing ~30 MB/s,
//! a 30 MB scene took 2.4 GB (larger ones aborted, exit 134), `plan /dev/zero` read without
//! end.

use spacearm_tests::cli::Sandbox;

#[test]
fn tracking_step_counts_are_bounded_before_the_run() {
    let sb = Sandbox::new();
    let scene = sb.scene("s.toml", "paper", &[]);
    let outputs = ["--csv", "t.csv", "--plot", "plots"];
    for (flags, needles) in [
        (
            &["--dt", "1e-9"][..],
            &["control periods", "100000 allowed", "--dt"][..],
        ),
        (&["--speed", "1e-6"], &["control periods", "--speed"]),
        // 3600 s at 100 Hz: 360,000 periods.
        (&["--hold", "3600"], &["control periods", "--hold"]),
        (
            &["--substeps", "255", "--speed", "0.005"],
            &["integrations", "--substeps"],
        ),
    ] {
        let mut args = vec!["track", scene.as_str(), "--json"];
        args.extend_from_slice(flags);
        args.extend_from_slice(&outputs);
        sb.refused(&args, 2, needles);
    }
}

#[test]
fn tracking_options_outside_their_meaningful_range_are_refused() {
    let sb = Sandbox::new();
    let scene = sb.scene("s.toml", "paper", &[]);
    for (flag, value) in [
        ("--dt", "1e300"),
        ("--dt", "5e-324"),
        ("--speed", "1e300"),
        ("--speed", "nan"),
        ("--hold", "-1"),
        ("--reach-fraction", "0"),
    ] {
        // `--hold=-1`: after a space, a value may not start with '-'.
        let arg = format!("{flag}={value}");
        sb.refused(&["track", &scene, &arg, "--csv", "t.csv"], 2, &[flag]);
    }
    sb.refused(&["track", &scene, "--substeps", "0"], 2, &["--substeps"]);
}

#[test]
fn input_files_are_read_only_up_to_their_limit() {
    let sb = Sandbox::new();
    // Tens of megabytes of [[obstacle]] tables, although a scene holds at most 16.
    let mut big = std::fs::read_to_string(sb.scene("head.toml", "paper", &[])).unwrap();
    let table = "[[obstacle]]\nvertices = [[4,4,1],[4,8,1],[8,4,1],[8,8,1],[5,5,4],[7,5,4],[5,7,4],[7,7,4]]\n";
    big.push_str(&table.repeat((32 << 20) / table.len()));
    let big = sb.write("big.toml", &big);
    // Just over the limit: comments only.
    let mut padded = std::fs::read_to_string(sb.scene("p.toml", "gate", &[])).unwrap();
    padded.push_str(&format!("# {}\n", "x".repeat(1 << 20)));
    let padded = sb.write("padded.toml", &padded);
    for scene in [big.as_str(), padded.as_str(), "/dev/zero"] {
        sb.refused(
            &["plan", scene, "--json"],
            2,
            &["larger than 1048576 bytes"],
        );
        sb.refused(&["track", scene, "--csv", "t.csv"], 2, &["larger than"]);
    }
    sb.refused(
        &["model", "--model", "/dev/zero"],
        2,
        &["model file /dev/zero", "larger than 1048576 bytes"],
    );
    sb.refused(
        &[
            "kinematics",
            "--q",
            "0,0,0,0,0,0,0",
            "--model",
            &big,
            "--json",
        ],
        2,
        &["larger than"],
    );
    // A golden file over 8 MiB (sparse: no disk needed).
    let scenes = sb.dir().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    std::fs::copy(sb.scene("g.toml", "gate", &[]), scenes.join("gate.toml")).unwrap();
    let golden = sb.dir().join("golden");
    std::fs::create_dir(&golden).unwrap();
    let f = std::fs::File::create(golden.join("gate.txt")).unwrap();
    f.set_len(9 << 20).unwrap();
    let (s, g) = (scenes.display().to_string(), golden.display().to_string());
    sb.refused(
        &["verify", "--scenes", &s, "--golden", &g, "--seeds", "1"],
        2,
        &["gate.txt", "larger than 8388608 bytes"],
    );
}

#[test]
fn colony_work_is_bounded_across_runs_and_scene_settings() {
    let sb = Sandbox::new();
    let paper = sb.scene("paper.toml", "paper", &[]);
    // 100,000 runs of each colony: 3.9e11 candidate evaluations.
    sb.refused(
        &[
            "bench", &paper, "--runs", "100000", "--csv", "t.csv", "--json",
        ],
        2,
        &["colony candidates", "1e11 allowed", "--runs"],
    );
    // The scene's own [aco] table at the host capacity: 64 ants x 1024 iterations.
    let heavy = sb.scene(
        "heavy.toml",
        "paper",
        &[("seed = 1", "seed = 1\nants = 64\niterations = 1024")],
    );
    sb.refused(
        &["bench", &heavy, "--runs", "2000", "--markdown", "t.md"],
        2,
        &["colony candidates", "[aco] ants or iterations"],
    );
    sb.refused(
        &[
            "plot",
            &heavy,
            "--runs",
            "2000",
            "--algorithm",
            "improved",
            "--out",
            "p",
        ],
        2,
        &["colony candidates"],
    );
    // verify: 201 planes per scene, 1000 seeds (verify ignores [aco]; the grid counts).
    let scenes = sb.dir().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    let fine = sb.scene(
        "f.toml",
        "paper",
        &[("spacing = [1.0, 1.0, 1.0]", "spacing = [0.1, 1.0, 1.0]")],
    );
    std::fs::copy(&fine, scenes.join("fine.toml")).unwrap();
    let s = scenes.display().to_string();
    let g = sb.arg("golden");
    sb.refused(
        &[
            "verify", "--scenes", &s, "--golden", &g, "--seeds", "1000", "--bless",
        ],
        2,
        &["colony candidates", "--seeds"],
    );
}

#[test]
fn verify_takes_a_bounded_number_of_scene_files() {
    let sb = Sandbox::new();
    for i in 0..257 {
        sb.write(&format!("scenes/s{i:03}.toml"), "");
    }
    let s = sb.arg("scenes");
    let g = sb.arg("golden");
    sb.refused(
        &["verify", "--scenes", &s, "--golden", &g, "--bless"],
        2,
        &["more than 256 *.toml scenes"],
    );
}
