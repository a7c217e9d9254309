//! Traced spatial algebra (Featherstone 2008, ch. 2): 3-vectors, motion and force vectors
//! `(angular; linear)` in the coordinates of one frame, and rigid-body inertias `(m, h, J)`
//! about the frame's origin, each operation recorded in the DAG.

use super::Tracer;
use crate::ir::Value;

/// A traced 3-vector.
pub type V3 = [Value; 3];

/// A motion vector `(ω; v)` or a force vector `(n; f)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spatial {
    /// Angular part (ω, or the moment n).
    pub ang: V3,
    /// Linear part (v at the origin, or the resultant f).
    pub lin: V3,
}

/// A symmetric 3×3 matrix by its six entries `[xx, yy, zz, xy, xz, yz]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sym3(pub [Value; 6]);

impl Sym3 {
    /// Entry (a, b).
    pub fn get(&self, a: usize, b: usize) -> Value {
        match (a.min(b), a.max(b)) {
            (0, 0) => self.0[0],
            (1, 1) => self.0[1],
            (2, 2) => self.0[2],
            (0, 1) => self.0[3],
            (0, 2) => self.0[4],
            _ => self.0[5],
        }
    }

    /// From a function of (a, b) evaluated on the upper triangle.
    pub fn from_fn(mut f: impl FnMut(usize, usize) -> Value) -> Sym3 {
        Sym3([f(0, 0), f(1, 1), f(2, 2), f(0, 1), f(0, 2), f(1, 2)])
    }
}

/// A rigid body's spatial inertia about the frame origin: mass m, first moment h = m c and
/// rotational inertia J about the origin; or, with m = 0, an inertia's rate İ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass \[kg\].
    pub m: Value,
    /// First moment m c \[kg·m\].
    pub h: V3,
    /// Rotational inertia about the origin \[kg·m²\].
    pub j: Sym3,
}

