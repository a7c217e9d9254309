//! The forms of each emitted function and the choice between them.
//!
//! Every quantity has several sources: its closed form (from [`crate::derive`], when the
//! derivation stayed within its budget), a recursive algorithm (from [`crate::recursive`]),
//! or other quantities of the same state (T from M, β from C and g, ...). A function's
//! candidates are the combinations of sources of what it returns; each is built into its own
//! DAG — closed and recursive parts side by side, sharing the sines and cosines and every
//! common subexpression — and the one with the fewest live operations kept (the first on
//! ties). Its [`Form`] is written into the generated file's header.

#![allow(non_snake_case)]

use std::fmt;
use std::rc::Rc;

use crate::function::{Function, FunctionKind, Outputs};
use crate::ir::{Dag, Input, Node, Value};
use crate::lower::Lowerer;
use crate::recursive::{ChainModel, NewtonEulerForm, Tracer};
use crate::simplify::Factored;
use crate::symbolic::Symbols;

/// The closed forms of one robot as factored trees, each `None` when its derivation was
/// abandoned past the budget.
#[derive(Debug, Clone, Default)]
pub struct ClosedForms {
    /// M(q) by rows.
    pub M: Option<Vec<Vec<Rc<Factored>>>>,
    /// C(q, q̇) by rows (the Christoffel factorization).
    pub C: Option<Vec<Vec<Rc<Factored>>>>,
    /// g(q).
    pub g: Option<Vec<Rc<Factored>>>,
    /// T(q, q̇).
    pub T: Option<Rc<Factored>>,
    /// U(q).
    pub U: Option<Rc<Factored>>,
    /// p = M q̇.
    pub p: Option<Vec<Rc<Factored>>>,
    /// β = g − Cᵀ q̇.
    pub beta: Option<Vec<Rc<Factored>>>,
}

impl ClosedForms {
    /// The shortest factored form of every closed form of `derived`.
    pub fn new(derived: &crate::derive::Derived, simplifier: &crate::simplify::Simplifier) -> Self {
        let matrix = |m: &Vec<Vec<crate::symbolic::Poly>>| -> Vec<Vec<Rc<Factored>>> {
            m.iter()
                .map(|row| row.iter().map(|p| simplifier.best(p)).collect())
                .collect()
        };
        let vector = |v: &Vec<crate::symbolic::Poly>| -> Vec<Rc<Factored>> {
            v.iter().map(|p| simplifier.best(p)).collect()
        };
        ClosedForms {
            M: derived.M.as_ref().map(matrix),
            C: derived.C.as_ref().map(matrix),
            g: Some(vector(&derived.g)),
            T: derived.T.as_ref().map(|t| simplifier.best(t)),
            U: Some(simplifier.best(&derived.U)),
            p: derived.p.as_ref().map(vector),
            beta: derived.beta.as_ref().map(vector),
        }
    }
}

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
    kind: FunctionKind,
}

impl Form {
    /// The function it is a form of.
    pub fn kind(&self) -> FunctionKind {
        self.kind
    }

