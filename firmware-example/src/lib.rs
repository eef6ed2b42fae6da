//! Flight-style firmware example for spacearm: the hardware-independent
//! application layer.
//!
//! The binary (`src/main.rs`) wires this layer to a Cortex-M under QEMU; the
//! layer itself is plain `no_std` Rust without `unsafe`, tested on the host
//! with `embedded-hal-mock`.
//!
//! * [`app::Controller`] — the control loop: one bounded planning slice per
//!   fixed period, busy pin high around the slice, framed link in and out.
//! * [`planner::StepPlanner`] — what the loop needs from a planner.
//! * [`core_planner::CorePlanner`] — the real planner: `spacearm-core`'s grid
//!   and colony, all state in one static value. [`planner::DummyPlanner`] is a
//!   cheap test double for the application-layer tests.
//! * [`wire`] — message types and framing.
//! * [`decimal`] — `f64` printing and `f32` widening without `core::fmt`'s
//!   float code (which alone would take a quarter of the flash budget).
//! * [`link::MemLink`] — an in-memory byte link (loopback ground station).
//!
//! # Wire format
//!
//! Each message travels as one frame:
//!
//! ```text
//! wire  = COBS(body) 0x00                  0x00 delimits frames, never occurs inside
//! body  = type:u8 len:u16le payload[len] crc:u16le
//! crc   = CRC-16/IBM-3740 ("CCITT-FALSE": poly 0x1021, init 0xFFFF, no reflect,
//!         xorout 0) over type, len and payload
//! ```
//!
//! All numbers are little-endian; reals are IEEE-754 `f32` and must be finite
//! unless said otherwise. `len <= 800` ([`wire::MAX_PAYLOAD`]); an encoded
//! frame longer than [`wire::MAX_WIRE`] bytes is dropped up to the next 0x00.
//! COBS framing resynchronises at every delimiter, so a damaged frame costs
//! only itself.
//!
//! | type | direction | payload |
//! |------|-----------|---------|
//! | 0x01 scene upload | ground -> fw | `name_len:u8 (1..=16) name (printable ASCII, no '=') main_axis:u8 (0 x, 1 start-goal) heuristic:u8 (0 ratio, 1 product, 2 detour) bounds_min:3f bounds_max:3f spacing:3f window:2u8 clearance:f start:3f goal:3f n_obst:u8 (<=6) { n_vert:u8 (4..=8) vert:3f * n_vert } * n_obst` |
//! | 0x02 obstacle update | ground -> fw | `index:u8 n_vert:u8 vert:3f * n_vert` (index = count appends) |
//! | 0x03 start plan | ground -> fw | `seed:u64 algorithm:u8 (0 improved, 1 classic, 2 optimal) preset:u8 (0 paper, 1 tuned)` |
//! | 0x04 status request | ground -> fw | empty |
//! | 0x81 status | fw -> ground | `state:u8 (0 idle, 1 scene, 2 planning, 3 done, 4 failed) last_error:u8 frames_ok:u32 frames_rejected:u32 commands_rejected:u32 steps:u32 has_len:u8 len:f` |
//! | 0x82 waypoints | fw -> ground | `seed:u64 length:f hash:u64 n:u8 (<=64) point:3f * n` |
//!
//! Rejections are checked in this order and counted per kind
//! ([`wire::FrameError`]): COBS invalid, oversized (wire too long or
//! `len > 800`), truncated (body shorter than `len` + 5), longer than
//! declared, CRC mismatch, unknown type, malformed payload. A rejected frame
//! never reaches the planner. Every accepted command is answered with a
//! status frame; a finished plan sends a waypoints frame then a status frame.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]

pub mod app;
pub mod core_planner;
pub mod decimal;
pub mod link;
pub mod planner;
pub mod wire;

pub use app::{AppBuffers, Controller};
pub use core_planner::{CorePlanner, PlanError};
pub use planner::{DummyPlanner, StepPlanner};
