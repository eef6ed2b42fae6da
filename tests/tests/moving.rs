//! Moving obstacles through the real `host-sim simulate` (SPEC §8, issue 18).
//!
//! The safety suite generates random scenarios (`spacearm_tests::moving`, fixed seeds), runs
//! the closed loop and the plan-once baseline on each, and checks every executed motion
//! itself: its own quintic law between the `executed` waypoints, its own model of the true
//! obstacle motion (surprises included) and its own point-to-polytope distance. Replanning
//! must never come closer than the clearance and must reach the goal in at least 95% of the
//! scenarios, on the tuning set and on a held-out set that was not looked at while the loop
//! was tuned. Run with `-- --nocapture` to see the figures (the README quotes them).

use serde_json::Value;
use spacearm_tests::cli::{Sandbox, host_sim_release};
use spacearm_tests::moving::{Scenario, check, scenario};
use std::process::Command;

/// The scenarios the loop was tuned on.
const TUNING: std::ops::Range<u64> = 0..50;
/// Held out: never looked at while tuning.
const HELD_OUT: std::ops::Range<u64> = 1000..1020;
/// Warm replan iterations in the generated scenes.
const REPLAN_ITERATIONS: u16 = 4;
/// The independent check's sample step (s).
const STEP: f64 = 0.005;

/// One run's figures, re-derived by the check.
struct Figures {
    reached: bool,
    time_s: f64,
    min_distance: f64,
    replans: u64,
}

fn simulate(dir: &Sandbox, s: &Scenario, replan: bool) -> Figures {
    let name = format!("s{}.toml", s.seed);
    dir.write(&name, &s.toml(REPLAN_ITERATIONS));
    let mut args = vec!["simulate", name.as_str(), "--json", "--quiet"];
    if !replan {
        args.push("--no-replan");
    }
    let out = Command::new(host_sim_release())
        .current_dir(dir.dir())
        .args(&args)
        .output()
        .expect("run host-sim");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "seed {}: {}{}",
        s.seed,
        stdout,
        String::from_utf8_lossy(&out.stderr)
    );
    let j: Value = serde_json::from_str(&stdout).expect("one JSON object");
    for key in [
        "scene",
        "seed",
        "reached",
        "collided",
        "min_clearance",
        "time_s",
        "replans",
        "executed",
    ] {
        assert!(j.get(key).is_some(), "seed {}: no key {key}", s.seed);
    }
    let executed: Vec<[f64; 5]> = j["executed"]
        .as_array()
        .expect("executed is an array")
        .iter()
        .map(|w| {
            let w = w.as_array().expect("a waypoint is an array");
            assert_eq!(w.len(), 5);
            std::array::from_fn(|i| w[i].as_f64().expect("a number"))
        })
        .collect();
    let c = check(s, &executed, STEP).unwrap_or_else(|e| panic!("seed {}: {e}", s.seed));
    let reached = j["reached"].as_bool().expect("reached");
    let last = executed.last().expect("a waypoint");
    if reached {
        assert!(
            spacearm_tests::dist([last[2], last[3], last[4]], s.goal) < 1e-9,
            "seed {}: reached, but the last waypoint is not the goal",
            s.seed
        );
    }
    // The binary's own verdict agrees with the check's (both sample; theirs at 10 ms).
    let theirs = j["min_clearance"].as_f64().expect("min_clearance");
    assert!(
        (theirs - c.min_distance).abs() < 0.02,
        "seed {}: host-sim says {theirs}, the check {}",
        s.seed,
        c.min_distance
    );
    let collided = j["collided"].as_bool().expect("collided");
    assert_eq!(
        collided,
        c.min_distance < s.clearance - 1e-6,
        "seed {}: collided says {collided}, the check {}",
        s.seed,
        c.min_distance
    );
    Figures {
        reached,
        time_s: j["time_s"].as_f64().expect("time_s"),
        min_distance: c.min_distance,
        replans: j["replans"].as_u64().expect("replans"),
    }
}

