//! Independent checkers shared by the cross-crate tests.
