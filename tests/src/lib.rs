//! Independent checkers shared by the cross-crate tests.

pub mod kinematics_ref;
