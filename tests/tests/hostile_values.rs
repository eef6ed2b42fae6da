//! Hostile input, issue 16: nonsense that was silently accepted. Fixed-length arrays of the
//! scene and model files were cut to length, junk included; numbers in ranges where the math
//! means nothing were used. Each case runs the real binary and asserts exit code 2 and a
//! one-line message at the right line, and that nothing was written.

use spacearm_tests::cli::Sandbox;

/// `(from, to, needle)` edits of `scenes/paper.toml` that must each be refused.
const SCENE_ARRAYS: [(&str, &str, &str); 10] = [
    (
        "window = [3, 3]",
        "window = [3, 3, 7]",
        "window: invalid length 3",
    ),
    (
        "window = [3, 3]",
        "window = [3]",
        "window: invalid length 1",
    ),
    (
        "spacing = [1.0, 1.0, 1.0]",
        "spacing = [1.0, 1.0, 1.0, 9.0]",
        "spacing: invalid length 4",
    ),
    (
        "start = [1.0, 4.0, 2.0]",
        "start = [1.0, 4.0, 2.0, \"junk\"]",
        "start: invalid length 4",
    ),
    (
        "goal = [21.0, 14.0, 1.0]",
        "goal = [21.0, 14.0]",
        "goal: invalid length 2",
    ),
    (
        "min = [1.0, 0.0, 1.0]",
        "min = [1.0, 0.0, 1.0, 0.0]",
        "bounds: invalid length 4",
    ),
    (
        "vertices = [[4,4,1],",
        "vertices = [[4,4,1,99],",
        "vertices: invalid length 4",
    ),
    (
        "origin = [2.05, -0.55, 0.55]",
        "origin = [2.05, -0.55, 0.55, 1]",
        "origin: invalid length 4",
    ),
    (
        "rotation = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
        "rotation = [[0.0, 0.0, 1.0, 5.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
        "rotation: invalid length 4",
    ),
    (
        "rotation = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
        "rotation = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], []]",
        "rotation: invalid length 4",
    ),
];

#[test]
fn scene_arrays_must_have_exactly_their_length() {
    let sb = Sandbox::new();
    for (from, to, needle) in SCENE_ARRAYS {
        let scene = sb.scene("s.toml", "paper", &[(from, to)]);
        let text = std::fs::read_to_string(&scene).unwrap();
        let line = text.lines().position(|l| l.contains(to)).unwrap() + 1;
        let at = format!("s.toml:{line}:");
        sb.refused(&["plan", &scene, "--json"], 2, &[&at, needle]);
        sb.refused(&["track", &scene, "--csv", "t.csv"], 2, &[needle]);
    }
}

#[test]
fn model_arrays_must_have_exactly_their_length() {
    let sb = Sandbox::new();
    let edits = [
        (
            "tool = [0.0, 0.0, 0.0]",
            "tool = [0.0, 0.0, 0.0, 5.0]",
            "invalid length 4",
        ),
        (
            "position = [0.0, 0.0, 0.425]",
            "position = [0.0, 0.425]",
            "invalid length 2",
        ),
        (
            "inertia = [291.077, 536.263, 669.647]",
            "inertia = [291.077, 536.263, 669.647, 1.0]",
            "found 4 numbers",
        ),
        (
            "inertia = [291.077, 536.263, 669.647]",
            "inertia = [[291.077, 0, 0], [0, 536.263, 0], [0, 0, 669.647, 7]]",
            "found rows of [3, 3, 4] numbers",
        ),
        (
            "com = [0.0, 0.0, -0.065]",
            "com = [0.0, 0.0, -0.065, 0.0]",
            "invalid length 4",
        ),
    ];
    for (from, to, needle) in edits {
        let model = sb.model("m.toml", &[(from, to)]);
        sb.refused(
            &["model", "--model", &model, "--json"],
            2,
            &["m.toml: line", needle],
        );
        sb.refused(
            &["kinematics", "--q", "0,0,0,0,0,0,0", "--model", &model],
            2,
            &[needle],
        );
    }
    // The rotation of the mount: a fourth row.
    let text = std::fs::read_to_string(sb.model("m.toml", &[])).unwrap();
    let rot = text
        .lines()
        .find(|l| l.starts_with("rotation = "))
        .expect("the model has a mount rotation")
        .to_string();
    let four = rot.replacen("]]", "], [0.0, 0.0, 0.0]]", 1);
    let model = sb.model("m.toml", &[(&rot, &four)]);
    sb.refused(&["model", "--model", &model], 2, &["invalid length 4"]);
}

