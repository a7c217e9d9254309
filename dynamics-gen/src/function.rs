//! The functions a model emits: their signatures ([`FunctionKind`]), what they return
//! ([`Outputs`]), and one straight-line program each ([`Function`]) with its live operation
//! count and an interpreter of exactly the emitted operations.

#![allow(non_snake_case)]

use std::collections::BTreeMap;
use std::fmt;

use crate::fuse::{Operand, Rounding, multiply_adds};
use crate::ir::{Dag, Input, Node, NodeId, Value};
use crate::lanes::LanePlan;
use crate::symbolic::{AngleId, AngleKind, Symbols};

/// The values a generated function returns, in the shape of its Rust return type.
#[derive(Debug, Clone, PartialEq)]
pub enum Outputs {
    /// `[[f64; N]; N]`, by rows.
    Matrix(Vec<Vec<Value>>),
    /// `[f64; N]`.
    Vector(Vec<Value>),
    /// `f64`.
    Scalar(Value),
    /// `Mcgt { m, c, g, t }`.
    Mcgt {
        /// M by rows.
        m: Vec<Vec<Value>>,
        /// C by rows.
        c: Vec<Vec<Value>>,
        /// g.
        g: Vec<Value>,
        /// T.
        t: Value,
    },
}

impl Outputs {
    /// Every output value, in emission order.
    pub fn values(&self) -> Vec<Value> {
        match self {
            Outputs::Matrix(m) => m.iter().flatten().copied().collect(),
            Outputs::Vector(v) => v.clone(),
            Outputs::Scalar(s) => vec![*s],
            Outputs::Mcgt { m, c, g, t } => m
                .iter()
                .flatten()
                .chain(c.iter().flatten())
                .chain(g)
                .copied()
                .chain(std::iter::once(*t))
                .collect(),
        }
    }
}

/// The functions of `dynamics::DynamicsModel`-style models, in emission order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FunctionKind {
    /// M(q).
    MassMatrix,
    /// C(q, q̇).
    CoriolisMatrix,
    /// g(q).
    Gravity,
    /// T(q, q̇).
    KineticEnergy,
    /// U(q).
    PotentialEnergy,
    /// p = M q̇.
    Momentum,
    /// β = g − Cᵀ q̇.
    Beta,
    /// C q̇ + g.
    Nle,
    /// τ = M q̈ + C q̇ + g.
    InverseDynamics,
    /// M, C, g and T together.
    Mcgt,
}

impl FunctionKind {
    /// All of them, in emission order.
    pub const ALL: [FunctionKind; 10] = [
        FunctionKind::MassMatrix,
        FunctionKind::CoriolisMatrix,
        FunctionKind::Gravity,
        FunctionKind::KineticEnergy,
        FunctionKind::PotentialEnergy,
        FunctionKind::Momentum,
        FunctionKind::Beta,
        FunctionKind::Nle,
        FunctionKind::InverseDynamics,
        FunctionKind::Mcgt,
    ];

    /// The trait method's name.
    pub fn name(self) -> &'static str {
        match self {
            FunctionKind::MassMatrix => "mass_matrix",
            FunctionKind::CoriolisMatrix => "coriolis_matrix",
            FunctionKind::Gravity => "gravity",
            FunctionKind::KineticEnergy => "kinetic_energy",
            FunctionKind::PotentialEnergy => "potential_energy",
            FunctionKind::Momentum => "momentum",
            FunctionKind::Beta => "beta",
            FunctionKind::Nle => "nle",
            FunctionKind::InverseDynamics => "inverse_dynamics",
            FunctionKind::Mcgt => "mcgt",
        }
    }

    /// Whether the function takes `qd`.
    pub fn takes_velocity(self) -> bool {
        !matches!(
            self,
            FunctionKind::MassMatrix | FunctionKind::Gravity | FunctionKind::PotentialEnergy
        )
    }

    /// Whether the function takes `qdd`.
    pub fn takes_acceleration(self) -> bool {
        self == FunctionKind::InverseDynamics
    }

    /// Whether the emitted output entries pass through `dynamics::hint::opaque`, so that LLVM's
    /// vectorizer does not pack their stores. Measured faster for M and the vectors (most for
    /// C q̇ + g and τ); for C and `mcgt` it did not pay across the two industrial arms.
    pub fn has_opaque_outputs(self) -> bool {
        matches!(
            self,
            FunctionKind::MassMatrix
                | FunctionKind::Gravity
                | FunctionKind::Momentum
                | FunctionKind::Beta
                | FunctionKind::Nle
                | FunctionKind::InverseDynamics
        )
    }
}

impl fmt::Display for FunctionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Operation counts of one function.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// `sin_cos` calls (one per joint angle that occurs).
    pub sin_cos: usize,
}

impl OpCount {
    /// Additions plus multiplications.
    pub fn flops(&self) -> usize {
        self.adds + self.muls
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} adds, {} muls, {} sin_cos",
            self.adds, self.muls, self.sin_cos
        )
    }
}

/// One generated function as a straight-line program.
#[derive(Debug, Clone)]
pub struct Function {
    /// Which function.
    pub kind: FunctionKind,
    /// Its DAG.
    pub dag: Dag,
    /// What it returns.
    pub outputs: Outputs,
    /// Names of nodes that stand for a variable (`s23`, `c23`), by node.
    pub labels: std::collections::BTreeMap<NodeId, String>,
    /// Pairs of nodes computed by the same operations, which the emitter may write as one
    /// two-lane value ([`crate::recursive::Tracer::lane_pairs`]).
    pub lanes: Vec<(NodeId, NodeId)>,
}

