//! What the QEMU images (`scenario`, `bench`, `f32-reference`) share: their error type, the
//! `PLAN`/`SMOOTH` lines, the planner driven directly, the measured segments and the memory
//! report with its budgets (bare-metal builds only).

#[cfg(all(feature = "arm", board_mps2_an386))]
pub mod arm;
pub mod measure;
pub mod plan;
#[cfg(feature = "ground")]
pub mod replan;

use core::fmt;

use cortex_m_semihosting::hprintln;

use crate::app::AppError;
use crate::board::{console, machine, memory};
use crate::core_planner::PlanError;
use crate::protocol::EncodeError;

/// Seeds planned for each preset (the README's tables and `tests/tests/firmware_qemu.rs`).
pub const SEEDS: [u64; 3] = [1, 2, 3];

/// Slices allowed for one plan before the image fails (bounded loops).
pub const MAX_STEPS: u32 = 100_000;

/// Budgets from issue 4 and issue 16, checked by the images themselves.
pub const PLANNER_RAM_BUDGET: usize = 48 * 1024;
/// Planner state allowed in the replan image (issue 18): the static planner's
/// [`PLANNER_RAM_BUDGET`] plus 4 KiB for the timed ants, the moving obstacles and the loop
/// (64 KiB of RAM less the 8 KiB stack budget still leaves room for both).
pub const REPLAN_RAM_BUDGET: usize = PLANNER_RAM_BUDGET + 4 * 1024;
/// Stack high water allowed (issue 4).
pub const STACK_BUDGET: usize = 8 * 1024;
/// Share of the stack region that must never be used (issue 16), in percent.
pub const STACK_HEADROOM_PERCENT: usize = 25;
/// Flash allowed (issue 4).
pub const FLASH_BUDGET: usize = 128 * 1024;
/// Flash allowed in the replan image (issue 18; the M4F board has 4 MiB of flash, the M3's
/// 256 KiB): 32 KiB over [`FLASH_BUDGET`], an exception stated in the README. With issue 17's
/// grid build and the moving test's `f32` certificates it was 138,828 B on the M4F (8 KiB
/// over); since its mover updates come as frames through the control loop it also carries
/// the controller, the receiver, the command decoders, the reply encoders and its ground's
/// encoder: 153,392 B. Back under 128 KiB needs the timed and static colonies to share their
/// walk (the image carries both).
pub const REPLAN_FLASH_BUDGET: usize = FLASH_BUDGET + 32 * 1024;

/// Why an image failed.
#[derive(Debug)]
pub enum FwError {
    /// The core peripherals were taken twice.
    NoPeripherals,
    /// The control loop stopped.
    App(AppError),
    /// A frame could not be encoded.
    Encode(EncodeError),
    /// The ground side found the link full.
    LinkFull,
    /// Replies that did not decode.
    BadReplies(u32),
    /// The scene upload was refused.
    SceneRejected,
    /// The grid was built with another heuristic than the upload asked for.
    WrongGrid,
    /// No result within the period limit.
    Timeout(u64),
    /// The planner failed or returned no result.
    PlanFailed(u64),
    /// The waypoints frame and the planner disagree.
    HashMismatch(u64),
    /// The planner refused a call.
    Planner(PlanError),
    /// A plan took more than [`MAX_STEPS`] slices.
    StepLimit,
    /// A measured run differs from the unmeasured run of the same seed.
    Nondeterministic,
    /// A budget was exceeded: what, got, allowed.
    Budget(&'static str, usize, usize),
    /// The smoothed path is longer than the grid path.
    SmoothLonger(u64),
    /// The arm objective's received data was refused (what).
    ArmData(&'static str),
}

impl fmt::Display for FwError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FwError::NoPeripherals => f.write_str("core peripherals already taken"),
            FwError::App(e) => write!(f, "control loop: {e}"),
            FwError::Encode(e) => write!(f, "encode: {e}"),
            FwError::LinkFull => f.write_str("link queue full"),
            FwError::BadReplies(n) => write!(f, "{n} undecodable replies"),
            FwError::SceneRejected => f.write_str("scene upload rejected"),
            FwError::WrongGrid => f.write_str("grid built with another heuristic"),
            FwError::Timeout(s) => write!(f, "seed {s}: no result in time"),
            FwError::PlanFailed(s) => write!(f, "seed {s}: planner failed"),
            FwError::HashMismatch(s) => {
                write!(f, "seed {s}: waypoints frame and planner disagree")
            }
            FwError::Planner(e) => write!(f, "planner: {e}"),
            FwError::StepLimit => write!(f, "a plan exceeded {MAX_STEPS} slices"),
            FwError::Nondeterministic => f.write_str("measured run differs from the first run"),
            FwError::SmoothLonger(s) => {
                write!(f, "seed {s}: smoothed path longer than the grid path")
            }
            FwError::Budget(what, got, max) => write!(f, "{what} = {got} exceeds budget {max}"),
            FwError::ArmData(what) => write!(f, "arm data refused: {what}"),
        }
    }
}

