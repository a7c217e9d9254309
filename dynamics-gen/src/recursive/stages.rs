//! A joint as elementary stages, from the frame of the body before it to its own body
//! frame, and the transports of motions, forces and inertias across them. Keeping the stages
//! elementary (a rotation about one coordinate axis costs 4 multiplications per 3-vector, a
//! sparse translation fewer) is what makes local-frame recursions cheap once traced.

use super::Tracer;
use super::spatial::{Inertia, Spatial, Sym3, V3};
use crate::ir::Value;

/// One elementary stage: `x_parent = stage · x_child`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// A rotation about coordinate axis `k` by an angle with sine `s` and cosine `c`.
    Rotate {
        /// 0, 1 or 2.
        k: usize,
        /// sin of the angle.
        s: Value,
        /// cos of the angle.
        c: Value,
    },
    /// A general rotation matrix (by rows), for a joint about a unit axis that is not a
    /// coordinate axis.
    Matrix([[Value; 3]; 3]),
    /// A translation: the child's origin in the parent's coordinates.
    Translate(V3),
}

impl Tracer<'_> {
    /// `R v` (`transpose`: `Rᵀ v`) for the rotation of a stage.
    pub(super) fn rotate(&mut self, stage: &Stage, v: V3, transpose: bool) -> V3 {
        match *stage {
            Stage::Rotate { k, s, c } => {
                let s = if transpose { self.neg(s) } else { s };
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                let mut out = v;
                let (ci, sj) = (self.mul(c, v[i]), self.mul(s, v[j]));
                let (si, cj) = (self.mul(s, v[i]), self.mul(c, v[j]));
                out[i] = self.sub(ci, sj);
                out[j] = self.add(si, cj);
                out
            }
            Stage::Matrix(r) => [0, 1, 2].map(|a| {
                let row = if transpose {
                    [r[0][a], r[1][a], r[2][a]]
                } else {
                    r[a]
                };
                self.dot(row, v)
            }),
            Stage::Translate(_) => v,
        }
    }

    /// `R J Rᵀ` for a symmetric `J`. About coordinate axis k, with (i, j, k) cyclic,
    /// d = J_ii − J_jj and w = d sin²θ + J_ij sin 2θ: J'_ii = J_ii − w, J'_jj = J_jj + w,
    /// J'_ij = J_ij cos 2θ + d sin θ cos θ, (J'_ik, J'_jk) the plane rotation of (J_ik, J_jk),
    /// J'_kk = J_kk.
    fn rotate_sym(&mut self, stage: &Stage, jm: &Sym3) -> Sym3 {
        match *stage {
            Stage::Rotate { k, s, c } => {
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                let s2 = self.mul(s, s);
                let sc = self.mul(s, c);
                let two = self.constant(2.0);
                let one = self.constant(1.0);
                let sin2 = self.mul(two, sc);
                let two_s2 = self.mul(two, s2);
                let cos2 = self.sub(one, two_s2);
                let d = self.sub(jm.get(i, i), jm.get(j, j));
                let ds2 = self.mul(d, s2);
                let js = self.mul(jm.get(i, j), sin2);
                let w = self.add(ds2, js);
                let mut out = [[jm.get(0, 0); 3]; 3];
                out[i][i] = self.sub(jm.get(i, i), w);
                out[j][j] = self.add(jm.get(j, j), w);
                let jc = self.mul(jm.get(i, j), cos2);
                let dsc = self.mul(d, sc);
                out[i][j] = self.add(jc, dsc);
                out[j][i] = out[i][j];
                let v = self.rotate(stage, [jm.get(0, k), jm.get(1, k), jm.get(2, k)], false);
                (out[i][k], out[k][i]) = (v[i], v[i]);
                (out[j][k], out[k][j]) = (v[j], v[j]);
                out[k][k] = jm.get(k, k);
                Sym3::from_fn(|a, b| out[a][b])
            }
            Stage::Matrix(r) => {
                // (R J)_ab, then (R J Rᵀ)_ab = Σ_k (R J)_ak R_bk on the upper triangle.
                let rj: [V3; 3] = [0, 1, 2].map(|a| {
                    [0, 1, 2].map(|b| {
                        let col = [jm.get(0, b), jm.get(1, b), jm.get(2, b)];
                        self.dot(r[a], col)
                    })
                });
                Sym3::from_fn(|a, b| self.dot(rj[a], r[b]))
            }
            Stage::Translate(_) => *jm,
        }
    }

    /// A motion vector in the parent's coordinates carried to the child's.
    pub fn motion_up(&mut self, stages: &[Stage], m: Spatial) -> Spatial {
        stages.iter().fold(m, |m, stage| match *stage {
            Stage::Translate(r) => {
                let rw = self.cross(r, m.ang);
                Spatial {
                    ang: m.ang,
                    lin: self.vsub(m.lin, rw),
                }
            }
            _ => Spatial {
                ang: self.rotate(stage, m.ang, true),
                lin: self.rotate(stage, m.lin, true),
            },
        })
    }

    /// A free vector (gravity) in the parent's coordinates carried to the child's.
    pub fn vector_up(&mut self, stages: &[Stage], v: V3) -> V3 {
        stages
            .iter()
            .fold(v, |v, stage| self.rotate(stage, v, true))
    }

    /// A force vector in the child's coordinates carried to the parent's.
    pub fn force_down(&mut self, stages: &[Stage], f: Spatial) -> Spatial {
        stages.iter().rev().fold(f, |f, stage| match *stage {
            Stage::Translate(r) => {
                let rf = self.cross(r, f.lin);
                Spatial {
                    ang: self.vadd(f.ang, rf),
                    lin: f.lin,
                }
            }
            _ => Spatial {
                ang: self.rotate(stage, f.ang, false),
                lin: self.rotate(stage, f.lin, false),
            },
        })
    }

    /// An inertia about the child's origin, in the child's axes, carried to the parent's.
    pub fn inertia_down(&mut self, stages: &[Stage], i: &Inertia) -> Inertia {
        stages.iter().rev().fold(*i, |i, stage| match *stage {
            Stage::Translate(r) => self.inertia_shift(&i, r),
            _ => Inertia {
                m: i.m,
                h: self.rotate(stage, i.h, false),
                j: self.rotate_sym(stage, &i.j),
            },
        })
    }

    /// The inertia of a body whose origin is at `r` (same axes), about the parent's origin:
    /// h' = h + m r, J' = J − m r̂r̂ − (r̂ĥ + ĥr̂).
    fn inertia_shift(&mut self, i: &Inertia, r: V3) -> Inertia {
        let r2 = self.dot(r, r);
        let rh = self.dot(r, i.h);
        let two = self.constant(2.0);
        let mr = self.vscale(i.m, r);
        let j = Sym3::from_fn(|a, b| {
            if a == b {
                let ra2 = self.mul(r[a], r[a]);
                let rest = self.sub(r2, ra2);
                let m_term = self.mul(i.m, rest);
                let rh_a = self.mul(r[a], i.h[a]);
                let h_rest = self.sub(rh, rh_a);
                let h_term = self.mul(two, h_rest);
                let x = self.add(i.j.get(a, a), m_term);
                self.add(x, h_term)
            } else {
                let m_term = self.mul(mr[a], r[b]);
                let p = self.mul(r[a], i.h[b]);
                let q = self.mul(i.h[a], r[b]);
                let pq = self.add(p, q);
                let x = self.sub(i.j.get(a, b), m_term);
                self.sub(x, pq)
            }
        });
        Inertia {
            m: i.m,
            h: self.vadd(i.h, mr),
            j,
        }
    }
}

