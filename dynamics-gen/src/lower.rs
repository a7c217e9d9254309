//! Lowering: factored closed forms → one straight-line program per emitted function.
//!
//! All outputs of one function go into one hash-consed DAG, so a subexpression that occurs
//! in several outputs (a Christoffel symbol shared by two entries of C, an entry of M reused
//! by T) is computed once. References carry a sign, so `x` and `−x` share a node and a
//! negation becomes a subtraction where it is used; constant 0 and ±1 factors fold away.
//! Each joint angle's sine and cosine come from one `sin_cos` call, emitted only when some
//! output uses them; the sines and cosines of angle sums follow by the addition theorems.
//! The op count of a function is the number of live operations of its DAG.

#![allow(non_snake_case)]

use std::collections::HashMap;
use std::fmt;
use std::rc::Rc;

use crate::derive::Derived;
use crate::simplify::{Factored, Simplifier};
use crate::symbolic::{AngleId, AngleKind, Symbols, Var, VarKind};

/// Index of a node in a [`Dag`].
pub type NodeId = u32;

/// A signed reference to a node: the node's value, negated when `neg`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Value {
    /// The node.
    pub node: NodeId,
    /// Whether the value is the node's negation.
    pub neg: bool,
}

/// A run-time input of a generated function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Input {
    /// `q[i]` (0-based).
    Q(usize),
    /// `qd[i]` (0-based).
    Qd(usize),
}

