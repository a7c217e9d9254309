//! Helpers shared by the tests of every crate of the workspace (a dev-dependency only).
//!
//! - [`allocator`]: a counting global allocator for the no-allocation tests;
//! - [`models`]: small closed-form dynamics models;
//! - [`mutation`]: random edits of an input file's text for the fuzzing tests.

pub mod allocator;
pub mod models;
pub mod mutation;
