//! The hardware-independent control loop.
//!
//! One call of [`Controller::run_period`] is one control period's work: drain a bounded
//! number of link bytes, run at most one planning slice with the busy pin high, emit replies.
//! [`Controller::run_scheduled`] adds the fixed-rate wait ([`schedule`]). The controller keeps
//! no state machine of its own: what it reports and what it does next are read from the
//! planner ([`StepPlanner::state`], [`StepPlanner::request`]). It is generic over the
//! embedded-hal 1.0 / embedded-io traits, so the same code runs on any board, under QEMU, and
//! in host tests with mocks.

mod commands;
pub mod schedule;
mod stats;

use embedded_hal::digital::{self, OutputPin};
use embedded_io::{Read, ReadReady, Write};

use crate::planner::StepPlanner;
use crate::protocol::{
    EncodeScratch, FrameReceiver, MAX_REPLY_BODY, MAX_REPLY_WIRE, PlanState, ReplyRef, RxEvent,
    SceneMsg, StatusMsg, WaypointsMsg, decode_command, encode_reply,
};
pub use schedule::{Monotonic, Schedule};
pub use stats::{AppError, CommandError, LinkStats, PLANNER_STEP_FAILED, PeriodReport};

/// Most link bytes consumed per control period. Bounds the time spent on input so a flood of
/// bytes cannot stretch the period; at 115200 baud a 10 ms period brings ~115 bytes, so this
/// keeps up with a real UART.
pub const RX_BUDGET: usize = 256;

/// A busy indicator that drives nothing: for a board without one, and for tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoBusyPin;

impl digital::ErrorType for NoBusyPin {
    type Error = core::convert::Infallible;
}

impl OutputPin for NoBusyPin {
    fn set_low(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// The controller's large buffers, kept apart so they can live in a static (`const fn new`,
/// all zero bytes, so in .bss) instead of on the stack (about 2.9 KB).
pub struct AppBuffers {
    rx: FrameReceiver,
    out: Outbox,
    reply: WaypointsMsg,
    /// The scene the planner holds (when it holds one); kept so an obstacle update can be
    /// applied and the scene loaded again.
    scene: SceneMsg,
    /// Where an incoming scene is decoded; swapped with `scene` only once the frame was valid
    /// and the planner accepted it.
    staging: SceneMsg,
}

impl AppBuffers {
    /// Empty buffers.
    pub const fn new() -> Self {
        Self {
            rx: FrameReceiver::new(),
            out: Outbox::new(),
            reply: WaypointsMsg::new(),
            scene: SceneMsg::empty(),
            staging: SceneMsg::empty(),
        }
    }
}

impl Default for AppBuffers {
    fn default() -> Self {
        Self::new()
    }
}

/// The control loop: owns the HAL parts, borrows the planner and buffers (both normally
/// `'static`).
pub struct Controller<'a, P, B, L> {
    planner: &'a mut P,
    bufs: &'a mut AppBuffers,
    busy: B,
    link: L,
    /// Slices run since the last start.
    steps: u32,
    /// The fixed-rate schedule's overrun count, as last seen (0 when not scheduled).
    overruns: u32,
    stats: LinkStats,
}

impl<'a, P, B, L> Controller<'a, P, B, L>
where
    P: StepPlanner,
    B: OutputPin,
    L: Read + ReadReady + Write,
{
    /// A controller over `planner` (whatever it holds) and `link`.
    pub fn new(planner: &'a mut P, bufs: &'a mut AppBuffers, busy: B, link: L) -> Self {
        Self {
            planner,
            bufs,
            busy,
            link,
            steps: 0,
            overruns: 0,
            stats: LinkStats::default(),
        }
    }

    /// One control period's work (no waiting).
    pub fn run_period(&mut self) -> Result<PeriodReport, AppError> {
        let mut report = PeriodReport {
            bytes_in: self.poll_link(),
            ..PeriodReport::default()
        };
        if self.planner.state() == PlanState::Planning {
            self.busy
                .set_high()
                .map_err(|e| AppError::BusyPin(digital::Error::kind(&e)))?;
            let r = self.planner.step();
            self.busy
                .set_low()
                .map_err(|e| AppError::BusyPin(digital::Error::kind(&e)))?;
            self.steps = self.steps.saturating_add(1);
            report.stepped = true;
            match r {
                Ok(true) => {
                    self.send_result();
                    self.send_status();
                    report.finished = true;
                }
                Ok(false) => {}
                Err(_) => {
                    self.stats.last_error = PLANNER_STEP_FAILED;
                    self.send_status();
                }
            }
        }
        Ok(report)
    }

    /// One period on a fixed-rate schedule: the work, then [`Schedule::wait`] for its
    /// deadline. Overruns are reported in every later status reply.
    pub fn run_scheduled<M: Monotonic>(
        &mut self,
        schedule: &mut Schedule,
        clock: &mut M,
    ) -> Result<PeriodReport, AppError> {
        let report = self.run_period()?;
        schedule.wait(clock);
        self.overruns = schedule.overruns();
        Ok(report)
    }

    /// The planner's state, as reported to the ground.
    pub fn state(&self) -> PlanState {
        self.planner.state()
    }

    /// Link and command counters.
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The planner (read-only), e.g. to check it was not disturbed.
    pub fn planner(&self) -> &P {
        self.planner
    }

    /// The planner, for work outside the control loop (e.g. smoothing a finished plan).
    pub fn planner_mut(&mut self) -> &mut P {
        self.planner
    }

    /// The scene the planner holds (the last accepted upload, with its updates), if any.
    pub fn scene(&self) -> Option<&SceneMsg> {
        self.planner.has_scene().then_some(&self.bufs.scene)
    }

    /// The planner and the scene it holds, together (e.g. to smooth the finished plan on it).
    pub fn planner_and_scene(&mut self) -> (&mut P, Option<&SceneMsg>) {
        let scene = self.planner.has_scene().then_some(&self.bufs.scene);
        (self.planner, scene)
    }

    /// The link, so a loopback ground side can inject and collect bytes.
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }

