//! Framed messages on the byte link: COBS framing, CRC-16, typed payloads.
//!
//! See the crate documentation for the wire format. Everything here works on
//! fixed-capacity buffers and returns typed errors: no input, however hostile,
//! can make these functions panic or allocate.

use core::fmt;

use crc::{CRC_16_IBM_3740, Crc};
use heapless::Vec;

/// CRC-16/IBM-3740 (also known as CRC-16/CCITT-FALSE): polynomial 0x1021,
/// init 0xFFFF, no reflection, no final xor. Chosen because it is the common
/// ground-segment CRC and is cheap on a Cortex-M without a table per bit.
pub const FRAME_CRC: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);

/// Largest payload a frame may carry, in bytes. Sized for a 64-waypoint reply
/// (8 + 4 + 8 + 1 + 64 * 12 = 789 bytes); anything larger is rejected.
pub const MAX_PAYLOAD: usize = 800;
/// Header (type + length) plus CRC around the payload.
pub const FRAME_OVERHEAD: usize = 1 + 2 + 2;
/// Largest decoded frame body.
pub const MAX_BODY: usize = MAX_PAYLOAD + FRAME_OVERHEAD;
/// Largest COBS-encoded frame, without the trailing 0x00 delimiter.
pub const MAX_WIRE: usize = cobs::max_encoding_length(MAX_BODY);

/// Longest scene name, in bytes (printable ASCII only, it is printed in `PLAN` lines).
pub const MAX_NAME: usize = 16;
/// Most obstacles a scene may hold (the paper scene has 3).
pub const MAX_OBSTACLES: usize = 6;
/// Most vertices per obstacle (the paper's frustums have 8).
pub const MAX_VERTICES: usize = 8;
/// Fewest vertices per obstacle: a convex hull needs at least a tetrahedron.
pub const MIN_VERTICES: usize = 4;
/// Most waypoints a plan may report (the paper grid has 21 planes).
pub const MAX_WAYPOINTS: usize = 64;

/// Why a received frame was rejected. Every variant is counted by the
/// application layer; a rejected frame never reaches the planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// The bytes between two delimiters are not valid COBS.
    Cobs,
    /// The frame is longer than [`MAX_WIRE`] or declares more than [`MAX_PAYLOAD`].
    Oversized,
    /// The frame ends before its declared payload and CRC.
    Truncated,
    /// The frame carries bytes beyond its declared payload and CRC.
    LengthMismatch,
    /// The CRC does not match the header and payload.
    BadCrc,
    /// The CRC matched but the message type is unknown in this direction.
    UnknownType,
    /// The message type is known but its payload is malformed (wrong length,
    /// non-finite number, capacity exceeded, bad name, ...).
    BadPayload,
}

impl FrameError {
    /// Number of variants, for per-kind counters.
    pub const COUNT: usize = 7;
    /// All variants, in counter order.
    pub const ALL: [FrameError; Self::COUNT] = [
        FrameError::Cobs,
        FrameError::Oversized,
        FrameError::Truncated,
        FrameError::LengthMismatch,
        FrameError::BadCrc,
        FrameError::UnknownType,
        FrameError::BadPayload,
    ];

    /// Index of this variant in per-kind counters (0..COUNT).
    pub const fn index(self) -> usize {
        match self {
            FrameError::Cobs => 0,
            FrameError::Oversized => 1,
            FrameError::Truncated => 2,
            FrameError::LengthMismatch => 3,
            FrameError::BadCrc => 4,
            FrameError::UnknownType => 5,
            FrameError::BadPayload => 6,
        }
    }

    /// Non-zero code sent in status replies (0 means "no error").
    pub const fn code(self) -> u8 {
        self.index() as u8 + 1
    }
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FrameError::Cobs => "invalid COBS encoding",
            FrameError::Oversized => "frame too large",
            FrameError::Truncated => "frame truncated",
            FrameError::LengthMismatch => "frame longer than declared",
            FrameError::BadCrc => "CRC mismatch",
            FrameError::UnknownType => "unknown message type",
            FrameError::BadPayload => "malformed payload",
        })
    }
}

