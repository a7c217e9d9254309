//! The choice of a function's form: the candidate with the fewest live operations.

use super::{Form, Forms};
use crate::function::{Function, FunctionKind};
use crate::program::Program;

/// What one joint angle's sine and cosine cost, in additions and multiplications: four
/// angles take about 28 ns in one `sin_cos4` where straight-line code runs about 6 operations
/// a nanosecond. A form that needs one angle more must save this many operations to win.
pub const ANGLE_COST: usize = 40;

/// What one division costs, in additions and multiplications: on the 2-core machine, a loop of
/// independent divisions ran at 0.93 ns each against 0.18 ns for multiplications, 5.3×
/// (`docs/generator.md`, "Division").
pub const DIVISION_COST: usize = 5;

impl Forms<'_> {
    /// The function `kind` in the candidate form with the fewest live operations, each sine
    /// and cosine pair counted as [`ANGLE_COST`] of them and each division as
    /// [`DIVISION_COST`] (the first on ties), and that form.
    pub fn cheapest(&self, kind: FunctionKind) -> (Function, Form) {
        let mut best: Option<(usize, Function, Form)> = None;
        for form in self.candidates(kind) {
            let function = self.build(form);
            let ops = function.op_count(self.symbols);
            let cost = ops.flops() + DIVISION_COST * ops.divs + ANGLE_COST * ops.sin_cos;
            if best.as_ref().is_none_or(|(c, ..)| cost < *c) {
                best = Some((cost, function, form));
            }
        }
        let (_, function, form) = best.expect("every function has a recursive candidate");
        (function, form)
    }

    /// The program of `kind` in its cheapest form ([`Forms::cheapest`]).
    pub fn choose(&self, kind: FunctionKind) -> Program {
        let (function, form) = self.cheapest(kind);
        Program::new(function, form)
    }
}
