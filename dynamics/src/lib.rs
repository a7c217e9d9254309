//! `dynamics`: rigid-body dynamics of serial arms behind one trait, [`DynamicsModel`].
//!
//! Two paths implement it: closed-form models generated at build time from `robots/*`
//! (the Table 1 arm is `Elbow3R`), and a generic recursive Newton–Euler path for any serial
//! chain ([`newton_euler`]: [`NewtonEuler`] for N known at compile time, `DynamicNewtonEuler`
//! for any description at run time). [`MassScaled`] scales either by a mass factor;
//! [`chain`] has the forward kinematics and geometric Jacobians of any chain.
//!
//! Without its default feature `std` the crate is `#![no_std]` and needs no allocator: the
//! trait, [`trig`], [`math`], the generated models and [`NewtonEuler`] built from a plain
//! [`Chain`] value, what a controller links. With it: robot descriptions
//! (`dynamics::description`, `dynamics::robots`), `NewtonEuler::new(&description)` and the
//! `faer`-based `DynamicNewtonEuler`.
#![cfg_attr(not(feature = "std"), no_std)]

// Generated models name this crate `::dynamics`, here as in a user's crate.
extern crate self as dynamics;

// The table's macros (`output_type!`) are used by the modules after it.
#[macro_use]
pub mod function;
pub mod chain;
pub mod derived;
pub mod generated;
pub mod hint;
pub mod kernel;
pub mod lanes;
pub mod linalg;
pub mod mass_scaled;
pub mod math;
pub mod model;
pub mod newton_euler;
pub use dynamics_shared::{friction, number};
#[cfg(feature = "std")]
pub mod robots;
pub mod trig;

pub use chain::Chain;
#[cfg(feature = "std")]
pub use dynamics_gen::description;
pub use generated::Elbow3R;
pub use mass_scaled::{InvalidMassScale, MassScaled};
pub use model::{DynamicsModel, ForwardDynamicsDerivatives, InverseDynamicsDerivatives, Mcgt};
pub use newton_euler::NewtonEuler;
#[cfg(feature = "std")]
pub use newton_euler::{DynamicNewtonEuler, NewtonEulerError};
