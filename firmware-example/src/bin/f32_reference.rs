//! The f32 reference: the same plans with the core's `Float` colony kernel, called directly
//! (its colony state, 21 KB instead of 12 KB, leaves no room in 64 KB for the control loop's
//! buffers and link). It prints the 6 `PLAN` and `SMOOTH` lines (`host-sim plan --kernel f32`'s;
//! `tests/tests/firmware_qemu.rs` compares them) and runs the bench's measured segments with
//! this kernel, checked bit for bit against the unmeasured seed-1 runs
//! (`scripts/fw-insn-count.sh <target> --f32`). Its planner state is over the 48 KB budget:
//! reported, not failed (it exists for the counts and the f32 comparison only).
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!(
        "the f32 reference runs on Cortex-M: `cargo fw-f32-m4` or `scripts/fw-insn-count.sh m4 --f32`"
    );
}

#[cfg(target_os = "none")]
mod target {
    use cortex_m_semihosting::hprintln;
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::qemu::{FwError, measure, memory_report, plan};

    type Planner = CorePlanner<spacearm_core::colony::Float>;

    firmware_example::qemu_image!("f32-reference", run, PLANNER: Planner = Planner::new());

    fn run(planner: &'static mut Planner) -> Result<(), FwError> {
        hprintln!(
            "NOTE planner=spacearm-core kernel=f32 planner_state={}",
            Planner::memory_bytes()
        );
        // Behind an opaque pointer, as in the bench (see there).
        let planner = core::hint::black_box(planner);
        let first = plan::plan_direct(planner, "f32")?;
        measure::measured_run(planner, Some(first))?;
        memory_report(Planner::memory_bytes(), true)
    }
}
