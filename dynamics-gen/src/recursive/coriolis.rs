//! The Christoffel factorization C(q, q̇) in O(n²) (Echeandia & Wensing 2021), in body
//! frames with composites relative to each link, which keeps the traced program short.
//!
//! With Īᵢ the composite inertia of links i..n, Yᵢ = Īᵢ sᵢ and, backward,
//! Kᵢ = X*ᵀ(K_{i+1} + q̇_{i+1} İ(Ī_{i+1}, s_{i+1}))X (the coordinate rate of Īᵢ) and
//! Rᵢ = X*ᵀ(R_{i+1} + q̇_{i+1} Y_{i+1}) (the subtree's momentum relative to link i):
//!
//! Fᵢ = ½(Vᵢ ×* Yᵢ + Kᵢ sᵢ + sᵢ ×* Rᵢ + İ(Īᵢ, sᵢ) Vᵢ), Gᵢ = ½(Vᵢ ×* Yᵢ + Kᵢ sᵢ − sᵢ ×* Rᵢ − İ(Īᵢ, sᵢ) Vᵢ),
//!
//! and, carrying Yᵢ, Fᵢ, Gᵢ down to every ancestor j: C_ji = s_j · Fᵢ (j ≤ i),
//! C_ij = Ṡ_j · Yᵢ + s_j · Gᵢ (j < i). This is the unique C with C q̇ the Coriolis and
//! centrifugal torque and Γ_ijk = Γ_ikj, i.e. the Christoffel symbols of M (paper eq. 4:
//! Ṁ = C + Cᵀ). K and R are carried at half scale, which absorbs every ½; for a revolute
//! joint about a coordinate axis the terms of Fᵢ and Gᵢ that cancel are left out by writing
//! them explicitly.
//!
//! Yᵢ and Fᵢ go down through the same stages side by side; their components are recorded as
//! lane pairs, which the emitter may compute as two-lane values ([`crate::lanes`]).

use super::Tracer;
use super::spatial::{Inertia, Spatial, Sym3};
use crate::ir::Value;

/// What the Coriolis recursion computes that other quantities of the same state reuse.
#[derive(Debug, Clone)]
pub struct CoriolisParts {
    /// C of the traced variables, by rows.
    pub c: Vec<Vec<Value>>,
    /// ½ Rᵢ: the momentum of links i..n relative to link i, halved, in body frame i.
    pub half_relative_momentum: Vec<Spatial>,
}