impl Tracer<'_> {
    /// `a + b`.
    pub fn vadd(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|k| self.add(a[k], b[k]))
    }

    /// `a − b`.
    pub fn vsub(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|k| self.sub(a[k], b[k]))
    }

    /// `k · a`.
    pub fn vscale(&mut self, k: Value, a: V3) -> V3 {
        a.map(|x| self.mul(k, x))
    }

    /// `Σ ±xᵢ yᵢ` over `terms` `(xᵢ, yᵢ, minus)`, added in order.
    pub fn signed_products(&mut self, terms: &[(Value, Value, bool)]) -> Value {
        terms.iter().fold(self.zero(), |acc, &(x, y, minus)| {
            let p = self.mul(x, y);
            if minus {
                self.sub(acc, p)
            } else {
                self.add(acc, p)
            }
        })
    }

    /// `a · b`.
    pub fn dot(&mut self, a: V3, b: V3) -> Value {
        let (x, y, z) = (
            self.mul(a[0], b[0]),
            self.mul(a[1], b[1]),
            self.mul(a[2], b[2]),
        );
        let xy = self.add(x, y);
        self.add(xy, z)
    }

    /// `a × b`.
    pub fn cross(&mut self, a: V3, b: V3) -> V3 {
        [(1, 2), (2, 0), (0, 1)].map(|(i, j)| {
            let (p, q) = (self.mul(a[i], b[j]), self.mul(a[j], b[i]));
            self.sub(p, q)
        })
    }

    /// `M v` for a symmetric `M`.
    pub fn sym_apply(&mut self, m: &Sym3, v: V3) -> V3 {
        [0, 1, 2].map(|a| {
            let row = [m.get(a, 0), m.get(a, 1), m.get(a, 2)];
            self.dot(row, v)
        })
    }

    /// The zero spatial vector.
    pub fn spatial_zero(&mut self) -> Spatial {
        let z = self.zero();
        Spatial {
            ang: [z; 3],
            lin: [z; 3],
        }
    }

    /// `a + b`.
    pub fn sadd(&mut self, a: Spatial, b: Spatial) -> Spatial {
        Spatial {
            ang: self.vadd(a.ang, b.ang),
            lin: self.vadd(a.lin, b.lin),
        }
    }

    /// `a − b`.
    pub fn ssub(&mut self, a: Spatial, b: Spatial) -> Spatial {
        Spatial {
            ang: self.vsub(a.ang, b.ang),
            lin: self.vsub(a.lin, b.lin),
        }
    }

    /// `k · a`.
    pub fn sscale(&mut self, k: Value, a: Spatial) -> Spatial {
        Spatial {
            ang: self.vscale(k, a.ang),
            lin: self.vscale(k, a.lin),
        }
    }

    /// `V × m`: the rate of a motion vector fixed in a body moving with V.
    pub fn mcross(&mut self, v: Spatial, m: Spatial) -> Spatial {
        let ang = self.cross(v.ang, m.ang);
        let a = self.cross(v.ang, m.lin);
        let b = self.cross(v.lin, m.ang);
        Spatial {
            ang,
            lin: self.vadd(a, b),
        }
    }

    /// `V ×* f`: the rate of a force vector fixed in a body moving with V.
    pub fn fcross(&mut self, v: Spatial, f: Spatial) -> Spatial {
        let a = self.cross(v.ang, f.ang);
        let b = self.cross(v.lin, f.lin);
        Spatial {
            ang: self.vadd(a, b),
            lin: self.cross(v.ang, f.lin),
        }
    }

    /// `mᵀ f`: the power of a force on a motion.
    pub fn sdot(&mut self, m: Spatial, f: Spatial) -> Value {
        let a = self.dot(m.ang, f.ang);
        let b = self.dot(m.lin, f.lin);
        self.add(a, b)
    }

    /// `I V = (J ω + h × v; m v − h × ω)`: the momentum of a body moving with V.
    pub fn iapply(&mut self, i: &Inertia, v: Spatial) -> Spatial {
        let jw = self.sym_apply(&i.j, v.ang);
        let hv = self.cross(i.h, v.lin);
        let mv = self.vscale(i.m, v.lin);
        let hw = self.cross(i.h, v.ang);
        Spatial {
            ang: self.vadd(jw, hv),
            lin: self.vsub(mv, hw),
        }
    }

    /// `a + b`.
    pub fn iadd(&mut self, a: &Inertia, b: &Inertia) -> Inertia {
        Inertia {
            m: self.add(a.m, b.m),
            h: self.vadd(a.h, b.h),
            j: Sym3(std::array::from_fn(|k| self.add(a.j.0[k], b.j.0[k]))),
        }
    }

    /// `k · I`.
    pub fn iscale(&mut self, k: Value, i: &Inertia) -> Inertia {
        Inertia {
            m: self.mul(k, i.m),
            h: self.vscale(k, i.h),
            j: Sym3(i.j.0.map(|x| self.mul(k, x))),
        }
    }

    /// İ(I, V) = V×*I − I V×, the rate of an inertia fixed in a body moving with V: a
    /// zero-mass inertia with ḣ = ω × h + m v and J̇ = [ω̂, J] − (v hᵀ + h vᵀ) + 2 (v·h) 1.
    pub fn idot(&mut self, i: &Inertia, v: Spatial) -> Inertia {
        let (w, lin) = (v.ang, v.lin);
        let wh = self.cross(w, i.h);
        let mv = self.vscale(i.m, lin);
        let hd = self.vadd(wh, mv);
        // Columns of ω̂ J: ω × (column b of J).
        let cols: [V3; 3] = [0, 1, 2].map(|b| {
            let col = [i.j.get(0, b), i.j.get(1, b), i.j.get(2, b)];
            self.cross(w, col)
        });
        let vh = self.dot(lin, i.h);
        let two = self.constant(2.0);
        let jd = Sym3::from_fn(|a, b| {
            if a == b {
                let p = self.mul(lin[a], i.h[a]);
                let x = self.sub(cols[a][a], p);
                let y = self.add(x, vh);
                self.mul(two, y)
            } else {
                let x = self.add(cols[b][a], cols[a][b]);
                let p = self.mul(lin[a], i.h[b]);
                let q = self.mul(i.h[a], lin[b]);
                let pq = self.add(p, q);
                self.sub(x, pq)
            }
        });
        let zero = self.zero();
        Inertia {
            m: zero,
            h: hd,
            j: jd,
        }
    }
}