    /// Whether nothing of it is a closed form.
    pub fn is_recursive(&self) -> bool {
        self.to_string()
            .split(", ")
            .all(|part| !part.contains("closed"))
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
            FunctionKind::MassMatrix => f.write_str(mass(self.mass)),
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

/// What one joint angle's sine and cosine cost, in additions and multiplications: four
/// angles take about 28 ns in one `sin_cos4` where straight-line code runs about 6 operations
/// a nanosecond. A form that needs one angle more must save this many operations to win.
pub const ANGLE_COST: usize = 40;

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

    /// Every candidate form of `kind`, the closed ones first.
    pub fn candidates(&self, kind: FunctionKind) -> Vec<Form> {
        let c = self.closed;
        let mass: Vec<Mass> =
            c.M.as_ref()
                .map(|_| Mass::Closed)
                .into_iter()
                .chain([Mass::Recursive])
                .collect();
        let coriolis: Vec<Coriolis> =
            c.C.as_ref()
                .map(|_| Coriolis::Closed)
                .into_iter()
                .chain([Coriolis::Recursive])
                .collect();
        let gravity: Vec<Gravity> =
            c.g.as_ref()
                .map(|_| Gravity::Closed)
                .into_iter()
                .chain([Gravity::Recursive, Gravity::Composite])
                .collect();
        let kinetic: Vec<Kinetic> =
            c.T.as_ref()
                .map(|_| Kinetic::Closed)
                .into_iter()
                .chain(mass.iter().map(|&m| Kinetic::FromMass(m)))
                .chain([Kinetic::Recursive])
                .collect();
        let base = Form {
            mass: mass[0],
            coriolis: coriolis[0],
            gravity: gravity[0],
            kinetic: kinetic[0],
            potential_closed: c.U.is_some(),
            momenta: Momenta::Recursive,
            newton_euler: false,
            newton_euler_form: NewtonEulerForm::Spatial,
            kind,
        };
        let mut out = Vec::new();
        match kind {
            FunctionKind::MassMatrix => out.extend(mass.iter().map(|&mass| Form { mass, ..base })),
            FunctionKind::CoriolisMatrix => {
                out.extend(coriolis.iter().map(|&coriolis| Form { coriolis, ..base }))
            }
            FunctionKind::Gravity => {
                out.extend(gravity.iter().map(|&gravity| Form { gravity, ..base }))
            }
            FunctionKind::KineticEnergy => {
                out.extend(kinetic.iter().map(|&kinetic| Form { kinetic, ..base }))
            }
            FunctionKind::PotentialEnergy => out.extend(
                c.U.iter()
                    .map(|_| true)
                    .chain([false])
                    .map(|potential_closed| Form {
                        potential_closed,
                        ..base
                    }),
            ),
            FunctionKind::Momentum => {
                if c.p.is_some() {
                    out.push(Form {
                        momenta: Momenta::Closed,
                        ..base
                    });
                }
                for &mass in &mass {
                    out.push(Form {
                        mass,
                        momenta: Momenta::FromMatrix,
                        ..base
                    });
                }
                for momenta in [Momenta::Recursive, Momenta::Composite] {
                    out.push(Form { momenta, ..base });
                }
            }
            FunctionKind::Beta => {
                if c.beta.is_some() {
                    out.push(Form {
                        momenta: Momenta::Closed,
                        ..base
                    });
                }
                for &gravity in &gravity {
                    for &coriolis in &coriolis {
                        out.push(Form {
                            gravity,
                            coriolis,
                            momenta: Momenta::FromMatrix,
                            ..base
                        });
                    }
                    for momenta in [Momenta::Recursive, Momenta::Composite] {
                        out.push(Form {
                            gravity,
                            momenta,
                            ..base
                        });
                    }
                }
            }
            FunctionKind::Nle | FunctionKind::InverseDynamics => {
                for &gravity in &gravity {
                    for &coriolis in &coriolis {
                        for &mass in &mass {
                            out.push(Form {
                                gravity,
                                coriolis,
                                mass,
                                ..base
                            });
                            if kind == FunctionKind::Nle {
                                break;
                            }
                        }
                    }
                }
                for newton_euler_form in [
                    NewtonEulerForm::Spatial,
                    NewtonEulerForm::Centroidal,
                    NewtonEulerForm::Classical,
                    NewtonEulerForm::ClassicalMomentsFromU,
                ] {
                    out.push(Form {
                        newton_euler: true,
                        newton_euler_form,
                        ..base
                    });
                }
            }
            FunctionKind::Mcgt => {
                for &mass in &mass {
                    for &coriolis in &coriolis {
                        for &gravity in &gravity {
                            for &kinetic in &kinetic {
                                out.push(Form {
                                    mass,
                                    coriolis,
                                    gravity,
                                    kinetic,
                                    ..base
                                });
                            }
                        }
                    }
                }
            }
        }
        out
    }

    /// The function `kind` in the candidate form with the fewest live operations, each sine
    /// and cosine pair counted as [`ANGLE_COST`] of them (the first on ties), and that form.
    pub fn lower(&self, kind: FunctionKind) -> (Function, Form) {
        let mut best: Option<(usize, Function, Form)> = None;
        for form in self.candidates(kind) {
            let function = self.build(form);
            let ops = function.op_count(self.symbols);
            let cost = ops.flops() + ANGLE_COST * ops.sin_cos;
            if best.as_ref().is_none_or(|(c, ..)| cost < *c) {
                best = Some((cost, function, form));
            }
        }
        let (_, function, form) = best.expect("every function has a recursive candidate");
        (function, form)
    }
}

impl Forms<'_> {
    /// The function of one candidate form.
    pub fn build(&self, form: Form) -> Function {
        Builder::new(self).build(form)
    }
}

/// Builds one candidate: closed parts lowered and recursive parts traced into one DAG.
/// Closed entries are lowered where they are first used, in the order of the formulas, so
/// that a closed form's program is the same whatever else the DAG holds.
struct Builder<'f, 'a> {
    forms: &'f Forms<'a>,
    tracer: Tracer<'a>,
    lowerer: Lowerer<'a>,
}

