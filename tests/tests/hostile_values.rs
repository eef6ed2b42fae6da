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
