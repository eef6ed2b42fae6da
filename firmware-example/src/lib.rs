//! Flight-style firmware for spacearm: the planner on a Cortex-M under QEMU, driven over a
//! framed byte link.
//!
//! The library is the hardware-independent part, plain `no_std` Rust tested on the host
//! (`cargo test -p firmware-example`), plus, on the bare-metal targets only, the board
//! support the binaries share:
//!
//! * [`protocol`] — the link: COBS framing, CRC, one module per message (parse and emit on
//!   one value type, named field ranges, checked views). The ground station's half is behind
//!   the `ground` feature.
//! * [`app`] — the control loop ([`app::Controller`]): one bounded planning slice per
//!   period, busy pin high around it, framed link in and out; its fixed-rate schedule
//!   ([`app::Schedule`], deadline = previous deadline + period, overruns counted).
//! * [`planner::StepPlanner`] — what the loop needs from a planner;
//!   [`core_planner::CorePlanner`] is the real one (`spacearm-core`'s grid and colony, all
//!   state in one static value), [`planner::DummyPlanner`] a test double.
//! * [`capacity`] — the planner's capacities, which the link takes its limits from.
//! * [`scenes`] — the extra scenes of `SPACEARM_FW_SCENES`, compiled in by `build.rs`.
//! * [`decimal`] — `f64` printing and `f32` widening without `core::fmt`'s float code.
//! * [`link::MemLink`] — an in-memory byte link (the scenario's loopback ground station).
//! * `board` (bare-metal only) — one module per QEMU machine, SysTick clock, semihosting
//!   console, memory report.
//!
//! The binaries (`src/bin/`): `flight` (the fixed-rate loop on the board's UART),
//! `scenario` (the paper scene through a loopback ground station, `PLAN` and `SMOOTH` lines
//! checked against `expected/`), `bench` (the instruction-count segments) and
//! `f32-reference` (the `f32` colony kernel).
#![cfg_attr(not(test), no_std)]
// The board support needs a few operations Rust counts as unsafe (linker symbols, register
// access, the stack scan); each carries a targeted `allow`. The host build has none.
#![cfg_attr(not(target_os = "none"), forbid(unsafe_code))]

pub mod app;
pub mod capacity;
pub mod core_planner;
#[cfg(feature = "ground")]
pub mod crossing;
pub mod decimal;
pub mod link;
pub mod paper;
pub mod planner;
pub mod protocol;
pub mod replan_planner;
pub mod scenes;

#[cfg(target_os = "none")]
pub mod board;
#[cfg(target_os = "none")]
pub mod qemu;

pub use app::{AppBuffers, Controller};
pub use core_planner::{CorePlanner, PlanError};
pub use planner::{DummyPlanner, StepPlanner};
