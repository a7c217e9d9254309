//! Forward-mode differentiation on the DAG: the derivative of values with respect to one input,
//! written into the same DAG, so that it shares every subexpression of the values themselves
//! and passes through the DAG's folding, hash-consing and cancellation like any other value.
//!
//! Each node's tangent follows from its operands' (the nodes are in dependency order, so one
//! pass in index order has them): a sum's is the sum of tangents, a product's a·ṫb + ṫa·b, a
//! quotient's (ṫa − (a/b) ṫb)/b, a joint angle's sine cos θ·θ̇ and cosine −sin θ·θ̇, a clamp's
//! the clamp's slope times ṫa. A tangent that is structurally zero is kept as none, so that
//! nothing is built for the parts of the DAG the input does not reach.

use crate::ir::{Dag, Input, Node, NodeId, Value};
use crate::symbolic::{AngleKind, Symbols};

/// The derivatives of `values` with respect to the input `wrt`.
pub(crate) fn derivatives(
    dag: &mut Dag,
    symbols: &Symbols,
    values: &[Value],
    wrt: Input,
) -> Vec<Value> {
    let len = dag.len();
    let mut needed = vec![false; len];
    let mut stack: Vec<NodeId> = values.iter().map(|v| v.node).collect();
    while let Some(id) = stack.pop() {
        if std::mem::replace(&mut needed[id as usize], true) {
            continue;
        }
        stack.extend(dag.node(id).operands());
    }
    let mut tangents: Vec<Option<Value>> = vec![None; len];
    for id in 0..len as NodeId {
        if !needed[id as usize] {
            continue;
        }
        tangents[id as usize] = tangent(dag, symbols, id, wrt, &tangents);
    }
    values
        .iter()
        .map(|v| match tangents[v.node as usize] {
            Some(t) => Value {
                node: t.node,
                neg: t.neg != v.neg,
            },
            None => dag.constant(0.0),
        })
        .collect()
}

/// The tangent of node `id` from its operands' `tangents` (none where zero).
fn tangent(
    dag: &mut Dag,
    symbols: &Symbols,
    id: NodeId,
    wrt: Input,
    tangents: &[Option<Value>],
) -> Option<Value> {
    let of = |node: NodeId| tangents[node as usize];
    let value = |node: NodeId| Value { node, neg: false };
    match dag.node(id) {
        Node::Const(_) | Node::SignSlope(_) => None,
        Node::Input(input) => (input == wrt).then(|| dag.constant(1.0)),
        Node::Trig { angle, cos } => {
            let AngleKind::Joint { joint, .. } = symbols.angle(angle).kind else {
                unreachable!("trig nodes are joint angles")
            };
            (wrt == Input::Q(joint)).then(|| {
                // sin′ = cos, cos′ = −sin.
                let other = dag.leaf(Node::Trig { angle, cos: !cos });
                Value { neg: cos, ..other }
            })
        }
        Node::Add(a, b) | Node::Sub(a, b) => {
            let subtract = matches!(dag.node(id), Node::Sub(..));
            match (of(a), of(b)) {
                (None, None) => None,
                (Some(ta), None) => Some(ta),
                (None, Some(tb)) => Some(if subtract { tb.negated() } else { tb }),
                (Some(ta), Some(tb)) => Some(if subtract {
                    dag.sub(ta, tb)
                } else {
                    dag.add(ta, tb)
                }),
            }
        }
        Node::Mul(a, b) => {
            let first = of(a).map(|ta| dag.mul(ta, value(b)));
            let second = of(b).map(|tb| dag.mul(value(a), tb));
            match (first, second) {
                (Some(x), Some(y)) => Some(dag.add(x, y)),
                (x, y) => x.or(y),
            }
        }
        Node::Div(a, b) => {
            // (ṫa − (a/b) ṫb) / b
            let numerator = match (of(a), of(b)) {
                (None, None) => return None,
                (ta, tb) => {
                    let quotient_rate = tb.map(|tb| dag.mul(value(id), tb));
                    match (ta, quotient_rate) {
                        (Some(ta), Some(q)) => dag.sub(ta, q),
                        (Some(ta), None) => ta,
                        (None, Some(q)) => q.negated(),
                        (None, None) => unreachable!("one of the two is some"),
                    }
                }
            };
            Some(dag.div(numerator, value(b)))
        }
        Node::Clamp(a) => of(a).map(|ta| {
            let slope = dag.sign_slope(value(a));
            dag.mul(slope, ta)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Input;

    #[test]
    fn products_quotients_and_clamps_differentiate_by_their_rules() {
        let mut dag = Dag::default();
        let symbols = Symbols::default();
        let x = dag.leaf(Node::Input(Input::Qd(0)));
        let y = dag.leaf(Node::Input(Input::Qd(1)));
        // f = x·y + x / y, g = clamp(3x)
        let xy = dag.mul(x, y);
        let quotient = dag.div(x, y);
        let f = dag.add(xy, quotient);
        let three = dag.constant(3.0);
        let scaled = dag.mul(three, x);
        let g = dag.clamp(scaled);
        let df = derivatives(&mut dag, &symbols, &[f, g], Input::Qd(0));
        let dg_dy = derivatives(&mut dag, &symbols, &[g], Input::Qd(1));
        // Evaluate at x = 0.1, y = 2 by hand: ∂f/∂x = y + 1/y, ∂g/∂x = 3 (inside the band).
        let value = |dag: &Dag, v: Value| evaluate(dag, v, [0.1, 2.0]);
        assert!((value(&dag, df[0]) - (2.0 + 0.5)).abs() < 1e-15);
        assert_eq!(value(&dag, df[1]), 3.0);
        assert_eq!(dag.value(dg_dy[0]), Some(0.0), "g does not depend on y");
    }

    /// `v` at qd = `qd` (no angles).
    fn evaluate(dag: &Dag, v: Value, qd: [f64; 2]) -> f64 {
        fn node(dag: &Dag, id: NodeId, qd: [f64; 2]) -> f64 {
            let op = |a: NodeId| node(dag, a, qd);
            match dag.node(id) {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input(Input::Qd(i)) => qd[i],
                Node::Add(a, b) => op(a) + op(b),
                Node::Sub(a, b) => op(a) - op(b),
                Node::Mul(a, b) => op(a) * op(b),
                Node::Div(a, b) => op(a) / op(b),
                Node::Clamp(a) => op(a).clamp(-1.0, 1.0),
                Node::SignSlope(a) => dynamics_shared::friction::smoothed_sign_slope(op(a)),
                other => unreachable!("{other:?}"),
            }
        }
        let x = node(dag, v.node, qd);
        if v.neg { -x } else { x }
    }
}