impl Function {
    /// How many times each node (by index) is an operand of a live node (`live`) or an output.
    pub fn uses(&self, live: &[NodeId]) -> Vec<usize> {
        let mut uses = vec![0usize; self.dag.len()];
        for &id in live {
            if let Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) = self.dag.node(id) {
                uses[a as usize] += 1;
                uses[b as usize] += 1;
            }
        }
        for v in self.outputs.values() {
            uses[v.node as usize] += 1;
        }
        uses
    }

    /// The live nodes (reachable from the outputs), in dependency order.
    pub fn live(&self) -> Vec<NodeId> {
        let mut live = vec![false; self.dag.len()];
        let mut stack: Vec<NodeId> = self.outputs.values().iter().map(|v| v.node).collect();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut live[id as usize], true) {
                continue;
            }
            if let Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) = self.dag.node(id) {
                stack.extend([a, b]);
            }
        }
        (0..self.dag.len() as NodeId)
            .filter(|&id| live[id as usize])
            .collect()
    }

    /// Its operation count (the `+ offset` of a joint with an inexact offset counts as an add).
    pub fn op_count(&self, symbols: &Symbols) -> OpCount {
        let mut count = OpCount::default();
        let mut angles = Vec::new();
        for id in self.live() {
            match self.dag.node(id) {
                Node::Add(..) | Node::Sub(..) => count.adds += 1,
                Node::Mul(..) => count.muls += 1,
                Node::Trig { angle, .. } => angles.push(angle),
                Node::Const(_) | Node::Input(_) => {}
            }
        }
        angles.sort_unstable();
        angles.dedup();
        count.sin_cos = angles.len();
        count.adds += angles
            .iter()
            .filter(|&&a| matches!(symbols.angle(a).kind, AngleKind::Joint { offset, .. } if offset != 0.0))
            .count();
        count
    }

    /// Runs the program in `f64` (with `std`'s `sin_cos`): exactly the operations that are
    /// emitted, each rounded separately, for checking the lowering against other models.
    pub fn eval(&self, symbols: &Symbols, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        self.eval_with(symbols, q, qd, qdd, f64::sin_cos, Rounding::Separate)
    }

    /// As [`Function::eval`], with the sines and cosines of `sin_cos` and the emitted
    /// multiply–adds ([`crate::fuse`]) rounded as `rounding` says: with the `sin_cos` and the
    /// kernel the emitted code runs, the results are those of the emitted code, bit for bit.
    pub fn eval_with(
        &self,
        symbols: &Symbols,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        sin_cos: impl Fn(f64) -> (f64, f64),
        rounding: Rounding,
    ) -> Vec<f64> {
        let live = self.live();
        let fused: BTreeMap<NodeId, Operand> = match rounding {
            Rounding::Separate => BTreeMap::new(),
            Rounding::Fused => multiply_adds(self, &live, &LanePlan::new(self, &live)),
        };
        let mut values = vec![0.0_f64; self.dag.len()];
        for id in live {
            let v = |n: NodeId| values[n as usize];
            let node = self.dag.node(id);
            values[id as usize] = match (node, fused.get(&id)) {
                (Node::Add(a, b) | Node::Sub(a, b), Some(&which)) => {
                    let (product, other) = match which {
                        Operand::First => (a, b),
                        Operand::Second => (b, a),
                    };
                    let Node::Mul(x, y) = self.dag.node(product) else {
                        unreachable!("a fused operand is a product")
                    };
                    match (node, which) {
                        (Node::Sub(..), Operand::Second) => (-v(x)).mul_add(v(y), v(other)),
                        (Node::Sub(..), Operand::First) => v(x).mul_add(v(y), -v(other)),
                        _ => v(x).mul_add(v(y), v(other)),
                    }
                }
                (Node::Const(bits), _) => f64::from_bits(bits),
                (Node::Input(Input::Q(i)), _) => q[i],
                (Node::Input(Input::Qd(i)), _) => qd[i],
                (Node::Input(Input::Qdd(i)), _) => qdd[i],
                (Node::Trig { angle, cos }, _) => {
                    let (s, c) = sin_cos(joint_angle_value(symbols, angle, q));
                    if cos { c } else { s }
                }
                (Node::Add(a, b), None) => v(a) + v(b),
                (Node::Sub(a, b), None) => v(a) - v(b),
                (Node::Mul(a, b), _) => v(a) * v(b),
            };
        }
        self.outputs
            .values()
            .iter()
            .map(|o| {
                if o.neg {
                    -values[o.node as usize]
                } else {
                    values[o.node as usize]
                }
            })
            .collect()
    }
}

/// θ = q + offset of a joint angle.
fn joint_angle_value(symbols: &Symbols, angle: AngleId, q: &[f64]) -> f64 {
    match symbols.angle(angle).kind {
        AngleKind::Joint { joint, offset } => {
            if offset == 0.0 {
                q[joint]
            } else {
                q[joint] + offset
            }
        }
        _ => unreachable!("trig nodes are joint angles"),
    }
}