impl Tracer<'_> {
    /// The recursion's results (cached for the evaluation).
    pub fn coriolis_parts(&mut self) -> CoriolisParts {
        self.prepare();
        if let Some(parts) = &self.cache.coriolis {
            return parts.clone();
        }
        let n = self.dof();
        let composites = self.composites();
        let (velocities, rates) = self.velocities();
        let half = self.constant(0.5);
        let mut y = vec![self.spatial_zero(); n];
        let mut f = vec![self.spatial_zero(); n];
        let mut g = vec![self.spatial_zero(); n];
        let mut half_r = vec![self.spatial_zero(); n];
        let zero = self.zero();
        let mut half_k = Inertia {
            m: zero,
            h: [zero; 3],
            j: Sym3([zero; 6]),
        };
        let mut r = self.spatial_zero();
        for i in (0..n).rev() {
            if i + 1 < n {
                let qd = self.qd(i + 1);
                let half_qd = self.mul(half, qd);
                let e = self.idot(&composites[i + 1], self.axes[i + 1]);
                let source = self.iscale(half_qd, &e);
                let sum = self.iadd(&half_k, &source);
                let stages = self.stages[i + 1].clone();
                half_k = self.inertia_down(&stages, &sum);
                let y_source = self.sscale(half_qd, y[i + 1]);
                let sum = self.sadd(r, y_source);
                r = self.force_down(&stages, sum);
            }
            y[i] = self.iapply(&composites[i], self.axes[i]);
            (f[i], g[i]) = self.f_and_g(i, &composites[i], velocities[i], &half_k, r);
            half_r[i] = r;
        }
        let mut c = vec![vec![zero; n]; n];
        for i in 0..n {
            let (mut yi, mut fi, mut gi) = (y[i], f[i], g[i]);
            c[i][i] = self.sdot(self.axes[i], fi);
            for j in (0..i).rev() {
                let stages = self.stages[j + 1].clone();
                yi = self.force_down(&stages, yi);
                fi = self.force_down(&stages, fi);
                self.pair_lanes(0, yi, fi);
                c[j][i] = self.sdot(self.axes[j], fi);
                gi = self.force_down(&stages, gi);
                let a = self.sdot(rates[j], yi);
                let b = self.sdot(self.axes[j], gi);
                c[i][j] = self.add(a, b);
            }
        }
        let parts = CoriolisParts {
            c,
            half_relative_momentum: half_r,
        };
        self.cache.coriolis = Some(parts.clone());
        parts
    }

    /// C(q, q̇), by rows, re-signed for the description's variables.
    pub fn coriolis_matrix(&mut self) -> Vec<Vec<Value>> {
        self.prepare();
        let c = self.coriolis_parts().c;
        let n = self.dof();
        (0..n)
            .map(|i| (0..n).map(|j| self.out2(i, j, c[i][j])).collect())
            .collect()
    }

    /// Fᵢ and Gᵢ from the composite Īᵢ, the velocity Vᵢ, ½Kᵢ and ½Rᵢ.
    fn f_and_g(
        &mut self,
        i: usize,
        composite: &Inertia,
        velocity: Spatial,
        half_k: &Inertia,
        half_r: Spatial,
    ) -> (Spatial, Spatial) {
        let s = self.axes[i];
        let ks = self.iapply(half_k, s);
        let sr = self.fcross(s, half_r);
        let (w, v) = (velocity.ang, velocity.lin);
        let (up, um) = match self.model.revolute_coordinate_axis(i) {
            Some(k) => {
                // U± = V ×* Y ± İ(Ī, s) V, written out for s = (e_k; 0): the axial
                // component of U⁺'s angular part vanishes.
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                let jm = &composite.j;
                let h = composite.h;
                let half = self.constant(0.5);
                let t = self.sub(jm.get(a, a), jm.get(b, b));
                let tp = self.add(t, jm.get(k, k));
                let tm = self.sub(t, jm.get(k, k));
                let (hsp, hsm) = (self.mul(half, tp), self.mul(half, tm));
                let zero = self.zero();
                let mut f_y = [zero; 3];
                f_y[a] = self.neg(h[b]);
                f_y[b] = h[a];
                let vf = self.cross(v, f_y);
                let mut upa = [zero; 3];
                let mut uma = [zero; 3];
                upa[a] = self.signed_products(&[
                    (hsp, w[b], false),
                    (jm.get(b, k), w[k], true),
                    (jm.get(a, b), w[a], true),
                ]);
                upa[b] = self.signed_products(&[
                    (hsm, w[a], false),
                    (jm.get(a, k), w[k], false),
                    (jm.get(a, b), w[b], false),
                ]);
                let x = self.signed_products(&[(jm.get(a, b), w[a], false), (hsm, w[b], true)]);
                uma[a] = self.add(x, vf[a]);
                let x = self.signed_products(&[(hsp, w[a], true), (jm.get(a, b), w[b], true)]);
                uma[b] = self.add(x, vf[b]);
                let x = self
                    .signed_products(&[(w[a], jm.get(b, k), false), (w[b], jm.get(a, k), true)]);
                uma[k] = self.add(x, vf[k]);
                let up = Spatial {
                    ang: upa,
                    lin: self.cross(w, f_y),
                };
                let um = Spatial {
                    ang: uma,
                    lin: [zero; 3],
                };
                (up, um)
            }
            None => {
                let y = self.iapply(composite, s);
                let e = self.idot(composite, s);
                let jew = self.sym_apply(&e.j, w);
                let wn = self.cross(w, y.ang);
                let half = self.constant(0.5);
                let sum = self.vadd(wn, jew);
                let difference = self.vsub(wn, jew);
                let up = Spatial {
                    ang: self.vscale(half, sum),
                    lin: self.cross(w, y.lin),
                };
                let half_difference = self.vscale(half, difference);
                let vf = self.cross(v, y.lin);
                let zero = self.zero();
                let um = Spatial {
                    ang: self.vadd(half_difference, vf),
                    lin: [zero; 3],
                };
                (up, um)
            }
        };
        let plus = self.sadd(ks, sr);
        let minus = self.ssub(ks, sr);
        (self.sadd(up, plus), self.sadd(um, minus))
    }
}