/// A matrix whose entries are closed forms to lower on use, or traced values.
enum Matrix<'a> {
    Closed(&'a [Vec<Rc<Factored>>]),
    Traced(Vec<Vec<Value>>),
}

/// A vector whose entries are closed forms to lower on use, or traced values.
enum Vector<'a> {
    Closed(&'a [Rc<Factored>]),
    Traced(Vec<Value>),
}

impl<'f, 'a> Builder<'f, 'a> {
    fn new(forms: &'f Forms<'a>) -> Self {
        Builder {
            forms,
            tracer: Tracer::new(forms.model),
            lowerer: Lowerer::new(forms.symbols),
        }
    }

    fn dag(&mut self) -> &mut Dag {
        self.tracer.dag()
    }

    fn lower(&mut self, f: &Factored) -> Value {
        self.lowerer.lower(self.tracer.dag(), f)
    }

    fn entry(&mut self, m: &Matrix, i: usize, j: usize) -> Value {
        match m {
            Matrix::Closed(f) => self.lower(&f[i][j]),
            Matrix::Traced(v) => v[i][j],
        }
    }

    fn element(&mut self, v: &Vector, i: usize) -> Value {
        match v {
            Vector::Closed(f) => self.lower(&f[i]),
            Vector::Traced(v) => v[i],
        }
    }

    fn all_entries(&mut self, m: &Matrix) -> Vec<Vec<Value>> {
        let n = self.forms.n;
        (0..n)
            .map(|i| (0..n).map(|j| self.entry(m, i, j)).collect())
            .collect()
    }

    fn all_elements(&mut self, v: &Vector) -> Vec<Value> {
        (0..self.forms.n).map(|i| self.element(v, i)).collect()
    }

    fn qd(&mut self, i: usize) -> Value {
        self.dag().leaf(Node::Input(Input::Qd(i)))
    }

    fn qdd(&mut self, i: usize) -> Value {
        self.dag().leaf(Node::Input(Input::Qdd(i)))
    }

