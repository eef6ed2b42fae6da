//! `SPACEARM_FW_SCENES` (issue 17): scenes given at build time are planned on both QEMU
//! boards (by the `bench` image, after its measured segments) for their file's `[aco]` seed and preset, and each `PLAN` line must be
//! `host-sim plan`'s for the same file, seed and preset (hash, 9-decimal length, waypoints);
//! a scene over the firmware's capacity is a build error naming that capacity.
//!
//! The scenes are the first five held-out random paper-style scenes (`scenes::HELD_OUT_SEED`,
//! never tuned on: three frustums each) whose grid fits the small preset (`SmallGrid`'s live
//! points), each with its own seed and one of the three presets, plus `scenes/gate.toml`, plus
//! the first held-out frustum fields (`scene_sets::HELD_OUT`, then `FIRST_HELD_OUT`) with exactly `SMALL_OBSTACLES`
//! obstacles whose grid fits (the largest scenes the boards hold); the over-capacity scene is
//! the first held-out cluttered scene. The cluttered scenes do not fit the boards at
//! all (more obstacles and points than the small preset): a host test says by how much.
//! The images are built in their own target directory (`<target>/fw-scenes`) so that the
//! images of `firmware_qemu.rs`, built without the variable, are not rebuilt.
//!
//! Needs `qemu-system-arm` and both thumb targets (see `firmware_qemu.rs`).

use std::path::PathBuf;

use spacearm_core::grid::GridError;
use spacearm_core::reference::{SMALL_OBSTACLES, SMALL_POINTS};
use spacearm_tests::bridge::{self, BuildError};
use spacearm_tests::qemu::{
    TARGETS, available, build_host_sim, build_image_in, fields, host_plan_file, image_build,
    run_semihosting, target_dir,
};
use spacearm_tests::scene_sets::{FIRST_HELD_OUT, Family, HELD_OUT, generate, to_toml};
use spacearm_tests::scenes::{HELD_OUT_SEED, RandomScene};

const PRESETS: [&str; 3] = ["paper", "tuned", "robust"];

/// Held-out random scenes planned on the boards.
const SCENES: u32 = 5;

/// Held-out frustum fields with exactly [`SMALL_OBSTACLES`] obstacles planned on the boards.
const FULL_FIELDS: usize = 2;

/// Writes the test's scene files; returns (path, name, preset, seed) of each.
fn scene_files(dir: &std::path::Path) -> Vec<(PathBuf, String, &'static str, u64)> {
    std::fs::create_dir_all(dir).expect("scene dir");
    let mut out = Vec::new();
    // The first SCENES of the set whose grid fits the small preset (many have more than its
    // SMALL_LIVE live points: 3 frustums leave more free room than the paper's).
    let fitting = (0..)
        .map(|i| RandomScene::generate(HELD_OUT_SEED, i))
        .take(20 * SCENES as usize)
        .filter(|r| bridge::small_grid(&r.raw()).is_ok())
        .take(SCENES as usize);
    for (i, r) in (0u32..).zip(fitting) {
        let preset = PRESETS[i as usize % PRESETS.len()];
        let seed = 100 + u64::from(i);
        let paper_aco = "[aco]\npreset = \"paper\"\nseed = 1\n";
        let text = r.toml();
        assert!(
            text.contains(paper_aco),
            "the generator's [aco] table changed"
        );
        let text = text.replace(
            paper_aco,
            &format!("[aco]\npreset = \"{preset}\"\nseed = {seed}\n"),
        );
        let path = dir.join(format!("random-{}.toml", r.name));
        std::fs::write(&path, text).expect("write scene");
        out.push((path, format!("random-{}", r.name), preset, seed));
    }
    assert_eq!(out.len(), SCENES as usize, "too few held-out scenes fit");
    // The largest held-out frustum fields that fit: SMALL_OBSTACLES obstacles each, grid
    // within SmallGrid's live points.
    // (The retired judge set too: the current one has a single such field.)
    let full: Vec<_> = HELD_OUT
        .chain(FIRST_HELD_OUT)
        .filter_map(|s| generate(Family::Field, s))
        .filter(|g| g.raw.obstacles.len() == SMALL_OBSTACLES)
        .filter(|g| bridge::small_grid(&g.raw).is_ok())
        .take(FULL_FIELDS)
        .collect();
    assert_eq!(
        full.len(),
        FULL_FIELDS,
        "too few held-out fields at the capacity fit"
    );
    for (i, g) in (0u32..).zip(&full) {
        let preset = PRESETS[i as usize % PRESETS.len()];
        let seed = 200 + u64::from(i);
        let text = format!(
            "{}\n[aco]\npreset = \"{preset}\"\nseed = {seed}\n",
            to_toml(g)
        );
        let path = dir.join(format!("{}.toml", g.name));
        std::fs::write(&path, text).expect("write scene");
        out.push((path, g.name.clone(), preset, seed));
    }
    let gate = spacearm_tests::qemu::root().join("scenes/gate.toml");
    out.push((gate, "gate".to_string(), "tuned", 1));
    out
}

