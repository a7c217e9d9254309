//! The composite-rigid-body algorithm (Walker & Orin 1982; Featherstone 2008, §6.2) in body
//! frames: composite inertias Īᵢ = Iᵢ + X*ᵀ Ī_{i+1} X, and M_ji = s_j · (Īᵢ sᵢ carried down
//! to body j). Columns i and i − 1 are carried down side by side below body i − 1, and
//! their components are recorded as lane pairs ([`crate::lanes`]).

use super::Tracer;
use super::spatial::Inertia;
use crate::ir::Value;

impl Tracer<'_> {
    /// The composite inertias Īᵢ of links i..n, each in body frame i.
    pub fn composites(&mut self) -> Vec<Inertia> {
        self.prepare();
        if let Some(c) = &self.cache.composites {
            return c.clone();
        }
        let n = self.dof();
        let mut out = vec![self.inertias[n - 1]; n];
        for i in (0..n - 1).rev() {
            let stages = self.stages[i + 1].clone();
            let carried = self.inertia_down(&stages, &out[i + 1]);
            let own = self.inertias[i];
            out[i] = self.iadd(&own, &carried);
        }
        self.cache.composites = Some(out.clone());
        out
    }

    /// M(q), by rows, re-signed for the description's variables.
    pub fn mass_matrix(&mut self) -> Vec<Vec<Value>> {
        self.prepare();
        let n = self.dof();
        let composites = self.composites();
        let mut m = vec![vec![self.zero(); n]; n];
        let mut carried = vec![Vec::new(); n];
        for i in 0..n {
            let mut y = self.iapply(&composites[i], self.axes[i]);
            m[i][i] = self.sdot(self.axes[i], y);
            for j in (0..i).rev() {
                let stages = self.stages[j + 1].clone();
                y = self.force_down(&stages, y);
                carried[i].push(y);
                let mji = self.sdot(self.axes[j], y);
                m[i][j] = self.out2(i, j, mji);
                m[j][i] = m[i][j];
            }
        }
        // Columns i and i − 1 go down through the same stages below body i − 1: lane pairs.
        for i in (1..n).rev().step_by(2) {
            for (&a, &b) in carried[i][1..].iter().zip(&carried[i - 1]) {
                self.pair_lanes(1, a, b);
            }
        }
        m
    }
}