/// Why a frame could not be encoded (only possible for out-of-range values
/// built by the caller, e.g. a name longer than [`MAX_NAME`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EncodeError {
    /// The payload or the encoded frame does not fit the buffer.
    TooLarge,
    /// A field is out of the range the wire format can carry.
    OutOfRange,
}

impl fmt::Display for EncodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EncodeError::TooLarge => "frame too large",
            EncodeError::OutOfRange => "field out of range",
        })
    }
}

/// Message type bytes. Ground-to-spacecraft types have bit 7 clear,
/// spacecraft-to-ground types have it set, so a looped-back frame is rejected
/// as [`FrameError::UnknownType`] rather than misread.
pub mod msg_type {
    /// Upload a whole scene; resets planning.
    pub const SCENE_UPLOAD: u8 = 0x01;
    /// Replace (or append) one obstacle of the loaded scene; resets planning.
    pub const OBSTACLE_UPDATE: u8 = 0x02;
    /// Start planning on the loaded scene.
    pub const START_PLAN: u8 = 0x03;
    /// Ask for a status reply.
    pub const STATUS_REQUEST: u8 = 0x04;
    /// Status reply.
    pub const STATUS: u8 = 0x81;
    /// Waypoints reply (a finished plan).
    pub const WAYPOINTS: u8 = 0x82;
}

/// How the grid's planes are oriented (SPEC section 1, `grid.main_axis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MainAxis {
    /// Planes are `x = const` (the paper's experiment).
    X,
    /// Planes are perpendicular to start -> goal (paper eq. 2).
    StartGoal,
}

/// Which heuristic the grid's η table is built with (SPEC section 3; the
/// core's `Heuristic`). Each ACO preset is meant for one grid: `paper` on
/// [`GridHeuristic::Ratio`], `tuned` on [`GridHeuristic::Detour`] (the core's
/// `Preset::heuristic`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GridHeuristic {
    /// η = S / (D·Q), the SPEC default (wire byte 0, so an all-zero scene
    /// message means this).
    #[default]
    Ratio,
    /// The paper's literal H = D·S·Q (wire byte 1).
    Product,
    /// The lookahead heuristic with the core's default sharpness λ (wire byte 2).
    Detour,
}

impl GridHeuristic {
    /// The wire byte.
    pub const fn to_byte(self) -> u8 {
        match self {
            GridHeuristic::Ratio => 0,
            GridHeuristic::Product => 1,
            GridHeuristic::Detour => 2,
        }
    }

    /// The heuristic for a wire byte, `None` for an unknown byte.
    pub const fn from_byte(b: u8) -> Option<Self> {
        match b {
            0 => Some(GridHeuristic::Ratio),
            1 => Some(GridHeuristic::Product),
            2 => Some(GridHeuristic::Detour),
            _ => None,
        }
    }
}

/// One convex obstacle: the hull of its vertices.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleMsg {
    /// Vertices in world coordinates, [`MIN_VERTICES`]..=[`MAX_VERTICES`] of them.
    pub vertices: Vec<[f32; 3], MAX_VERTICES>,
}

/// A scene as it travels on the link (SPEC section 1, without the `[aco]`
/// table, which travels with [`PlanRequest`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneMsg {
    /// Scene name, printed in `PLAN` lines.
    pub name: heapless::String<MAX_NAME>,
    /// Plane orientation.
    pub main_axis: MainAxis,
    /// Heuristic the grid is built with (default [`GridHeuristic::Ratio`]).
    pub heuristic: GridHeuristic,
    /// World box minimum corner.
    pub bounds_min: [f32; 3],
    /// World box maximum corner.
    pub bounds_max: [f32; 3],
    /// Plane spacing along the main axis, then the two cross-section axes.
    pub spacing: [f32; 3],
    /// Visible area: max grid steps per plane in the two cross-section axes.
    pub window: [u8; 2],
    /// Obstacle inflation distance.
    pub clearance: f32,
    /// Start point.
    pub start: [f32; 3],
    /// Goal point.
    pub goal: [f32; 3],
    /// Obstacles.
    pub obstacles: Vec<ObstacleMsg, MAX_OBSTACLES>,
}