#[test]
fn extra_scenes_plan_on_both_boards_like_the_host() {
    if !available("firmware_scenes") {
        return;
    }
    let dir = target_dir().join("fw-scenes");
    // First (one test, so the two builds of this directory never race): a scene over the
    // capacity is refused.
    over_capacity_is_a_build_error(&dir);
    let scenes = scene_files(&dir.join("scenes"));
    let list: Vec<String> = scenes.iter().map(|s| s.0.display().to_string()).collect();
    let list = list.join(":");
    let host_sim = build_host_sim();
    let host: Vec<_> = scenes
        .iter()
        .map(|(path, _, preset, seed)| {
            host_plan_file(
                &host_sim,
                &path.display().to_string(),
                preset,
                "fixed",
                &seed.to_string(),
            )
        })
        .collect();
    for t in &TARGETS {
        let elf = build_image_in(t, "bench", &dir, Some(&list));
        let (code, out) = run_semihosting(&elf, t);
        assert_eq!(code, Some(0), "{}: bench failed:\n{out}", t.machine);
        for ((_, name, preset, seed), h) in scenes.iter().zip(&host) {
            let want = format!("PLAN scene={name} seed={seed} ");
            let line = out
                .lines()
                .find(|l| l.starts_with(&want))
                .unwrap_or_else(|| panic!("{}: no `{want}...` line in:\n{out}", t.machine));
            let f = fields(line);
            assert_eq!(f["preset"], *preset, "{}: {line}", t.machine);
            assert_eq!(
                f["hash"], h.hash,
                "{}: hash differs from host-sim: {line}",
                t.machine
            );
            assert_eq!(
                f["length"], h.length,
                "{}: length differs: {line}",
                t.machine
            );
            assert_eq!(
                f["waypoints"],
                h.path.len().to_string(),
                "{}: waypoints differ: {line}",
                t.machine
            );
            println!("{}: {line}", t.machine);
        }
    }
}

/// A held-out cluttered scene (more obstacles than the firmware holds: a frustum field has
/// at most 8) fails the build, naming the obstacle capacity (checked before the points).
fn over_capacity_is_a_build_error(dir: &std::path::Path) {
    let g = HELD_OUT
        .filter_map(|s| generate(Family::Clutter, s))
        .find(|g| g.raw.obstacles.len() > SMALL_OBSTACLES)
        .expect("a held-out cluttered scene over the obstacle capacity");
    std::fs::create_dir_all(dir).expect("dir");
    let path = dir.join(format!("over-{}.toml", g.name));
    std::fs::write(&path, to_toml(&g)).expect("write scene");
    let out = image_build(&TARGETS[0], "bench", dir, Some(&path.display().to_string()));
    assert!(
        !out.status.success(),
        "the build accepted {}",
        path.display()
    );
    let err = String::from_utf8_lossy(&out.stderr);
    let want = format!(
        "{} obstacles exceed the firmware's capacity of {SMALL_OBSTACLES} (SMALL_OBSTACLES)",
        g.raw.obstacles.len()
    );
    assert!(err.contains(&want), "expected `{want}` in:\n{err}");
}

/// Why the cluttered scenes (10-16 obstacles, 25-37 planes) are not planned on the
/// boards: every held-out one has more obstacles than [`SMALL_OBSTACLES`] and more grid points
/// than [`SMALL_POINTS`] (at least 25 planes of 21 × 11 = 5,775 points), so the firmware build
/// refuses it. Host only; no QEMU needed.
#[test]
fn cluttered_scenes_exceed_the_board_capacities() {
    let mut fewest_points = u32::MAX;
    for g in HELD_OUT.filter_map(|s| generate(Family::Clutter, s)) {
        assert!(g.raw.obstacles.len() > SMALL_OBSTACLES, "{}", g.name);
        match bridge::small_grid(&g.raw) {
            Err(BuildError::Grid(GridError::TooManyPoints { needed, capacity })) => {
                assert_eq!(capacity as usize, SMALL_POINTS);
                fewest_points = fewest_points.min(needed);
            }
            other => panic!("{}: {:?}", g.name, other.map(|_| ())),
        }
    }
    assert!(fewest_points >= 25 * 21 * 11, "{fewest_points}");
    println!("fewest points of a held-out cluttered scene: {fewest_points}");
}
