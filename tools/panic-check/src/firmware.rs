//! The firmware's part of the workload: every link decoder first (the code that takes
//! untrusted bytes), then the encoders, then the control loop with the real planner and the
//! smoother, as the flight and scenario images run them.

use core::hint::black_box;

use firmware_example::app::{AppBuffers, Controller, Monotonic, NoBusyPin, Schedule};
use firmware_example::core_planner::CorePlanner;
use firmware_example::link::MemLink;
use firmware_example::protocol::scene::SceneUpload;
use firmware_example::protocol::{
    CommandRef, EncodeScratch, Frame, FrameReceiver, MAX_WIRE, MoverUpdate, ObstacleUpdate,
    PlanRequest, ReplyRef, RxEvent, SceneMsg, StatusMsg, WaypointsMsg, decode_command,
    decode_reply, encode_command, encode_reply, status,
};

/// Link bytes the workload feeds (opaque to the optimiser).
pub const STREAM: usize = 1024;

/// The firmware state the workload runs on (about 52 KB).
pub struct FirmwareState {
    planner: CorePlanner,
    bufs: AppBuffers,
    link: MemLink<256, 1024>,
    rx: FrameReceiver,
    scene: SceneMsg,
    waypoints: WaypointsMsg,
    scratch: EncodeScratch,
    out: [u8; MAX_WIRE + 1],
}

impl FirmwareState {
    /// Empty state.
    pub const fn new() -> Self {
        Self {
            planner: CorePlanner::new(),
            bufs: AppBuffers::new(),
            link: MemLink::new(),
            rx: FrameReceiver::new(),
            scene: SceneMsg::empty(),
            waypoints: WaypointsMsg::new(),
            scratch: EncodeScratch::new(),
            out: [0; MAX_WIRE + 1],
        }
    }
}

impl Default for FirmwareState {
    fn default() -> Self {
        Self::new()
    }
}

/// Every decoder on the frames of `stream`: the receiver, the command and reply decoders and
/// each message's own parser on each payload. Returns an opaque digest.
// Not inlined, so scripts/panic-check.sh finds its symbol in the image.
#[inline(never)]
pub fn decoders(stream: &[u8; STREAM], state: &mut FirmwareState) -> u64 {
    let mut digest = 0u64;
    for &b in stream.iter() {
        let RxEvent::Frame(n) = state.rx.push(b) else {
            continue;
        };
        let body = state.rx.body(n);
        digest = digest.rotate_left(3) ^ decode_command(body, &mut state.scene).is_ok() as u64;
        digest ^= decode_reply(body, &mut state.waypoints).is_ok() as u64;
        if let Ok(frame) = Frame::new_checked(body) {
            let p = frame.payload();
            if let Ok(view) = SceneUpload::new_checked(p) {
                digest ^= SceneMsg::parse_into(&view, &mut state.scene).is_ok() as u64;
            }
            digest ^= ObstacleUpdate::parse(p).map_or(0, |u| u64::from(u.index));
            digest ^= PlanRequest::parse(p).map_or(0, |r| r.seed);
            digest ^= MoverUpdate::parse(p).map_or(0, |u| u.time().to_bits());
            digest ^= status::parse_request(p).is_ok() as u64;
            digest ^= StatusMsg::parse(p).map_or(0, |s| u64::from(s.steps));
            digest ^= WaypointsMsg::parse_into(p, &mut state.waypoints).is_ok() as u64;
        }
    }
    digest
}

/// Every encoder, on the values the decoders left (whatever they are).
// Not inlined, so scripts/panic-check.sh finds its symbol in the image.
#[inline(never)]
pub fn encoders(status: &StatusMsg, request: &PlanRequest, state: &mut FirmwareState) -> u64 {
    let mut n = 0;
    let update = ObstacleUpdate {
        index: request.seed as u8,
        obstacle: state.scene.obstacles.first().cloned().unwrap_or_default(),
    };
    for cmd in [
        CommandRef::SceneUpload(&state.scene),
        CommandRef::ObstacleUpdate(&update),
        CommandRef::StartPlan(*request),
        CommandRef::StatusRequest,
    ] {
        n += encode_command(&cmd, &mut state.scratch, &mut state.out).unwrap_or(0);
    }
    for reply in [
        ReplyRef::Status(*status),
        ReplyRef::Waypoints(&state.waypoints),
    ] {
        n += encode_reply(&reply, &mut state.scratch, &mut state.out).unwrap_or(0);
    }
    n as u64
}

/// A clock whose time the optimiser cannot see.
struct OpaqueClock(u32);

impl Monotonic for OpaqueClock {
    fn now(&mut self) -> u32 {
        self.0 = black_box(self.0.wrapping_add(1));
        self.0
    }
    fn wait_until(&mut self, deadline: u32) {
        self.0 = black_box(deadline);
    }
}

/// What the control loop did, folded so that nothing can be optimised away.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoopOutput {
    /// Digest of the replies and reports.
    pub digest: u64,
    /// Frames the controller accepted.
    pub frames_ok: u32,
    /// Periods in which a plan finished.
    pub finished: u32,
}

/// The control loop with the real planner on `stream` fed through the link, `periods`
/// scheduled periods, then the smoother on whatever the planner finished.
// Not inlined, so scripts/panic-check.sh finds its symbol in the image.
#[inline(never)]
pub fn control_loop(stream: &[u8; STREAM], periods: u32, state: &mut FirmwareState) -> LoopOutput {
    let link = &mut state.link;
    let mut ctl = Controller::new(&mut state.planner, &mut state.bufs, NoBusyPin, link);
    let mut clock = OpaqueClock(black_box(0));
    let mut schedule = Schedule::new(clock.now(), black_box(10));
    let mut rest: &[u8] = stream;
    let mut digest = 0u64;
    let mut finished = 0;
    for _ in 0..periods {
        let n = ctl.link_mut().inject(rest);
        rest = rest.get(n..).unwrap_or(&[]);
        if let Ok(r) = ctl.run_scheduled(&mut schedule, &mut clock) {
            digest = digest.rotate_left(5) ^ r.bytes_in as u64;
            finished += u32::from(r.finished);
        }
        while let Some(b) = ctl.link_mut().take() {
            digest ^= u64::from(b);
        }
    }
    let (planner, scene) = ctl.planner_and_scene();
    if let Some(scene) = scene {
        if let Ok(s) = planner.smooth_best(scene) {
            digest ^= s.length().to_bits();
        }
    }
    LoopOutput {
        digest,
        frames_ok: ctl.stats().frames_ok,
        finished,
    }
}