#[test]
fn a_bad_workspace_table_is_refused_by_every_command_at_its_line() {
    let sb = Sandbox::new();
    let scene = sb.scene(
        "s.toml",
        "paper",
        &[(
            "rotation = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
            "rotation = [[0.0, 0.0, 2.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]",
        )],
    );
    let text = std::fs::read_to_string(&scene).unwrap();
    let line = text.lines().position(|l| l == "[workspace]").unwrap() + 1;
    let at = format!("s.toml:{line}:");
    for cmd in ["plan", "track"] {
        sb.refused(&[cmd, &scene], 2, &[&at, "workspace rotation is not valid"]);
    }
}

#[test]
fn a_base_too_far_out_for_f64_is_refused() {
    let sb = Sandbox::new();
    for pos in ["1e300,0,0", "0,0,-2e6"] {
        sb.refused(
            &[
                "kinematics",
                "--q",
                "0,0,0,0,0,0,0",
                "--base-pos",
                pos,
                "--json",
            ],
            2,
            &["--base-pos", "within ±1e6 m"],
        );
    }
    let out = sb.run(&[
        "kinematics",
        "--q",
        "0,0,0,0,0,0,0",
        "--base-pos",
        "1e6,0,0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn colony_and_workspace_numbers_the_math_cannot_use_are_refused() {
    let sb = Sandbox::new();
    let aco = |line: &str| {
        sb.scene(
            "s.toml",
            "paper",
            &[("seed = 1", &format!("seed = 1\n{line}"))],
        )
    };
    for (line, needle) in [
        ("k = 1e38", "aco: the pheromone scale"),
        ("k = 1e-40", "aco: the pheromone scale"),
        ("tau_min_ratio = 1e-6", "need 1/65535 <= tau_min_ratio"),
    ] {
        let scene = aco(line);
        for kernel in ["fixed", "f32"] {
            sb.refused(
                &["plan", &scene, "--kernel", kernel, "--json"],
                2,
                &["s.toml:22:", needle],
            );
        }
    }
    for (from, to, needle) in [
        (
            "scale = 0.05",
            "scale = 1e-310",
            "workspace scale (within [1e-12, 1e12] m per unit)",
        ),
        ("scale = 0.05", "scale = 1e300", "workspace scale"),
        (
            "origin = [2.05, -0.55, 0.55]",
            "origin = [2e6, 0.0, 0.0]",
            "workspace origin (within ±1e6 m)",
        ),
    ] {
        let scene = sb.scene("s.toml", "paper", &[(from, to)]);
        sb.refused(&["plan", &scene], 2, &["s.toml:35:", needle]);
        sb.refused(&["track", &scene, "--csv", "t.csv"], 2, &[needle]);
    }
}

#[test]
fn model_numbers_out_of_range_are_refused_naming_the_model_file() {
    let sb = Sandbox::new();
    let scene = sb.scene("s.toml", "paper", &[]);
    for (from, to, needle) in [
        (
            "d = 1.62",
            "d = 1e308",
            "a length in DH row 3 is beyond ±1e3 m",
        ),
        (
            "mass = 1146.342",
            "mass = 5e-324",
            "mass of base must be within [1e-6, 1e15] kg",
        ),
        (
            "upper_deg = 120.0",
            "upper_deg = 1e300",
            "an angle in limits of joint",
        ),
        (
            "tool = [0.0, 0.0, 0.0]",
            "tool = [0.0, 0.0, 1e4]",
            "a length in tool",
        ),
    ] {
        let model = sb.model("m.toml", &[(from, to)]);
        sb.refused(
            &["model", "--model", &model, "--json"],
            2,
            &["m.toml:", needle],
        );
        // track names the model file, not the scene (before: "scenes/paper.toml: damped
        // least squares: damped system is singular" for d = 1e308).
        let err = sb.refused(
            &["track", &scene, "--model", &model, "--csv", "t.csv"],
            2,
            &[needle],
        );
        assert!(err.contains("m.toml") && !err.contains("s.toml"), "{err}");
    }
}

/// Messages that were false because the arithmetic had overflowed: each says what is wrong.
#[test]
fn scenes_with_huge_or_tiny_numbers_get_true_messages() {
    let sb = Sandbox::new();
    let n = std::cell::Cell::new(0);
    let scene = |min: &str, max: &str, spacing: &str, start: &str, goal: &str, extra: &str| {
        n.set(n.get() + 1);
        sb.write(
            &format!("s{}.toml", n.get()),
            &format!(
                "name = \"s\"\n[grid]\nmain_axis = \"x\"\nbounds = {{ min = {min}, max = {max} }}\n\
                 spacing = {spacing}\nwindow = [1, 1]\nclearance = 0.0\nstart = {start}\n\
                 goal = {goal}\n{extra}"
            ),
        )
    };
    let unit = (
        "[0, 0, 0]",
        "[10, 10, 10]",
        "[1, 1, 1]",
        "[0, 0, 0]",
        "[10, 0, 0]",
    );
    let with_obstacle = |vertices: &str| {
        let extra = format!("[[obstacle]]\nvertices = {vertices}\n");
        scene(unit.0, unit.1, unit.2, unit.3, unit.4, &extra)
    };
    let cases = [
        // Was: "grid.start: equals the goal" (|S - G| overflowed).
        (
            scene(
                "[-1e308, -1e308, -1e308]",
                "[1e308, 1e308, 1e308]",
                "[1e307, 1e307, 1e307]",
                "[-1e308, 0, 0]",
                "[1e308, 0, 0]",
                "",
            ),
            "grid.bounds: a number is beyond ±1e12",
        ),
        // Was: a path of length inf, exit 0.
        (
            scene(
                "[-1e200, -1e200, -1e200]",
                "[1e200, 1e200, 1e200]",
                "[1e199, 1e199, 1e199]",
                "[-1e200, 0, 0]",
                "[1e200, 0, 0]",
                "",
            ),
            "grid.bounds: a number is beyond ±1e12",
        ),
        // Was: "grid.start: equals the goal".
        (
            scene(
                "[0, 0, 0]",
                "[1e-300, 1e-300, 1e-300]",
                "[1e-301, 1e-301, 1e-301]",
                "[0, 0, 0]",
                "[1e-300, 0, 0]",
                "",
            ),
            "grid.spacing: below the scene's resolution",
        ),
        // Was: "grid.goal: unreachable from the start".
        (
            scene(unit.0, unit.1, "[100, 1, 1]", "[0, 0, 0]", "[0, 5, 0]", ""),
            "grid.spacing: the main axis holds a single plane",
        ),
        // Was: "obstacle[0]: all vertices are coplanar: no volume".
        (
            with_obstacle(
                "[[1e300,1e300,1e300],[-1e300,1e300,1e300],[1e300,-1e300,1e300],[1e300,1e300,-1e300]]",
            ),
            "obstacle[0]: a vertex coordinate is beyond ±1e12",
        ),
        // Was: "obstacle[0]: vertex 1 duplicates an earlier vertex".
        (
            with_obstacle(
                "[[5,5,5],[5.00000000000001,5,5],[5,5.00000000000001,5],[5,5,5.00000000000001]]",
            ),
            "obstacle[0]: the vertices span less than 1e-9",
        ),
    ];
    for (file, needle) in cases {
        let text = std::fs::read_to_string(&file).unwrap();
        for cmd in ["plan", "bench", "track"] {
            let err = sb.refused(&[cmd, &file, "--json"], 2, &[needle]);
            assert!(
                !err.contains("equals the goal") && !err.contains("coplanar"),
                "{text}: {err}"
            );
        }
    }
}
