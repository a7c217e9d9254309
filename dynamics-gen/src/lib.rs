//! `dynamics-gen`: derives the closed-form rigid-body dynamics of a serial arm from its
//! description at build time and emits them as flattened, allocation-free Rust.
//!
//! # Using it for your own arm
//!
//! Put the description (the TOML format of [`description`], e.g. `robots/my_arm.toml`) in
//! your crate, depend on `dynamics` and, as a build-dependency, on `dynamics-gen`, and call
//! [`generate`] from `build.rs`:
//!
//! ```no_run
//! // build.rs
//! fn main() {
//!     let out_dir = std::env::var_os("OUT_DIR").unwrap();
//!     println!("cargo:rerun-if-changed=robots/my_arm.toml");
//!     if let Err(e) = dynamics_gen::generate("robots/my_arm.toml", &out_dir) {
//!         eprintln!("error: {e}"); // names the file and the key
//!         std::process::exit(1);
//!     }
//! }
//! ```
//!
//! and include the result, which defines `MyArm: dynamics::DynamicsModel<N>`:
//!
//! ```ignore
//! mod my_arm {
//!     include!(concat!(env!("OUT_DIR"), "/my_arm.rs"));
//! }
//! use dynamics::DynamicsModel;
//! let m = my_arm::MyArm.mass_matrix(&[0.0; 3]);
//! ```
//!
//! The same call works anywhere; here on a one-link pendulum written on the spot:
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("dynamics-gen-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let description = dir.join("pendulum.toml");
//! std::fs::write(&description, r#"
//!     gravity = [0.0, -9.81, 0.0]
//!     [[joint]]
//!     kind = "revolute"
//!     a = 0.5
//!     alpha = 0
//!     d = 0.0
//!     [joint.link]
//!     mass = 2.0
//!     com = [-0.25, 0.0, 0.0]
//!     cylinder = { length = 0.5, radius = 0.02, axis = "x" }
//! "#)?;
//! let report = dynamics_gen::generate(&description, &dir)?;
//! assert_eq!(report.type_name, "Pendulum");
//! let source = std::fs::read_to_string(dir.join("pendulum.rs"))?;
//! assert!(source.contains("impl ::dynamics::DynamicsModel<1> for Pendulum"));
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Set `SYMDYN_GENERATED_DIR=some/folder` while building to get a copy of every generated
//! file there.
//!
//! # How it works
//!
//! The pipeline has one stage a module (all private: the API is [`generate`] and the
//! description format; `docs/generator.md` has the details):
//!
//! 1. [`description`]: parse and validate the description (a DH table, a URDF, a URDF
//!    wrapper) into the general chain of [`description::chain`].
//! 2. `derive`: link kinematics, Jacobians, M, U, g, the Christoffel-symbol C, T, p and β,
//!    all as exact polynomials (`symbolic`) in sᵢ, cᵢ of the revolute joints, qᵢ of the
//!    prismatic ones and q̇ᵢ, with big-rational coefficients taken from the shortest decimal
//!    of each constant (0.4 is 2/5). Reducing sᵢ² → 1 − cᵢ² after every product keeps each
//!    polynomial in a canonical normal form, so cancellation is exact: a π/2 twist folds to
//!    0 and 1, a zero inertia entry produces no term, and Ṁ − C − Cᵀ is identically zero.
//! 3. `simplify`: every polynomial is also rewritten over the cumulative angles of each run
//!    of parallel revolute joints (θ₂, θ₂ + θ₃), a second canonical form, and the shorter
//!    one kept; coefficients become `f64`, and a multivariate Horner scheme factors it.
//! 4. `recursive`: the Newton–Euler, composite-rigid-body and Coriolis recursions traced once
//!    over symbols into the same kind of DAG.
//! 5. `forms` and `lower`: per function, every combination of closed and recursive sources
//!    built into one hash-consed DAG with signed references (common subexpressions computed
//!    once, negations folded into subtractions, factors 0 and ±1 gone), and the one with the
//!    fewest live operations kept.
//! 6. `program`: how the chosen function is written, decided once: its pairs of operations in
//!    two SIMD lanes (`lanes`) and its products fused into multiply–adds (`fuse`), read by the
//!    emitter and by the interpreter that the tests check the emitted code against.
//! 7. `emit`: `quote!` tokens, checked by `syn`, printed by `prettyplease`, behind an
//!    `// @generated` header with the op counts. Sines and cosines are computed only for
//!    the angles that occur, four or two at a time (`dynamics::trig::sin_cos4`, `sin_cos2`);
//!    each function is a `dynamics::kernel::Program` generic over how a multiply–add rounds,
//!    run with FMA where the CPU has it.
//!
//! Without its default feature `codegen` the crate is only the description format (what a
//! runtime crate needs): no syn, quote, prettyplease or big integers to compile.

#![allow(
    clippy::needless_doctest_main,
    reason = "the first example is a build script, whose `main` is the point"
)]

pub mod description;

#[cfg(feature = "codegen")]
mod derive;
#[cfg(feature = "codegen")]
mod differentiate;
#[cfg(feature = "codegen")]
mod emit;
#[cfg(feature = "codegen")]
mod forms;
#[cfg(feature = "codegen")]
mod function;
#[cfg(feature = "codegen")]
mod fuse;
#[cfg(feature = "codegen")]
mod generate;
#[cfg(feature = "codegen")]
mod interpret;
#[cfg(feature = "codegen")]
mod ir;
#[cfg(feature = "codegen")]
mod lanes;
#[cfg(feature = "codegen")]
mod lower;
#[cfg(feature = "codegen")]
mod program;
#[cfg(feature = "codegen")]
mod recursive;
#[cfg(feature = "codegen")]
mod simplify;
#[cfg(feature = "codegen")]
mod symbolic;

pub use description::{
    Angle, Axis, DescriptionError, Inertia, Inertial, Joint, JointKind, Link, Motion, Placement,
    RobotDescription, Step,
};
#[cfg(feature = "codegen")]
pub use function::{FunctionKind, OpCount};
#[cfg(feature = "codegen")]
pub use generate::{
    Error, FunctionReport, GENERATED_DIR_ENV, Generated, Report, generate, generate_registry,
    generate_source,
};

/// The pipeline's stages, for the workspace's own tests and benches: not an API, and not
/// stable.
#[cfg(feature = "codegen")]
#[doc(hidden)]
pub mod internals {
    pub use crate::derive::{Budget, DeriveError, Derived, derive, joint_symbols};
    pub use crate::forms::{ClosedForms, Form, Forms};
    pub use crate::function::{Function, Outputs};
    pub use crate::generate::{Pipeline, pipeline, pipeline_within};
    pub use crate::interpret::{Arithmetic, Rounding, interpret};
    pub use crate::program::Program;
    pub use crate::recursive::ChainModel;
    pub use crate::simplify::{Simplifier, factor, numeric};
    pub use crate::symbolic::rational::ratio;
    pub use crate::symbolic::{AngleKind, Poly, Symbols, VarKind};
}
