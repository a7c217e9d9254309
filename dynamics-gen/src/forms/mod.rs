//! The forms of each emitted function and the choice between them.
//!
//! Every quantity has several sources: its closed form (from [`crate::derive`], when the
//! derivation stayed within its budget), a recursive algorithm (from [`crate::recursive`]),
//! or other quantities of the same state (T from M, β from C and g, ...). A function's
//! candidates are the combinations of sources of what it returns (`candidates`); each is
//! built into its own DAG (`build`) — closed and recursive parts side by side, sharing the
//! sines and cosines and every common subexpression — and the one with the fewest live
//! operations kept (`choose`). Its [`Form`] is written into the generated file's header.

mod build;
mod candidates;
mod choose;
mod closed;

use std::fmt;

use crate::function::FunctionKind;
use crate::recursive::{ChainModel, NewtonEulerForm};
use crate::symbolic::Symbols;

pub use closed::ClosedForms;

/// Where M comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mass {
    /// The closed form.
    Closed,
    /// The composite-rigid-body algorithm.
    Recursive,
}

/// Where C comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coriolis {
    /// The closed form (Christoffel symbols of M).
    Closed,
    /// The O(n²) recursion.
    Recursive,
}

/// Where g comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gravity {
    /// The closed form ∂U/∂q.
    Closed,
    /// Newton–Euler with q̇ = q̈ = 0.
    Recursive,
    /// The composite inertias of M.
    Composite,
}

/// Where T comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinetic {
    /// The closed form.
    Closed,
    /// ½ q̇ᵀ M q̇.
    FromMass(Mass),
    /// ½ Σ Vᵢ · Iᵢ Vᵢ.
    Recursive,
}

/// Where p (and the momenta β needs) come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Momenta {
    /// The closed form.
    Closed,
    /// M q̇ (or, for β, Cᵀ q̇).
    FromMatrix,
    /// Subtree momenta summed backward.
    Recursive,
    /// Subtree momenta from M's and C's composites.
    Composite,
}

/// Where the derivatives take ∂τ/∂q̇ from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocityDerivative {
    /// Forward mode on τ's program, one pass per q̇ⱼ.
    Forward,
    /// 2 C(q, q̇): C q̇ = Σ_jk Γ_ijk q̇_j q̇_k with the Christoffel symbols Γ symmetric in j, k,
    /// so ∂(C q̇)/∂q̇ = 2C; M q̈ and g do not depend on q̇.
    Coriolis,
}

/// The sources of one candidate: each field is used by the functions that need it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Form {
    mass: Mass,
    coriolis: Coriolis,
    gravity: Gravity,
    kinetic: Kinetic,
    /// U: closed (`true`) or from the composite first moment.
    potential_closed: bool,
    momenta: Momenta,
    /// C q̇ + g (and τ) by Newton–Euler rather than from C and g (and M).
    newton_euler: bool,
    /// How Newton–Euler carries the motions and writes the inertial forces.
    newton_euler_form: NewtonEulerForm,
    /// Where the derivatives take ∂τ/∂q̇ from (the source of C in `coriolis`).
    velocity_derivative: VelocityDerivative,
    kind: FunctionKind,
}

impl Form {
    /// The function it is a form of.
    pub fn kind(&self) -> FunctionKind {
        self.kind
    }

    /// Whether nothing of it is a closed form.
    pub fn is_recursive(&self) -> bool {
        let mass = self.mass != Mass::Closed;
        let coriolis = self.coriolis != Coriolis::Closed;
        let gravity = self.gravity != Gravity::Closed;
        let kinetic = match self.kinetic {
            Kinetic::Closed => false,
            Kinetic::FromMass(m) => m != Mass::Closed,
            Kinetic::Recursive => true,
        };
        match self.kind {
            FunctionKind::MassMatrix | FunctionKind::MassMatrixInverse => mass,
            FunctionKind::ForwardDynamics | FunctionKind::ForwardDynamicsDerivatives
                if self.newton_euler =>
            {
                mass
            }
            FunctionKind::ForwardDynamics | FunctionKind::ForwardDynamicsDerivatives => {
                mass && coriolis && gravity
            }
            FunctionKind::CoriolisMatrix => coriolis,
            FunctionKind::Gravity => gravity,
            FunctionKind::KineticEnergy => kinetic,
            FunctionKind::PotentialEnergy => !self.potential_closed,
            FunctionKind::Momentum => match self.momenta {
                Momenta::Closed => false,
                Momenta::FromMatrix => mass,
                Momenta::Recursive | Momenta::Composite => true,
            },
            FunctionKind::Beta => match self.momenta {
                Momenta::Closed => false,
                Momenta::FromMatrix => coriolis && gravity,
                Momenta::Recursive | Momenta::Composite => gravity,
            },
            FunctionKind::Nle
            | FunctionKind::InverseDynamics
            | FunctionKind::InverseDynamicsDerivatives
                if self.newton_euler =>
            {
                true
            }
            FunctionKind::Nle => coriolis && gravity,
            FunctionKind::InverseDynamics | FunctionKind::InverseDynamicsDerivatives => {
                mass && coriolis && gravity
            }
            FunctionKind::Mcgt => mass && coriolis && gravity && kinetic,
            FunctionKind::Friction | FunctionKind::FrictionSlope | FunctionKind::Armature => true,
        }
    }
}

