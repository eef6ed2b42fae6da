//! Firmware image for QEMU's Cortex-M4F (`mps2-an386`) and Cortex-M3
//! (`lm3s6965evb`): plans through the application layer, prints `PLAN` lines
//! and memory figures over semihosting, and exits with 0 on success and
//! non-zero on any failure (error, panic, HardFault, unexpected exception).
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!(
        "firmware-example runs on Cortex-M under QEMU: `cargo fw-m4` or `cargo fw-m3`. \
         Its application layer is tested on the host with `cargo test -p firmware-example`."
    );
}

#[cfg(target_os = "none")]
// The f32 reference image (instruction counts) has no control loop: the
// link, buffers and ground side are compiled but unused there.
#[cfg_attr(feature = "f32-reference", allow(dead_code, unused_imports))]
mod target {
    use core::convert::Infallible;
    use core::fmt;
    use core::sync::atomic::{AtomicU32, Ordering};

    use cortex_m_rt::{ExceptionFrame, entry, exception};
    use cortex_m_semihosting::{debug, hprintln};
    use embedded_hal::digital::{ErrorType, OutputPin};
    use firmware_example::app::{AppBuffers, AppError, Controller};
    use firmware_example::core_planner::{PlanError, SmoothedPath, preset_heuristic};
    use firmware_example::decimal::Decimal9;
    use firmware_example::link::MemLink;
    use firmware_example::planner::{StepPlanner, paper_scene};
    use firmware_example::wire::{
        Algorithm, CommandRef, EncodeError, EncodeScratch, FrameReceiver, GridHeuristic, MAX_WIRE,
        PlanRequest, PlanState, Preset, Reply, RxEvent, SceneMsg, WaypointsMsg, decode_reply,
        encode_command,
    };
    use static_cell::ConstStaticCell;

    // ------------------------------------------------------------ the planner
    //
    // The planner's type has a `const fn new()` whose value is all zero bytes
    // (so the ~48 KB state lands in .bss, costing no flash).

    /// The colony arithmetic: fixed point (flight), or the f32 reference with
    /// the `f32-reference` feature (instruction counts only; over the RAM budget).
    #[cfg(not(feature = "f32-reference"))]
    type Kern = spacearm_core::colony::Fixed;
    #[cfg(feature = "f32-reference")]
    type Kern = spacearm_core::colony::Float;
    /// Printed as `kernel=` (same names as `host-sim --kernel`).
    #[cfg(not(feature = "f32-reference"))]
    const KERNEL_NAME: &str = "fixed";
    #[cfg(feature = "f32-reference")]
    const KERNEL_NAME: &str = "f32";

    /// The planner this image runs.
    type Planner = firmware_example::core_planner::CorePlanner<Kern>;
    /// The planner's whole state, placed by the linker, never on the stack.
    static PLANNER: ConstStaticCell<Planner> = ConstStaticCell::new(Planner::new());

    // ------------------------------------------------------------ the rest

    /// Control period. Under QEMU the time is not meaningful; on a board this
    /// is the rate the loop keeps while planning advances one slice per period.
    const PERIOD_NS: u32 = 1_000_000;
    /// Fixed seeds planned through the control loop, for each preset.
    const SEEDS: [u64; 3] = [1, 2, 3];
    /// Presets planned (`paper` is `scenes/paper.toml`'s default).
    const PRESETS: [Preset; 2] = [Preset::Paper, Preset::Tuned];
    /// Periods allowed for one plan before the image fails (bounded loop).
    const MAX_PERIODS: u32 = 100_000;
    /// Slices allowed in the measured run.
    const MAX_STEPS: u32 = 10_000_000;

    /// Budgets from issue 4, checked by the image itself (the f32 reference
    /// image is for instruction counts and reports its overrun instead).
    const PLANNER_RAM_BUDGET: usize = 48 * 1024;
    const STACK_BUDGET: usize = 8 * 1024;
    const FLASH_BUDGET: usize = 128 * 1024;

