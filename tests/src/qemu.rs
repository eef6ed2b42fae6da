//! Running the firmware images in QEMU from a test: the targets, the builds (in the outer
//! cargo's target directory, so nothing is built twice), the runs with a wall-clock limit,
//! and `host-sim plan` as the reference each image's results are compared with.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A Rust target and the QEMU machine and CPU it runs on.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// Rust target triple.
    pub triple: &'static str,
    /// `qemu-system-arm -machine`.
    pub machine: &'static str,
    /// `qemu-system-arm -cpu`.
    pub cpu: &'static str,
}

/// Both firmware targets.
pub const TARGETS: [Target; 2] = [
    Target {
        triple: "thumbv7em-none-eabihf",
        machine: "mps2-an386",
        cpu: "cortex-m4",
    },
    Target {
        triple: "thumbv7m-none-eabi",
        machine: "lm3s6965evb",
        cpu: "cortex-m3",
    },
];

/// Wall-clock limit of one QEMU run (a normal run takes seconds).
pub const QEMU_TIMEOUT: Duration = Duration::from_secs(300);

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The outer cargo's target directory.
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) => root().join(d),
        None => root().join("target"),
    }
}

/// `cargo` in the workspace root, with the outer target directory.
pub fn cargo() -> Command {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(root()).env("CARGO_TARGET_DIR", target_dir());
    c
}

/// Why the firmware cannot be run here, if it cannot.
pub fn missing() -> Vec<String> {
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
    for t in TARGETS {
        let installed = sysroot
            .as_ref()
            .is_some_and(|s| s.join("lib/rustlib").join(t.triple).join("lib").is_dir());
        if !installed {
            why.push(format!(
                "Rust target {} is not installed (rustup target add {})",
                t.triple, t.triple
            ));
        }
    }
    why
}

/// Returns `true` when the firmware can run; otherwise fails under `CI` and, outside CI,
/// prints why the test skips and returns `false`.
pub fn available(test: &str) -> bool {
    let why = missing();
    if why.is_empty() {
        return true;
    }
    let why = why.join("; ");
    if std::env::var_os("CI").is_some() {
        panic!("CI is set and the firmware cannot be run: {why}");
    }
    eprintln!("{test}: SKIPPED (CI not set): {why}");
    false
}

