//! spacearm-core: the onboard planner.
#![no_std]
#![forbid(unsafe_code)]

pub mod kinematics;