/// Runs a QEMU image: prints `BOOT` with the image's name and the machine, runs `run`, prints
/// `DONE ok` or `FAIL <why>` and exits with status 0 or 1.
pub fn image(name: &str, run: impl FnOnce() -> Result<(), FwError>) -> ! {
    hprintln!(
        "BOOT spacearm firmware-example {} {} board={}",
        env!("CARGO_PKG_VERSION"),
        name,
        machine::NAME
    );
    let ok = match run() {
        Ok(()) => {
            hprintln!("DONE ok");
            true
        }
        Err(e) => {
            hprintln!("FAIL {}", e);
            false
        }
    };
    console::exit(ok)
}

/// Defines a QEMU image's failure handlers: a panic, a HardFault and an exception nobody
/// handles each print one line over semihosting and exit with status 1
/// ([`crate::board::console`]).
#[macro_export]
macro_rules! qemu_failure_handlers {
    () => {
        #[panic_handler]
        fn panic(info: &core::panic::PanicInfo) -> ! {
            $crate::board::console::panicked(info)
        }

        // cortex-m-rt requires the HardFault handler to be an `unsafe fn`.
        #[allow(unsafe_code)]
        #[cortex_m_rt::exception]
        unsafe fn HardFault(ef: &cortex_m_rt::ExceptionFrame) -> ! {
            $crate::board::console::hard_fault(ef)
        }

        // cortex-m-rt requires the default handler to be an `unsafe fn`.
        #[allow(unsafe_code)]
        #[cortex_m_rt::exception]
        unsafe fn DefaultHandler(irqn: i16) {
            $crate::board::console::unexpected(irqn)
        }
    };
}

/// Defines a QEMU image's entry point and its failure handlers
/// ([`qemu_failure_handlers`]): `main` declares the image's whole state as `static mut`s,
/// which cortex-m-rt hands to it as `&'static mut` (`main` runs once; zero bytes land in
/// .bss, an initial image in .data, never on the stack), and runs `run(state, …)` through
/// [`image`] (the `BOOT` line, the verdict, the exit status).
#[macro_export]
macro_rules! qemu_image {
    ($name:literal, $run:ident, $($state:ident: $ty:ty = $init:expr),+ $(,)?) => {
        $crate::qemu_failure_handlers!();

        #[cortex_m_rt::entry]
        fn main() -> ! {
            $(static mut $state: $ty = $init;)+
            $crate::qemu::image($name, || $run($($state),+))
        }
    };
}

/// Prints the `MEM` and `STACK` lines and checks the budgets: planner state, stack high
/// water, stack headroom, flash. With `reference` (the f32 image, which exists for counts
/// and the f32 comparison) the planner and headroom budgets are reported, not failed.
pub fn memory_report(planner_state: usize, reference: bool) -> Result<(), FwError> {
    memory_report_with(planner_state, PLANNER_RAM_BUDGET, FLASH_BUDGET, reference)
}

/// [`memory_report`] against the planner-state budget `budget` and the flash budget
/// `flash_budget`.
pub fn memory_report_with(
    planner_state: usize,
    budget: usize,
    flash_budget: usize,
    reference: bool,
) -> Result<(), FwError> {
    memory_report_budgets(planner_state, budget, flash_budget, STACK_BUDGET, reference)
}

/// [`memory_report_with`] against the stack budget `stack_budget` too.
pub fn memory_report_budgets(
    planner_state: usize,
    budget: usize,
    flash_budget: usize,
    stack_budget: usize,
    reference: bool,
) -> Result<(), FwError> {
    let m = memory::figures();
    hprintln!(
        "MEM text={} rodata={} data={} bss={} flash_used={} ram_static={} planner_state={}",
        m.text,
        m.rodata,
        m.data,
        m.bss,
        m.flash_used,
        m.ram_static,
        planner_state
    );
    let headroom = m.stack_headroom_percent();
    hprintln!(
        "STACK high_water={} region={} headroom={}% budget={} min_headroom={}%",
        m.stack_high_water,
        m.stack_region,
        headroom,
        stack_budget,
        STACK_HEADROOM_PERCENT
    );
    let over = |what, got: usize, max: usize| {
        if reference {
            hprintln!(
                "NOTE {} {} exceeds {} (f32 reference image, counts only)",
                what,
                got,
                max
            );
            Ok(())
        } else {
            Err(FwError::Budget(what, got, max))
        }
    };
    if planner_state > budget {
        over("planner_state", planner_state, budget)?;
    }
    if headroom < STACK_HEADROOM_PERCENT {
        // Reported as the high water against the most the region allows.
        let max = m.stack_region * (100 - STACK_HEADROOM_PERCENT) / 100;
        over("stack high_water", m.stack_high_water, max)?;
    }
    if m.stack_high_water > stack_budget {
        return Err(FwError::Budget(
            "stack high_water",
            m.stack_high_water,
            stack_budget,
        ));
    }
    if m.flash_used > flash_budget {
        return Err(FwError::Budget("flash_used", m.flash_used, flash_budget));
    }
    Ok(())
}
