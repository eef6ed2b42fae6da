//! The replanning scenario (SPEC §8): the paper scene with two drifting boxes, one turning
//! back without notice, replanned warm every second in closed loop against their true motion
//! (`firmware_example::qemu::replan`): a loopback ground station sends the obstacles' places
//! and velocities as mover update frames to the control loop. Prints `REPLAN` lines and the executed motion's
//! digest, which `tests/tests/firmware_qemu.rs` compares with `host-sim simulate`; the cold
//! plan and two warm replans are between the instruction-count markers
//! (`scripts/fw-insn-count.sh m4 --replan`).
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!("the replan scenario runs on Cortex-M: `cargo fw-replan-m4` or `cargo fw-replan-m3`");
}

#[cfg(target_os = "none")]
mod target {
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::qemu::replan::{self, LinkState};
    use firmware_example::qemu::{self, FwError, memory_report_with};
    use firmware_example::replan_planner::{ReplanPlanner, ReplanState};

    type Planner = CorePlanner<spacearm_core::colony::Fixed>;

    // The planner's and the loop's whole state (all zero bytes: in .bss).
    firmware_example::qemu_image!(
        "replan",
        run,
        PLANNER: Planner = Planner::new(),
        STATE: ReplanState = ReplanState::new(),
        LINK: LinkState = LinkState::new(),
    );

    fn run(
        planner: &'static mut Planner,
        state: &'static mut ReplanState,
        link: &'static mut LinkState,
    ) -> Result<(), FwError> {
        let planner = core::hint::black_box(planner);
        replan::run(planner, state, link)?;
        // The planner's state: the static planner, the timed ants and movers, and the loop
        // (on the stack); the link's buffers are not counted.
        let bytes = Planner::memory_bytes()
            + core::mem::size_of::<ReplanState>()
            + core::mem::size_of::<ReplanPlanner<'static>>();
        memory_report_with(
            bytes,
            qemu::REPLAN_RAM_BUDGET,
            qemu::REPLAN_FLASH_BUDGET,
            false,
        )
    }
}