    #[cfg(board_mps2_an386)]
    const BOARD: &str = "mps2-an386 cpu=cortex-m4f";
    /// AN386's system clock (SysTick runs from it).
    #[cfg(board_mps2_an386)]
    const CORE_HZ: u32 = 25_000_000;
    #[cfg(board_lm3s6965)]
    const BOARD: &str = "lm3s6965evb cpu=cortex-m3";
    /// LM3S6965 default clock (PLL off, 12 MHz crystal... close enough for
    /// QEMU, where the period only needs to exist).
    #[cfg(board_lm3s6965)]
    const CORE_HZ: u32 = 12_000_000;

    /// Link queues. Ground->fw: the ground streams a frame as space frees
    /// (like a UART feeding a FIFO), so this need not hold a whole scene
    /// frame; fw->ground: one waypoints and one status reply of the largest
    /// size (the ground drains them every period).
    type Link = MemLink<256, 1024>;
    static LINK: ConstStaticCell<Link> = ConstStaticCell::new(Link::new());
    static APP_BUFS: ConstStaticCell<AppBuffers> = ConstStaticCell::new(AppBuffers::new());
    static GROUND: ConstStaticCell<Ground> = ConstStaticCell::new(Ground::new());

    // ------------------------------------------------- instruction markers
    //
    // The QEMU plugin (tools/qemu-insn-plugin) counts guest instructions
    // executed between a call of `spacearm_mark_begin` and the next call of
    // `spacearm_mark_end`, finding them by symbol name. The bodies differ (the
    // value stored) so LLVM cannot merge the two into one address, and go
    // through `black_box` (an optimisation barrier) so the calls are not
    // deleted as side-effect free.

    static MARK: AtomicU32 = AtomicU32::new(0);

    /// Start of a measured region.
    // `no_mangle` is unsafe in edition 2024 (symbol clashes); the name is
    // project-prefixed and unique, and the plugin script looks it up.
    #[allow(unsafe_code)]
    #[unsafe(no_mangle)]
    #[inline(never)]
    pub extern "C" fn spacearm_mark_begin() {
        MARK.store(core::hint::black_box(1), Ordering::SeqCst);
    }

    /// End of a measured region.
    #[allow(unsafe_code)] // as for `spacearm_mark_begin`
    #[unsafe(no_mangle)]
    #[inline(never)]
    pub extern "C" fn spacearm_mark_end() {
        MARK.store(core::hint::black_box(2), Ordering::SeqCst);
    }

    // ------------------------------------------------------- failure paths

    #[panic_handler]
    fn panic(info: &core::panic::PanicInfo) -> ! {
        hprintln!("PANIC {}", info);
        debug::exit(debug::EXIT_FAILURE);
        halt()
    }

