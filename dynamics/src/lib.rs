//! `dynamics`: rigid-body dynamics of serial arms behind one trait, [`DynamicsModel`].
//!
//! Two paths implement it: closed-form models generated at build time from `robots/*.toml`
//! (the Table 1 arm is `Elbow3R`), and a generic recursive Newton–Euler path for any DH chain.

// Generated models name this crate `::dynamics`, here as in a user's crate.
extern crate self as dynamics;

pub mod generated;
pub mod model;
pub mod trig;

pub use dynamics_gen::description;
pub use generated::Elbow3R;
pub use model::{DynamicsModel, Mcgt};
