//! The generic path: the dynamics of any serial chain (revolute and prismatic joints) computed
//! numerically by recursions over the links, for any description.
//!
//! | quantity | algorithm | cost |
//! |---|---|---|
//! | τ = M q̈ + C q̇ + g | recursive Newton–Euler (`rnea`) | O(n) |
//! | M q̈ + C v + g | modified Newton–Euler, De Luca & Ferrajoli 2009, Christoffel-consistent (`modified`) | O(n) |
//! | M | composite rigid bodies (`crba`) | O(n²) |
//! | C, the Christoffel factorization | composite inertias and their rates, Echeandia & Wensing 2021 (`coriolis`) | O(n²) |
//! | g | Newton–Euler with q̇ = q̈ = 0 | O(n) |
//! | T, U | one pass over the links (`energy`) | O(n) |
//! | p = M q̇, β = g − Cᵀ q̇ | composite momenta (`momentum`) | O(n) |
//! | q̈ of M q̈ = τ − τ_F − C q̇ − g | articulated bodies, Featherstone 1983 (`aba`) | O(n) |
//! | M⁻¹ | articulated bodies on unit torques (`aba`) | O(n²) |
//! | ∂τ/∂q, ∂τ/∂q̇ | Newton–Euler differentiated, Carpentier & Mansard 2018 (`derivatives`) | O(n²) |
//! | ∂q̈/∂q, ∂q̈/∂q̇ | −M⁻¹ times those at q̈ (`dynamics::derived`) | O(n³) |
//!
//! Every recursion works in spatial vectors (`spatial`) of the base frame at the base
//! origin: `kinematics` expresses each joint axis s_i and each link inertia I_i there once
//! per configuration; the recursions then only add, cross and project, with no frame changes.
//! The chain is [`crate::chain`]'s: each joint a constant placement, then a rotation about
//! or translation along its axis; U = −Σ m_i g₀·c_i, zero with every centre of mass at the
//! base origin's height.
//!
//! Two front ends share these functions, which work on slices with caller-provided
//! workspace: [`NewtonEuler<N>`] on stack arrays (implements
//! [`DynamicsModel`](crate::DynamicsModel), never allocates) and [`DynamicNewtonEuler`] with
//! `faer` matrices for any n.

mod aba;
mod coriolis;
mod crba;
mod derivatives;
mod drive;
#[cfg(feature = "std")]
mod dynamic;
mod energy;
mod fixed;
mod kinematics;
mod modified;
mod momentum;
mod rnea;
mod spatial;

#[cfg(feature = "std")]
pub use dynamic::{DynamicNewtonEuler, Evaluation, ForwardDerivatives, InverseDerivatives};
pub use fixed::NewtonEuler;

/// Why a Newton–Euler model could not be built or evaluated.
#[cfg(feature = "std")]
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NewtonEulerError {
    /// The description has a different number of joints than the model's N.
    #[error("robot `{robot}` has {found} joints, but this model is built for {expected}")]
    JointCount {
        /// The robot's name.
        robot: String,
        /// The model's number of joints N.
        expected: usize,
        /// The description's number of joints.
        found: usize,
    },
    /// An argument has a different length than the robot's number of joints.
    #[error("`{argument}` has {found} values, but robot `{robot}` has {expected} joints")]
    Length {
        /// The robot's name.
        robot: String,
        /// The argument, e.g. `qd`.
        argument: &'static str,
        /// The robot's number of joints.
        expected: usize,
        /// The argument's length.
        found: usize,
    },
}