impl SceneMsg {
    /// An empty scene (no name, no obstacles); all-zero bytes, so a static
    /// holding one lands in .bss and costs no flash.
    pub const fn empty() -> Self {
        Self {
            name: heapless::String::new(),
            main_axis: MainAxis::X,
            heuristic: GridHeuristic::Ratio,
            bounds_min: [0.0; 3],
            bounds_max: [0.0; 3],
            spacing: [0.0; 3],
            window: [0; 2],
            clearance: 0.0,
            start: [0.0; 3],
            goal: [0.0; 3],
            obstacles: Vec::new(),
        }
    }
}

/// Which algorithm to run (SPEC sections 2-4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// The paper's improved ant colony.
    Improved,
    /// Classic Ant System baseline.
    Classic,
    /// Exact grid optimum by dynamic programming.
    Optimal,
}

/// ACO parameter preset (SPEC section 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// The paper's Table 4.
    Paper,
    /// The project's tuned values.
    Tuned,
}

/// Everything a plan depends on besides the scene: a plan is a pure function
/// of (scene, request), SPEC section 5.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanRequest {
    /// Random seed.
    pub seed: u64,
    /// Algorithm.
    pub algorithm: Algorithm,
    /// Parameter preset.
    pub preset: Preset,
}

/// A decoded ground-to-spacecraft message. Large payloads are not carried by
/// value (that would put ~0.7 KB temporaries on the stack): a scene upload is
/// decoded straight into a caller-provided [`SceneMsg`] slot.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// A scene was decoded into the slot passed to [`decode_command`].
    SceneUpload,
    /// Replace obstacle `index` (or append it when `index` equals the count).
    ObstacleUpdate {
        /// Obstacle index.
        index: u8,
        /// New obstacle.
        obstacle: ObstacleMsg,
    },
    /// Start planning the loaded scene.
    StartPlan(PlanRequest),
    /// Ask for a status reply.
    StatusRequest,
}

/// A ground-to-spacecraft message to encode, borrowing its payload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CommandRef<'a> {
    /// Replace the scene; planning stops until the next start.
    SceneUpload(&'a SceneMsg),
    /// Replace obstacle `index` (or append it when `index` equals the count).
    ObstacleUpdate {
        /// Obstacle index.
        index: u8,
        /// New obstacle.
        obstacle: &'a ObstacleMsg,
    },
    /// Start planning the loaded scene.
    StartPlan(PlanRequest),
    /// Ask for a status reply.
    StatusRequest,
}

/// Planner state as reported to the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanState {
    /// No scene loaded.
    Idle,
    /// A scene is loaded, no plan running.
    SceneLoaded,
    /// Planning in progress, one slice per control period.
    Planning,
    /// The last plan finished; its waypoints were sent.
    Done,
    /// The planner reported an error; a new scene or start is needed.
    Failed,
}

impl PlanState {
    const fn to_byte(self) -> u8 {
        match self {
            PlanState::Idle => 0,
            PlanState::SceneLoaded => 1,
            PlanState::Planning => 2,
            PlanState::Done => 3,
            PlanState::Failed => 4,
        }
    }
    const fn from_byte(b: u8) -> Option<Self> {
        match b {
            0 => Some(PlanState::Idle),
            1 => Some(PlanState::SceneLoaded),
            2 => Some(PlanState::Planning),
            3 => Some(PlanState::Done),
            4 => Some(PlanState::Failed),
            _ => None,
        }
    }
}

