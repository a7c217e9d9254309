//! The interpreter of a [`Program`]: exactly the operations the emitter writes, in `f64`, for
//! checking a program against other models, and the emitted code against it bit for bit.

use crate::function::Argument;
use crate::fuse::Operand;
use crate::ir::{Node, NodeId};
use crate::program::Program;
use crate::symbolic::{AngleKind, Symbols};

/// How the interpreter rounds the multiply–adds, as the kernels `dynamics::kernel::Separate`
/// and `Fused` do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rounding {
    /// The product, then the sum.
    Separate,
    /// Once, as [`f64::mul_add`].
    Fused,
}

/// What the interpreter computes sines and cosines and multiply–adds with: with the
/// `sin_cos` and the kernel of the emitted code, the results are those of the emitted code,
/// bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct Arithmetic {
    /// The sine and cosine of an angle.
    pub sin_cos: fn(f64) -> (f64, f64),
    /// How multiply–adds round.
    pub rounding: Rounding,
}

impl Default for Arithmetic {
    /// `std`'s `sin_cos`, each operation rounded separately.
    fn default() -> Self {
        Arithmetic {
            sin_cos: f64::sin_cos,
            rounding: Rounding::Separate,
        }
    }
}

/// The outputs of `program` (over `symbols`) in emission order, for the named arguments
/// (`("q", &q)`, …; every argument of the function must be there).
pub fn interpret(
    program: &Program,
    symbols: &Symbols,
    arguments: &[(&str, &[f64])],
    arithmetic: Arithmetic,
) -> Vec<f64> {
    let function = &program.function;
    let argument = |which: Argument| -> &[f64] {
        arguments
            .iter()
            .find(|(name, _)| *name == which.name())
            .map(|&(_, values)| values)
            .unwrap_or_else(|| panic!("the interpreter needs `{}`", which.name()))
    };
    let mut values = vec![0.0_f64; function.dag.len()];
    for &id in &program.plan.live {
        let v = |n: NodeId| values[n as usize];
        let node = function.dag.node(id);
        let fused = match arithmetic.rounding {
            Rounding::Separate => None,
            Rounding::Fused => program.plan.multiply_adds.get(&id),
        };
        values[id as usize] = match (node, fused) {
            (Node::Add(a, b) | Node::Sub(a, b), Some(&which)) => {
                let (product, other) = match which {
                    Operand::First => (a, b),
                    Operand::Second => (b, a),
                };
                let Node::Mul(x, y) = function.dag.node(product) else {
                    unreachable!("a fused operand is a product")
                };
                match (node, which) {
                    (Node::Sub(..), Operand::Second) => (-v(x)).mul_add(v(y), v(other)),
                    (Node::Sub(..), Operand::First) => v(x).mul_add(v(y), -v(other)),
                    _ => v(x).mul_add(v(y), v(other)),
                }
            }
            (Node::Const(bits), _) => f64::from_bits(bits),
            (Node::Input(input), _) => {
                let (which, index) = input.argument();
                argument(which)[index]
            }
            (Node::Trig { angle, cos }, _) => {
                let AngleKind::Joint { joint, offset } = symbols.angle(angle).kind else {
                    unreachable!("trig nodes are joint angles")
                };
                let q = argument(Argument::Q)[joint];
                let (s, c) = (arithmetic.sin_cos)(if offset == 0.0 { q } else { q + offset });
                if cos { c } else { s }
            }
            (Node::Add(a, b), None) => v(a) + v(b),
            (Node::Sub(a, b), None) => v(a) - v(b),
            (Node::Mul(a, b), _) => v(a) * v(b),
            (Node::Div(a, b), _) => v(a) / v(b),
            (Node::Clamp(a), _) => v(a).clamp(-1.0, 1.0),
            (Node::SignSlope(a), _) => dynamics_shared::friction::smoothed_sign_slope(v(a)),
        };
    }
    function
        .outputs
        .values()
        .iter()
        .map(|o| {
            let value = values[o.node as usize];
            if o.neg { -value } else { value }
        })
        .collect()
}
