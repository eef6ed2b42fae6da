//! The arm objective on the board (issue 13; `firmware_example::qemu::arm`): the ground's arm
//! table of the paper scene checked against the board's own grid, the start solution and a
//! few entries recomputed on board and compared bit for bit (`ARMCHECK`), the arm colony's
//! run (preset paper, seed 1) and its `PLAN … objective=arm` line, which
//! `tests/tests/firmware_arm.rs` compares with `host-sim plan --json`'s
//! `arm_planner.colony`. The start solve, each recomputed entry and the colony run are
//! between the instruction-count markers (`scripts/fw-insn-count.sh m4 --arm`).
//!
//! M4F only, with the board's 4 MiB of RAM (`memory-mps2-an386-arm.x`): the table is 164 KB.
//! On the M3 (64 KiB of RAM) the image refuses the arm objective with one line and exits 0.
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!("the arm image runs on the Cortex-M4F: `cargo fw-arm-m4`");
}

#[cfg(all(target_os = "none", board_mps2_an386))]
mod target {
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::qemu::arm::{self, ArmTable};
    use firmware_example::qemu::{self, FwError, memory_report_budgets};

    type Planner = CorePlanner<spacearm_core::colony::Fixed>;

    /// Flash allowed (the board has 4 MiB): the code plus the received table (131 KB) and
    /// the table's initial image (its `.data`, 164 KB; `ArmCosts::new` is not all zero bytes).
    const ARM_FLASH_BUDGET: usize = 512 * 1024;
    /// Planner state allowed: the planner's budget plus the arm table.
    const ARM_STATE_BUDGET: usize = qemu::PLANNER_RAM_BUDGET + 168 * 1024;
    /// Stack allowed: the recomputed entries need about 25 KB (the tracking stack in soft
    /// `f64`).
    const ARM_STACK_BUDGET: usize = 32 * 1024;

    // The planner (all zero bytes, in .bss) and the arm table (in .data).
    firmware_example::qemu_image!(
        "arm",
        run,
        PLANNER: Planner = Planner::new(),
        TABLE: ArmTable = ArmTable::new(),
    );

    fn run(planner: &'static mut Planner, table: &'static mut ArmTable) -> Result<(), FwError> {
        let planner = core::hint::black_box(planner);
        arm::load(planner)?;
        arm::load_table(planner, table)?;
        let mismatches = arm::check_entries(planner)?;
        arm::plan_arm(planner, table)?;
        let state = Planner::memory_bytes() + core::mem::size_of::<ArmTable>();
        memory_report_budgets(
            state,
            ARM_STATE_BUDGET,
            ARM_FLASH_BUDGET,
            ARM_STACK_BUDGET,
            false,
        )?;
        if mismatches > 0 {
            return Err(FwError::ArmData("recomputed entries differ from the table"));
        }
        Ok(())
    }
}

#[cfg(all(target_os = "none", not(board_mps2_an386)))]
mod target {
    use cortex_m_rt::entry;
    use cortex_m_semihosting::hprintln;
    use firmware_example::qemu;

    firmware_example::qemu_failure_handlers!();

    #[entry]
    fn main() -> ! {
        qemu::image("arm", || {
            hprintln!(
                "REFUSED objective=arm board={} reason=the arm table needs 164 KB of RAM, the board has {}",
                firmware_example::board::machine::NAME,
                firmware_example::board::machine::RAM_BYTES
            );
            Ok(())
        })
    }
}