/// Status reply: lets the ground see progress and every rejection counter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatusMsg {
    /// Planner state.
    pub state: PlanState,
    /// Code of the most recent rejection (frame error code 1..=7, command
    /// error code 0x10.., planner error 0x20), 0 if none yet.
    pub last_error: u8,
    /// Frames accepted.
    pub frames_ok: u32,
    /// Frames rejected (all [`FrameError`] kinds).
    pub frames_rejected: u32,
    /// Well-formed commands rejected (no scene, bad index, planner refused).
    pub commands_rejected: u32,
    /// Planning slices run since the last start.
    pub steps: u32,
    /// Best length so far, if any.
    pub best_length: Option<f32>,
}

/// A finished plan, as decoded by the ground.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointsMsg {
    /// Seed the plan was computed with.
    pub seed: u64,
    /// Path length.
    pub length: f32,
    /// Stable digest of the plan (SPEC section 5).
    pub hash: u64,
    /// Waypoints in world coordinates, start first, goal last.
    pub points: Vec<[f32; 3], MAX_WAYPOINTS>,
}

impl WaypointsMsg {
    /// An empty message; `const` so a decode slot can live in a static.
    pub const fn new() -> Self {
        Self {
            seed: 0,
            length: 0.0,
            hash: 0,
            points: Vec::new(),
        }
    }
}

impl Default for WaypointsMsg {
    fn default() -> Self {
        Self::new()
    }
}

/// A decoded spacecraft-to-ground message; waypoints are decoded into a
/// caller-provided [`WaypointsMsg`] slot (see [`decode_reply`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reply {
    /// Status.
    Status(StatusMsg),
    /// Waypoints were decoded into the slot.
    Waypoints,
}

/// A spacecraft-to-ground message to encode, borrowing its payload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplyRef<'a> {
    /// Status.
    Status(StatusMsg),
    /// Waypoints of a finished plan.
    Waypoints {
        /// Seed the plan was computed with.
        seed: u64,
        /// Path length.
        length: f32,
        /// Stable digest of the plan.
        hash: u64,
        /// Waypoints, at most [`MAX_WAYPOINTS`].
        points: &'a [[f32; 3]],
    },
}

// ---------------------------------------------------------------- payload I/O

/// Bounded little-endian writer over a payload buffer.
struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
}

impl<'a> Writer<'a> {
    fn new(buf: &'a mut [u8]) -> Self {
        Self { buf, pos: 0 }
    }
    fn bytes(&mut self, b: &[u8]) -> Result<(), EncodeError> {
        let end = self.pos.checked_add(b.len()).ok_or(EncodeError::TooLarge)?;
        let dst = self
            .buf
            .get_mut(self.pos..end)
            .ok_or(EncodeError::TooLarge)?;
        dst.copy_from_slice(b);
        self.pos = end;
        Ok(())
    }
    fn u8(&mut self, v: u8) -> Result<(), EncodeError> {
        self.bytes(&[v])
    }
    fn u32(&mut self, v: u32) -> Result<(), EncodeError> {
        self.bytes(&v.to_le_bytes())
    }
    fn u64(&mut self, v: u64) -> Result<(), EncodeError> {
        self.bytes(&v.to_le_bytes())
    }
    fn f32(&mut self, v: f32) -> Result<(), EncodeError> {
        self.bytes(&v.to_le_bytes())
    }
    fn vec3(&mut self, v: &[f32; 3]) -> Result<(), EncodeError> {
        for c in v {
            self.f32(*c)?;
        }
        Ok(())
    }
}

