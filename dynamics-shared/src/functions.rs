//! The table of dynamics functions: the one list from which the runtime's trait
//! (`dynamics::DynamicsModel`), its function types and kernels, the mass-scaled wrapper, and
//! the generator's function kinds and emitter names all come.
//!
//! [`dynamics_functions!`](crate::dynamics_functions) hands the table to a macro of the
//! caller's, which turns each entry into what that crate needs. Every such macro matches the
//! same grammar:
//!
//! ```text
//! structs {
//!     /// docs
//!     Name { /// docs
//!            field: shape, ... }
//! }
//! functions {
//!     /// docs
//!     method / Camel (argument, ...) -> shape [default, stores, masses];
//! }
//! ```
//!
//! - `method` is the trait method's name, `Camel` the name of its type (`dynamics::function`)
//!   and of the generator's function kind.
//! - Each argument is a `&[f64; N]` named for what it holds: `q` (joint positions \[rad or
//!   m\]), `qd` (velocities \[rad/s or m/s\]), `qdd` (accelerations \[rad/s² or m/s²\]),
//!   `tau` (joint torques or forces \[N·m or N\]); a function may take none (`armature ()`:
//!   a model's constant).
//! - A shape is `scalar` (`f64`), `vector` (`[f64; N]`), `matrix` (`[[f64; N]; N]`, by rows)
//!   or the name of one of the `structs` (each field a `scalar`, `vector` or `matrix`).
//! - `default` is `required` (every model implements it) or `derived` (the trait computes it
//!   from the required ones, by the function of the same name in `dynamics::derived`; a
//!   model may override it with a faster derivation).
//! - `stores` is `opaque` where the generated code passes each computed output entry through
//!   `dynamics::hint::opaque` (measured faster for these, by keeping the vectorizer from
//!   packing the stores) and `plain` elsewhere.
//! - `masses` is `inertial` for a function linear in the links' inertial parameters (its
//!   rigid-body part scales with them, as `dynamics::MassScaled` does; the armature's part
//!   does not), `nonlinear` for one that is not (M⁻¹, q̈: `MassScaled` computes them by their
//!   `derived` default from its scaled M, C, g) and `drive` for one of the joints' drives
//!   alone (friction, armature: no scaling).

//!
//! Adding a function is one entry here plus its derivations: its generic recursion
//! (`dynamics::NewtonEuler`, or a `derived` default), and its forms in the generator.
//! The order is the generated files' order.