impl fmt::Display for Form {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let source = |closed: bool| if closed { "closed" } else { "recursive" };
        let mass = |m: Mass| source(m == Mass::Closed);
        let gravity = |g: Gravity| match g {
            Gravity::Closed => "closed",
            Gravity::Recursive => "recursive",
            Gravity::Composite => "from M's composites",
        };
        let c = source(self.coriolis == Coriolis::Closed);
        let kinetic = match self.kinetic {
            Kinetic::Closed => "closed".to_owned(),
            Kinetic::FromMass(m) => format!("½q̇ᵀMq̇ (M {})", mass(m)),
            Kinetic::Recursive => "recursive".to_owned(),
        };
        match self.kind {
            FunctionKind::Friction => f.write_str("the joints' friction"),
            FunctionKind::FrictionSlope => f.write_str("the slope of the joints' friction"),
            FunctionKind::InverseDynamicsDerivatives | FunctionKind::ForwardDynamicsDerivatives => {
                let of = Form {
                    kind: match self.kind {
                        FunctionKind::InverseDynamicsDerivatives => FunctionKind::InverseDynamics,
                        _ => FunctionKind::ForwardDynamics,
                    },
                    ..*self
                };
                let c = source(self.coriolis == Coriolis::Closed);
                match self.velocity_derivative {
                    VelocityDerivative::Forward => {
                        write!(f, "differentiated forward on the DAG of: {of}")
                    }
                    VelocityDerivative::Coriolis => write!(
                        f,
                        "∂/∂q differentiated forward, ∂τ/∂q̇ = 2C (C {c}), on the DAG of: {of}"
                    ),
                }
            }
            FunctionKind::Armature => f.write_str("the joints' armature"),
            FunctionKind::MassMatrix => f.write_str(mass(self.mass)),
            FunctionKind::MassMatrixInverse => {
                write!(f, "M = LDLᵀ inverted (M {})", mass(self.mass))
            }
            FunctionKind::ForwardDynamics => {
                let nle = Form {
                    kind: FunctionKind::Nle,
                    ..*self
                };
                write!(
                    f,
                    "M = LDLᵀ solved for τ − τ_F − n (M {}, n {nle})",
                    mass(self.mass)
                )
            }
            FunctionKind::CoriolisMatrix => f.write_str(c),
            FunctionKind::Gravity => f.write_str(gravity(self.gravity)),
            FunctionKind::KineticEnergy => f.write_str(&kinetic),
            FunctionKind::PotentialEnergy => f.write_str(source(self.potential_closed)),
            FunctionKind::Momentum => match self.momenta {
                Momenta::FromMatrix => write!(f, "Mq̇ (M {})", mass(self.mass)),
                m => f.write_str(momenta(m)),
            },
            FunctionKind::Beta => match self.momenta {
                Momenta::Closed => f.write_str("closed"),
                Momenta::FromMatrix => {
                    write!(f, "g − Cᵀq̇ (C {c}, g {})", gravity(self.gravity))
                }
                m => write!(f, "g − Cᵀq̇ ({}, g {})", momenta(m), gravity(self.gravity)),
            },
            FunctionKind::Nle | FunctionKind::InverseDynamics if self.newton_euler => {
                f.write_str(match self.newton_euler_form {
                    NewtonEulerForm::Spatial => "recursive",
                    NewtonEulerForm::Centroidal => "recursive, forces at the centres of mass",
                    NewtonEulerForm::Classical => "recursive, classical accelerations",
                    NewtonEulerForm::ClassicalMomentsFromU => {
                        "recursive, classical accelerations, moments from U"
                    }
                })
            }
            FunctionKind::Nle => write!(f, "Cq̇ + g (C {c}, g {})", gravity(self.gravity)),
            FunctionKind::InverseDynamics => write!(
                f,
                "Mq̈ + Cq̇ + g (M {}, C {c}, g {})",
                mass(self.mass),
                gravity(self.gravity)
            ),
            FunctionKind::Mcgt => write!(
                f,
                "M {}, C {c}, g {}, T {kinetic}",
                mass(self.mass),
                gravity(self.gravity)
            ),
        }
    }
}

fn momenta(m: Momenta) -> &'static str {
    match m {
        Momenta::Closed => "closed",
        Momenta::FromMatrix => "from the matrices",
        Momenta::Recursive => "recursive subtree momenta",
        Momenta::Composite => "subtree momenta from the composites",
    }
}

/// Everything a function's candidates are made of.
pub struct Forms<'a> {
    n: usize,
    symbols: &'a Symbols,
    closed: &'a ClosedForms,
    model: &'a ChainModel,
}

impl<'a> Forms<'a> {
    /// The forms of a robot with `closed` forms over `symbols` and the recursive `model`.
    pub fn new(symbols: &'a Symbols, closed: &'a ClosedForms, model: &'a ChainModel) -> Self {
        Forms {
            n: model.dof(),
            symbols,
            closed,
            model,
        }
    }
}
