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

/// How many of the cheapest forms of a function the functions built on it try: q̈ on the
/// forms of n, the derivatives on the forms of τ and q̈.
pub const SHORTLIST: usize = 2;

impl Forms<'_> {
    /// The function `kind` in the candidate form with the fewest live operations, each sine
    /// and cosine pair counted as [`ANGLE_COST`] of them and each division as
    /// [`DIVISION_COST`] (the first on ties), and that form. The functions built on another
    /// one range over the [`SHORTLIST`] cheapest forms of it only (`shortlist`), where the
    /// rest would cost the same work again for little.
    pub fn cheapest(&self, kind: FunctionKind) -> (Function, Form) {
        self.ranked(self.shortlist(kind))
            .into_iter()
            .next()
            .map(|(_, function, form)| (function, form))
            .expect("every function has a recursive candidate")
    }

    /// The program of `kind` in its cheapest form ([`Forms::cheapest`]).
    pub fn choose(&self, kind: FunctionKind) -> Program {
        let (function, form) = self.cheapest(kind);
        Program::new(function, form)
    }

    /// The forms `cheapest` tries for `kind`: every candidate, except for q̈ (every source of M
    /// with the cheapest forms of n) and the derivatives (the cheapest forms of what they
    /// differentiate, each with ∂τ/∂q̇ by forward mode and as 2C).
    fn shortlist(&self, kind: FunctionKind) -> Vec<Form> {
        let best = |of: FunctionKind| -> Vec<Form> {
            let ranked = self.ranked(self.shortlist(of));
            ranked
                .into_iter()
                .take(SHORTLIST)
                .map(|(_, _, form)| Form { kind, ..form })
                .collect()
        };
        let coriolis: Vec<_> = self
            .candidates(FunctionKind::CoriolisMatrix)
            .into_iter()
            .map(|form| form.coriolis)
            .collect();
        match kind {
            FunctionKind::ForwardDynamics => {
                let masses: Vec<Form> = self.candidates(FunctionKind::MassMatrix);
                best(FunctionKind::Nle)
                    .into_iter()
                    .flat_map(|nle| {
                        masses.iter().map(move |m| Form {
                            mass: m.mass,
                            ..nle
                        })
                    })
                    .collect()
            }
            FunctionKind::InverseDynamicsDerivatives => {
                self.derivative_forms(kind, best(FunctionKind::InverseDynamics), &coriolis)
            }
            FunctionKind::ForwardDynamicsDerivatives => {
                self.derivative_forms(kind, best(FunctionKind::ForwardDynamics), &coriolis)
            }
            _ => self.candidates(kind),
        }
    }

    /// `forms` built, cheapest first (stable: the first of equals first), with their costs.
    fn ranked(&self, forms: Vec<Form>) -> Vec<(usize, Function, Form)> {
        let mut ranked: Vec<(usize, Function, Form)> = forms
            .into_iter()
            .map(|form| {
                let function = self.build(form);
                let ops = function.op_count(self.symbols);
                let cost = ops.flops() + DIVISION_COST * ops.divs + ANGLE_COST * ops.sin_cos;
                (cost, function, form)
            })
            .collect();
        ranked.sort_by_key(|(cost, ..)| *cost);
        ranked
    }
}
