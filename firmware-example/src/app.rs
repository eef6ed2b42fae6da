//! The hardware-independent control loop.
//!
//! One call of [`Controller::run_period`] is one control period: drain a
//! bounded number of link bytes, run at most one planning slice with the busy
//! pin high, emit replies, then wait the fixed period. It is generic over the
//! embedded-hal 1.0 / embedded-io traits so the same code runs on any board,
//! under QEMU, and in host tests with mocks.

use core::fmt;

use embedded_hal::delay::DelayNs;
use embedded_hal::digital::{self, OutputPin};
use embedded_io::{Read, ReadReady, Write};
use heapless::Vec;

use crate::planner::StepPlanner;
use crate::wire::{
    Command, EncodeScratch, FrameError, FrameReceiver, MAX_WAYPOINTS, MAX_WIRE, PlanRequest,
    PlanState, ReplyRef, RxEvent, SceneMsg, StatusMsg, decode_command, encode_reply,
};

/// Most link bytes consumed per control period. Bounds the time spent on
/// input so a flood of bytes cannot stretch the period; at 115200 baud a
/// 10 ms period brings ~115 bytes, so this keeps up with a real UART.
pub const RX_BUDGET: usize = 256;

/// Why a well-formed command was refused. Counted, and reported in status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandError {
    /// Obstacle update or start before any scene was uploaded.
    NoScene,
    /// Obstacle index beyond the scene's obstacles (or capacity).
    BadObstacleIndex,
    /// The planner refused the scene or the start.
    PlannerRefused,
}

impl CommandError {
    /// Code sent in [`StatusMsg::last_error`] (0x10.., apart from frame errors).
    pub const fn code(self) -> u8 {
        match self {
            CommandError::NoScene => 0x10,
            CommandError::BadObstacleIndex => 0x11,
            CommandError::PlannerRefused => 0x12,
        }
    }
}

impl fmt::Display for CommandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CommandError::NoScene => "no scene loaded",
            CommandError::BadObstacleIndex => "obstacle index out of range",
            CommandError::PlannerRefused => "planner refused the command",
        })
    }
}

/// Status code for "the planner's step failed".
pub const PLANNER_STEP_FAILED: u8 = 0x20;

/// A failure that stops the control loop (everything else is counted).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AppError {
    /// The busy indicator pin could not be driven.
    BusyPin(digital::ErrorKind),
}

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AppError::BusyPin(k) => write!(f, "busy pin: {k:?}"),
        }
    }
}

/// Counters kept by the controller; reported in every status reply.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Frames that decoded into a command.
    pub frames_ok: u32,
    /// Rejected frames, per [`FrameError::index`].
    pub rejected: [u32; FrameError::COUNT],
    /// Well-formed commands refused.
    pub commands_rejected: u32,
    /// Link read errors (e.g. UART overrun) and write errors (full queue).
    pub link_errors: u32,
    /// Code of the most recent rejection, 0 if none.
    pub last_error: u8,
}

impl LinkStats {
    /// All rejected frames.
    pub fn frames_rejected(&self) -> u32 {
        self.rejected.iter().fold(0u32, |a, b| a.saturating_add(*b))
    }
    /// Rejected frames of one kind.
    pub fn rejected_of(&self, kind: FrameError) -> u32 {
        self.rejected[kind.index()]
    }
}

/// What happened in one period (for the caller's bookkeeping and tests).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PeriodReport {
    /// Link bytes consumed.
    pub bytes_in: usize,
    /// A planning slice ran.
    pub stepped: bool,
    /// The plan finished in this period (waypoints were sent).
    pub finished: bool,
}

/// The controller's large buffers, kept apart so they can live in a static
/// (`const fn new`, all zero bytes, so in .bss) instead of on the stack (~4 KB).
pub struct AppBuffers {
    rx: FrameReceiver,
    scratch: EncodeScratch,
    tx: [u8; MAX_WIRE + 1],
    waypoints: Vec<[f32; 3], MAX_WAYPOINTS>,
    /// The scene the planner holds (valid when `has_scene`); kept so an
    /// obstacle update can be applied and re-loaded.
    scene: SceneMsg,
    /// Where an incoming scene is decoded; swapped with `scene` only once
    /// the frame was valid and the planner accepted it.
    staging: SceneMsg,
    has_scene: bool,
}

impl AppBuffers {
    /// Empty buffers, no scene.
    pub const fn new() -> Self {
        Self {
            rx: FrameReceiver::new(),
            scratch: EncodeScratch::new(),
            tx: [0; MAX_WIRE + 1],
            waypoints: Vec::new(),
            scene: SceneMsg::empty(),
            staging: SceneMsg::empty(),
            has_scene: false,
        }
    }

    /// The scene the planner holds, if any.
    pub fn scene(&self) -> Option<&SceneMsg> {
        self.has_scene.then_some(&self.scene)
    }
}

impl Default for AppBuffers {
    fn default() -> Self {
        Self::new()
    }
}

