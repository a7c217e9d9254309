//! The intermediate representation of generated code: one hash-consed expression DAG per
//! function, whose references carry a sign, so that `x` and `−x` share a node and a negation
//! becomes a subtraction where it is used; constant 0 and ±1 factors fold away as the DAG is
//! built. Every derivation (closed forms, traced recursions) writes into it.

use std::collections::HashMap;

use crate::symbolic::AngleId;

/// How many levels of sums [`Dag::add`] opens to find terms that cancel.
const CANCEL_DEPTH: u32 = 3;

/// Index of a node in a [`Dag`].
pub type NodeId = u32;

/// A signed reference to a node: the node's value, negated when `neg`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Value {
    pub node: NodeId,
    /// Whether the value is the node's negation.
    pub neg: bool,
}

impl Value {
    /// −value: the same node, the sign flipped.
    pub fn negated(self) -> Value {
        Value {
            neg: !self.neg,
            ..self
        }
    }
}

/// A run-time input of a generated function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Input {
    /// `q[i]` (0-based).
    Q(usize),
    /// `qd[i]` (0-based).
    Qd(usize),
    /// `qdd[i]` (0-based).
    Qdd(usize),
    /// `tau[i]` (0-based).
    Tau(usize),
}

/// One operation. Operands of commutative operations are ordered; constants are positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A positive constant (its bits).
    Const(u64),
    Input(Input),
    /// sin (`cos == false`) or cos of a joint angle, from one `sin_cos` call per angle.
    Trig {
        /// The joint angle (`AngleKind::Joint` of the model's symbols).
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
    /// `a / b`.
    Div(NodeId, NodeId),
    /// `a` clamped to \[−1, 1\]: the smoothed sign of the friction model (odd, so a negated
    /// operand is a negated clamp).
    Clamp(NodeId),
    /// The clamp's slope: 1 inside (−1, 1), 0 outside and on its edges (even, so a negated
    /// operand gives the same slope).
    SignSlope(NodeId),
}

impl Node {
    /// The nodes this one is computed from.
    pub fn operands(self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match self {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
            Node::Clamp(a) | Node::SignSlope(a) => (Some(a), None),
            Node::Const(_) | Node::Input(_) | Node::Trig { .. } => (None, None),
        };
        a.into_iter().chain(b)
    }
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

    /// The value of `v` when it is a constant.
    pub fn value(&self, v: Value) -> Option<f64> {
        match self.node(v.node) {
            Node::Const(bits) => Some(if v.neg {
                -f64::from_bits(bits)
            } else {
                f64::from_bits(bits)
            }),
            _ => None,
        }
    }

    pub fn constant(&mut self, c: f64) -> Value {
        let node = self.intern(Node::Const(c.abs().to_bits()));
        Value {
            node,
            neg: c.is_sign_negative() && c != 0.0,
        }
    }

    pub fn leaf(&mut self, node: Node) -> Value {
        Value {
            node: self.intern(node),
            neg: false,
        }
    }

    /// `x` clamped to \[−1, 1\] (a constant folds; `clamp(−x) = −clamp(x)`).
    pub fn clamp(&mut self, x: Value) -> Value {
        if let Some(c) = self.value(x) {
            return self.constant(c.clamp(-1.0, 1.0));
        }
        Value {
            node: self.intern(Node::Clamp(x.node)),
            neg: x.neg,
        }
    }

    /// The slope of `x`'s clamp (a constant folds; `slope(−x) = slope(x)`).
    pub fn sign_slope(&mut self, x: Value) -> Value {
        if let Some(c) = self.value(x) {
            return self.constant(dynamics_shared::friction::smoothed_sign_slope(c));
        }
        self.leaf(Node::SignSlope(x.node))
    }

