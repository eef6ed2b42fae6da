//! The replanning scenario (SPEC §8): the paper scene with two drifting boxes, one turning
//! back without notice, replanned warm every second in closed loop against their true motion
//! (`firmware_example::qemu::replan`). Prints `REPLAN` lines and the executed motion's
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
    use cortex_m_rt::entry;
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::qemu::replan::{self, ReplanState};
    use firmware_example::qemu::{self, FwError, memory_report_with};

    type Planner = CorePlanner<spacearm_core::colony::Fixed>;

    firmware_example::qemu_failure_handlers!();

    #[entry]
    fn main() -> ! {
        // The planner's and the loop's whole state (all zero bytes: in .bss, never on the
        // stack), handed to `main` as `&'static mut` by cortex-m-rt.
        static mut PLANNER: Planner = Planner::new();
        static mut STATE: ReplanState = ReplanState::new();
        qemu::image("replan", || run(PLANNER, STATE))
    }

    fn run(planner: &'static mut Planner, state: &'static mut ReplanState) -> Result<(), FwError> {
        let planner = core::hint::black_box(planner);
        replan::run(planner, state)?;
        let bytes = Planner::memory_bytes() + core::mem::size_of::<ReplanState>();
        memory_report_with(
            bytes,
            qemu::REPLAN_RAM_BUDGET,
            qemu::REPLAN_FLASH_BUDGET,
            false,
        )
    }
}