/// A body's angular velocity ω, angular acceleration ω̇ and the classical acceleration a of
/// its origin (not the spatial one: no linear velocity is needed), in one frame's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMotion {
    /// ω \[rad/s\].
    pub w: V3,
    /// ω̇ \[rad/s²\].
    pub wd: V3,
    /// a, the acceleration of the origin \[m/s²\].
    pub a: V3,
}

impl Tracer<'_> {
    /// U = [ω̇]× + ω ωᵀ − |ω|² 1 (Khalil & Dombre 2002, ch. 9), by rows: U r = ω̇ × r + ω × (ω × r)
    /// is the acceleration of the point r of a body of motion `m` relative to its origin. The
    /// DAG shares the entries between the uses of one body's motion.
    pub fn acceleration_matrix(&mut self, m: &PointMotion) -> [V3; 3] {
        let (w, wd) = (m.w, m.wd);
        [0, 1, 2].map(|a| {
            let (b, c) = ((a + 1) % 3, (a + 2) % 3);
            // Row a of U: −(ω_b² + ω_c²), ω_a ω_b − ω̇_c, ω_a ω_c + ω̇_b.
            let (wb2, wc2) = (self.mul(w[b], w[b]), self.mul(w[c], w[c]));
            let sq = self.add(wb2, wc2);
            let diagonal = self.neg(sq);
            let wab = self.mul(w[a], w[b]);
            let wac = self.mul(w[a], w[c]);
            let mut row = [diagonal; 3];
            row[b] = self.sub(wab, wd[c]);
            row[c] = self.add(wac, wd[b]);
            row
        })
    }

    /// U r ([`Self::acceleration_matrix`]): the acceleration of the point r of a body of
    /// motion `m` relative to its origin.
    pub fn point_acceleration(&mut self, m: &PointMotion, r: V3) -> V3 {
        let u = self.acceleration_matrix(m);
        u.map(|row| self.dot(row, r))
    }

    /// The motion of the parent body at the child's origin, in the child's coordinates: a
    /// rotation turns all three vectors, a translation by r moves to another point of the
    /// parent body, a + ω̇ × r + ω × (ω × r).
    pub fn point_motion_up(&mut self, stages: &[Stage], m: PointMotion) -> PointMotion {
        stages.iter().fold(m, |m, stage| match *stage {
            Stage::Translate(r) => {
                let ur = self.point_acceleration(&m, r);
                PointMotion {
                    a: self.vadd(m.a, ur),
                    ..m
                }
            }
            _ => PointMotion {
                w: self.rotate(stage, m.w, true),
                wd: self.rotate(stage, m.wd, true),
                a: self.rotate(stage, m.a, true),
            },
        })
    }
}
