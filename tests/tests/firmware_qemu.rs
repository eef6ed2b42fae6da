//! Cross-target determinism (issue 4, SPEC sections 5 and 7): the firmware runs under QEMU on
//! both Cortex-M targets, fixed-point image and f32-reference image, and every `PLAN` line it
//! prints must carry the same hash (which covers the path and the exact length bits) and the
//! same length, to the 9 printed decimals, as `host-sim plan` for the same scene, algorithm,
//! preset, kernel and seed.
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

/// PLAN lines each image prints: seeds 1, 2, 3 for presets paper and tuned.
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

/// `host-sim plan` for one (scene, preset, kernel, seed): (hash, length to 9 decimals).
fn host_plan(
    host_sim: &Path,
    scene: &str,
    preset: &str,
    kernel: &str,
    seed: &str,
) -> (String, String) {
    let file = format!("scenes/{scene}.toml");
    let out = Command::new(host_sim)
        .current_dir(root())
        .args(["plan", &file, "--algorithm", "improved", "--seed", seed])
        .args(["--preset", preset, "--kernel", kernel, "--json"])
        .output()
        .expect("run host-sim");
    check(
        &out,
        &format!("host-sim plan {file} --seed {seed} --preset {preset} --kernel {kernel}"),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("host-sim JSON");
    let hash = v["hash"].as_str().expect("hash is a string").to_string();
    let length = v["length"].as_f64().expect("length is a number");
    (hash, format!("{length:.9}"))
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

    let mut host: BTreeMap<(String, String, String, String), (String, String)> = BTreeMap::new();
    let mut compared = 0;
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
            for line in plans {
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
                let (hash, length) = host
                    .entry(key.clone())
                    .or_insert_with(|| host_plan(&host_sim, &key.0, &key.1, &key.2, &key.3));
                assert_eq!(
                    get("hash"),
                    hash.as_str(),
                    "{label}: hash differs from host-sim: {line}"
                );
                assert_eq!(
                    get("length"),
                    length.as_str(),
                    "{label}: length differs from host-sim: {line}"
                );
                compared += 1;
            }
            eprintln!("firmware_qemu: {label}: {PLANS_PER_IMAGE} PLAN lines match host-sim");
        }
    }
    assert_eq!(compared, TARGETS.len() * IMAGES.len() * PLANS_PER_IMAGE);
    eprintln!(
        "firmware_qemu: {compared} PLAN lines compared with host-sim in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}