/// Panics with the output unless the command succeeded.
pub fn check(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Builds firmware binary `bin` in release for `target` (the scenario with feature `ground`,
/// the arm image with feature `arm`) and returns its ELF.
pub fn build_image(target: &Target, bin: &str) -> PathBuf {
    build_image_with(target, bin, &[])
}

/// [`build_image`] with extra cargo features of `firmware-example` (e.g. `replan-short`).
pub fn build_image_with(target: &Target, bin: &str, features: &[&str]) -> PathBuf {
    let dir = target_dir();
    let out = image_build_with(target, bin, &dir, None, features);
    check(&out, &format!("build {bin} for {}", target.triple));
    dir.join(target.triple).join("release").join(bin)
}

/// [`build_image`] into target directory `dir`, with `SPACEARM_FW_SCENES` set to `scenes`
/// when given (its own directory, so that the images built without it are not rebuilt).
pub fn build_image_in(target: &Target, bin: &str, dir: &Path, scenes: Option<&str>) -> PathBuf {
    let out = image_build(target, bin, dir, scenes);
    check(&out, &format!("build {bin} for {}", target.triple));
    dir.join(target.triple).join("release").join(bin)
}

/// The cargo build of [`build_image_in`], whatever its outcome.
pub fn image_build(target: &Target, bin: &str, dir: &Path, scenes: Option<&str>) -> Output {
    image_build_with(target, bin, dir, scenes, &[])
}

/// [`image_build`] with extra cargo features.
fn image_build_with(
    target: &Target,
    bin: &str,
    dir: &Path,
    scenes: Option<&str>,
    features: &[&str],
) -> Output {
    let mut build = cargo();
    build.env("CARGO_TARGET_DIR", dir);
    build.args(["build", "-q", "--release", "-p", "firmware-example"]);
    build.args(["--target", target.triple, "--bin", bin]);
    let mut feats: Vec<&str> = features.to_vec();
    if bin == "scenario" || bin == "replan" {
        feats.push("ground");
    }
    if !feats.is_empty() {
        build.args(["--features", &feats.join(",")]);
    }
    if bin == "arm" {
        build.args(["--features", "arm"]);
    }
    match scenes {
        Some(s) => build.env("SPACEARM_FW_SCENES", s),
        None => build.env_remove("SPACEARM_FW_SCENES"),
    };
    build.output().expect("run cargo")
}

/// Builds the release `host-sim` and returns its path.
pub fn build_host_sim() -> PathBuf {
    let out = cargo()
        .args(["build", "-q", "--release", "-p", "host-sim"])
        .output()
        .expect("run cargo");
    check(&out, "cargo build --release -p host-sim");
    target_dir().join("release").join("host-sim")
}

/// Runs a semihosting image in QEMU with a wall-clock limit; returns (exit code, output).
pub fn run_semihosting(elf: &Path, target: &Target) -> (Option<i32>, String) {
    let dir = std::env::temp_dir().join(format!("spacearm-fw-qemu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let name = elf.file_name().map(|n| n.to_string_lossy().into_owned());
    let log = dir.join(format!(
        "{}-{}.out",
        target.machine,
        name.unwrap_or_default()
    ));
    let file = std::fs::File::create(&log).expect("log file");
    let mut child = Command::new("qemu-system-arm")
        .args(["-machine", target.machine, "-cpu", target.cpu, "-nographic"])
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
    let _ = std::fs::remove_file(&log);
    match status {
        Some(s) => (s.code(), out),
        None => panic!(
            "{}: no exit within {QEMU_TIMEOUT:?}; output so far:\n{out}",
            target.machine
        ),
    }
}

/// `key=value` fields of one output line (after its first word).
pub fn fields(line: &str) -> std::collections::BTreeMap<&str, &str> {
    line.split_whitespace()
        .skip(1)
        .filter_map(|kv| kv.split_once('='))
        .collect()
}

/// What the host says about one (scene, preset, kernel, seed).
#[derive(Clone, Debug)]
pub struct HostPlan {
    /// `hash` of `host-sim plan`.
    pub hash: String,
    /// `length`, to 9 decimals.
    pub length: String,
    /// The best path's points.
    pub path: Vec<[f64; 3]>,
    /// host-sim's own best-of-4 `smoothed_length` (9 decimals) and `smoothed_from_rank`.
    pub smoothed_best_of: (String, u64),
}

/// `host-sim plan --smooth --json` for one (scene, preset, kernel, seed).
pub fn host_plan(host_sim: &Path, scene: &str, preset: &str, kernel: &str, seed: &str) -> HostPlan {
    host_plan_file(
        host_sim,
        &format!("scenes/{scene}.toml"),
        preset,
        kernel,
        seed,
    )
}

/// [`host_plan`] of scene file `file` (relative to the workspace root, or absolute).
pub fn host_plan_file(
    host_sim: &Path,
    file: &str,
    preset: &str,
    kernel: &str,
    seed: &str,
) -> HostPlan {
    let out = Command::new(host_sim)
        .current_dir(root())
        .args([
            "plan",
            file,
            "--objective",
            "length",
            "--algorithm",
            "improved",
        ])
        .args(["--seed", seed])
        .args(["--preset", preset, "--kernel", kernel, "--smooth", "--json"])
        .output()
        .expect("run host-sim");
    check(
        &out,
        &format!("host-sim plan {file} --seed {seed} --preset {preset} --kernel {kernel} --smooth"),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("host-sim JSON");
    let number = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} is a number"));
    let path = v["path"]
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
    HostPlan {
        hash: v["hash"].as_str().expect("hash is a string").to_string(),
        length: format!("{:.9}", number("length")),
        path,
        smoothed_best_of: (
            format!("{:.9}", number("smoothed_length")),
            v["smoothed_from_rank"]
                .as_u64()
                .expect("smoothed_from_rank is a number"),
        ),
    }
}
