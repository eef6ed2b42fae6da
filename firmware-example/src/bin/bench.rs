//! The instruction-count benchmark: the fixed-point planner alone between the markers that
//! `scripts/fw-insn-count.sh` counts with the QEMU plugin (segments: `load_scene` of the ratio
//! grid, a full paper-preset run, a full tuned-preset run, `load_scene` of the detour grid;
//! `firmware_example::qemu::measure`). Each run prints its hash and exact length
//! (`tests/tests/firmware_qemu.rs` compares them with `host-sim plan`). With the feature
//! `insn-calibrate` the segments are loops of known length instead.
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!("the benchmark runs on Cortex-M: `scripts/fw-insn-count.sh m4` or `m3`");
}

#[cfg(target_os = "none")]
mod target {
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::qemu::plan::plan_extra_scenes;
    use firmware_example::qemu::{FwError, measure, memory_report};

    type Planner = CorePlanner<spacearm_core::colony::Fixed>;

    firmware_example::qemu_image!("bench", run, PLANNER: Planner = Planner::new());

    fn run(planner: &'static mut Planner) -> Result<(), FwError> {
        // Behind an opaque pointer, as the control loop reaches it: the optimiser must not
        // specialise the planner's code on the static's address (absolute addressing would
        // cost the walk about 4 instructions per move).
        let planner = core::hint::black_box(planner);
        if cfg!(feature = "insn-calibrate") {
            measure::calibrate();
        } else {
            measure::measured_run(planner, None)?;
            // The extra scenes of `SPACEARM_FW_SCENES` (none without it: then this is no
            // code), after the measured segments.
            plan_extra_scenes(planner, "fixed")?;
        }
        memory_report(Planner::memory_bytes(), false)
    }
}
