//! The panic-freedom proof's image (issue 7).
//!
//! On `thumbv7em-none-eabihf` / `thumbv7m-none-eabi` this links [`panic_check::planner`]
//! and [`panic_check::kinematics`] with `panic-never`: every input goes through
//! `core::hint::black_box`, so the optimiser cannot specialise the code to the values, and
//! every output goes through it too, so it cannot drop the work. If any panic branch
//! survives the release build, the link fails with panic-never's undefined symbol. The
//! image is never run.
//!
//! On the host it runs the same workload on the paper scene and the reference arm and
//! prints what it found (a smoke test that the workload does real work).
#![cfg_attr(target_os = "none", no_std, no_main)]

use core::hint::black_box;

use firmware_example::paper::paper_scene;
use firmware_example::protocol::{
    self as wire, CommandRef, EncodeScratch, Heuristic, MAX_WIRE, PlanRequest, encode_command,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use panic_check::firmware::{self, FirmwareState, STREAM};
use panic_check::{KinematicsInput, OBSTACLES, PlannerInput, PlannerState, VERTICES};
use spacearm_core::colony::{ColonyConfig, Preset};
use spacearm_core::kinematics::{
    BaseBox, BaseInertia, BasePose, JOINTS, JointLimit, JointVector, LinkCapsule, LinkInertia,
    ModelParams, Mount, StandardDhRow, Vector6, modified_from_standard,
};
use spacearm_core::reference::{PAPER_OBSTACLES, PAPER_PARAMS};
use spacearm_core::tracking::{InitialConfig, TrackerConfig};

/// The paper scene as a [`PlannerInput`].
fn paper_input() -> PlannerInput {
    let mut vertices = [[[0.0; 3]; VERTICES]; OBSTACLES];
    let mut vertex_counts = [0; OBSTACLES];
    for ((slot, n), src) in vertices
        .iter_mut()
        .zip(vertex_counts.iter_mut())
        .zip(PAPER_OBSTACLES.iter())
    {
        for (d, s) in slot.iter_mut().zip(src.iter()) {
            *d = *s;
        }
        *n = src.len();
    }
    PlannerInput {
        params: PAPER_PARAMS,
        vertices,
        vertex_counts,
        obstacle_count: PAPER_OBSTACLES.len(),
        heuristic: 2,
        lambda: 3.0,
        improved: ColonyConfig::improved(Preset::Tuned),
        classic: ColonyConfig::classic(),
        seed: 1,
        steps: 3,
        arm: ([1e-3; 9], 0.25, 28.6, 26.9),
    }
}

/// A 7-DOF S-R-S arm close to `models/srs7.toml` (standard DH converted by the core).
fn arm_input() -> Option<KinematicsInput> {
    let alpha = core::f64::consts::FRAC_PI_2;
    let d = [0.13, 0.0, 1.62, 0.0, 1.46, 0.0, 0.08];
    let mut std_rows = [StandardDhRow {
        alpha: 0.0,
        a: 0.0,
        d: 0.0,
        theta_offset: 0.0,
    }; JOINTS];
    for (i, (row, di)) in std_rows.iter_mut().zip(d).enumerate() {
        row.alpha = if i == JOINTS - 1 {
            0.0
        } else if i % 2 == 0 {
            -alpha
        } else {
            alpha
        };
        row.d = di;
    }
    let dh = modified_from_standard(&black_box(std_rows)).ok()?;
    let link = LinkInertia {
        mass: 5.0,
        com: Vector3::new(0.0, 0.0, -0.1),
        inertia: Matrix3::from_diagonal(&Vector3::new(0.5, 0.5, 0.1)),
    };
    Some(KinematicsInput {
        params: ModelParams {
            dh,
            base_to_joint1: Mount {
                position: Vector3::new(0.0, 0.0, 0.425),
                rotation: Matrix3::identity(),
            },
            base: BaseInertia {
                mass: 1146.342,
                inertia: Matrix3::from_diagonal(&Vector3::new(291.077, 536.263, 669.647)),
            },
            links: [link; JOINTS],
            tool: Vector3::zeros(),
            limits: [JointLimit {
                lower: -3.0,
                upper: 3.0,
            }; JOINTS],
        },
        base: BasePose {
            position: Vector3::new(0.1, -0.2, 0.3),
            orientation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        },
        q: JointVector::from_column_slice(&[0.1, 0.5, -0.2, 1.2, 0.3, -0.4, 0.2]),
        xdot: Vector6::new(0.01, 0.0, -0.02, 0.0, 0.001, 0.0),
        w0: 0.05,
        lambda_max: 0.1,
        tracker: TrackerConfig::reference(),
        initial: InitialConfig::reference(),
        line: Vector3::new(0.05, -0.02, 0.03),
        periods: 20,
        shapes: (
            BaseBox {
                center: Vector3::zeros(),
                half_extents: Vector3::new(1.1, 0.75, 0.425),
            },
            [LinkCapsule {
                from: Vector3::zeros(),
                to: Vector3::new(0.0, 0.0, -0.1),
                radius: 0.03,
            }; JOINTS],
        ),
        obstacle: {
            // A 0.2 m cube about 0.3 m beside the tracked line's start.
            let c = [2.0, 0.3, 1.5];
            let mut v = [[0.0; 3]; 8];
            for (i, p) in v.iter_mut().enumerate() {
                let s = |bit: usize| if i & bit == 0 { -0.1 } else { 0.1 };
                *p = [c[0] + s(1), c[1] + s(2), c[2] + s(4)];
            }
            v
        },
    })
}

/// Link bytes as the ground sends them: the paper scene upload, a start, a status request
/// (then idle fill).
fn link_stream() -> [u8; STREAM] {
    let mut stream = [0u8; STREAM];
    let mut scratch = EncodeScratch::new();
    let mut out = [0u8; MAX_WIRE + 1];
    let scene = paper_scene(Heuristic::Ratio);
    let start = PlanRequest {
        seed: 1,
        algorithm: wire::Algorithm::Improved,
        preset: wire::Preset::Paper,
    };
    let mut at = 0;
    for cmd in [
        CommandRef::SceneUpload(&scene),
        CommandRef::StartPlan(start),
        CommandRef::StatusRequest,
    ] {
        let n = encode_command(&cmd, &mut scratch, &mut out).unwrap_or(0);
        for (d, s) in stream.iter_mut().skip(at).zip(out.iter().take(n)) {
            *d = *s;
        }
        at += n;
    }
    stream
}

/// The firmware's workload on opaque link bytes: decoders first, then the encoders, the
/// control loop (150 periods: the upload, the 100 iterations, the replies) and the smoother.
fn firmware_run(state: &mut FirmwareState) -> (u64, firmware::LoopOutput) {
    let stream = black_box(link_stream());
    let decoded = firmware::decoders(&stream, state);
    let status = black_box(wire::StatusMsg {
        state: wire::PlanState::Done,
        last_error: 0,
        frames_ok: 1,
        frames_rejected: 2,
        commands_rejected: 3,
        steps: 4,
        overruns: 5,
        best_length: Some(6.0),
    });
    let request = black_box(PlanRequest {
        seed: 7,
        algorithm: wire::Algorithm::Classic,
        preset: wire::Preset::Tuned,
    });
    let encoded = firmware::encoders(&status, &request, state);
    let out = firmware::control_loop(&stream, black_box(150), state);
    (decoded ^ encoded, out)
}

/// Runs the workload on opaque inputs; returns an opaque digest of everything it computed.
fn run(state: &mut PlannerState, fw: &mut FirmwareState) -> u64 {
    let mut input = black_box(paper_input());
    let out = panic_check::planner(&input, state);
    // A second scene through the same state: in-place rebuild after a previous build.
    input.params = black_box(input.params);
    let again = panic_check::planner(&input, state);
    let kin = arm_input().map_or(0.0, |k| panic_check::kinematics(&black_box(k)));
    let (fw_digest, fw_loop) = firmware_run(fw);
    #[cfg(feature = "canary")]
    let canary = {
        // Negative control: a bounds check on an opaque index keeps a panic branch.
        let table = black_box([1u64, 2, 3, 4]);
        table[black_box(input.steps as usize)]
    };
    #[cfg(not(feature = "canary"))]
    let canary = 0u64;
    black_box(out);
    black_box(again);
    out.optimum_hash
        ^ out.improved_hash.rotate_left(1)
        ^ out.classic_hash.rotate_left(2)
        ^ again.optimum_hash.rotate_left(3)
        ^ u64::from(out.errors)
        ^ (out.world_sum + out.optimum_length + kin).to_bits()
        ^ fw_digest
        ^ fw_loop.digest
        ^ canary
}

#[cfg(not(target_os = "none"))]
fn main() {
    let mut state = Box::new(PlannerState::new());
    let input = paper_input();
    let out = panic_check::planner(&input, &mut state);
    println!(
        "paper scene: optimum length {:.6} hash {:016x}; improved hash {:016x}; classic hash {:016x}; errors {:#x}",
        out.optimum_length, out.optimum_hash, out.improved_hash, out.classic_hash, out.errors
    );
    let kin = arm_input().map(|k| panic_check::kinematics(&k));
    println!("kinematics digest: {kin:?}");
    let arm = arm_input().and_then(|k| {
        let m = spacearm_core::kinematics::Model::new_checked(k.params).ok()?;
        Some(panic_check::arm(&m, &k))
    });
    println!("arm-law digest: {arm:?}");
    let mut fw = Box::new(FirmwareState::new());
    let (_, fw_loop) = firmware_run(&mut fw);
    println!(
        "firmware: {} frames accepted, {} plans finished through the control loop",
        fw_loop.frames_ok, fw_loop.finished
    );
    let mut fw = Box::new(FirmwareState::new());
    println!("digest {:016x}", run(&mut state, &mut fw));
    if out.errors != 0
        || kin.is_none_or(|k| k < 0.0)
        || arm.is_none_or(|a| a < 0.0)
        || fw_loop.frames_ok != 3
        || fw_loop.finished != 1
    {
        std::process::exit(1);
    }
}

#[cfg(target_os = "none")]
mod target {
    #[cfg(feature = "prove")]
    use panic_never as _;

    /// Diagnosis build only (`--no-default-features`): a handler that keeps the image
    /// linkable so that the panic call sites can be listed.
    #[cfg(not(feature = "prove"))]
    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        loop {
            core::hint::black_box(());
        }
    }

    #[cortex_m_rt::entry]
    fn main() -> ! {
        let mut state = super::PlannerState::new();
        let mut fw = super::FirmwareState::new();
        let digest = super::run(&mut state, &mut fw);
        loop {
            core::hint::black_box(digest);
        }
    }
}