/// Bounded little-endian reader over a payload; every read is checked.
struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn new(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0 }
    }
    fn take<const N: usize>(&mut self) -> Result<[u8; N], FrameError> {
        let end = self.pos.checked_add(N).ok_or(FrameError::BadPayload)?;
        let src = self.buf.get(self.pos..end).ok_or(FrameError::BadPayload)?;
        let mut out = [0u8; N];
        out.copy_from_slice(src);
        self.pos = end;
        Ok(out)
    }
    fn u8(&mut self) -> Result<u8, FrameError> {
        Ok(self.take::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, FrameError> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64, FrameError> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    /// Finite f32 only: NaN and infinities are rejected at the link (SPEC:
    /// degenerate input is an error, never a silent skip).
    fn f32(&mut self) -> Result<f32, FrameError> {
        let v = f32::from_le_bytes(self.take()?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(FrameError::BadPayload)
        }
    }
    /// Any f32 bit pattern (for fields where NaN is meaningful).
    fn f32_raw(&mut self) -> Result<f32, FrameError> {
        Ok(f32::from_le_bytes(self.take()?))
    }
    fn vec3(&mut self) -> Result<[f32; 3], FrameError> {
        Ok([self.f32()?, self.f32()?, self.f32()?])
    }
    fn finish(&self) -> Result<(), FrameError> {
        if self.pos == self.buf.len() {
            Ok(())
        } else {
            Err(FrameError::BadPayload)
        }
    }
}

fn write_obstacle(w: &mut Writer<'_>, o: &ObstacleMsg) -> Result<(), EncodeError> {
    let n = o.vertices.len();
    if !(MIN_VERTICES..=MAX_VERTICES).contains(&n) {
        return Err(EncodeError::OutOfRange);
    }
    w.u8(n as u8)?;
    for v in &o.vertices {
        w.vec3(v)?;
    }
    Ok(())
}

fn read_obstacle(r: &mut Reader<'_>) -> Result<ObstacleMsg, FrameError> {
    let n = usize::from(r.u8()?);
    if !(MIN_VERTICES..=MAX_VERTICES).contains(&n) {
        return Err(FrameError::BadPayload);
    }
    let mut vertices = Vec::new();
    for _ in 0..n {
        vertices
            .push(r.vec3()?)
            .map_err(|_| FrameError::BadPayload)?;
    }
    Ok(ObstacleMsg { vertices })
}

fn write_scene(w: &mut Writer<'_>, s: &SceneMsg) -> Result<(), EncodeError> {
    let name = s.name.as_bytes();
    w.u8(name.len() as u8)?;
    w.bytes(name)?;
    w.u8(match s.main_axis {
        MainAxis::X => 0,
        MainAxis::StartGoal => 1,
    })?;
    w.u8(s.heuristic.to_byte())?;
    w.vec3(&s.bounds_min)?;
    w.vec3(&s.bounds_max)?;
    w.vec3(&s.spacing)?;
    w.bytes(&s.window)?;
    w.f32(s.clearance)?;
    w.vec3(&s.start)?;
    w.vec3(&s.goal)?;
    w.u8(s.obstacles.len() as u8)?;
    for o in &s.obstacles {
        write_obstacle(w, o)?;
    }
    Ok(())
}

/// Decodes a scene into `s` in place. On error `s` holds a partial scene and
/// must be discarded (it is a staging slot, never the active scene).
fn read_scene_into(r: &mut Reader<'_>, s: &mut SceneMsg) -> Result<(), FrameError> {
    let name_len = usize::from(r.u8()?);
    if name_len == 0 || name_len > MAX_NAME {
        return Err(FrameError::BadPayload);
    }
    s.name.clear();
    for _ in 0..name_len {
        let c = r.u8()?;
        // Printable ASCII without space or '=': the name is printed as
        // `scene=<name>` and must stay one token.
        if !(c.is_ascii_graphic() && c != b'=') {
            return Err(FrameError::BadPayload);
        }
        s.name
            .push(char::from(c))
            .map_err(|_| FrameError::BadPayload)?;
    }
    s.main_axis = match r.u8()? {
        0 => MainAxis::X,
        1 => MainAxis::StartGoal,
        _ => return Err(FrameError::BadPayload),
    };
    s.heuristic = GridHeuristic::from_byte(r.u8()?).ok_or(FrameError::BadPayload)?;
    s.bounds_min = r.vec3()?;
    s.bounds_max = r.vec3()?;
    s.spacing = r.vec3()?;
    s.window = [r.u8()?, r.u8()?];
    s.clearance = r.f32()?;
    s.start = r.vec3()?;
    s.goal = r.vec3()?;
    let n_obst = usize::from(r.u8()?);
    if n_obst > MAX_OBSTACLES {
        return Err(FrameError::BadPayload);
    }
    s.obstacles.clear();
    for _ in 0..n_obst {
        s.obstacles
            .push(read_obstacle(r)?)
            .map_err(|_| FrameError::BadPayload)?;
    }
    // Cheap sanity checks that any planner needs; geometry checks (start on a
    // grid point, hull degeneracy) belong to the planner's `load_scene`.
    let spacing_ok = s.spacing.iter().all(|h| *h > 0.0);
    let box_ok = (0..3).all(|i| s.bounds_min[i] < s.bounds_max[i]);
    if !spacing_ok || !box_ok || s.clearance < 0.0 || s.window[0] == 0 || s.window[1] == 0 {
        return Err(FrameError::BadPayload);
    }
    Ok(())
}

fn algorithm_byte(a: Algorithm) -> u8 {
    match a {
        Algorithm::Improved => 0,
        Algorithm::Classic => 1,
        Algorithm::Optimal => 2,
    }
}

fn preset_byte(p: Preset) -> u8 {
    match p {
        Preset::Paper => 0,
        Preset::Tuned => 1,
    }
}

// ---------------------------------------------------------------- frames

/// Wraps `payload` as a frame body (type, length, payload, CRC), COBS-encodes
/// it into `out` and appends the 0x00 delimiter. Returns the bytes written.
fn finish_frame(
    ty: u8,
    body: &mut [u8; MAX_BODY],
    payload_len: usize,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    if payload_len > MAX_PAYLOAD {
        return Err(EncodeError::TooLarge);
    }
    body[0] = ty;
    body[1..3].copy_from_slice(&(payload_len as u16).to_le_bytes());
    let crc_at = 3 + payload_len;
    let crc = FRAME_CRC.checksum(&body[..crc_at]);
    body[crc_at..crc_at + 2].copy_from_slice(&crc.to_le_bytes());
    let body_len = crc_at + 2;
    let n = cobs::try_encode(&body[..body_len], out).map_err(|_| EncodeError::TooLarge)?;
    let delim = out.get_mut(n).ok_or(EncodeError::TooLarge)?;
    *delim = 0;
    Ok(n + 1)
}

/// Scratch space for encoding one frame. Kept outside the stack by callers
/// that care (it is ~0.8 KB).
pub struct EncodeScratch {
    body: [u8; MAX_BODY],
}

impl EncodeScratch {
    /// A zeroed scratch buffer; `const` so it can live in a static.
    pub const fn new() -> Self {
        Self {
            body: [0; MAX_BODY],
        }
    }
}

impl Default for EncodeScratch {
    fn default() -> Self {
        Self::new()
    }
}

/// Encodes a ground-to-spacecraft command as a complete wire frame
/// (COBS bytes plus trailing 0x00) into `out`; returns its length.
pub fn encode_command(
    cmd: &CommandRef<'_>,
    scratch: &mut EncodeScratch,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let (ty, len) = {
        let mut w = Writer::new(&mut scratch.body[3..3 + MAX_PAYLOAD]);
        let ty = match cmd {
            CommandRef::SceneUpload(s) => {
                if s.name.is_empty() {
                    return Err(EncodeError::OutOfRange);
                }
                write_scene(&mut w, s)?;
                msg_type::SCENE_UPLOAD
            }
            CommandRef::ObstacleUpdate { index, obstacle } => {
                w.u8(*index)?;
                write_obstacle(&mut w, obstacle)?;
                msg_type::OBSTACLE_UPDATE
            }
            CommandRef::StartPlan(req) => {
                w.u64(req.seed)?;
                w.u8(algorithm_byte(req.algorithm))?;
                w.u8(preset_byte(req.preset))?;
                msg_type::START_PLAN
            }
            CommandRef::StatusRequest => msg_type::STATUS_REQUEST,
        };
        (ty, w.pos)
    };
    finish_frame(ty, &mut scratch.body, len, out)
}

/// Encodes a spacecraft-to-ground reply as a complete wire frame into `out`.
pub fn encode_reply(
    reply: &ReplyRef<'_>,
    scratch: &mut EncodeScratch,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let (ty, len) = {
        let mut w = Writer::new(&mut scratch.body[3..3 + MAX_PAYLOAD]);
        let ty = match reply {
            ReplyRef::Status(s) => {
                w.u8(s.state.to_byte())?;
                w.u8(s.last_error)?;
                w.u32(s.frames_ok)?;
                w.u32(s.frames_rejected)?;
                w.u32(s.commands_rejected)?;
                w.u32(s.steps)?;
                match s.best_length {
                    Some(l) => {
                        w.u8(1)?;
                        w.f32(l)?;
                    }
                    None => {
                        w.u8(0)?;
                        w.f32(0.0)?;
                    }
                }
                msg_type::STATUS
            }
            ReplyRef::Waypoints {
                seed,
                length,
                hash,
                points,
            } => {
                if points.len() > MAX_WAYPOINTS {
                    return Err(EncodeError::OutOfRange);
                }
                w.u64(*seed)?;
                w.f32(*length)?;
                w.u64(*hash)?;
                w.u8(points.len() as u8)?;
                for v in points.iter() {
                    w.vec3(v)?;
                }
                msg_type::WAYPOINTS
            }
        };
        (ty, w.pos)
    };
    finish_frame(ty, &mut scratch.body, len, out)
}

/// Checks a decoded frame body's length fields and CRC; returns the message
/// type and the payload.
pub fn check_body(body: &[u8]) -> Result<(u8, &[u8]), FrameError> {
    if body.len() < FRAME_OVERHEAD {
        return Err(FrameError::Truncated);
    }
    let declared = usize::from(u16::from_le_bytes([body[1], body[2]]));
    if declared > MAX_PAYLOAD {
        return Err(FrameError::Oversized);
    }
    let expected = declared + FRAME_OVERHEAD;
    if body.len() < expected {
        return Err(FrameError::Truncated);
    }
    if body.len() > expected {
        return Err(FrameError::LengthMismatch);
    }
    let crc_at = 3 + declared;
    let got = u16::from_le_bytes([body[crc_at], body[crc_at + 1]]);
    if FRAME_CRC.checksum(&body[..crc_at]) != got {
        return Err(FrameError::BadCrc);
    }
    Ok((body[0], &body[3..crc_at]))
}

/// Decodes a frame body (already COBS-decoded) as a command. A scene upload
/// is decoded into `scene_slot`, which holds garbage if this returns `Err`
/// (use a staging slot, never the active scene).
// Not inlined: its temporaries stay out of the caller's frame, which is on
// the path to the planner's deepest call (the firmware's stack budget).
#[inline(never)]
pub fn decode_command(body: &[u8], scene_slot: &mut SceneMsg) -> Result<Command, FrameError> {
    let (ty, payload) = check_body(body)?;
    let mut r = Reader::new(payload);
    let cmd = match ty {
        msg_type::SCENE_UPLOAD => {
            read_scene_into(&mut r, scene_slot)?;
            Command::SceneUpload
        }
        msg_type::OBSTACLE_UPDATE => {
            let index = r.u8()?;
            let obstacle = read_obstacle(&mut r)?;
            Command::ObstacleUpdate { index, obstacle }
        }
        msg_type::START_PLAN => {
            let seed = r.u64()?;
            let algorithm = match r.u8()? {
                0 => Algorithm::Improved,
                1 => Algorithm::Classic,
                2 => Algorithm::Optimal,
                _ => return Err(FrameError::BadPayload),
            };
            let preset = match r.u8()? {
                0 => Preset::Paper,
                1 => Preset::Tuned,
                _ => return Err(FrameError::BadPayload),
            };
            Command::StartPlan(PlanRequest {
                seed,
                algorithm,
                preset,
            })
        }
        msg_type::STATUS_REQUEST => Command::StatusRequest,
        _ => return Err(FrameError::UnknownType),
    };
    r.finish()?;
    Ok(cmd)
}

/// Decodes a frame body (already COBS-decoded) as a reply. Waypoints are
/// decoded into `slot` (garbage if this returns `Err`).
pub fn decode_reply(body: &[u8], slot: &mut WaypointsMsg) -> Result<Reply, FrameError> {
    let (ty, payload) = check_body(body)?;
    let mut r = Reader::new(payload);
    let reply = match ty {
        msg_type::STATUS => {
            let state = PlanState::from_byte(r.u8()?).ok_or(FrameError::BadPayload)?;
            let last_error = r.u8()?;
            let frames_ok = r.u32()?;
            let frames_rejected = r.u32()?;
            let commands_rejected = r.u32()?;
            let steps = r.u32()?;
            let has = r.u8()?;
            let l = r.f32_raw()?;
            let best_length = match has {
                0 => None,
                1 => Some(l),
                _ => return Err(FrameError::BadPayload),
            };
            Reply::Status(StatusMsg {
                state,
                last_error,
                frames_ok,
                frames_rejected,
                commands_rejected,
                steps,
                best_length,
            })
        }
        msg_type::WAYPOINTS => {
            slot.seed = r.u64()?;
            slot.length = r.f32_raw()?;
            slot.hash = r.u64()?;
            let n = usize::from(r.u8()?);
            slot.points.clear();
            for _ in 0..n {
                slot.points
                    .push(r.vec3()?)
                    .map_err(|_| FrameError::BadPayload)?;
            }
            Reply::Waypoints
        }
        _ => return Err(FrameError::UnknownType),
    };
    r.finish()?;
    Ok(reply)
}

/// Result of feeding one byte to a [`FrameReceiver`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RxEvent {
    /// Nothing complete yet (or an idle delimiter).
    Pending,
    /// A COBS frame of this many decoded bytes is ready in [`FrameReceiver::body`].
    /// Its length and CRC are not checked yet.
    Frame(usize),
    /// A frame was rejected at the framing level.
    Error(FrameError),
}

