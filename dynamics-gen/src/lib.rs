//! `dynamics-gen`: derives the closed-form rigid-body dynamics of a serial arm from its
//! description and emits them as flattened, allocation-free Rust.
//!
//! Pipeline, one stage a module: [`description`] (parse and validate a robot description)
//! → derivation → simplification and common-subexpression sharing → emission.

pub mod description;

pub use description::{
    Angle, Axis, DescriptionError, Inertia, Joint, JointKind, Link, RobotDescription,
};
