//! `dynamics`: rigid-body dynamics of serial arms behind one trait, [`DynamicsModel`].
//!
//! Two paths implement it: closed-form models generated at build time from `robots/*.toml`
//! (the Table 1 arm is `Elbow3R`), and a generic recursive Newton–Euler path for any DH chain
//! ([`newton_euler`]: [`NewtonEuler`] for N known at compile time, [`DynamicNewtonEuler`] for
//! any description at run time). [`MassScaled`] scales either by a mass factor.

pub mod mass_scaled;
pub mod model;
pub mod newton_euler;
pub mod robots;

pub use dynamics_gen::description;
pub use mass_scaled::{InvalidMassScale, MassScaled};
pub use model::{DynamicsModel, Mcgt};
pub use newton_euler::{DynamicNewtonEuler, NewtonEuler, NewtonEulerError};
