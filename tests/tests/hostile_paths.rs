//! Hostile input, issue 16: paths chosen by file contents. A scene's `name` names its golden
//! file (`verify --bless`) and its plot files; before, `name = "../x"` or an absolute name
//! wrote outside `--golden`, and two scenes of one name overwrote each other's golden file,
//! after which `verify` could never pass. `verify --seeds 1` against goldens blessed with more
//! seeds reported "result changed" when nothing had changed.

use spacearm_tests::cli::{Sandbox, root};

/// A scenes directory in the sandbox with `gate.toml` renamed as each of `names` (file
/// `s<i>.toml`), returning the `--scenes` and `--golden` arguments.
fn scenes(sb: &Sandbox, names: &[&str]) -> (String, String) {
    for (i, name) in names.iter().enumerate() {
        let line = format!("name = {name:?}");
        sb.scene(
            &format!("scenes/s{i}.toml"),
            "gate",
            &[("name = \"gate\"", &line)],
        );
    }
    (sb.arg("scenes"), sb.arg("golden"))
}

#[test]
fn scene_names_cannot_leave_the_golden_directory() {
    // An absolute name would have written into another directory: check that one too.
    let outside = Sandbox::new();
    let absolute = format!("{}/x", outside.dir().display());
    let long = "n".repeat(65);
    for name in [
        "../x",
        &absolute,
        "a/b",
        "..",
        ".hidden",
        "",
        "a b",
        "a\nb",
        "tab\there",
        &long,
    ] {
        // `refused` checks that the sandbox (golden directory's parent included) is unchanged.
        let sb = Sandbox::new();
        let (s, g) = scenes(&sb, &[name]);
        sb.refused(
            &[
                "verify", "--scenes", &s, "--golden", &g, "--seeds", "1", "--bless",
            ],
            2,
            &["s0.toml:", "name: must be 1 to 64 of the characters"],
        );
        // Every command refuses the name, not only verify.
        let scene = sb.arg("scenes/s0.toml");
        sb.refused(&["plan", &scene, "--json"], 2, &["name:"]);
    }
    assert!(outside.tree().is_empty(), "{:?}", outside.tree());
}

#[test]
fn two_scenes_of_one_name_are_refused_before_any_golden_is_written() {
    let sb = Sandbox::new();
    let (s, g) = scenes(&sb, &["twin", "other", "twin"]);
    let err = sb.refused(
        &[
            "verify", "--scenes", &s, "--golden", &g, "--seeds", "1", "--bless",
        ],
        2,
        &["s0.toml and ", "s2.toml are both named \"twin\""],
    );
    assert!(!err.contains("s1.toml"), "{err}");
}

#[test]
fn a_bad_scene_after_good_ones_leaves_no_golden_file() {
    let sb = Sandbox::new();
    let (s, g) = scenes(&sb, &["a", "b"]);
    sb.write("scenes/s9.toml", "name = \"broken\"\n[grid]\n");
    sb.refused(
        &[
            "verify", "--scenes", &s, "--golden", &g, "--seeds", "1", "--bless",
        ],
        2,
        &["s9.toml", "missing field"],
    );
}

#[test]
fn fewer_seeds_than_the_goldens_check_what_ran() {
    let sb = Sandbox::new();
    let (s, g) = scenes(&sb, &["gate"]);
    let verify = |seeds: &str, extra: &[&str]| {
        let mut args = vec![
            "verify", "--scenes", &s, "--golden", &g, "--seeds", seeds, "--json",
        ];
        args.extend_from_slice(extra);
        sb.run(&args)
    };
    assert!(verify("2", &["--bless"]).status.success());
    let blessed = std::fs::read_to_string(sb.dir().join("golden/gate.txt")).unwrap();
    let out = verify("1", &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Per grid: 1 optimum + 2 kernels x 2 colonies x seeds; two grids; then the robust
    // preset's 2 kernels x seeds on tuned's grid. Blessed with 2 seeds: 22 lines, of which
    // seed 2's (10 lines) are not checked by --seeds 1.
    assert_eq!(v["scenes"][0]["runs"], 12);
    assert_eq!(v["scenes"][0]["unchecked"], 10);
    assert_eq!(blessed.lines().filter(|l| !l.starts_with('#')).count(), 22);
    // More seeds than blessed: a missing line, exit 1.
    let out = verify("3", &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing golden line"));
    // Nothing was rewritten by the checks.
    assert_eq!(
        std::fs::read_to_string(sb.dir().join("golden/gate.txt")).unwrap(),
        blessed
    );
}

#[test]
fn malformed_golden_files_are_refused_with_their_line() {
    let sb = Sandbox::new();
    let (s, g) = scenes(&sb, &["gate"]);
    assert!(
        sb.run(&[
            "verify", "--scenes", &s, "--golden", &g, "--seeds", "1", "--bless"
        ])
        .status
        .success()
    );
    let file = sb.dir().join("golden/gate.txt");
    let good = std::fs::read_to_string(&file).unwrap();
    let first = good.lines().nth(1).unwrap().to_string();
    for (text, code, needle) in [
        (format!("{good}junk\n"), 2, ":14: not a golden line"),
        (format!("{good}{first}\n"), 2, ":14: a second golden line"),
        // A well-formed line of seed 1 that no run produces (a method that does not exist).
        (
            format!("{good}ratio foo fixed - 1 1.0e1 0000000000000000\n"),
            1,
            ":14: golden line `ratio foo fixed - 1` matches no run",
        ),
        (good.replacen(&first, "", 1), 1, "missing golden line"),
        (
            good.replacen(&first, &first.replace(" 0 ", " x "), 1),
            2,
            ":2: not a golden line",
        ),
    ] {
        std::fs::write(&file, &text).unwrap();
        sb.refused(
            &["verify", "--scenes", &s, "--golden", &g, "--seeds", "1"],
            code,
            &["gate.txt", needle],
        );
    }
}

#[test]
fn plot_files_stay_in_the_output_directory() {
    let sb = Sandbox::new();
    let scene = sb.scene(
        "s.toml",
        "gate",
        &[("name = \"gate\"", "name = \"a.b-c_d\"")],
    );
    let out = sb.run(&[
        "plot",
        &scene,
        "--algorithm",
        "optimal",
        "--format",
        "svg",
        "--out",
        "plots",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["files"], serde_json::json!(["plots/a_b-c_d-scene.svg"]));
    let written: Vec<_> = sb.tree().into_iter().collect();
    assert_eq!(
        written,
        ["plots", "plots/a_b-c_d-scene.svg", "s.toml"].map(std::path::PathBuf::from)
    );
    // The repository's scenes are all plain names (verify blesses them; `scenes/moving/`
    // holds the moving scenes of `simulate`).
    let files = ["scenes", "scenes/moving"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file());
    for p in files {
        let text = std::fs::read_to_string(&p).unwrap();
        let name = text
            .lines()
            .find_map(|l| l.strip_prefix("name = "))
            .unwrap();
        assert!(
            host_sim::scene_file::check_name(name.trim_matches('"')).is_ok(),
            "{name}"
        );
    }
}
