//! The functions a model emits: which one ([`FunctionKind`]), what it returns ([`Outputs`]),
//! and one straight-line program each ([`Function`]) with its live operation count.

mod kind;

use std::fmt;

use crate::ir::{Dag, Node, NodeId, Value};
use crate::symbolic::{AngleKind, Symbols};

pub use kind::FunctionKind;
pub(crate) use kind::{Argument, Shape};

/// The values a generated function returns, in the shape of its Rust return type.
#[derive(Debug, Clone, PartialEq)]
pub enum Outputs {
    /// `f64`.
    Scalar(Value),
    /// `[f64; N]`.
    Vector(Vec<Value>),
    /// `[[f64; N]; N]`, by rows.
    Matrix(Vec<Vec<Value>>),
    /// A struct's fields, in the order of its `Shape::Struct`.
    Struct(Vec<Outputs>),
}

impl Outputs {
    /// Every output value, in emission order.
    pub fn values(&self) -> Vec<Value> {
        let mut values = Vec::new();
        self.push_values(&mut values);
        values
    }

    fn push_values(&self, values: &mut Vec<Value>) {
        match self {
            Outputs::Scalar(s) => values.push(*s),
            Outputs::Vector(v) => values.extend(v),
            Outputs::Matrix(m) => values.extend(m.iter().flatten()),
            Outputs::Struct(fields) => fields.iter().for_each(|f| f.push_values(values)),
        }
    }

    /// Whether these are the outputs of a function of `shape` on `n` joints.
    pub(crate) fn has_shape(&self, shape: Shape, n: usize) -> bool {
        match (self, shape) {
            (Outputs::Scalar(_), Shape::Scalar) => true,
            (Outputs::Vector(v), Shape::Vector) => v.len() == n,
            (Outputs::Matrix(m), Shape::Matrix) => {
                m.len() == n && m.iter().all(|row| row.len() == n)
            }
            (Outputs::Struct(fields), Shape::Struct(s)) => {
                fields.len() == s.fields.len()
                    && fields
                        .iter()
                        .zip(s.fields)
                        .all(|(f, &(_, shape))| f.has_shape(shape, n))
            }
            _ => false,
        }
    }
}

/// Operation counts of one function.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions (and two for a clamp of the friction model, a min and a
    /// max, or for its slope, a comparison and a choice).
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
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
        write!(f, "{} adds, {} muls, ", self.adds, self.muls)?;
        if self.divs > 0 {
            write!(f, "{} divs, ", self.divs)?;
        }
        write!(f, "{} sin_cos", self.sin_cos)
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
    /// two-lane value (the tracer's `lane_pairs`).
    pub lanes: Vec<(NodeId, NodeId)>,
}

impl Function {
    /// How many times each node (by index) is an operand of a live node (`live`) or an output.
    pub fn uses(&self, live: &[NodeId]) -> Vec<usize> {
        let mut uses = vec![0usize; self.dag.len()];
        for &id in live {
            for operand in self.dag.node(id).operands() {
                uses[operand as usize] += 1;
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
            stack.extend(self.dag.node(id).operands());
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
                Node::Div(..) => count.divs += 1,
                Node::Clamp(..) | Node::SignSlope(..) => count.adds += 2,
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
}