/// One operation. Operands of commutative operations are ordered; constants are positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A positive constant (its bits).
    Const(u64),
    /// An input.
    Input(Input),
    /// sin (`cos == false`) or cos of a joint angle, from one `sin_cos` call per angle.
    Trig {
        /// The joint angle ([`AngleKind::Joint`]).
        angle: AngleId,
        /// Cosine rather than sine.
        cos: bool,
    },
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a − b`.
    Sub(NodeId, NodeId),
    /// `a · b`.
    Mul(NodeId, NodeId),
}

/// A hash-consed expression DAG.
#[derive(Debug, Clone, Default)]
pub struct Dag {
    nodes: Vec<Node>,
    index: HashMap<Node, NodeId>,
}

impl Dag {
    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = self.nodes.len() as NodeId;
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The node `id`.
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id as usize]
    }

    /// Number of nodes (live or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the DAG is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn value(&self, v: Value) -> Option<f64> {
        match self.node(v.node) {
            Node::Const(bits) => Some(if v.neg {
                -f64::from_bits(bits)
            } else {
                f64::from_bits(bits)
            }),
            _ => None,
        }
    }

    /// A constant.
    pub fn constant(&mut self, c: f64) -> Value {
        let node = self.intern(Node::Const(c.abs().to_bits()));
        Value {
            node,
            neg: c.is_sign_negative() && c != 0.0,
        }
    }

    /// A leaf.
    pub fn leaf(&mut self, node: Node) -> Value {
        Value {
            node: self.intern(node),
            neg: false,
        }
    }

    /// `x + y` (rule `add_zero`: `x + 0 = x`; constants fold; `x + (−y) = x − y`).
    pub fn add(&mut self, x: Value, y: Value) -> Value {
        match (self.value(x), self.value(y)) {
            (Some(a), Some(b)) => return self.constant(a + b),
            (Some(0.0), None) => return y,
            (None, Some(0.0)) => return x,
            _ => {}
        }
        match (x.neg, y.neg) {
            (false, false) => self.commutative(x.node, y.node, false, Node::Add),
            (true, true) => self.commutative(x.node, y.node, true, Node::Add),
            (false, true) => self.difference(x.node, y.node),
            (true, false) => self.difference(y.node, x.node),
        }
    }

    /// `x − y`.
    pub fn sub(&mut self, x: Value, y: Value) -> Value {
        self.add(x, Value { neg: !y.neg, ..y })
    }

    /// `x · y` (rules `mul_zero`, `mul_one`: `x·0 = 0`, `x·(±1) = ±x`; constants fold).
    pub fn mul(&mut self, x: Value, y: Value) -> Value {
        let sign = x.neg != y.neg;
        match (self.value(x), self.value(y)) {
            (Some(a), Some(b)) => return self.constant(a * b),
            (Some(a), None) | (None, Some(a)) if a == 0.0 => return self.constant(0.0),
            (Some(a), None) if a.abs() == 1.0 => {
                return Value {
                    node: y.node,
                    neg: sign,
                };
            }
            (None, Some(b)) if b.abs() == 1.0 => {
                return Value {
                    node: x.node,
                    neg: sign,
                };
            }
            _ => {}
        }
        self.commutative(x.node, y.node, sign, Node::Mul)
    }

    fn commutative(
        &mut self,
        a: NodeId,
        b: NodeId,
        neg: bool,
        op: fn(NodeId, NodeId) -> Node,
    ) -> Value {
        let node = self.intern(op(a.min(b), a.max(b)));
        Value { node, neg }
    }

    /// `a − b` with the operands in canonical order (`b − a = −(a − b)`).
    fn difference(&mut self, a: NodeId, b: NodeId) -> Value {
        if a == b {
            return self.constant(0.0);
        }
        if a < b {
            Value {
                node: self.intern(Node::Sub(a, b)),
                neg: false,
            }
        } else {
            Value {
                node: self.intern(Node::Sub(b, a)),
                neg: true,
            }
        }
    }
}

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
    /// M, C, g and T together.
    Mcgt,
}

impl FunctionKind {
    /// All of them, in emission order.
    pub const ALL: [FunctionKind; 8] = [
        FunctionKind::MassMatrix,
        FunctionKind::CoriolisMatrix,
        FunctionKind::Gravity,
        FunctionKind::KineticEnergy,
        FunctionKind::PotentialEnergy,
        FunctionKind::Momentum,
        FunctionKind::Beta,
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
}

impl Function {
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
    /// emitted, for checking the lowering against other models.
    pub fn eval(&self, symbols: &Symbols, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let mut values = vec![0.0; self.dag.len()];
        for id in self.live() {
            let v = |n: NodeId| values[n as usize];
            values[id as usize] = match self.dag.node(id) {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input(Input::Q(i)) => q[i],
                Node::Input(Input::Qd(i)) => qd[i],
                Node::Trig { angle, cos } => {
                    let (s, c) = joint_angle_value(symbols, angle, q).sin_cos();
                    if cos { c } else { s }
                }
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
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

/// Lowers factored trees into one DAG.
struct Lowerer<'a> {
    symbols: &'a Symbols,
    dag: Dag,
    vars: HashMap<Var, Value>,
}

impl<'a> Lowerer<'a> {
    fn new(symbols: &'a Symbols) -> Lowerer<'a> {
        Lowerer {
            symbols,
            dag: Dag::default(),
            vars: HashMap::new(),
        }
    }

    fn var(&mut self, v: Var) -> Value {
        if let Some(&value) = self.vars.get(&v) {
            return value;
        }
        let value = match self.symbols.kind(v) {
            VarKind::Position(i) => self.dag.leaf(Node::Input(Input::Q(i))),
            VarKind::Velocity(i) => self.dag.leaf(Node::Input(Input::Qd(i))),
            VarKind::Sin(a) | VarKind::Cos(a) => {
                let cos = matches!(self.symbols.kind(v), VarKind::Cos(_));
                match &self.symbols.angle(a).kind {
                    AngleKind::Joint { .. } => self.dag.leaf(Node::Trig { angle: a, cos }),
                    AngleKind::Sum { terms } => self.angle_sum(terms, cos),
                    AngleKind::Constant { .. } => {
                        unreachable!("constant angles are folded into coefficients")
                    }
                }
            }
        };
        self.vars.insert(v, value);
        value
    }

    /// sin or cos of φ = φ' + σθ by the addition theorems (rule `angle_sum`), φ' the sum of
    /// all but the last term.
    fn angle_sum(&mut self, terms: &[(AngleId, i8)], cos: bool) -> Value {
        let (&(last, sign), head) = terms.split_last().expect("angle sums have terms");
        let prefix = if head.len() == 1 {
            head[0].0
        } else {
            self.symbols
                .angles()
                .iter()
                .position(|a| matches!(&a.kind, AngleKind::Sum { terms } if terms == head))
                .expect("every prefix of a run's sum is an angle too")
        };
        let (sp, cp) = (
            self.symbols.angle(prefix).sin,
            self.symbols.angle(prefix).cos,
        );
        let (st, ct) = (self.symbols.angle(last).sin, self.symbols.angle(last).cos);
        let (sp, cp, st, ct) = (self.var(sp), self.var(cp), self.var(st), self.var(ct));
        let st = if sign < 0 {
            Value { neg: !st.neg, ..st }
        } else {
            st
        };
        if cos {
            let a = self.dag.mul(cp, ct);
            let b = self.dag.mul(sp, st);
            self.dag.sub(a, b)
        } else {
            let a = self.dag.mul(sp, ct);
            let b = self.dag.mul(cp, st);
            self.dag.add(a, b)
        }
    }

    fn lower(&mut self, f: &Factored) -> Value {
        match f {
            Factored::Const(c) => self.dag.constant(*c),
            Factored::Var(v) => self.var(*v),
            Factored::Add(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                self.dag.add(a, b)
            }
            Factored::Mul(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                self.dag.mul(a, b)
            }
        }
    }
}

/// The factored forms of every closed form of one robot, ready to be combined into functions.
pub struct Forms {
    n: usize,
    qd: Vec<Var>,
    M: Vec<Vec<Rc<Factored>>>,
    C: Vec<Vec<Rc<Factored>>>,
    g: Vec<Rc<Factored>>,
    T: Rc<Factored>,
    U: Rc<Factored>,
    p: Vec<Rc<Factored>>,
    beta: Vec<Rc<Factored>>,
}

impl Forms {
    /// The shortest factored form of every closed form of `derived`.
    pub fn new(derived: &Derived, simplifier: &Simplifier) -> Forms {
        let matrix = |m: &Vec<Vec<crate::symbolic::Poly>>| -> Vec<Vec<Rc<Factored>>> {
            m.iter()
                .map(|row| row.iter().map(|p| simplifier.best(p)).collect())
                .collect()
        };
        let vector = |v: &Vec<crate::symbolic::Poly>| -> Vec<Rc<Factored>> {
            v.iter().map(|p| simplifier.best(p)).collect()
        };
        let qd = (0..derived.n)
            .map(|i| {
                simplifier
                    .symbols
                    .find(&format!("qd{}", i + 1))
                    .expect("every joint has a velocity variable")
            })
            .collect();
        Forms {
            n: derived.n,
            qd,
            M: matrix(&derived.M),
            C: matrix(&derived.C),
            g: vector(&derived.g),
            T: simplifier.best(&derived.T),
            U: simplifier.best(&derived.U),
            p: vector(&derived.p),
            beta: vector(&derived.beta),
        }
    }

    fn qd(&self, i: usize) -> Rc<Factored> {
        Factored::var(self.qd[i])
    }

    /// T = Σᵢ q̇ᵢ (½ M_ii q̇ᵢ + Σ_{j>i} M_ij q̇ⱼ), reusing the entries of M.
    fn kinetic_from_mass(&self) -> Rc<Factored> {
        let mut total = Factored::constant(0.0);
        for i in 0..self.n {
            let mut inner = Factored::product(
                Factored::product(Factored::constant(0.5), self.M[i][i].clone()),
                self.qd(i),
            );
            for j in i + 1..self.n {
                inner = Factored::sum(inner, Factored::product(self.M[i][j].clone(), self.qd(j)));
            }
            total = Factored::sum(total, Factored::product(self.qd(i), inner));
        }
        total
    }

    /// p = M q̇.
    fn momentum_from_mass(&self) -> Vec<Rc<Factored>> {
        (0..self.n)
            .map(|i| {
                (0..self.n).fold(Factored::constant(0.0), |acc, j| {
                    Factored::sum(acc, Factored::product(self.M[i][j].clone(), self.qd(j)))
                })
            })
            .collect()
    }

    /// β = g − Cᵀ q̇, reusing the entries of C.
    fn beta_from_coriolis(&self) -> Vec<Rc<Factored>> {
        (0..self.n)
            .map(|j| {
                (0..self.n).fold(self.g[j].clone(), |acc, i| {
                    let term = Factored::product(self.C[i][j].clone(), self.qd(i));
                    Factored::sum(acc, Factored::product(Factored::constant(-1.0), term))
                })
            })
            .collect()
    }

    /// The candidate programs of `kind` (each a set of output trees).
    fn candidates(&self, kind: FunctionKind) -> Vec<Candidate> {
        use Candidate as K;
        match kind {
            FunctionKind::MassMatrix => vec![K::Matrix(self.M.clone())],
            FunctionKind::CoriolisMatrix => vec![K::Matrix(self.C.clone())],
            FunctionKind::Gravity => vec![K::Vector(self.g.clone())],
            FunctionKind::KineticEnergy => {
                vec![
                    K::Scalar(self.T.clone()),
                    K::Scalar(self.kinetic_from_mass()),
                ]
            }
            FunctionKind::PotentialEnergy => vec![K::Scalar(self.U.clone())],
            FunctionKind::Momentum => {
                vec![
                    K::Vector(self.p.clone()),
                    K::Vector(self.momentum_from_mass()),
                ]
            }
            FunctionKind::Beta => {
                vec![
                    K::Vector(self.beta.clone()),
                    K::Vector(self.beta_from_coriolis()),
                ]
            }
            FunctionKind::Mcgt => [self.T.clone(), self.kinetic_from_mass()]
                .into_iter()
                .map(|t| K::Mcgt(self.M.clone(), self.C.clone(), self.g.clone(), t))
                .collect(),
        }
    }
}

enum Candidate {
    Matrix(Vec<Vec<Rc<Factored>>>),
    Vector(Vec<Rc<Factored>>),
    Scalar(Rc<Factored>),
    Mcgt(
        Vec<Vec<Rc<Factored>>>,
        Vec<Vec<Rc<Factored>>>,
        Vec<Rc<Factored>>,
        Rc<Factored>,
    ),
}

/// Lowers one function: every candidate formulation is lowered and the one with the fewest
/// live operations kept (the first on ties).
pub fn lower(kind: FunctionKind, forms: &Forms, symbols: &Symbols) -> Function {
    let mut best: Option<(usize, Function)> = None;
    for candidate in forms.candidates(kind) {
        let mut l = Lowerer::new(symbols);
        let matrix = |l: &mut Lowerer, m: &Vec<Vec<Rc<Factored>>>| -> Vec<Vec<Value>> {
            m.iter()
                .map(|row| row.iter().map(|f| l.lower(f)).collect())
                .collect()
        };
        let outputs = match &candidate {
            Candidate::Matrix(m) => Outputs::Matrix(matrix(&mut l, m)),
            Candidate::Vector(v) => Outputs::Vector(v.iter().map(|f| l.lower(f)).collect()),
            Candidate::Scalar(s) => Outputs::Scalar(l.lower(s)),
            Candidate::Mcgt(m, c, g, t) => Outputs::Mcgt {
                m: matrix(&mut l, m),
                c: matrix(&mut l, c),
                g: g.iter().map(|f| l.lower(f)).collect(),
                t: l.lower(t),
            },
        };
        let mut named: Vec<(Var, Value)> =
            l.vars.iter().map(|(&var, &value)| (var, value)).collect();
        named.sort_by_key(|&(var, _)| std::cmp::Reverse(var));
        let labels = named
            .into_iter()
            .filter(|(_, value)| !value.neg)
            .map(|(var, value)| (value.node, symbols.name(var).to_owned()))
            .collect();
        let function = Function {
            kind,
            dag: l.dag,
            outputs,
            labels,
        };
        let cost = function.op_count(symbols).flops();
        if best.as_ref().is_none_or(|(c, _)| cost < *c) {
            best = Some((cost, function));
        }
    }
    best.expect("every function has a candidate").1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leaves(dag: &mut Dag) -> (Value, Value) {
        (
            dag.leaf(Node::Input(Input::Qd(0))),
            dag.leaf(Node::Input(Input::Qd(1))),
        )
    }

    #[test]
    fn mul_by_zero_and_one_fold() {
        let mut dag = Dag::default();
        let (x, _) = leaves(&mut dag);
        let (zero, one, minus_one) = (dag.constant(0.0), dag.constant(1.0), dag.constant(-1.0));
        assert_eq!(dag.mul(x, one), x);
        assert_eq!(dag.mul(one, x), x);
        assert_eq!(dag.mul(x, minus_one), Value { neg: true, ..x });
        assert_eq!(dag.mul(x, zero), zero);
        assert_eq!(dag.add(x, zero), x);
        let before = dag.len();
        let two = dag.constant(2.0);
        let three = dag.constant(3.0);
        assert_eq!(dag.mul(two, three), dag.constant(6.0));
        assert_eq!(dag.len(), before + 3, "constants fold without operations");
    }

    #[test]
    fn negation_becomes_subtraction_and_shares_nodes() {
        let mut dag = Dag::default();
        let (x, y) = leaves(&mut dag);
        let neg_y = Value { neg: true, ..y };
        let difference = dag.add(x, neg_y);
        assert_eq!(dag.node(difference.node), Node::Sub(x.node, y.node));
        // y − x is the same node, negated.
        let reverse = dag.sub(y, x);
        assert_eq!(
            reverse,
            Value {
                neg: true,
                ..difference
            }
        );
        // x·(−y) and −(x·y) are one node.
        let product = dag.mul(x, y);
        assert_eq!(
            dag.mul(x, neg_y),
            Value {
                neg: true,
                ..product
            }
        );
        assert_eq!(dag.mul(y, x), product, "commutative operands are ordered");
        assert_eq!(dag.sub(x, x), dag.constant(0.0));
    }
}
