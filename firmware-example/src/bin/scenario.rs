//! The QEMU scenario: the paper scene through the flight control loop, fed by a loopback
//! ground station over an in-memory link.
//!
//! For each preset the ground uploads the paper scene (with the preset's grid heuristic) and
//! starts seeds 1, 2, 3; the image prints one `PLAN` line per plan (checked bit for bit
//! against `host-sim plan` by `tests/tests/firmware_qemu.rs`), smooths the plan on the
//! target and prints its `SMOOTH` line, then `LOOP`, `MEM`, `STACK` and `DONE ok`, and exits 0
//! (1 on any error, budget overrun, panic or fault). The lines both targets must print
//! identically are checked in as `firmware-example/expected/scenario.txt`
//! (`scripts/fw-run-all.sh` compares them). The features `selftest-panic`,
//! `selftest-hardfault` and `selftest-default-handler` make the image fail on purpose.
//!
//! On the host this is a stub so that `cargo build --workspace` works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    println!("the QEMU scenario runs on Cortex-M: `cargo fw-m4` or `cargo fw-m3`");
}

#[cfg(target_os = "none")]
mod target {
    use core::convert::Infallible;

    use cortex_m_semihosting::hprintln;
    use embedded_hal::digital::{ErrorType, OutputPin};
    use firmware_example::app::{AppBuffers, Controller};
    use firmware_example::core_planner::CorePlanner;
    use firmware_example::link::MemLink;
    use firmware_example::paper::paper_scene;
    use firmware_example::planner::StepPlanner;
    use firmware_example::protocol::{
        Algorithm, CommandRef, EncodeScratch, FrameReceiver, Heuristic, MAX_WIRE, PlanRequest,
        PlanState, Reply, RxEvent, WaypointsMsg, decode_reply, encode_command,
    };
    use firmware_example::qemu::plan::{PRESETS, Run, check_grid, print_plan, smooth_and_report};
    use firmware_example::qemu::{FwError, SEEDS, memory_report};

    type Planner = CorePlanner<spacearm_core::colony::Fixed>;
    /// Link queues. Ground->fw: the ground streams a frame as space frees (as a UART feeds
    /// a FIFO), so this need not hold a whole frame; fw->ground: one waypoints and one status
    /// reply of the largest size (the ground drains them every period).
    type Link = MemLink<128, 512>;

    /// Periods allowed for one plan or one upload before the image fails (bounded loops).
    const MAX_PERIODS: u32 = 100_000;

