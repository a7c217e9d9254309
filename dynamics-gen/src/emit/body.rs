//! Expressions of a function body: a node as Rust tokens, by name where it has one, else by
//! its definition, with the parentheses the evaluation order needs (floating-point addition is
//! not associative, so the emitted code computes the program bit for bit).

use std::collections::BTreeMap;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::function::Function;
use crate::fuse::Operand;
use crate::ir::{Node, NodeId, Value};

/// Binding precedence of an emitted expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Prec {
    Sum,
    Product,
    Atom,
}

/// The expressions of one function's body.
pub(super) struct Body<'a> {
    pub(super) function: &'a Function,
    /// The names of the nodes bound so far (`s2`, `qd1`, `t3`, `p1.lo()`).
    pub(super) names: BTreeMap<NodeId, TokenStream>,
    /// The sums that absorb a product, as `K::mul_add`.
    pub(super) multiply_adds: &'a BTreeMap<NodeId, Operand>,
}

impl Body<'_> {
    /// `id` by its name, else by its definition.
    pub(super) fn expr(&self, id: NodeId) -> (TokenStream, Prec) {
        if let Some(name) = self.names.get(&id) {
            return (name.clone(), Prec::Atom);
        }
        self.definition(id)
    }

    /// `id` as an operand that binds at least as tightly as `min`.
    pub(super) fn operand(&self, id: NodeId, min: Prec) -> TokenStream {
        let (tokens, prec) = self.expr(id);
        if prec < min {
            quote!((#tokens))
        } else {
            tokens
        }
    }

    /// The operation of `id` on its operands.
    pub(super) fn definition(&self, id: NodeId) -> (TokenStream, Prec) {
        if let Some(&fused) = self.multiply_adds.get(&id) {
            return (self.multiply_add(id, fused), Prec::Atom);
        }
        match self.function.dag.node(id) {
            Node::Const(bits) => {
                let lit = Literal::f64_unsuffixed(f64::from_bits(bits));
                (quote!(#lit), Prec::Atom)
            }
            Node::Input(_) | Node::Trig { .. } => {
                unreachable!("inputs and sines/cosines are always named")
            }
            Node::Add(a, b) => {
                let (a, b) = (self.operand(a, Prec::Sum), self.operand(b, Prec::Product));
                (quote!(#a + #b), Prec::Sum)
            }
            Node::Sub(a, b) => {
                let (a, b) = (self.operand(a, Prec::Sum), self.operand(b, Prec::Product));
                (quote!(#a - #b), Prec::Sum)
            }
            Node::Mul(a, b) => {
                let (a, b) = (self.operand(a, Prec::Product), self.operand(b, Prec::Atom));
                (quote!(#a * #b), Prec::Product)
            }
            Node::Div(a, b) => {
                let (a, b) = (self.operand(a, Prec::Product), self.operand(b, Prec::Atom));
                (quote!(#a / #b), Prec::Product)
            }
            Node::SignSlope(a) => {
                let a = self.expr(a).0;
                (
                    quote!(::dynamics::friction::smoothed_sign_slope(#a)),
                    Prec::Atom,
                )
            }
            Node::Clamp(a) => {
                let a = self.operand(a, Prec::Atom);
                (quote!(#a.clamp(-1.0, 1.0)), Prec::Atom)
            }
        }
    }

    /// `K::mul_add(x, y, c)` for the sum or difference `id` of `c` and the product `x · y`.
    fn multiply_add(&self, id: NodeId, fused: Operand) -> TokenStream {
        let (subtract, a, b) = match self.function.dag.node(id) {
            Node::Add(a, b) => (false, a, b),
            Node::Sub(a, b) => (true, a, b),
            _ => unreachable!("only sums and differences absorb a product"),
        };
        let (product, other) = match fused {
            Operand::First => (a, b),
            Operand::Second => (b, a),
        };
        let Node::Mul(x, y) = self.function.dag.node(product) else {
            unreachable!("a fused operand is a product")
        };
        let negated = |id: NodeId| {
            let atom = self.operand(id, Prec::Atom);
            quote!(-#atom)
        };
        let (x, y) = match (subtract, fused) {
            // c − x·y = (−x)·y + c
            (true, Operand::Second) => (negated(x), self.expr(y).0),
            _ => (self.expr(x).0, self.expr(y).0),
        };
        let c = match (subtract, fused) {
            // x·y − c
            (true, Operand::First) => negated(other),
            _ => self.expr(other).0,
        };
        quote!(K::mul_add(#x, #y, #c))
    }

    /// An output value, negated where it says so.
    pub(super) fn value(&self, v: Value) -> TokenStream {
        if v.neg {
            let inner = self.operand(v.node, Prec::Atom);
            quote!(-#inner)
        } else {
            self.expr(v.node).0
        }
    }
}
