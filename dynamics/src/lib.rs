//! `dynamics`: rigid-body dynamics of serial arms behind one trait, [`DynamicsModel`].
//!
//! Two paths implement it: closed-form models generated at build time from `robots/*.toml`
//! (the Table 1 arm is `Elbow3R`), and a generic recursive Newton–Euler path for any DH chain.

pub mod model;

pub use dynamics_gen::description;
pub use model::{DynamicsModel, Mcgt};