/// Calls `$callback! { structs { … } functions { … } }` with the table of every dynamics
/// function (the grammar is in [the module's documentation](crate::functions)).
#[macro_export]
macro_rules! dynamics_functions {
    ($callback:ident) => {
        $callback! {
            structs {
                /// M(q), C(q, q̇), g(q) and T(q, q̇) of one state: the work of one detector
                /// cycle.
                Mcgt {
                    /// Inertia matrix M(q).
                    m: matrix,
                    /// Coriolis/centrifugal factorization C(q, q̇).
                    c: matrix,
                    /// Gravity torque g(q).
                    g: vector,
                    /// Kinetic energy T \[J\].
                    t: scalar,
                }
                /// The partial derivatives of the inverse dynamics τ(q, q̇, q̈) at one state,
                /// `[i][j]` = ∂τᵢ/∂xⱼ (∂τ/∂q̈ is M).
                InverseDynamicsDerivatives {
                    /// ∂τ/∂q \[N·m/rad, N/m, …\].
                    dtau_dq: matrix,
                    /// ∂τ/∂q̇ \[N·m·s/rad, …\].
                    dtau_dqd: matrix,
                }
                /// The partial derivatives of the forward dynamics q̈(q, q̇, τ) at one state,
                /// `[i][j]` = ∂q̈ᵢ/∂xⱼ, friction's included.
                ForwardDynamicsDerivatives {
                    /// ∂q̈/∂q \[1/s²\].
                    dqdd_dq: matrix,
                    /// ∂q̈/∂q̇ \[1/s\].
                    dqdd_dqd: matrix,
                    /// ∂q̈/∂τ = M⁻¹(q).
                    minv: matrix,
                }
            }
            functions {
                /// Inertia matrix M(q), symmetric positive definite, the joints' armature on its
                /// diagonal.
                mass_matrix / MassMatrix (q) -> matrix [required, opaque, inertial];
                /// The Coriolis/centrifugal matrix C(q, q̇) of the Christoffel symbols of M,
                /// c_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k, so that
                /// Ṁ = C + Cᵀ (paper eq. 4): the same matrix from every model (Pinocchio's
                /// `computeCoriolisMatrix` too).
                coriolis_matrix / CoriolisMatrix (q, qd) -> matrix [required, plain, inertial];
                /// Gravity torque g(q) = (∂U/∂q)ᵀ \[N·m or N\].
                gravity / Gravity (q) -> vector [required, opaque, inertial];
                /// Kinetic energy T = ½ q̇ᵀ M(q) q̇ \[J\] (paper eq. 7), the rotors' included.
                kinetic_energy / KineticEnergy (q, qd) -> scalar [required, plain, inertial];
                /// Potential energy U(q) of gravity \[J\] (paper eq. 7), zero with every
                /// link's centre of mass at the base origin's height.
                potential_energy / PotentialEnergy (q) -> scalar [required, plain, inertial];
                /// Generalized momentum p = M(q) q̇ (paper eq. 9).
                momentum / Momentum (q, qd) -> vector [derived, opaque, inertial];
                /// β(q, q̇) = g(q) − Cᵀ(q, q̇) q̇ \[N·m or N\] (paper eq. 14).
                beta / Beta (q, qd) -> vector [derived, opaque, inertial];
                /// The nonlinear effects n(q, q̇) = C(q, q̇) q̇ + g(q) \[N·m or N\]: the torque
                /// that holds the motion with zero acceleration (paper eq. 1 with q̈ = 0).
                nle / Nle (q, qd) -> vector [derived, opaque, inertial];
                /// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) \[N·m or N\] (paper eq. 1
                /// without friction and external torques; the armature's torque is in M q̈).
                inverse_dynamics / InverseDynamics (q, qd, qdd) -> vector [derived, opaque, inertial];
                /// M, C, g and T of one state together: the work of one detector cycle.
                mcgt / Mcgt (q, qd) -> Mcgt [derived, plain, inertial];
                /// The inverse of the inertia matrix, M⁻¹(q) = ∂q̈/∂τ, symmetric positive
                /// definite (non-finite where M is not positive definite).
                mass_matrix_inverse / MassMatrixInverse (q) -> matrix [derived, opaque, nonlinear];
                /// Forward dynamics q̈ \[rad/s² or m/s²\] for the drive torques `tau`: the
                /// solution of M(q) q̈ = τ − τ_F(q̇) − C(q, q̇) q̇ − g(q) (paper eq. 1 without
                /// external torques), so that `forward_dynamics(q, qd, inverse_dynamics(q, qd,
                /// qdd) + friction(qd)) = qdd`; non-finite where M is not positive definite.
                forward_dynamics / ForwardDynamics (q, qd, tau) -> vector [derived, opaque, nonlinear];
                /// ∂τ/∂q and ∂τ/∂q̇ of `inverse_dynamics` at (q, q̇, q̈). The default takes
                /// central differences (`dynamics::derived`); the generic and generated models
                /// compute them exactly.
                inverse_dynamics_derivatives / InverseDynamicsDerivatives (q, qd, qdd)
                    -> InverseDynamicsDerivatives [derived, plain, inertial];
                /// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹ of `forward_dynamics` at (q, q̇, τ): at
                /// q̈ = `forward_dynamics(q, qd, tau)`, ∂q̈/∂q = −M⁻¹ ∂τ/∂q and
                /// ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + ∂τ_F/∂q̇), with the smoothed slope of friction
                /// (`dynamics::friction::JointFriction::slope`).
                forward_dynamics_derivatives / ForwardDynamicsDerivatives (q, qd, tau)
                    -> ForwardDynamicsDerivatives [derived, plain, nonlinear];
                /// Joint friction τ_F(q̇) \[N·m or N\] (paper eq. 1), per joint
                /// F_v q̇ + F_c sat(q̇/ε) (`dynamics::friction`); zero for a frictionless arm.
                /// Not part of `inverse_dynamics`: the drive torque is `inverse_dynamics` plus
                /// this.
                friction / Friction (qd) -> vector [derived, plain, drive];
                /// The slope of each joint's friction, dτ_F/dq̇ \[N·m·s/rad or N·s/m\] (the
                /// diagonal of ∂τ_F/∂q̇): F_v + F_c/ε inside the smoothing band, F_v outside
                /// (`dynamics::friction::JointFriction::slope`); zero for a frictionless arm. A
                /// model that overrides `friction` overrides this too.
                friction_slope / FrictionSlope (qd) -> vector [derived, plain, drive];
                /// The joints' armature I_a \[kg·m² or kg\]: the reflected inertia of each
                /// motor's rotor, on M's diagonal (so in T, p, τ and `mcgt`, not in C, g or β);
                /// zero for an arm without.
                armature / Armature () -> vector [derived, plain, drive];
            }
        }
    };
}