    /// `x + y` (rule `add_zero`: `x + 0 = x`; constants fold, also into a sum that holds one,
    /// `(x + c₁) + c₂ = x + (c₁ + c₂)`; `x + (−y) = x − y`).
    pub fn add(&mut self, x: Value, y: Value) -> Value {
        match (self.value(x), self.value(y)) {
            (Some(a), Some(b)) => return self.constant(a + b),
            (Some(0.0), None) => return y,
            (None, Some(0.0)) => return x,
            (Some(k), None) => {
                if let Some((rest, c)) = self.split_constant(y) {
                    let k = self.constant(c + k);
                    return self.add(rest, k);
                }
            }
            (None, Some(k)) => {
                if let Some((rest, c)) = self.split_constant(x) {
                    let k = self.constant(c + k);
                    return self.add(rest, k);
                }
            }
            _ => {}
        }
        if let Some(sum) = self.cancel_common_terms(x, y) {
            return sum;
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

    /// `x · y` (rules `mul_zero`, `mul_one`: `x·0 = 0`, `x·(±1) = ±x`; constants fold, also
    /// into a product that holds one, `(x·c₁)·c₂ = x·(c₁c₂)`).
    pub fn mul(&mut self, x: Value, y: Value) -> Value {
        let sign = x.neg != y.neg;
        match (self.value(x), self.value(y)) {
            (Some(a), Some(b)) => return self.constant(a * b),
            (Some(a), None) | (None, Some(a)) if a == 0.0 => return self.constant(0.0),
            (Some(k), None) | (None, Some(k)) if k.abs() != 1.0 => {
                let other = if self.value(x).is_some() { y } else { x };
                if let Some((rest, c)) = self.split_factor(other) {
                    let k = self.constant(c * k);
                    return self.mul(rest, k);
                }
            }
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

    /// `x / y` (`0 / y = 0`, `x / (±1) = ±x`; constants fold; the signs come out in front,
    /// `(−x) / y = −(x / y)`). A zero divisor folds only as a constant over a constant.
    pub fn div(&mut self, x: Value, y: Value) -> Value {
        let sign = x.neg != y.neg;
        match (self.value(x), self.value(y)) {
            (Some(a), Some(b)) => return self.constant(a / b),
            (Some(0.0), None) => return self.constant(0.0),
            (None, Some(b)) if b.abs() == 1.0 => {
                return Value {
                    node: x.node,
                    neg: sign,
                };
            }
            _ => {}
        }
        Value {
            node: self.intern(Node::Div(x.node, y.node)),
            neg: sign,
        }
    }

    /// `values` with each input for which `replace` gives a value replaced by it, the nodes
    /// that depend on one rebuilt through the folding constructors.
    pub fn substitute(
        &mut self,
        values: &[Value],
        replace: impl Fn(Input) -> Option<Value>,
    ) -> Vec<Value> {
        let len = self.len();
        let mut rebuilt: Vec<Option<Value>> = vec![None; len];
        for id in 0..len as NodeId {
            let node = self.node(id);
            let operand = |a: NodeId, rebuilt: &[Option<Value>]| {
                rebuilt[a as usize].unwrap_or(Value {
                    node: a,
                    neg: false,
                })
            };
            if let Node::Input(input) = node {
                rebuilt[id as usize] = replace(input);
                continue;
            }
            if !node.operands().any(|a| rebuilt[a as usize].is_some()) {
                continue;
            }
            rebuilt[id as usize] = Some(match node {
                Node::Add(a, b) => self.add(operand(a, &rebuilt), operand(b, &rebuilt)),
                Node::Sub(a, b) => self.sub(operand(a, &rebuilt), operand(b, &rebuilt)),
                Node::Mul(a, b) => self.mul(operand(a, &rebuilt), operand(b, &rebuilt)),
                Node::Div(a, b) => self.div(operand(a, &rebuilt), operand(b, &rebuilt)),
                Node::Clamp(a) => self.clamp(operand(a, &rebuilt)),
                Node::SignSlope(a) => self.sign_slope(operand(a, &rebuilt)),
                Node::Const(_) | Node::Input(_) | Node::Trig { .. } => {
                    unreachable!("leaves have no operands")
                }
            });
        }
        values
            .iter()
            .map(|v| match rebuilt[v.node as usize] {
                Some(r) => Value {
                    node: r.node,
                    neg: r.neg != v.neg,
                },
                None => *v,
            })
            .collect()
    }

    /// `x + y` when the two share a term with opposite signs (rule `cancel`:
    /// `(a + b) − (a + c) = b − c`) or both hold a constant, and what remains takes no more
    /// operations than `x + y` itself: one addition at most. Each side's sums are opened down
    /// to [`CANCEL_DEPTH`] levels, the shallowest openings that cancel winning, so that
    /// `a − (a − (b − c))` and `a + (b − a)` cancel `a` whole even when `a` is itself a sum.
    fn cancel_common_terms(&mut self, x: Value, y: Value) -> Option<Value> {
        let is_sum = |node| matches!(node, Node::Add(..) | Node::Sub(..));
        if !is_sum(self.node(x.node)) && !is_sum(self.node(y.node)) {
            return None;
        }
        (1..=2 * CANCEL_DEPTH).find_map(|total| {
            (total.saturating_sub(CANCEL_DEPTH)..=total.min(CANCEL_DEPTH))
                .find_map(|depth_x| self.cancel_at_depths(x, y, depth_x, total - depth_x))
        })
    }

    /// [`Self::cancel_common_terms`] with the sums of `x` opened `depth_x` levels and those of
    /// `y` `depth_y` levels.
    fn cancel_at_depths(
        &mut self,
        x: Value,
        y: Value,
        depth_x: u32,
        depth_y: u32,
    ) -> Option<Value> {
        let mut terms = Vec::new();
        let (mut constant_x, mut constant_y) = (0.0, 0.0);
        self.signed_terms(x, depth_x, &mut terms, &mut constant_x);
        self.signed_terms(y, depth_y, &mut terms, &mut constant_y);
        // Constants on both sides fold into one, which saves an addition as a cancelled
        // term does.
        let mut cancelled = constant_x != 0.0 && constant_y != 0.0;
        let constant = constant_x + constant_y;
        let mut i = 0;
        while i < terms.len() {
            let t: Value = terms[i];
            match terms[i + 1..]
                .iter()
                .position(|u| u.node == t.node && u.neg != t.neg)
            {
                Some(j) => {
                    terms.remove(i + 1 + j);
                    terms.remove(i);
                    cancelled = true;
                }
                None => i += 1,
            }
        }
        let additions = terms.len().saturating_sub(1) + usize::from(constant != 0.0);
        if !cancelled || additions > 1 {
            return None;
        }
        let start = self.constant(constant);
        Some(terms.into_iter().fold(start, |acc, t| self.add(acc, t)))
    }

    /// The signed terms of `v` and its constant part, opening sums and differences `depth`
    /// levels deep: `v = Σ terms + constant`.
    fn signed_terms(&self, v: Value, depth: u32, terms: &mut Vec<Value>, constant: &mut f64) {
        match self.node(v.node) {
            Node::Const(bits) => {
                *constant += if v.neg { -1.0 } else { 1.0 } * f64::from_bits(bits);
            }
            Node::Add(a, b) | Node::Sub(a, b) if depth > 0 => {
                let subtract = matches!(self.node(v.node), Node::Sub(..));
                self.signed_terms(
                    Value {
                        node: a,
                        neg: v.neg,
                    },
                    depth - 1,
                    terms,
                    constant,
                );
                let b = Value {
                    node: b,
                    neg: v.neg != subtract,
                };
                self.signed_terms(b, depth - 1, terms, constant);
            }
            _ => terms.push(v),
        }
    }

    /// `v = rest + c` when `v` is a sum or difference with one constant operand.
    fn split_constant(&mut self, v: Value) -> Option<(Value, f64)> {
        let sign = if v.neg { -1.0 } else { 1.0 };
        let signed = |node, neg| Value { node, neg };
        match self.node(v.node) {
            Node::Add(a, b) | Node::Sub(a, b) => {
                let subtract = matches!(self.node(v.node), Node::Sub(..));
                if let Node::Const(bits) = self.node(b) {
                    // ±(a ± c)
                    let c = f64::from_bits(bits) * if subtract { -1.0 } else { 1.0 };
                    Some((signed(a, v.neg), sign * c))
                } else if let Node::Const(bits) = self.node(a) {
                    // ±(c ± b)
                    Some((signed(b, v.neg != subtract), sign * f64::from_bits(bits)))
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    /// `v = rest · c` when `v` is a product with one constant operand.
    fn split_factor(&mut self, v: Value) -> Option<(Value, f64)> {
        match self.node(v.node) {
            Node::Mul(a, b) => {
                let (rest, bits) = match (self.node(a), self.node(b)) {
                    (_, Node::Const(bits)) => (a, bits),
                    (Node::Const(bits), _) => (b, bits),
                    _ => return None,
                };
                Some((
                    Value {
                        node: rest,
                        neg: v.neg,
                    },
                    f64::from_bits(bits),
                ))
            }
            _ => None,
        }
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
    fn constants_fold_into_sums_and_products_that_hold_one() {
        let mut dag = Dag::default();
        let (x, _) = leaves(&mut dag);
        let (two, three, five) = (dag.constant(2.0), dag.constant(3.0), dag.constant(5.0));
        let x_plus_2 = dag.add(x, two);
        assert_eq!(dag.add(x_plus_2, three), dag.add(x, five));
        let two_minus_x = dag.sub(two, x);
        let seven = dag.constant(7.0);
        // (2 − x) + 5 = 7 − x
        assert_eq!(dag.add(two_minus_x, five), dag.sub(seven, x));
        let x_minus_2 = dag.sub(x, two);
        // −(x − 2) + 3 = −x + 5 = 5 − x
        let negated = Value {
            neg: true,
            ..x_minus_2
        };
        assert_eq!(dag.add(negated, three), dag.sub(five, x));
        assert_eq!(dag.add(x_minus_2, two), x);
        let x_times_2 = dag.mul(x, two);
        let six = dag.constant(6.0);
        assert_eq!(dag.mul(x_times_2, three), dag.mul(x, six));
        let minus_three = dag.constant(-3.0);
        assert_eq!(
            dag.mul(minus_three, x_times_2),
            Value {
                neg: true,
                ..dag.mul(x, six)
            }
        );
    }

    #[test]
    fn a_sum_cancels_whole_against_its_negation() {
        let mut dag = Dag::default();
        let (x, y) = leaves(&mut dag);
        let z = dag.leaf(Node::Input(Input::Qd(2)));
        let w = dag.leaf(Node::Input(Input::Qd(3)));
        let v = dag.leaf(Node::Input(Input::Qd(4)));
        // a = x + y, itself a sum, and b = (z − w) + v, three terms deep.
        let a = dag.add(x, y);
        let z_minus_w = dag.sub(z, w);
        let b = dag.add(z_minus_w, v);
        // a − (a − b) = b
        let a_minus_b = dag.sub(a, b);
        assert_eq!(dag.sub(a, a_minus_b), b);
        // a + (b − a) = b
        let b_minus_a = dag.sub(b, a);
        assert_eq!(dag.add(a, b_minus_a), b);
        // (2 + x) − (2 − z) = x + z: the constants fold away.
        let two = dag.constant(2.0);
        let two_plus_x = dag.add(two, x);
        let two_minus_z = dag.sub(two, z);
        let expected = dag.add(x, z);
        assert_eq!(dag.sub(two_plus_x, two_minus_z), expected);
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