    /// Gives the HAL parts back (tests call `done()` on their mocks).
    pub fn release(self) -> (B, L) {
        (self.busy, self.link)
    }

    /// Reads at most [`RX_BUDGET`] bytes; returns how many.
    fn poll_link(&mut self) -> usize {
        let mut consumed = 0;
        // Bounded: every pass consumes at least one byte or breaks.
        while consumed < RX_BUDGET {
            match self.link.read_ready() {
                Ok(true) => {}
                Ok(false) => break,
                Err(_) => {
                    self.stats.link_error();
                    break;
                }
            }
            let mut chunk = [0u8; 32];
            let want = chunk.len().min(RX_BUDGET - consumed);
            let Some(window) = chunk.get_mut(..want) else {
                break;
            };
            match self.link.read(window) {
                Ok(0) => break,
                Ok(n) => {
                    let got = window.get(..n).unwrap_or(window);
                    for &b in got.iter() {
                        self.on_byte(b);
                    }
                    consumed += got.len();
                }
                Err(_) => {
                    self.stats.link_error();
                    break;
                }
            }
        }
        consumed
    }

    // Not inlined: the decoded command lives in this frame, not in `run_period`'s.
    #[inline(never)]
    fn on_byte(&mut self, b: u8) {
        match self.bufs.rx.push(b) {
            RxEvent::Pending => {}
            RxEvent::Error(e) => self.stats.reject(e),
            RxEvent::Frame(n) => {
                match decode_command(self.bufs.rx.body(n), &mut self.bufs.staging) {
                    Ok(cmd) => {
                        self.stats.frames_ok = self.stats.frames_ok.saturating_add(1);
                        if let Err(e) = self.handle(cmd) {
                            self.stats.refuse(e);
                        }
                        self.send_status();
                    }
                    Err(e) => self.stats.reject(e),
                }
            }
        }
    }

    fn status(&self) -> StatusMsg {
        StatusMsg {
            state: self.planner.state(),
            last_error: self.stats.last_error,
            frames_ok: self.stats.frames_ok,
            frames_rejected: self.stats.frames_rejected(),
            commands_rejected: self.stats.commands_rejected,
            steps: self.steps,
            overruns: self.overruns,
            best_length: self.planner.best_length(),
        }
    }

    #[inline(never)]
    fn send_status(&mut self) {
        let reply = ReplyRef::Status(self.status());
        self.bufs.out.send(&mut self.link, &mut self.stats, &reply);
    }

    #[inline(never)]
    fn send_result(&mut self) {
        let b = &mut *self.bufs;
        let Some(length) = self.planner.best(&mut b.reply.points) else {
            return;
        };
        b.reply.length = length;
        b.reply.seed = self.planner.request().map_or(0, |r| r.seed);
        b.reply.hash = self.planner.hash().unwrap_or(0);
        b.out.send(
            &mut self.link,
            &mut self.stats,
            &ReplyRef::Waypoints(&b.reply),
        );
    }
}

/// The transmit side: a frame body being built and its encoded bytes, sized for the largest
/// reply (the flight side sends nothing larger).
struct Outbox {
    scratch: EncodeScratch<MAX_REPLY_BODY>,
    tx: [u8; MAX_REPLY_WIRE + 1],
}

impl Outbox {
    const fn new() -> Self {
        Self {
            scratch: EncodeScratch::new(),
            tx: [0; MAX_REPLY_WIRE + 1],
        }
    }

    /// Encodes and writes one reply; failures are counted, never fatal.
    fn send<L: Write>(&mut self, link: &mut L, stats: &mut LinkStats, reply: &ReplyRef<'_>) {
        let frame = encode_reply(reply, &mut self.scratch, &mut self.tx)
            .ok()
            .and_then(|n| self.tx.get(..n));
        let Some(mut rest) = frame else {
            stats.link_error();
            return;
        };
        // Bounded: each pass writes at least one byte or stops.
        while !rest.is_empty() {
            match link.write(rest) {
                Ok(k) if k > 0 && k <= rest.len() => rest = rest.get(k..).unwrap_or(&[]),
                _ => {
                    stats.link_error();
                    return;
                }
            }
        }
    }
}