/// Streaming COBS de-framer with a fixed buffer. Resynchronises on every
/// 0x00, so one bad frame costs exactly that frame.
pub struct FrameReceiver {
    buf: [u8; MAX_WIRE],
    len: usize,
    /// Set after an overflow: discard bytes until the next delimiter.
    skipping: bool,
}

impl FrameReceiver {
    /// An empty receiver; `const` so it can live in a static.
    pub const fn new() -> Self {
        Self {
            buf: [0; MAX_WIRE],
            len: 0,
            skipping: false,
        }
    }

    /// Feeds one byte from the link.
    pub fn push(&mut self, byte: u8) -> RxEvent {
        if byte != 0 {
            if self.skipping {
                return RxEvent::Pending;
            }
            match self.buf.get_mut(self.len) {
                Some(slot) => {
                    *slot = byte;
                    self.len += 1;
                    RxEvent::Pending
                }
                None => {
                    self.skipping = true;
                    self.len = 0;
                    RxEvent::Error(FrameError::Oversized)
                }
            }
        } else {
            let len = core::mem::replace(&mut self.len, 0);
            if core::mem::replace(&mut self.skipping, false) || len == 0 {
                // End of an already-reported oversized frame, or idle fill.
                return RxEvent::Pending;
            }
            match cobs::decode_in_place(&mut self.buf[..len]) {
                Ok(n) => {
                    self.len = 0;
                    RxEvent::Frame(n)
                }
                Err(_) => RxEvent::Error(FrameError::Cobs),
            }
        }
    }

    /// The decoded body of the last [`RxEvent::Frame`] of length `n`.
    pub fn body(&self, n: usize) -> &[u8] {
        &self.buf[..n.min(MAX_WIRE)]
    }
}

impl Default for FrameReceiver {
    fn default() -> Self {
        Self::new()
    }
}