/// Runs a set both ways; checks replanning's safety and success; prints both.
fn suite(label: &str, seeds: std::ops::Range<u64>) {
    let dir = Sandbox::new();
    let (mut n, mut surprises) = (0, 0);
    let mut rows: [(usize, usize, f64, f64, u64); 2] = [(0, 0, 0.0, f64::INFINITY, 0); 2];
    for seed in seeds {
        let s = scenario(seed);
        n += 1;
        surprises += usize::from(s.has_surprise());
        for (k, replan) in [true, false].into_iter().enumerate() {
            let f = simulate(&dir, &s, replan);
            let r = &mut rows[k];
            let safe = f.min_distance >= s.clearance - 1e-6;
            if replan {
                assert!(
                    safe,
                    "{label} seed {seed}: replanning came within {} of an obstacle (clearance {})",
                    f.min_distance, s.clearance
                );
            }
            r.0 += usize::from(safe);
            if f.reached && safe {
                r.1 += 1;
                r.2 += f.time_s;
            }
            r.3 = r.3.min(f.min_distance);
            r.4 += f.replans;
        }
    }
    println!("{label}: {n} scenarios, {surprises} with a surprise");
    for (k, name) in ["replanning", "plan once"].iter().enumerate() {
        let (safe, ok, t, d, replans) = rows[k];
        println!(
            "  {name:>10}: safe {safe}/{n}, reached safely {ok}/{n} ({:.0}%), mean time to goal {:.2} s, least distance {d:.3}, replans {replans}",
            100.0 * ok as f64 / n as f64,
            if ok > 0 { t / ok as f64 } else { f64::NAN },
        );
    }
    let reached = rows[0].1;
    assert!(
        reached * 100 >= n * 95,
        "{label}: replanning reached the goal in {reached} of {n}"
    );
}

#[test]
fn replanning_is_safe_and_reaches_the_goal_on_the_tuning_set() {
    suite("tuning set", TUNING);
}

#[test]
fn replanning_is_safe_and_reaches_the_goal_on_the_held_out_set() {
    suite("held-out set", HELD_OUT);
}

/// The crossing scene with one edit, refused by `simulate` with exit 2 and one line that
/// names the line and the field.
fn refused(from: &str, to: &str, needles: &[&str]) {
    let dir = Sandbox::new();
    let path = dir.scene("bad.toml", "moving/crossing", &[(from, to)]);
    dir.refused(&["simulate", &path, "--quiet"], 2, needles);
    dir.refused(&["simulate", &path, "--json"], 2, needles);
}

#[test]
fn bad_motion_keys_are_refused_at_their_line() {
    let change = "changes = [{ at = 22.0, velocity = [0.0, -0.3, 0.0] }]";
    refused(
        change,
        "changes = [{ at = 22.0, velocity = [0.0, -0.3, 0.0] }, { at = 21.0, velocity = [0.0, 0.0, 0.0] }]",
        &["obstacle[4]", ":29:", "changes[1].at"],
    );
    refused(
        change,
        "changes = [{ at = -1.0, velocity = [0.0, 0.0, 0.0] }]",
        &["obstacle[4]"],
    );
    refused("speed = 1.0", "speed = -1.0", &["motion.speed", ":32:"]);
    refused("speed = 1.0", "speed = 0.0", &["motion.speed"]);
    refused(
        "velocity = [0.0, -0.35, 0.0]",
        "velocity = [0.0, nan, 0.0]",
        &["obstacle[3].velocity", "NaN"],
    );
    refused(
        "velocity = [0.0, 0.4, 0.0]",
        "velocity = [inf, 0.4, 0.0]",
        &["obstacle[4].velocity"],
    );
    refused(
        change,
        "changes = [{ at = 22.0, velocity = [0.0, -inf, 0.0] }]",
        &["obstacle[4].velocity"],
    );
    refused(
        "velocity = [0.0, 0.4, 0.0]",
        "velocity = [0.0, 0.4]",
        &[":28:", "3"],
    );
    refused("period = 1.0", "period = 0.0", &["replan.period"]);
    refused("surprise = 0.3", "surprise = -0.3", &["replan.surprise"]);
    refused("iterations = 20", "iterations = 0", &["replan.iterations"]);
    refused(
        "surprise = 0.3",
        "surprise = 0.3\nants_per_period = 256",
        &["ants_per_period", "u8"],
    );
    refused(
        "surprise = 0.3",
        "surprise = 0.3\nants_per_period = -1",
        &["ants_per_period"],
    );
    refused("[replan]", "[replan]\nwhen = 3", &["when"]);
}

#[test]
fn the_planning_commands_refuse_a_moving_scene_and_simulate_takes_a_static_one() {
    let dir = Sandbox::new();
    let path = root_scene("moving/crossing.toml");
    dir.refused(
        &["plan", &path, "--quiet"],
        2,
        &["obstacle[3] moves", "simulate"],
    );
    // A static scene: the loop plans once and replans against nothing that moves.
    let out = Command::new(host_sim_release())
        .args(["simulate", &root_scene("paper.toml"), "--json"])
        .output()
        .expect("run host-sim");
    assert!(out.status.success());
    let j: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(j["reached"], Value::Bool(true));
    assert_eq!(j["collided"], Value::Bool(false));
}

fn root_scene(rel: &str) -> String {
    spacearm_tests::cli::root()
        .join("scenes")
        .join(rel)
        .display()
        .to_string()
}
