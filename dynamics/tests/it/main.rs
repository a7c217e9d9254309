//! The integration tests of `dynamics`: one test binary, a module per topic.

mod common;
mod derivatives;
mod drives;
mod forward_dynamics;
mod newton_euler;
mod no_allocation;
mod urdf_runtime;
