//! Cross-target determinism (issue 4, SPEC sections 5 and 7): the firmware runs under QEMU on
//! both Cortex-M targets, fixed-point image and f32-reference image, and every `PLAN` line it
//! prints must carry the same hash (which covers the path and the exact length bits) and the
//! same length, to the 9 printed decimals, as `host-sim plan` for the same scene, algorithm,
//! preset, kernel and seed.
//!
//! After each `PLAN` line the image smooths that plan's best path on the target and prints a
//! `SMOOTH` line. `host-sim plan --smooth` on a colony run smooths the best 4 distinct ant paths
//! and keeps the shortest, so it is not the firmware's computation; each `SMOOTH` line is
//! compared instead with `spacearm_core::smooth::smooth` run here on the host, on the same single
//! path (host-sim's JSON `path`, the best path, whose hash matched), at the firmware's capacity
//! and with the default configuration: same length to 9 decimals and same waypoint count. When
//! host-sim's own best-of-4 came from rank 0 (that same path), its `smoothed_length` must match
//! too. The smoothed length must never exceed the grid length.
//!
//! Needs `qemu-system-arm` and the Rust targets `thumbv7em-none-eabihf` and
//! `thumbv7m-none-eabi`. Without them the test fails when `CI` is set and otherwise passes
//! after printing why it skipped. It builds the release images and the release `host-sim` in
//! the same target directory as the outer `cargo` (so `.ci/run`'s later firmware and
//! `host-sim` steps reuse them), f32 images first so the fixed-point ELFs are what is left.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Rust target, QEMU machine, QEMU CPU.
const TARGETS: [(&str, &str, &str); 2] = [
    ("thumbv7em-none-eabihf", "mps2-an386", "cortex-m4"),
    ("thumbv7m-none-eabi", "lm3s6965evb", "cortex-m3"),
];

/// Image feature sets, each with the `kernel=` its PLAN lines must name. The fixed-point image
/// is built last so it is the one left in the target directory.
const IMAGES: [(Option<&str>, &str); 2] = [(Some("f32-reference"), "f32"), (None, "fixed")];

/// PLAN lines each image prints: seeds 1, 2, 3 for presets paper and tuned (and as many
/// SMOOTH lines, one after each).
const PLANS_PER_IMAGE: usize = 6;

/// Wall-clock limit of one QEMU run (a normal run takes seconds).
const QEMU_TIMEOUT: Duration = Duration::from_secs(300);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The outer cargo's target directory, so nothing is built twice.
fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) => root().join(d),
        None => root().join("target"),
    }
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(root()).env("CARGO_TARGET_DIR", target_dir());
    c
}

/// Why the firmware cannot be run here, if it cannot.
fn missing() -> Vec<String> {
    let mut why = Vec::new();
    let qemu = Command::new("qemu-system-arm")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    if !qemu.is_ok_and(|s| s.success()) {
        why.push("qemu-system-arm is not installed (apt-get install qemu-system-arm)".to_string());
    }
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let sysroot = Command::new(rustc)
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    for (target, _, _) in TARGETS {
        let installed = sysroot
            .as_ref()
            .is_some_and(|s| s.join("lib/rustlib").join(target).join("lib").is_dir());
        if !installed {
            why.push(format!(
                "Rust target {target} is not installed (rustup target add {target})"
            ));
        }
    }
    why
}