    fn mass(&mut self, source: Mass) -> Matrix<'a> {
        match (source, &self.forms.closed.M) {
            (Mass::Closed, Some(m)) => Matrix::Closed(m),
            _ => Matrix::Traced(self.tracer.mass_matrix()),
        }
    }

    fn coriolis(&mut self, source: Coriolis) -> Matrix<'a> {
        match (source, &self.forms.closed.C) {
            (Coriolis::Closed, Some(c)) => Matrix::Closed(c),
            _ => Matrix::Traced(self.tracer.coriolis_matrix()),
        }
    }

    fn gravity(&mut self, source: Gravity) -> Vector<'a> {
        match (source, &self.forms.closed.g) {
            (Gravity::Closed, Some(g)) => Vector::Closed(g),
            (Gravity::Composite, _) => Vector::Traced(self.tracer.gravity_from_composites()),
            _ => Vector::Traced(self.tracer.gravity()),
        }
    }

    /// T = Σᵢ q̇ᵢ (½ M_ii q̇ᵢ + Σ_{j>i} M_ij q̇ⱼ).
    fn kinetic(&mut self, source: Kinetic) -> Value {
        match (source, &self.forms.closed.T) {
            (Kinetic::Closed, Some(t)) => self.lower(t),
            (Kinetic::FromMass(mass), _) => {
                let m = self.mass(mass);
                let n = self.forms.n;
                let mut total = self.dag().constant(0.0);
                for i in 0..n {
                    let half = self.dag().constant(0.5);
                    let mii = self.entry(&m, i, i);
                    let half_m = self.dag().mul(half, mii);
                    let qdi = self.qd(i);
                    let mut inner = self.dag().mul(half_m, qdi);
                    for j in i + 1..n {
                        let mij = self.entry(&m, i, j);
                        let qdj = self.qd(j);
                        let term = self.dag().mul(mij, qdj);
                        inner = self.dag().add(inner, term);
                    }
                    let term = self.dag().mul(qdi, inner);
                    total = self.dag().add(total, term);
                }
                total
            }
            _ => self.tracer.kinetic_energy(),
        }
    }

    /// `start + Σ_j ±A_ij x_j` (`transpose`: A_ji) with the entries lowered in that order.
    fn row(
        &mut self,
        a: &Matrix,
        i: usize,
        x: &mut dyn FnMut(&mut Self, usize) -> Value,
        start: Value,
        transpose: bool,
        subtract: bool,
    ) -> Value {
        (0..self.forms.n).fold(start, |acc, j| {
            let entry = if transpose {
                self.entry(a, j, i)
            } else {
                self.entry(a, i, j)
            };
            let xj = x(self, j);
            let term = self.dag().mul(entry, xj);
            if subtract {
                self.dag().sub(acc, term)
            } else {
                self.dag().add(acc, term)
            }
        })
    }

    /// C q̇ + g, row i.
    fn nle_row(&mut self, c: &Matrix, g: &Vector, i: usize) -> Value {
        let gi = self.element(g, i);
        self.row(c, i, &mut |b: &mut Self, j| b.qd(j), gi, false, false)
    }

    fn build(mut self, form: Form) -> Function {
        let n = self.forms.n;
        let closed = self.forms.closed;
        let outputs = match form.kind {
            FunctionKind::MassMatrix => {
                let m = self.mass(form.mass);
                Outputs::Matrix(self.all_entries(&m))
            }
            FunctionKind::CoriolisMatrix => {
                let c = self.coriolis(form.coriolis);
                Outputs::Matrix(self.all_entries(&c))
            }
            FunctionKind::Gravity => {
                let g = self.gravity(form.gravity);
                Outputs::Vector(self.all_elements(&g))
            }
            FunctionKind::KineticEnergy => Outputs::Scalar(self.kinetic(form.kinetic)),
            FunctionKind::PotentialEnergy => {
                Outputs::Scalar(match (&closed.U, form.potential_closed) {
                    (Some(u), true) => self.lower(u),
                    _ => self.tracer.potential_energy(),
                })
            }
            FunctionKind::Momentum => Outputs::Vector(match (form.momenta, &closed.p) {
                (Momenta::Closed, Some(p)) => self.all_elements(&Vector::Closed(p)),
                (Momenta::FromMatrix, _) => {
                    let m = self.mass(form.mass);
                    (0..n)
                        .map(|i| {
                            let zero = self.dag().constant(0.0);
                            self.row(&m, i, &mut |b: &mut Self, j| b.qd(j), zero, false, false)
                        })
                        .collect()
                }
                (Momenta::Composite, _) => self.tracer.momentum(true),
                _ => self.tracer.momentum(false),
            }),
            FunctionKind::Beta => Outputs::Vector(match (form.momenta, &closed.beta) {
                (Momenta::Closed, Some(beta)) => self.all_elements(&Vector::Closed(beta)),
                (Momenta::FromMatrix, _) => {
                    let g = self.gravity(form.gravity);
                    let c = self.coriolis(form.coriolis);
                    (0..n)
                        .map(|j| {
                            let gj = self.element(&g, j);
                            self.row(&c, j, &mut |b: &mut Self, i| b.qd(i), gj, true, true)
                        })
                        .collect()
                }
                (momenta, _) => {
                    let g = self.gravity(form.gravity);
                    let g = self.all_elements(&g);
                    self.tracer.beta(&g, momenta == Momenta::Composite)
                }
            }),
            FunctionKind::Nle | FunctionKind::InverseDynamics if form.newton_euler => {
                let accelerations = form.kind == FunctionKind::InverseDynamics;
                Outputs::Vector(
                    self.tracer
                        .inverse_dynamics(accelerations, form.newton_euler_form),
                )
            }
            FunctionKind::Nle => {
                let g = self.gravity(form.gravity);
                let c = self.coriolis(form.coriolis);
                Outputs::Vector((0..n).map(|i| self.nle_row(&c, &g, i)).collect())
            }
            FunctionKind::InverseDynamics => {
                let g = self.gravity(form.gravity);
                let c = self.coriolis(form.coriolis);
                let m = self.mass(form.mass);
                Outputs::Vector(
                    (0..n)
                        .map(|i| {
                            let nle = self.nle_row(&c, &g, i);
                            self.row(&m, i, &mut |b: &mut Self, j| b.qdd(j), nle, false, false)
                        })
                        .collect(),
                )
            }
            FunctionKind::Mcgt => {
                let m = self.mass(form.mass);
                let m_values = self.all_entries(&m);
                let c = self.coriolis(form.coriolis);
                let c = self.all_entries(&c);
                let g = self.gravity(form.gravity);
                let g = self.all_elements(&g);
                let t = self.kinetic(form.kinetic);
                Outputs::Mcgt {
                    m: m_values,
                    c,
                    g,
                    t,
                }
            }
        };
        let labels = self.lowerer.labels();
        let lanes = self.tracer.lane_pairs();
        Function {
            kind: form.kind,
            dag: self.tracer.into_dag(),
            outputs,
            labels,
            lanes,
        }
    }
}
