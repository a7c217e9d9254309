//! One candidate built: its closed parts lowered and its recursive parts traced into one DAG.

#![allow(non_snake_case)]

use std::rc::Rc;

use super::{Coriolis, Form, Forms, Gravity, Kinetic, Mass, Momenta, VelocityDerivative};
use crate::differentiate::derivatives;
use crate::function::{Function, FunctionKind, Outputs};
use crate::ir::{Dag, Input, Node, Value};
use crate::lower::Lowerer;
use crate::recursive::Tracer;
use crate::simplify::Factored;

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

    fn tau(&mut self, i: usize) -> Value {
        self.dag().leaf(Node::Input(Input::Tau(i)))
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

    /// n = C q̇ + g in `form`'s sources: Newton–Euler with q̈ = 0, or C's rows and g.
    fn nle(&mut self, form: Form) -> Vec<Value> {
        if form.newton_euler {
            return self.tracer.inverse_dynamics(false, form.newton_euler_form);
        }
        let g = self.gravity(form.gravity);
        let c = self.coriolis(form.coriolis);
        (0..self.forms.n).map(|i| self.nle_row(&c, &g, i)).collect()
    }

    /// M with the joints' armature on its diagonal, factored as L D Lᵀ (L unit lower
    /// triangular): `l[i][k]` = L_ik for k < i, and 1/d_k, by the left-looking order of
    /// `dynamics::linalg::cholesky_solve` (each entry of L from the row products before it,
    /// `scaled` = L_ik d_k saving a multiplication per term).
    fn ldl(&mut self, source: Mass) -> (Vec<Vec<Value>>, Vec<Value>) {
        let n = self.forms.n;
        let m = self.mass(source);
        let mut m = self.all_entries(&m);
        for (i, &armature) in self.forms.model.armature.clone().iter().enumerate() {
            let armature = self.dag().constant(armature);
            m[i][i] = self.dag().add(m[i][i], armature);
        }
        let zero = self.dag().constant(0.0);
        let one = self.dag().constant(1.0);
        let mut l = vec![vec![zero; n]; n];
        let mut scaled = vec![vec![zero; n]; n];
        let mut inverse_d = vec![zero; n];
        for j in 0..n {
            let mut pivot = m[j][j];
            for k in 0..j {
                let term = self.dag().mul(l[j][k], scaled[j][k]);
                pivot = self.dag().sub(pivot, term);
            }
            inverse_d[j] = self.dag().div(one, pivot);
            for i in j + 1..n {
                let mut entry = m[i][j];
                for k in 0..j {
                    let term = self.dag().mul(l[i][k], scaled[j][k]);
                    entry = self.dag().sub(entry, term);
                }
                scaled[i][j] = entry;
                l[i][j] = self.dag().mul(entry, inverse_d[j]);
            }
        }
        (l, inverse_d)
    }

    /// x solving L D Lᵀ x = b: L y = b forward, then x = D⁻¹ y − Lᵀ x backward.
    fn ldl_solve(&mut self, l: &[Vec<Value>], inverse_d: &[Value], b: Vec<Value>) -> Vec<Value> {
        let n = b.len();
        let mut x = b;
        for i in 0..n {
            for k in 0..i {
                let term = self.dag().mul(l[i][k], x[k]);
                x[i] = self.dag().sub(x[i], term);
            }
        }
        for i in (0..n).rev() {
            let mut xi = self.dag().mul(x[i], inverse_d[i]);
            for k in i + 1..n {
                let term = self.dag().mul(l[k][i], x[k]);
                xi = self.dag().sub(xi, term);
            }
            x[i] = xi;
        }
        x
    }

    /// X = M⁻¹ from M = L D Lᵀ by X L = L⁻ᵀ D⁻¹, upper triangular with diagonal D⁻¹: for
    /// j from the last column down and i ≥ j, X_ij = δ_ij/d_j − Σ_{k>j} X_ik L_kj, each
    /// X_ik (k > j) known and X symmetric (Takahashi, Fagan & Chin 1973).
    fn ldl_inverse(&mut self, l: &[Vec<Value>], inverse_d: &[Value]) -> Vec<Vec<Value>> {
        let n = inverse_d.len();
        let zero = self.dag().constant(0.0);
        let mut x = vec![vec![zero; n]; n];
        for j in (0..n).rev() {
            for i in (j..n).rev() {
                let mut entry = if i == j { inverse_d[j] } else { zero };
                for k in j + 1..n {
                    let x_ik = if i >= k { x[i][k] } else { x[k][i] };
                    let term = self.dag().mul(x_ik, l[k][j]);
                    entry = self.dag().sub(entry, term);
                }
                x[i][j] = entry;
                x[j][i] = entry;
            }
        }
        x
    }

    /// τ = M q̈ + C q̇ + g of the rigid bodies in `form`'s sources (the armature's I_a q̈ is
    /// added by `with_armature`).
    fn inverse_dynamics(&mut self, form: Form) -> Vec<Value> {
        if form.newton_euler {
            return self.tracer.inverse_dynamics(true, form.newton_euler_form);
        }
        let g = self.gravity(form.gravity);
        let c = self.coriolis(form.coriolis);
        let m = self.mass(form.mass);
        (0..self.forms.n)
            .map(|i| {
                let nle = self.nle_row(&c, &g, i);
                self.row(&m, i, &mut |b: &mut Self, j| b.qdd(j), nle, false, false)
            })
            .collect()
    }

    /// ∂y/∂x (`[i][j]` = ∂yᵢ/∂xⱼ, xⱼ = `input(j)`) of the values `y` by forward-mode
    /// differentiation on the DAG.
    fn jacobian(&mut self, y: &[Value], input: fn(usize) -> Input) -> Vec<Vec<Value>> {
        let n = self.forms.n;
        let symbols = self.forms.symbols;
        let columns: Vec<Vec<Value>> = (0..n)
            .map(|j| derivatives(self.dag(), symbols, y, input(j)))
            .collect();
        (0..n)
            .map(|i| (0..n).map(|j| columns[j][i]).collect())
            .collect()
    }

    /// ∂τ/∂q̇ of the values `tau` of τ(q, q̇, ·) in `form`'s way: forward mode, or 2C.
    fn velocity_jacobian(&mut self, form: Form, tau: &[Value]) -> Vec<Vec<Value>> {
        match form.velocity_derivative {
            VelocityDerivative::Forward => self.jacobian(tau, Input::Qd),
            VelocityDerivative::Coriolis => {
                let c = self.coriolis(form.coriolis);
                let two = self.dag().constant(2.0);
                self.all_entries(&c)
                    .into_iter()
                    .map(|row| row.into_iter().map(|x| self.dag().mul(two, x)).collect())
                    .collect()
            }
        }
    }

    /// q̈ solving M q̈ = τ − τ_F − n in `form`'s sources, with the factorization it took
    /// (L, 1/d).
    fn forward_dynamics(&mut self, form: Form) -> (Vec<Vec<Value>>, Vec<Value>, Vec<Value>) {
        let nle = self.nle(form);
        let friction = self.friction();
        let rhs = (0..self.forms.n)
            .map(|i| {
                let tau = self.tau(i);
                let rhs = self.dag().sub(tau, friction[i]);
                self.dag().sub(rhs, nle[i])
            })
            .collect();
        let (l, inverse_d) = self.ldl(form.mass);
        let qdd = self.ldl_solve(&l, &inverse_d, rhs);
        (l, inverse_d, qdd)
    }

    /// ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹: q̈ solved from M = L D Lᵀ; τ(q, q̇, q̈) of the same form
    /// differentiated with q̈ an input, and the q̈ found put in its place (∂τ/∂q, ∂τ/∂q̇ at
    /// q̈); friction's slope added, and the columns solved with the same factorization:
    /// ∂q̈/∂x = −M⁻¹ ∂τ/∂x.
    fn forward_dynamics_derivatives(&mut self, form: Form) -> Outputs {
        let n = self.forms.n;
        let (l, inverse_d, qdd) = self.forward_dynamics(form);
        let tau = self.inverse_dynamics(form);
        let dtau_dq = self.jacobian(&tau, Input::Q);
        // ∂τ/∂q̇ does not depend on q̈ (τ is M(q) q̈ plus terms in q and q̇), in either way.
        let dtau_dqd = self.velocity_jacobian(form, &tau);
        let entries: Vec<Value> = dtau_dq.iter().chain(&dtau_dqd).flatten().copied().collect();
        let at_qdd = self.dag().substitute(&entries, |input| match input {
            Input::Qdd(k) => Some(qdd[k]),
            _ => None,
        });
        let mut rows = at_qdd.chunks(n).map(<[Value]>::to_vec);
        let dtau_dq: Vec<Vec<Value>> = rows.by_ref().take(n).collect();
        let mut dtau_dqd: Vec<Vec<Value>> = rows.collect();
        let slope = self.friction_slope();
        for (i, slope) in slope.into_iter().enumerate() {
            dtau_dqd[i][i] = self.dag().add(dtau_dqd[i][i], slope);
        }
        let solved = |b: &mut Self, d: &[Vec<Value>]| -> Vec<Vec<Value>> {
            let columns: Vec<Vec<Value>> = (0..n)
                .map(|j| {
                    let column = (0..n).map(|i| d[i][j]).collect();
                    b.ldl_solve(&l, &inverse_d, column)
                })
                .collect();
            (0..n)
                .map(|i| (0..n).map(|j| columns[j][i].negated()).collect())
                .collect()
        };
        let dqdd_dq = solved(self, &dtau_dq);
        let dqdd_dqd = solved(self, &dtau_dqd);
        let minv = self.ldl_inverse(&l, &inverse_d);
        Outputs::Struct(vec![
            Outputs::Matrix(dqdd_dq),
            Outputs::Matrix(dqdd_dqd),
            Outputs::Matrix(minv),
        ])
    }

    /// dτ_F/dq̇ per joint, F_v + F_c (1/ε) sat′(q̇ (1/ε)), as
    /// `dynamics::friction::JointFriction::slope` computes it.
    fn friction_slope(&mut self) -> Vec<Value> {
        (0..self.forms.n)
            .map(|i| {
                let friction = self.forms.model.friction[i];
                let inverse_width = 1.0 / friction.width;
                let qd = self.qd(i);
                let viscous = self.dag().constant(friction.viscous);
                let scaled = self.dag().constant(inverse_width);
                let scaled = self.dag().mul(qd, scaled);
                let slope = self.dag().sign_slope(scaled);
                let coulomb = self.dag().constant(friction.coulomb * inverse_width);
                let coulomb = self.dag().mul(coulomb, slope);
                self.dag().add(viscous, coulomb)
            })
            .collect()
    }

    /// The joints' friction, F_v q̇ + F_c clamp(q̇ · (1/ε)) each, as `dynamics::friction`
    /// computes it.
    fn friction(&mut self) -> Vec<Value> {
        (0..self.forms.n)
            .map(|i| {
                let friction = self.forms.model.friction[i];
                let qd = self.qd(i);
                let viscous = self.dag().constant(friction.viscous);
                let viscous = self.dag().mul(viscous, qd);
                let inverse_width = self.dag().constant(1.0 / friction.width);
                let scaled = self.dag().mul(qd, inverse_width);
                let sign = self.dag().clamp(scaled);
                let coulomb = self.dag().constant(friction.coulomb);
                let coulomb = self.dag().mul(coulomb, sign);
                self.dag().add(viscous, coulomb)
            })
            .collect()
    }

    /// `outputs` of `kind` (rigid bodies only) with the joints' armature I_a added where it
    /// enters: M's diagonal, T (½ I_a q̇²), p (I_a q̇), τ (I_a q̈), `mcgt`'s M and T.
    fn with_armature(&mut self, kind: FunctionKind, outputs: Outputs) -> Outputs {
        let armature = self.forms.model.armature.clone();
        if armature.iter().all(|&a| a == 0.0) {
            return outputs;
        }
        let add_to_diagonal = |b: &mut Self, m: &mut [Vec<Value>]| {
            for (i, &a) in armature.iter().enumerate() {
                let a = b.dag().constant(a);
                m[i][i] = b.dag().add(m[i][i], a);
            }
        };
        let kinetic = |b: &mut Self, t: Value| {
            (0..armature.len()).fold(t, |t, i| {
                let half = b.dag().constant(0.5 * armature[i]);
                let qd = b.qd(i);
                let term = b.dag().mul(half, qd);
                let term = b.dag().mul(term, qd);
                b.dag().add(t, term)
            })
        };
        let times = |b: &mut Self, v: Vec<Value>, input: fn(usize) -> Input| -> Vec<Value> {
            v.into_iter()
                .enumerate()
                .map(|(i, x)| {
                    let a = b.dag().constant(armature[i]);
                    let y = b.dag().leaf(Node::Input(input(i)));
                    let term = b.dag().mul(a, y);
                    b.dag().add(x, term)
                })
                .collect()
        };
        match (kind, outputs) {
            (FunctionKind::MassMatrix, Outputs::Matrix(mut m)) => {
                add_to_diagonal(self, &mut m);
                Outputs::Matrix(m)
            }
            (FunctionKind::KineticEnergy, Outputs::Scalar(t)) => Outputs::Scalar(kinetic(self, t)),
            (FunctionKind::Momentum, Outputs::Vector(p)) => {
                Outputs::Vector(times(self, p, Input::Qd))
            }
            (FunctionKind::InverseDynamics, Outputs::Vector(tau)) => {
                Outputs::Vector(times(self, tau, Input::Qdd))
            }
            (FunctionKind::Mcgt, Outputs::Struct(mut fields)) => {
                if let Outputs::Matrix(m) = &mut fields[0] {
                    add_to_diagonal(self, m);
                }
                if let Outputs::Scalar(t) = fields[3] {
                    fields[3] = Outputs::Scalar(kinetic(self, t));
                }
                Outputs::Struct(fields)
            }
            (_, outputs) => outputs,
        }
    }

    fn build(mut self, form: Form) -> Function {
        let n = self.forms.n;
        let closed = self.forms.closed;
        let outputs = match form.kind {
            FunctionKind::Friction => Outputs::Vector(self.friction()),
            FunctionKind::Armature => Outputs::Vector(
                (0..n)
                    .map(|i| {
                        let armature = self.forms.model.armature[i];
                        self.dag().constant(armature)
                    })
                    .collect(),
            ),
            FunctionKind::MassMatrix => {
                let m = self.mass(form.mass);
                Outputs::Matrix(self.all_entries(&m))
            }
            FunctionKind::MassMatrixInverse => {
                let (l, inverse_d) = self.ldl(form.mass);
                Outputs::Matrix(self.ldl_inverse(&l, &inverse_d))
            }
            FunctionKind::ForwardDynamics => Outputs::Vector(self.forward_dynamics(form).2),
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
            FunctionKind::Nle => Outputs::Vector(self.nle(form)),
            FunctionKind::InverseDynamics => Outputs::Vector(self.inverse_dynamics(form)),
            FunctionKind::InverseDynamicsDerivatives => {
                // The armature's I_a q̈ depends on neither q nor q̇.
                let tau = self.inverse_dynamics(form);
                let dq = self.jacobian(&tau, Input::Q);
                let dqd = self.velocity_jacobian(form, &tau);
                Outputs::Struct(vec![Outputs::Matrix(dq), Outputs::Matrix(dqd)])
            }
            FunctionKind::ForwardDynamicsDerivatives => self.forward_dynamics_derivatives(form),
            FunctionKind::FrictionSlope => Outputs::Vector(self.friction_slope()),
            FunctionKind::Mcgt => {
                let m = self.mass(form.mass);
                let m_values = self.all_entries(&m);
                let c = self.coriolis(form.coriolis);
                let c = self.all_entries(&c);
                let g = self.gravity(form.gravity);
                let g = self.all_elements(&g);
                let t = self.kinetic(form.kinetic);
                Outputs::Struct(vec![
                    Outputs::Matrix(m_values),
                    Outputs::Matrix(c),
                    Outputs::Vector(g),
                    Outputs::Scalar(t),
                ])
            }
        };
        let outputs = self.with_armature(form.kind, outputs);
        debug_assert!(outputs.has_shape(form.kind.output(), n), "{form}");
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