    // cortex-m-rt requires the HardFault handler to be an `unsafe fn`.
    #[allow(unsafe_code)]
    #[exception]
    unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
        hprintln!("HARDFAULT pc={:#010x} lr={:#010x}", ef.pc(), ef.lr());
        debug::exit(debug::EXIT_FAILURE);
        halt()
    }

    // cortex-m-rt requires the default handler to be an `unsafe fn`.
    #[allow(unsafe_code)]
    #[exception]
    unsafe fn DefaultHandler(irqn: i16) {
        hprintln!("UNEXPECTED EXCEPTION irqn={}", irqn);
        debug::exit(debug::EXIT_FAILURE);
        halt()
    }

    /// After a semihosting exit QEMU has stopped; on hardware without a
    /// debugger, park the core.
    fn halt() -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    // ---------------------------------------------------------- HAL parts

    /// Busy indicator. The QEMU boards have no LED worth driving, so this
    /// pin records what a scope would see: the number of high pulses.
    #[derive(Default)]
    struct CountingPin {
        high: bool,
        pulses: u32,
    }

    impl ErrorType for CountingPin {
        type Error = Infallible;
    }

    impl OutputPin for CountingPin {
        fn set_high(&mut self) -> Result<(), Infallible> {
            if !self.high {
                self.pulses += 1;
            }
            self.high = true;
            Ok(())
        }
        fn set_low(&mut self) -> Result<(), Infallible> {
            self.high = false;
            Ok(())
        }
    }

    // ------------------------------------------------------- ground side

    /// The loopback "ground station": encodes commands into the link and
    /// decodes the replies, exactly as a real ground segment would.
    struct Ground {
        rx: FrameReceiver,
        scratch: EncodeScratch,
        /// The frame being sent: `tx[sent..len]` is still to go.
        tx: [u8; MAX_WIRE + 1],
        len: usize,
        sent: usize,
        /// Decode slot for waypoint replies.
        slot: WaypointsMsg,
        /// Hash and exact length of the seed-1 plan of each preset (for the
        /// determinism check of the measured run).
        first: [Option<(u64, f64)>; 2],
        bad_replies: u32,
    }

    impl Ground {
        const fn new() -> Self {
            Self {
                rx: FrameReceiver::new(),
                scratch: EncodeScratch::new(),
                tx: [0; MAX_WIRE + 1],
                len: 0,
                sent: 0,
                slot: WaypointsMsg::new(),
                first: [None; 2],
                bad_replies: 0,
            }
        }

        /// Encodes a command; its bytes go out with [`Ground::pump`].
        fn send(&mut self, cmd: &CommandRef<'_>) -> Result<(), FwError> {
            if self.sent < self.len {
                return Err(FwError::LinkFull);
            }
            self.len =
                encode_command(cmd, &mut self.scratch, &mut self.tx).map_err(FwError::Encode)?;
            self.sent = 0;
            Ok(())
        }

        /// Encodes the paper scene upload with the grid heuristic
        /// `heuristic`. Not inlined: the scene message (about 0.7 KB) is on
        /// the stack only while it is encoded.
        #[inline(never)]
        fn send_paper_scene(&mut self, heuristic: GridHeuristic) -> Result<(), FwError> {
            let mut scene = paper_scene();
            scene.heuristic = heuristic;
            self.send(&CommandRef::SceneUpload(&scene))
        }

        /// Moves as many pending bytes into the link as fit; returns whether
        /// the whole frame has gone.
        fn pump(&mut self, link: &mut Link) -> bool {
            let rest = self.tx.get(self.sent..self.len).unwrap_or(&[]);
            self.sent += link.inject(rest);
            self.sent >= self.len
        }

        /// Decodes every reply waiting in the link; returns whether a
        /// waypoints reply arrived (it is in `self.slot`) and the last status
        /// state seen.
        fn drain(&mut self, link: &mut Link) -> (bool, Option<PlanState>) {
            let mut got = false;
            let mut state = None;
            while let Some(b) = link.take() {
                match self.rx.push(b) {
                    RxEvent::Pending => {}
                    RxEvent::Error(_) => self.bad_replies += 1,
                    RxEvent::Frame(n) => match decode_reply(self.rx.body(n), &mut self.slot) {
                        Ok(Reply::Waypoints) => got = true,
                        Ok(Reply::Status(s)) => state = Some(s.state),
                        Err(_) => self.bad_replies += 1,
                    },
                }
            }
            (got, state)
        }
    }

    // ------------------------------------------------------------ errors

    #[derive(Debug)]
    // The calibration build replaces the measured run, which owns some variants.
    #[cfg_attr(feature = "insn-calibrate", allow(dead_code))]
    enum FwError {
        NoPeripherals,
        App(AppError),
        Encode(EncodeError),
        LinkFull,
        BadReplies(u32),
        SceneRejected,
        WrongGrid,
        Timeout(u64),
        PlanFailed(u64),
        HashMismatch(u64),
        Planner(<Planner as StepPlanner>::Error),
        StepLimit,
        Nondeterministic,
        Budget(&'static str, usize, usize),
        SmoothLonger(u64),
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
                FwError::Timeout(s) => {
                    write!(f, "seed {s}: no result within {MAX_PERIODS} periods")
                }
                FwError::PlanFailed(s) => write!(f, "seed {s}: planner failed"),
                FwError::HashMismatch(s) => {
                    write!(f, "seed {s}: waypoints frame and planner disagree")
                }
                FwError::Planner(e) => write!(f, "planner: {e}"),
                FwError::StepLimit => write!(f, "measured run exceeded {MAX_STEPS} slices"),
                FwError::Nondeterministic => {
                    f.write_str("measured run differs from the control-loop run")
                }
                FwError::SmoothLonger(s) => {
                    write!(f, "seed {s}: smoothed path longer than the grid path")
                }
                FwError::Budget(what, got, max) => {
                    write!(f, "{what} = {got} bytes exceeds budget {max}")
                }
            }
        }
    }

    // ------------------------------------------------------------- memory

    /// Addresses from cortex-m-rt's `link.x`.
    mod linker {
        // Linker-defined symbols: only their addresses are used, never their
        // contents; `unsafe extern` is the only way to name them.
        #[allow(unsafe_code)]
        unsafe extern "C" {
            static __stext: u8;
            static __etext: u8;
            static __srodata: u8;
            static __erodata: u8;
            static __sdata: u8;
            static __edata: u8;
            static __sidata: u8;
            static __sbss: u8;
            static __ebss: u8;
            static __euninit: u8;
            static _stack_start: u8;
            static _stack_end: u8;
        }

        /// Section bounds, as addresses.
        pub struct Layout {
            pub text: (usize, usize),
            pub rodata: (usize, usize),
            pub data: (usize, usize),
            pub data_load: usize,
            pub bss: (usize, usize),
            pub uninit_end: usize,
            pub stack: (usize, usize),
        }

        pub fn layout() -> Layout {
            Layout {
                text: (&raw const __stext as usize, &raw const __etext as usize),
                rodata: (&raw const __srodata as usize, &raw const __erodata as usize),
                data: (&raw const __sdata as usize, &raw const __edata as usize),
                data_load: &raw const __sidata as usize,
                bss: (&raw const __sbss as usize, &raw const __ebss as usize),
                uninit_end: &raw const __euninit as usize,
                stack: (
                    &raw const _stack_end as usize,
                    &raw const _stack_start as usize,
                ),
            }
        }

        /// Deepest stack use since reset: cortex-m-rt's `paint-stack` filled
        /// `_stack_end.._stack_start` with `STACK_PAINT_VALUE`; scan up from
        /// the bottom to the first word that is no longer paint.
        pub fn stack_high_water(bottom: usize, top: usize) -> usize {
            let mut addr = bottom;
            // Bounded by the stack region's size.
            while addr < top {
                // Volatile read of our own RAM within the linker-given stack
                // region, word aligned (link.x asserts 4/8-byte alignment).
                #[allow(unsafe_code)]
                let word = unsafe { core::ptr::read_volatile(addr as *const u32) };
                if word != cortex_m_rt::STACK_PAINT_VALUE {
                    break;
                }
                addr += 4;
            }
            top - addr
        }
    }

    // -------------------------------------------------------------- main

    #[entry]
    fn main() -> ! {
        let code = match run() {
            Ok(()) => debug::EXIT_SUCCESS,
            Err(e) => {
                hprintln!("FAIL {}", e);
                debug::EXIT_FAILURE
            }
        };
        debug::exit(code);
        halt()
    }

    fn run() -> Result<(), FwError> {
        hprintln!(
            "BOOT spacearm firmware-example {} board={}",
            env!("CARGO_PKG_VERSION"),
            BOARD
        );
        hprintln!(
            "NOTE planner=spacearm-core kernel={} grid_bytes={} planner_state={}",
            KERNEL_NAME,
            core::mem::size_of::<spacearm_core::reference::SmallGrid>(),
            core::mem::size_of::<Planner>()
        );
        selftests();
        let planner = PLANNER.take();
        #[cfg(not(feature = "f32-reference"))]
        control_loop(planner)?;
        #[cfg(feature = "f32-reference")]
        plan_direct(planner)?;
        memory_report()
    }

    /// The flight path: the scene and the plan requests arrive as frames
    /// through the link, planning advances one slice per control period, the
    /// waypoints go back as frames. Then the measured run.
    #[cfg(not(feature = "f32-reference"))]
    fn control_loop(planner: &mut Planner) -> Result<(), FwError> {
        let cp = cortex_m::Peripherals::take().ok_or(FwError::NoPeripherals)?;
        let delay = cortex_m::delay::Delay::new(cp.SYST, CORE_HZ);
        let mut ctl = Controller::new(
            planner,
            APP_BUFS.take(),
            CountingPin::default(),
            delay,
            LINK.take(),
            PERIOD_NS,
        );
        let ground = GROUND.take();

        let mut periods_total = 0u32;
        for (pi, preset) in PRESETS.into_iter().enumerate() {
            // Upload the scene with this preset's grid heuristic through the
            // link (streamed as the link's queue frees) and let the loop take
            // it in: each preset is planned on its own grid, as `host-sim
            // plan --preset` builds it.
            let heuristic = preset_heuristic(preset);
            ground.send_paper_scene(heuristic)?;
            for _ in 0..16 {
                let all_sent = ground.pump(ctl.link_mut());
                ctl.run_period().map_err(FwError::App)?;
                if all_sent && ctl.link_mut().rx_pending() == 0 {
                    break;
                }
            }
            let _ = ground.drain(ctl.link_mut());
            if ctl.state() != PlanState::SceneLoaded {
                return Err(FwError::SceneRejected);
            }
            check_grid(ctl.planner(), heuristic)?;
            let scene_name = ctl.scene().map(|s| s.name.clone()).unwrap_or_default();
            for seed in SEEDS {
                let req = PlanRequest {
                    seed,
                    algorithm: Algorithm::Improved,
                    preset,
                };
                ground.send(&CommandRef::StartPlan(req))?;
                let mut got = false;
                let mut done = false;
                for _ in 0..MAX_PERIODS {
                    ground.pump(ctl.link_mut());
                    ctl.run_period().map_err(FwError::App)?;
                    periods_total += 1;
                    let (w, state) = ground.drain(ctl.link_mut());
                    got |= w;
                    match state {
                        Some(PlanState::Done) => {
                            done = true;
                            break;
                        }
                        Some(PlanState::Failed) => return Err(FwError::PlanFailed(seed)),
                        _ => {}
                    }
                }
                let w = &ground.slot;
                if !(done && got && w.seed == seed) {
                    return Err(FwError::Timeout(seed));
                }
                // The frame carries the length as f32; the PLAN line prints
                // the planner's exact f64 (the one `host-sim` prints and the
                // hash covers), after checking the frame's hash against it.
                let length = ctl
                    .planner()
                    .best_length()
                    .ok_or(FwError::PlanFailed(seed))?;
                if ctl.planner().hash() != Some(w.hash) {
                    return Err(FwError::HashMismatch(seed));
                }
                print_plan(&scene_name, seed, length, w.hash, preset, w.points.len());
                if seed == SEEDS[0] {
                    ground.first[pi] = Some((w.hash, length));
                }
                // The result has gone out: smooth it on the target (this
                // drops the plan; the planner is left loaded for the next
                // start).
                let (planner, scene) = ctl.planner_and_scene();
                let scene = scene.ok_or(FwError::SceneRejected)?;
                smooth_and_report(planner, Some(scene), &scene_name, seed, preset, length)?;
            }
        }
        let stats = *ctl.stats();
        if ground.bad_replies != 0 {
            return Err(FwError::BadReplies(ground.bad_replies));
        }

        measured_run(ctl.planner_mut(), ground.first)?;

        let (pin, _delay, _link) = ctl.release();
        hprintln!(
            "LOOP periods={} busy_pulses={} frames_ok={} frames_rejected={} commands_rejected={} link_errors={}",
            periods_total,
            pin.pulses,
            stats.frames_ok,
            stats.frames_rejected(),
            stats.commands_rejected,
            stats.link_errors
        );
        Ok(())
    }

    /// The f32 reference image: its colony state (~21 KB instead of ~12 KB)
    /// leaves no room in 64 KB for the control loop's buffers and link, so it
    /// plans the same seeds by calling the planner directly, then runs the
    /// same measured run. Its PLAN lines are `host-sim plan --kernel f32`'s.
    #[cfg(feature = "f32-reference")]
    fn plan_direct(planner: &mut Planner) -> Result<(), FwError> {
        let mut first = [None; 2];
        for (pi, preset) in PRESETS.into_iter().enumerate() {
            // Each preset on its own grid, as in the control-loop image.
            let heuristic = preset_heuristic(preset);
            load_paper_scene(planner, heuristic).map_err(FwError::Planner)?;
            check_grid(planner, heuristic)?;
            for seed in SEEDS {
                let req = PlanRequest {
                    seed,
                    algorithm: Algorithm::Improved,
                    preset,
                };
                planner.start(&req).map_err(FwError::Planner)?;
                let mut steps = 0u32;
                while !planner.step().map_err(FwError::Planner)? {
                    steps += 1;
                    if steps >= MAX_STEPS {
                        return Err(FwError::StepLimit);
                    }
                }
                let length = planner.best_length().ok_or(FwError::PlanFailed(seed))?;
                let hash = planner.hash().ok_or(FwError::PlanFailed(seed))?;
                let points = planner.waypoint_count().unwrap_or(0);
                print_plan("paper", seed, length, hash, preset, points);
                if seed == SEEDS[0] {
                    first[pi] = Some((hash, length));
                }
                stage_paper_smoothing(planner).map_err(FwError::Planner)?;
                smooth_and_report(planner, None, "paper", seed, preset, length)?;
            }
        }
        measured_run(planner, first)
    }

    /// Loads the paper scene with grid heuristic `heuristic` (what
    /// `load_scene` of its upload does) without keeping its message: the
    /// message is built on the stack for `CorePlanner::stage_scene` only and
    /// is gone before the grid build, the deepest call (the f32 image's RAM
    /// is full; the control-loop image's measured run uses it too, so both
    /// measure the same code).
    fn load_paper_scene(planner: &mut Planner, heuristic: GridHeuristic) -> Result<(), PlanError> {
        #[inline(never)]
        fn stage(planner: &mut Planner, heuristic: GridHeuristic) -> Result<(), PlanError> {
            let mut scene = paper_scene();
            scene.heuristic = heuristic;
            planner.stage_scene(&scene)
        }
        stage(planner, heuristic)?;
        planner.build_staged()
    }

    /// Stages the smoothing of the finished plan on the paper scene (the f32
    /// image has no controller holding the scene message): not inlined, so
    /// the message is on the stack only while the scene is rebuilt.
    #[cfg(feature = "f32-reference")]
    #[inline(never)]
    fn stage_paper_smoothing(planner: &mut Planner) -> Result<(), PlanError> {
        planner.stage_smoothing(&paper_scene())
    }

    /// Smooths the finished plan on `msg` (the scene it was planned on; with
    /// `None`, what `stage_smoothing` staged), prints the `SMOOTH` line and
    /// fails if the smoothed path is longer than `grid_length` (the smoother
    /// never returns a longer path). Leaves the planner loaded, without a
    /// plan. Not inlined: the smoothed path (about 0.8 KB) is on the stack
    /// only during this call, not in `main`'s frame.
    #[inline(never)]
    fn smooth_and_report(
        planner: &mut Planner,
        msg: Option<&SceneMsg>,
        scene: &str,
        seed: u64,
        preset: Preset,
        grid_length: f64,
    ) -> Result<(), FwError> {
        let s: SmoothedPath = match msg {
            Some(m) => planner.smooth_best(m),
            None => planner.smooth_staged(),
        }
        .map_err(FwError::Planner)?;
        hprintln!(
            "SMOOTH scene={} seed={} preset={} kernel={} length={} waypoints={} grid_length={}",
            scene,
            seed,
            preset_name(preset),
            KERNEL_NAME,
            Decimal9(s.length()),
            s.points().len(),
            Decimal9(grid_length)
        );
        if s.length() > grid_length || s.points().len() < 2 {
            return Err(FwError::SmoothLonger(seed));
        }
        Ok(())
    }

    /// Fails unless the planner's grid was built with `heuristic`.
    fn check_grid(planner: &Planner, heuristic: GridHeuristic) -> Result<(), FwError> {
        let want = firmware_example::core_planner::core_heuristic(heuristic);
        if planner.grid().heuristic() == want {
            Ok(())
        } else {
            Err(FwError::WrongGrid)
        }
    }

    fn heuristic_name(h: GridHeuristic) -> &'static str {
        match h {
            GridHeuristic::Ratio => "ratio",
            GridHeuristic::Product => "product",
            GridHeuristic::Detour => "detour",
        }
    }

    /// One `PLAN` line (SPEC section 7's fields first). The length is the
    /// planner's exact f64 (the one `host-sim` prints and the hash covers)
    /// to 9 decimals, exactly rounded with integer arithmetic (no
    /// `core::fmt` float code).
    fn print_plan(scene: &str, seed: u64, length: f64, hash: u64, preset: Preset, points: usize) {
        hprintln!(
            "PLAN scene={} seed={} length={} hash={:016x} preset={} algorithm=improved kernel={} waypoints={}",
            scene,
            seed,
            Decimal9(length),
            hash,
            preset_name(preset),
            KERNEL_NAME,
            points
        );
    }

    fn preset_name(p: Preset) -> &'static str {
        match p {
            Preset::Paper => "paper",
            Preset::Tuned => "tuned",
        }
    }

    /// The planner alone between the instruction-count markers, outside the
    /// control loop (no link, no delay), in four segments: 0 = `load_scene`
    /// of the paper preset's grid (scene validation + ratio grid build), 1 =
    /// one full improved run (start + all iterations) with the paper preset
    /// on it, 2 = the same with the tuned preset on its detour grid (loaded,
    /// unmeasured, between 1 and 2), 3 = `load_scene` of the detour grid
    /// again, measured (the plugin numbers segments in time order). Runs are
    /// seed 1, checked bit-for-bit against the control-loop runs.
    #[cfg(not(feature = "insn-calibrate"))]
    fn measured_run(
        planner: &mut Planner,
        reference: [Option<(u64, f64)>; 2],
    ) -> Result<(), FwError> {
        let ratio = preset_heuristic(Preset::Paper);
        spacearm_mark_begin();
        let loaded = load_paper_scene(planner, ratio);
        spacearm_mark_end();
        loaded.map_err(FwError::Planner)?;
        check_grid(planner, ratio)?;
        hprintln!(
            "MEASURED segment=0 what=load_scene heuristic={} (scene checks + grid build)",
            heuristic_name(ratio)
        );
        for (pi, preset) in PRESETS.into_iter().enumerate() {
            let heuristic = preset_heuristic(preset);
            if planner.grid().heuristic()
                != firmware_example::core_planner::core_heuristic(heuristic)
            {
                load_paper_scene(planner, heuristic).map_err(FwError::Planner)?;
                check_grid(planner, heuristic)?;
            }
            let req = PlanRequest {
                seed: SEEDS[0],
                algorithm: Algorithm::Improved,
                preset,
            };
            let mut steps = 0u32;
            spacearm_mark_begin();
            planner.start(&req).map_err(FwError::Planner)?;
            loop {
                steps += 1;
                if planner.step().map_err(FwError::Planner)? {
                    break;
                }
                if steps >= MAX_STEPS {
                    return Err(FwError::StepLimit);
                }
            }
            spacearm_mark_end();
            let hash = planner.hash();
            hprintln!(
                "MEASURED segment={} what=run preset={} heuristic={} seed={} slices={} hash={:016x}",
                pi + 1,
                preset_name(preset),
                heuristic_name(heuristic),
                req.seed,
                steps,
                hash.unwrap_or(0)
            );
            let length = planner.best_length();
            match reference[pi] {
                Some((h, l))
                    if Some(h) == hash && length.map(f64::to_bits) == Some(l.to_bits()) => {}
                _ => return Err(FwError::Nondeterministic),
            }
        }
        let detour = preset_heuristic(Preset::Tuned);
        spacearm_mark_begin();
        let loaded = load_paper_scene(planner, detour);
        spacearm_mark_end();
        loaded.map_err(FwError::Planner)?;
        check_grid(planner, detour)?;
        hprintln!(
            "MEASURED segment=3 what=load_scene heuristic={} (scene checks + grid build)",
            heuristic_name(detour)
        );
        Ok(())
    }

    /// Calibration workload for the instruction-count plugin: loops of N, 2N
    /// and 4N iterations, each between its own pair of markers, so the counts
    /// must scale linearly.
    #[cfg(feature = "insn-calibrate")]
    fn measured_run(
        _planner: &mut Planner,
        _reference: [Option<(u64, f64)>; 2],
    ) -> Result<(), FwError> {
        #[inline(never)]
        fn workload(n: u32) -> u32 {
            let mut acc = 0u32;
            for i in 0..core::hint::black_box(n) {
                acc = acc.wrapping_mul(31).wrapping_add(core::hint::black_box(i));
            }
            acc
        }
        for (segment, n) in [1000u32, 2000, 4000].into_iter().enumerate() {
            spacearm_mark_begin();
            let acc = workload(n);
            spacearm_mark_end();
            hprintln!("CALIBRATE segment={} iters={} acc={}", segment, n, acc);
        }
        Ok(())
    }

    fn memory_report() -> Result<(), FwError> {
        let l = linker::layout();
        let len = |r: (usize, usize)| r.1 - r.0;
        // Flash: vector table + .text + .rodata + the .data load image.
        let flash_used = l.data_load + len(l.data);
        let planner_ram = core::mem::size_of::<ConstStaticCell<Planner>>();
        let planner_over = planner_ram > PLANNER_RAM_BUDGET;
        let stack_hwm = linker::stack_high_water(l.stack.0, l.stack.1);
        hprintln!(
            "MEM text={} rodata={} data={} bss={} flash_used={} ram_static={} planner_state={}",
            len(l.text),
            len(l.rodata),
            len(l.data),
            len(l.bss),
            flash_used,
            l.uninit_end - l.data.0,
            planner_ram
        );
        hprintln!(
            "STACK high_water={} region={} budget={}",
            stack_hwm,
            len(l.stack),
            STACK_BUDGET
        );
        if planner_over && cfg!(feature = "f32-reference") {
            hprintln!(
                "NOTE planner_state {} exceeds budget {} by {} (f32 reference image, counts only)",
                planner_ram,
                PLANNER_RAM_BUDGET,
                planner_ram - PLANNER_RAM_BUDGET
            );
        } else if planner_over {
            return Err(FwError::Budget(
                "planner_state",
                planner_ram,
                PLANNER_RAM_BUDGET,
            ));
        }
        if stack_hwm > STACK_BUDGET {
            return Err(FwError::Budget("stack high water", stack_hwm, STACK_BUDGET));
        }
        if flash_used > FLASH_BUDGET {
            return Err(FwError::Budget("flash_used", flash_used, FLASH_BUDGET));
        }
        hprintln!("DONE ok");
        Ok(())
    }

    /// Deliberate failures, compiled in only with a `selftest-*` feature, to
    /// prove each failure path gives a non-zero QEMU exit status.
    fn selftests() {
        if cfg!(feature = "selftest-panic") {
            panic!("selftest-panic: deliberate panic");
        }
        if cfg!(feature = "selftest-hardfault") {
            hprintln!("SELFTEST hardfault: executing UDF");
            // UsageFault is disabled at reset, so UDF escalates to HardFault.
            cortex_m::asm::udf();
        }
        if cfg!(feature = "selftest-default-handler") {
            hprintln!("SELFTEST default-handler: pending PendSV without a handler");
            cortex_m::peripheral::SCB::set_pendsv();
            cortex_m::asm::isb();
        }
    }
}