fn check(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs one image in QEMU with a wall-clock limit; returns (exit code, stdout).
fn run_qemu(elf: &Path, machine: &str, cpu: &str) -> (Option<i32>, String) {
    let dir = std::env::temp_dir().join(format!("spacearm-fw-qemu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join(format!("{machine}.out"));
    let file = std::fs::File::create(&log).expect("log file");
    let mut child = Command::new("qemu-system-arm")
        .args(["-machine", machine, "-cpu", cpu, "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(file.try_clone().expect("log file"))
        .stderr(file)
        .spawn()
        .expect("start qemu-system-arm");
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for qemu") {
            break Some(s);
        }
        if started.elapsed() > QEMU_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = std::fs::read_to_string(&log).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    match status {
        Some(s) => (s.code(), out),
        None => panic!("{machine}: no exit within {QEMU_TIMEOUT:?}; output so far:\n{out}"),
    }
}

/// `key=value` fields of one `PLAN` line.
fn fields(line: &str) -> BTreeMap<&str, &str> {
    line.split_whitespace()
        .skip(1)
        .filter_map(|kv| kv.split_once('='))
        .collect()
}

/// What the host says about one (scene, preset, kernel, seed).
struct HostPlan {
    /// `hash` of `host-sim plan`.
    hash: String,
    /// `length`, to 9 decimals.
    length: String,
    /// The core's smoother on the host, on the same single path at the firmware's capacity:
    /// (length to 9 decimals, waypoints).
    smoothed_single: (String, usize),
    /// host-sim's own best-of-4 `smoothed_length` (9 decimals) and `smoothed_from_rank`.
    smoothed_best_of: (String, u64),
}

/// `host-sim plan --smooth` for one (scene, preset, kernel, seed), plus the core's smoother on
/// its best path.
fn host_plan(host_sim: &Path, scene: &str, preset: &str, kernel: &str, seed: &str) -> HostPlan {
    use spacearm_core::smooth::{SmoothConfig, Smoothed, smooth};
    let file = format!("scenes/{scene}.toml");
    let out = Command::new(host_sim)
        .current_dir(root())
        .args(["plan", &file, "--algorithm", "improved", "--seed", seed])
        .args(["--preset", preset, "--kernel", kernel, "--smooth", "--json"])
        .output()
        .expect("run host-sim");
    check(
        &out,
        &format!("host-sim plan {file} --seed {seed} --preset {preset} --kernel {kernel} --smooth"),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("host-sim JSON");
    let hash = v["hash"].as_str().expect("hash is a string").to_string();
    let length = v["length"].as_f64().expect("length is a number");
    let path: Vec<[f64; 3]> = v["path"]
        .as_array()
        .expect("path is an array")
        .iter()
        .map(|p| {
            let c: Vec<f64> = p
                .as_array()
                .expect("a point is an array")
                .iter()
                .map(|x| x.as_f64().expect("a coordinate is a number"))
                .collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    let loaded = host_sim::scene_file::SceneFile::load(&root().join(&file)).expect("scene file");
    const N: usize = firmware_example::core_planner::SMOOTH_WAYPOINTS;
    let single: Smoothed<N> =
        smooth(&loaded.scene, &path, &SmoothConfig::new()).expect("smooth the best path");
    let best_of = v["smoothed_length"]
        .as_f64()
        .expect("smoothed_length is a number");
    let rank = v["smoothed_from_rank"]
        .as_u64()
        .expect("smoothed_from_rank is a number");
    HostPlan {
        hash,
        length: format!("{length:.9}"),
        smoothed_single: (format!("{:.9}", single.length()), single.points().len()),
        smoothed_best_of: (format!("{best_of:.9}"), rank),
    }
}

#[test]
fn firmware_plans_match_host_sim_on_both_targets() {
    let why = missing();
    if !why.is_empty() {
        let why = why.join("; ");
        if std::env::var_os("CI").is_some() {
            panic!("CI is set and the firmware cannot be run: {why}");
        }
        eprintln!("firmware_qemu: SKIPPED (CI not set): {why}");
        return;
    }
    let t0 = Instant::now();

    let out = cargo()
        .args(["build", "-q", "--release", "-p", "host-sim"])
        .output()
        .expect("run cargo");
    check(&out, "cargo build --release -p host-sim");
    let host_sim = target_dir().join("release").join("host-sim");

    let mut host: BTreeMap<(String, String, String, String), HostPlan> = BTreeMap::new();
    let mut compared = 0;
    let mut smooth_compared = 0;
    let mut smooth_rank0 = 0;
    for (target, machine, cpu) in TARGETS {
        for (feature, kernel) in IMAGES {
            let mut build = cargo();
            build.args([
                "build",
                "-q",
                "--release",
                "-p",
                "firmware-example",
                "--target",
                target,
            ]);
            if let Some(f) = feature {
                build.args(["--features", f]);
            }
            let label = format!("{target} kernel={kernel}");
            check(
                &build.output().expect("run cargo"),
                &format!("build {label}"),
            );
            let elf = target_dir()
                .join(target)
                .join("release")
                .join("firmware-example");

            let (code, out) = run_qemu(&elf, machine, cpu);
            assert_eq!(
                code,
                Some(0),
                "{label}: exit status {code:?}, output:\n{out}"
            );
            assert!(
                out.lines().any(|l| l == "DONE ok"),
                "{label}: no `DONE ok` line:\n{out}"
            );
            let plans: Vec<&str> = out.lines().filter(|l| l.starts_with("PLAN ")).collect();
            assert_eq!(plans.len(), PLANS_PER_IMAGE, "{label}: PLAN lines:\n{out}");
            let smooths: Vec<&str> = out.lines().filter(|l| l.starts_with("SMOOTH ")).collect();
            assert_eq!(
                smooths.len(),
                PLANS_PER_IMAGE,
                "{label}: SMOOTH lines:\n{out}"
            );
            for (line, smooth_line) in plans.into_iter().zip(smooths) {
                let f = fields(line);
                let get = |k: &str| {
                    *f.get(k)
                        .unwrap_or_else(|| panic!("{label}: no `{k}=` in `{line}`"))
                };
                assert_eq!(get("algorithm"), "improved", "{label}: {line}");
                assert_eq!(get("kernel"), kernel, "{label}: {line}");
                let key = (
                    get("scene").to_string(),
                    get("preset").to_string(),
                    kernel.to_string(),
                    get("seed").to_string(),
                );
                let h = host
                    .entry(key.clone())
                    .or_insert_with(|| host_plan(&host_sim, &key.0, &key.1, &key.2, &key.3));
                assert_eq!(
                    get("hash"),
                    h.hash.as_str(),
                    "{label}: hash differs from host-sim: {line}"
                );
                assert_eq!(
                    get("length"),
                    h.length.as_str(),
                    "{label}: length differs from host-sim: {line}"
                );
                compared += 1;

                // The SMOOTH line of the same plan.
                let sf = fields(smooth_line);
                let sget = |k: &str| {
                    *sf.get(k)
                        .unwrap_or_else(|| panic!("{label}: no `{k}=` in `{smooth_line}`"))
                };
                for k in ["scene", "seed", "preset", "kernel"] {
                    assert_eq!(sget(k), get(k), "{label}: {smooth_line} after {line}");
                }
                assert_eq!(sget("grid_length"), get("length"), "{label}: {smooth_line}");
                let fw_len: f64 = sget("length").parse().expect("SMOOTH length");
                let grid_len: f64 = get("length").parse().expect("PLAN length");
                assert!(
                    fw_len <= grid_len,
                    "{label}: smoothed longer than the grid path: {smooth_line}"
                );
                assert_eq!(
                    (sget("length"), sget("waypoints")),
                    (
                        h.smoothed_single.0.as_str(),
                        h.smoothed_single.1.to_string().as_str()
                    ),
                    "{label}: differs from the core's smoother on the host (same path): {smooth_line}"
                );
                if h.smoothed_best_of.1 == 0 {
                    assert_eq!(
                        sget("length"),
                        h.smoothed_best_of.0.as_str(),
                        "{label}: host-sim --smooth came from the same path (rank 0) but differs: {smooth_line}"
                    );
                    smooth_rank0 += 1;
                }
                smooth_compared += 1;
            }
            eprintln!(
                "firmware_qemu: {label}: {PLANS_PER_IMAGE} PLAN lines match host-sim, \
                 {PLANS_PER_IMAGE} SMOOTH lines match the core's smoother on the host"
            );
        }
    }
    assert_eq!(compared, TARGETS.len() * IMAGES.len() * PLANS_PER_IMAGE);
    assert_eq!(smooth_compared, compared);
    eprintln!(
        "firmware_qemu: {compared} PLAN lines compared with host-sim, {smooth_compared} SMOOTH \
         lines with the core's smoother on the host ({smooth_rank0} also with host-sim --smooth, \
         rank 0) in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}