/// The control loop: owns the HAL parts, borrows the planner and buffers
/// (both normally `'static`).
pub struct Controller<'a, P, B, D, L> {
    planner: &'a mut P,
    bufs: &'a mut AppBuffers,
    busy: B,
    delay: D,
    link: L,
    period_ns: u32,
    state: PlanState,
    request: Option<PlanRequest>,
    steps: u32,
    last_length: Option<f32>,
    stats: LinkStats,
}

impl<'a, P, B, D, L> Controller<'a, P, B, D, L>
where
    P: StepPlanner,
    B: OutputPin,
    D: DelayNs,
    L: Read + ReadReady + Write,
{
    /// A controller in state [`PlanState::Idle`]. `period_ns` is the fixed
    /// control period waited at the end of every [`run_period`](Self::run_period).
    pub fn new(
        planner: &'a mut P,
        bufs: &'a mut AppBuffers,
        busy: B,
        delay: D,
        link: L,
        period_ns: u32,
    ) -> Self {
        Self {
            planner,
            bufs,
            busy,
            delay,
            link,
            period_ns,
            state: PlanState::Idle,
            request: None,
            steps: 0,
            last_length: None,
            stats: LinkStats::default(),
        }
    }

    /// One control period.
    pub fn run_period(&mut self) -> Result<PeriodReport, AppError> {
        let mut report = PeriodReport {
            bytes_in: self.poll_link(),
            ..PeriodReport::default()
        };
        if self.state == PlanState::Planning {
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
                    self.state = PlanState::Done;
                    self.send_result();
                    self.send_status();
                    report.finished = true;
                }
                Ok(false) => {}
                Err(_) => {
                    self.state = PlanState::Failed;
                    self.stats.last_error = PLANNER_STEP_FAILED;
                    self.send_status();
                }
            }
        }
        self.delay.delay_ns(self.period_ns);
        Ok(report)
    }

    /// Current planning state.
    pub fn state(&self) -> PlanState {
        self.state
    }

    /// Link and command counters.
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The planner (read-only), e.g. to check it was not disturbed.
    pub fn planner(&self) -> &P {
        self.planner
    }

    /// The planner, for work outside the control loop (e.g. a measured run).
    pub fn planner_mut(&mut self) -> &mut P {
        self.planner
    }

    /// The scene the planner holds (the last accepted upload), if any.
    pub fn scene(&self) -> Option<&SceneMsg> {
        self.bufs.scene()
    }

    /// The planner and the scene it holds, together (e.g. to reload the
    /// scene in a measured run outside the control loop).
    pub fn planner_and_scene(&mut self) -> (&mut P, Option<&SceneMsg>) {
        (self.planner, self.bufs.scene())
    }

    /// The link, so a loopback ground side can inject and collect bytes.
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }

    /// Gives the HAL parts back (tests call `done()` on their mocks).
    pub fn release(self) -> (B, D, L) {
        (self.busy, self.delay, self.link)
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
                    self.stats.link_errors = self.stats.link_errors.saturating_add(1);
                    break;
                }
            }
            let mut chunk = [0u8; 32];
            let want = chunk.len().min(RX_BUDGET - consumed);
            match self.link.read(&mut chunk[..want]) {
                Ok(0) => break,
                Ok(n) => {
                    for b in &chunk[..n.min(want)] {
                        self.on_byte(*b);
                    }
                    consumed += n.min(want);
                }
                Err(_) => {
                    self.stats.link_errors = self.stats.link_errors.saturating_add(1);
                    break;
                }
            }
        }
        consumed
    }

    // Not inlined: the decoded command lives in this frame, not in
    // `run_period`'s (see `handle`).
    #[inline(never)]
    fn on_byte(&mut self, b: u8) {
        match self.bufs.rx.push(b) {
            RxEvent::Pending => {}
            RxEvent::Error(e) => self.reject_frame(e),
            RxEvent::Frame(n) => match decode_command(self.bufs.rx.body(n), &mut self.bufs.staging)
            {
                Ok(cmd) => {
                    self.stats.frames_ok = self.stats.frames_ok.saturating_add(1);
                    if let Err(e) = self.handle(cmd) {
                        self.stats.commands_rejected =
                            self.stats.commands_rejected.saturating_add(1);
                        self.stats.last_error = e.code();
                    }
                    self.send_status();
                }
                Err(e) => self.reject_frame(e),
            },
        }
    }

    fn reject_frame(&mut self, e: FrameError) {
        let c = &mut self.stats.rejected[e.index()];
        *c = c.saturating_add(1);
        self.stats.last_error = e.code();
    }

    // Not inlined (nor are the senders below): the planner's `load_scene` is
    // the deepest call of the image, made from here, so the locals of the
    // reply encoders must not sit in the frames above it.
    #[inline(never)]
    fn handle(&mut self, cmd: Command) -> Result<(), CommandError> {
        match cmd {
            Command::SceneUpload => {
                if self.planner.load_scene(&self.bufs.staging).is_err() {
                    self.recover_scene();
                    return Err(CommandError::PlannerRefused);
                }
                core::mem::swap(&mut self.bufs.scene, &mut self.bufs.staging);
                self.bufs.has_scene = true;
                self.state = PlanState::SceneLoaded;
                self.request = None;
                self.last_length = None;
                Ok(())
            }
            Command::ObstacleUpdate { index, obstacle } => {
                if !self.bufs.has_scene {
                    return Err(CommandError::NoScene);
                }
                let scene = &mut self.bufs.scene;
                let i = usize::from(index);
                let old = if i < scene.obstacles.len() {
                    Some(core::mem::replace(&mut scene.obstacles[i], obstacle))
                } else if i == scene.obstacles.len() {
                    scene
                        .obstacles
                        .push(obstacle)
                        .map_err(|_| CommandError::BadObstacleIndex)?;
                    None
                } else {
                    return Err(CommandError::BadObstacleIndex);
                };
                if self.planner.load_scene(scene).is_err() {
                    // Put the stored scene back as it was: it must keep
                    // describing what the planner holds.
                    match old {
                        Some(o) => scene.obstacles[i] = o,
                        None => {
                            scene.obstacles.pop();
                        }
                    }
                    self.recover_scene();
                    return Err(CommandError::PlannerRefused);
                }
                self.last_length = None;
                // The world changed under a running plan: replan with the same request.
                match (self.state, self.request) {
                    (PlanState::Planning, Some(req)) => {
                        if self.planner.start(&req).is_err() {
                            self.state = PlanState::Failed;
                            return Err(CommandError::PlannerRefused);
                        }
                        self.steps = 0;
                    }
                    _ => self.state = PlanState::SceneLoaded,
                }
                Ok(())
            }
            Command::StartPlan(req) => {
                if !self.bufs.has_scene {
                    return Err(CommandError::NoScene);
                }
                self.planner
                    .start(&req)
                    .map_err(|_| CommandError::PlannerRefused)?;
                self.request = Some(req);
                self.state = PlanState::Planning;
                self.steps = 0;
                self.last_length = None;
                Ok(())
            }
            Command::StatusRequest => Ok(()),
        }
    }

    /// After the planner refused a scene: if the refusal cost it the scene it
    /// held (the one exception of [`StepPlanner`]'s contract: a scene that only
    /// its grid build can refuse), loads the stored scene again and restarts a
    /// running plan with the same request, so that the refused command changes
    /// nothing but time (the planner is deterministic: the restarted plan ends
    /// with the same result). A finished plan's result is gone with the grid:
    /// the state falls back to `SceneLoaded`.
    #[inline(never)]
    fn recover_scene(&mut self) {
        if self.planner.has_scene() || !self.bufs.has_scene {
            return;
        }
        if self.planner.load_scene(&self.bufs.scene).is_err() {
            // It loaded before; if it no longer does, say so rather than pretend.
            self.bufs.has_scene = false;
            self.state = PlanState::Idle;
            self.request = None;
            return;
        }
        match (self.state, self.request) {
            (PlanState::Planning, Some(req)) => {
                if self.planner.start(&req).is_err() {
                    self.state = PlanState::Failed;
                } else {
                    self.steps = 0;
                }
            }
            (PlanState::Done | PlanState::Failed, _) => self.state = PlanState::SceneLoaded,
            _ => {}
        }
    }

    fn status(&self) -> StatusMsg {
        StatusMsg {
            state: self.state,
            last_error: self.stats.last_error,
            frames_ok: self.stats.frames_ok,
            frames_rejected: self.stats.frames_rejected(),
            commands_rejected: self.stats.commands_rejected,
            steps: self.steps,
            best_length: self.last_length,
        }
    }

    #[inline(never)]
    fn send_status(&mut self) {
        let reply = ReplyRef::Status(self.status());
        let b = &mut *self.bufs;
        send(
            &mut self.link,
            &mut b.scratch,
            &mut b.tx,
            &mut self.stats,
            &reply,
        );
    }

    #[inline(never)]
    fn send_result(&mut self) {
        let b = &mut *self.bufs;
        let Some(length) = self.planner.best(&mut b.waypoints) else {
            return;
        };
        self.last_length = Some(length);
        let reply = ReplyRef::Waypoints {
            seed: self.request.map_or(0, |r| r.seed),
            length,
            hash: self.planner.hash().unwrap_or(0),
            points: &b.waypoints,
        };
        send(
            &mut self.link,
            &mut b.scratch,
            &mut b.tx,
            &mut self.stats,
            &reply,
        );
    }
}

/// Encodes and writes one reply; failures are counted, never fatal.
fn send<L: Write>(
    link: &mut L,
    scratch: &mut EncodeScratch,
    tx: &mut [u8],
    stats: &mut LinkStats,
    reply: &ReplyRef<'_>,
) {
    let Ok(n) = encode_reply(reply, scratch, tx) else {
        stats.link_errors = stats.link_errors.saturating_add(1);
        return;
    };
    let mut rest = &tx[..n];
    // Bounded: each pass writes at least one byte or stops.
    while !rest.is_empty() {
        match link.write(rest) {
            Ok(k) if k > 0 && k <= rest.len() => rest = &rest[k..],
            _ => {
                stats.link_errors = stats.link_errors.saturating_add(1);
                return;
            }
        }
    }
}