    /// Busy indicator: the QEMU boards' LEDs are not visible here, so this pin records what a
    /// scope would see: the number of high pulses.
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
                self.pulses = self.pulses.saturating_add(1);
            }
            self.high = true;
            Ok(())
        }
        fn set_low(&mut self) -> Result<(), Infallible> {
            self.high = false;
            Ok(())
        }
    }

    /// The loopback ground station: encodes commands into the link and decodes the replies,
    /// as a real ground segment would.
    struct Ground {
        rx: FrameReceiver,
        scratch: EncodeScratch,
        /// The frame being sent: `tx[sent..len]` is still to go.
        tx: [u8; MAX_WIRE + 1],
        len: usize,
        sent: usize,
        /// Decode slot for waypoint replies.
        slot: WaypointsMsg,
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

        /// Encodes the paper scene upload with grid heuristic `heuristic`. Not inlined: the
        /// scene message is on the stack only while it is encoded.
        #[inline(never)]
        fn send_paper_scene(&mut self, heuristic: Heuristic) -> Result<(), FwError> {
            self.send(&CommandRef::SceneUpload(&paper_scene(heuristic)))
        }

        /// Moves as many pending bytes into the link as fit; returns whether the whole frame
        /// has gone.
        fn pump(&mut self, link: &mut Link) -> bool {
            let rest = self.tx.get(self.sent..self.len).unwrap_or(&[]);
            self.sent += link.inject(rest);
            self.sent >= self.len
        }

        /// Decodes every reply waiting in the link; returns whether a waypoints reply
        /// arrived (it is in `self.slot`) and the last status state seen.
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

    type Ctl = Controller<'static, Planner, CountingPin, &'static mut Link>;

    // All zero bytes, in .bss.
    firmware_example::qemu_image!(
        "scenario",
        run,
        PLANNER: Planner = Planner::new(),
        APP_BUFS: AppBuffers = AppBuffers::new(),
        LINK: Link = Link::new(),
        GROUND: Ground = Ground::new(),
    );

    fn run(
        planner: &'static mut Planner,
        bufs: &'static mut AppBuffers,
        link: &'static mut Link,
        ground: &'static mut Ground,
    ) -> Result<(), FwError> {
        hprintln!(
            "NOTE planner=spacearm-core kernel=fixed grid_bytes={} planner_state={}",
            core::mem::size_of::<spacearm_core::reference::SmallGrid>(),
            Planner::memory_bytes()
        );
        let c = spacearm_core::reference::small_capacity_cost();
        hprintln!(
            "NOTE capacity obstacles={} vertices={} faces={} points={} live={} moves={} grid_bytes_per_32_points={} grid_bytes_per_live_point={} colony_bytes_per_32_points={} scene_bytes_per_obstacle={}",
            firmware_example::capacity::SCENE_OBSTACLES,
            firmware_example::capacity::OBSTACLE_VERTICES,
            firmware_example::capacity::OBSTACLE_FACES,
            spacearm_core::reference::SMALL_POINTS,
            spacearm_core::reference::SMALL_LIVE,
            spacearm_core::reference::SMALL_MOVES,
            c.grid_per_32_points,
            c.grid_per_live_point,
            c.colony_per_32_points,
            c.scene_per_obstacle
        );
        selftests();
        let mut ctl: Ctl = Controller::new(planner, bufs, CountingPin::default(), link);
        let mut periods = 0u32;
        for preset in PRESETS {
            // Each preset on its own grid, as `host-sim plan --preset` builds it.
            let heuristic = preset.heuristic();
            upload(&mut ctl, ground, heuristic, &mut periods)?;
            check_grid(ctl.planner(), heuristic)?;
            for seed in SEEDS {
                let req = PlanRequest {
                    seed,
                    algorithm: Algorithm::Improved,
                    preset,
                };
                plan(&mut ctl, ground, &req, &mut periods)?;
            }
        }
        if ground.bad_replies != 0 {
            return Err(FwError::BadReplies(ground.bad_replies));
        }
        let stats = *ctl.stats();
        let (pin, _link) = ctl.release();
        hprintln!(
            "LOOP periods={} busy_pulses={} frames_ok={} frames_rejected={} commands_rejected={} link_errors={}",
            periods,
            pin.pulses,
            stats.frames_ok,
            stats.frames_rejected(),
            stats.commands_rejected,
            stats.link_errors
        );
        memory_report(Planner::memory_bytes(), false)
    }

    /// Streams the paper scene upload through the link until the loop has taken it in.
    fn upload(
        ctl: &mut Ctl,
        ground: &mut Ground,
        heuristic: Heuristic,
        periods: &mut u32,
    ) -> Result<(), FwError> {
        ground.send_paper_scene(heuristic)?;
        for _ in 0..MAX_PERIODS {
            let all_sent = ground.pump(ctl.link_mut());
            ctl.run_period().map_err(FwError::App)?;
            *periods += 1;
            if all_sent && ctl.link_mut().rx_pending() == 0 {
                let _ = ground.drain(ctl.link_mut());
                return match ctl.state() {
                    PlanState::SceneLoaded => Ok(()),
                    _ => Err(FwError::SceneRejected),
                };
            }
        }
        Err(FwError::SceneRejected)
    }

    /// Starts `req` through the link, runs periods until the waypoints and the final status
    /// come back, prints the `PLAN` line (after checking the frame's hash against the
    /// planner), then smooths the plan and prints the `SMOOTH` line.
    fn plan(
        ctl: &mut Ctl,
        ground: &mut Ground,
        req: &PlanRequest,
        periods: &mut u32,
    ) -> Result<(), FwError> {
        let seed = req.seed;
        ground.send(&CommandRef::StartPlan(*req))?;
        let mut got = false;
        let mut done = false;
        for _ in 0..MAX_PERIODS {
            ground.pump(ctl.link_mut());
            ctl.run_period().map_err(FwError::App)?;
            *periods += 1;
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
        // The frame carries the length as f32; the PLAN line prints the planner's exact f64
        // (the one `host-sim` prints and the hash covers), after checking the frame's hash
        // against it.
        let length = ctl
            .planner()
            .best_length_f64()
            .ok_or(FwError::PlanFailed(seed))?;
        if ctl.planner().hash() != Some(w.hash) {
            return Err(FwError::HashMismatch(seed));
        }
        let (planner, scene) = ctl.planner_and_scene();
        let scene = scene.ok_or(FwError::SceneRejected)?;
        let run = Run {
            scene: scene.name.as_str(),
            seed,
            preset: req.preset,
            kernel: "fixed",
        };
        print_plan(&run, length, w.hash, w.points.len());
        // The result has gone out: smooth it on the target (this drops the plan; the planner
        // is left loaded for the next start).
        smooth_and_report(planner, Some(scene), &run, length)
    }

    /// Deliberate failures, compiled in only with a `selftest-*` feature, to prove each
    /// failure path gives a non-zero QEMU exit status.
    fn selftests() {
        #[cfg(feature = "selftest-panic")]
        panic!("selftest-panic: deliberate panic");
        #[cfg(feature = "selftest-hardfault")]
        {
            hprintln!("SELFTEST hardfault: executing UDF");
            // UsageFault is disabled at reset, so UDF escalates to HardFault.
            cortex_m::asm::udf();
        }
        #[cfg(feature = "selftest-default-handler")]
        {
            hprintln!("SELFTEST default-handler: pending PendSV without a handler");
            cortex_m::peripheral::SCB::set_pendsv();
            cortex_m::asm::isb();
        }
    }
}
