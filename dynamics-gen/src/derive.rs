//! Derivation: from a description to the exact closed forms of M, C, g, T, U, p and β.
//!
//! Link kinematics by standard DH, `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`; the link Jacobians
//! by symbolic differentiation of the centre-of-mass positions (linear part) and by the joint
//! axes expressed in the link frame (angular part); then (paper eqs. 1–9, 14)
//!
//! - M(q) = Σᵢ mᵢ J_vᵢᵀ J_vᵢ + J_ωᵢᵀ Iᵢ J_ωᵢ, so that T = ½ q̇ᵀ M q̇,
//! - U(q) = −Σᵢ mᵢ g₀ · p_cᵢ and g = ∂U/∂q,
//! - C from the Christoffel symbols, c_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k,
//! - p = M q̇ and β = g − Cᵀ q̇.
//!
//! Every polynomial is kept in normal form (see [`crate::symbolic`]).

#![allow(non_snake_case)]

use crate::description::{Angle, Inertia, JointKind, RobotDescription};
use crate::symbolic::rational::{self, Rational};
use crate::symbolic::{AngleKind, Poly, Symbols, Var};

/// Why a description cannot be derived.
#[derive(Debug, thiserror::Error)]
pub enum DeriveError {
    /// A constant of the description is not a finite number.
    #[error("{}`{key}`: {value} is not a finite number", joint.map(|j| format!("joint {j}: ")).unwrap_or_default())]
    NotFinite {
        /// The joint, numbered from 1 (`None` for a key of the robot as a whole).
        joint: Option<usize>,
        /// The key.
        key: &'static str,
        /// The value.
        value: f64,
    },
}

/// The closed forms of one robot, all in normal form over [`Derived::symbols`].
///
/// Matrices are stored by rows, indices 0-based (joint i+1).
#[derive(Debug, Clone)]
pub struct Derived {
    /// The variables: sine/cosine of each revolute joint angle, positions of the prismatic
    /// joints, velocities, and sine/cosine of inexact constant angles.
    pub symbols: Symbols,
    /// Number of joints n.
    pub n: usize,
    /// For joint i: the variable whose value is qᵢ at run time (its sine/cosine for revolute).
    pub joint_vars: Vec<JointVars>,
    /// Inertia matrix M(q).
    pub M: Vec<Vec<Poly>>,
    /// Christoffel factorization C(q, q̇).
    pub C: Vec<Vec<Poly>>,
    /// Gravity torque g(q).
    pub g: Vec<Poly>,
    /// Kinetic energy T(q, q̇).
    pub T: Poly,
    /// Potential energy U(q).
    pub U: Poly,
    /// Momentum p = M q̇.
    pub p: Vec<Poly>,
    /// β = g − Cᵀ q̇.
    pub beta: Vec<Poly>,
}

/// The variables of one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointVars {
    /// A revolute joint: sin and cos of θ = q + offset.
    Revolute {
        /// sin θ.
        sin: Var,
        /// cos θ.
        cos: Var,
    },
    /// A prismatic joint: its position q.
    Prismatic {
        /// q.
        position: Var,
    },
}

/// Rotation `R` and translation `p` of one homogeneous transform, as polynomials.
#[derive(Debug, Clone)]
struct Frame {
    R: [[Poly; 3]; 3],
    p: [Poly; 3],
}

/// `value` of `key` of joint `joint` (1-based; 0 for the robot as a whole) as an exact rational.
fn exact(joint: usize, key: &'static str, value: f64) -> Result<Rational, DeriveError> {
    rational::from_f64(value).ok_or(DeriveError::NotFinite {
        joint: (joint > 0).then_some(joint),
        key,
        value,
    })
}

/// (sin, cos) of a constant angle: exact 0/±1 for multiples of π/2, symbols otherwise.
fn constant_sin_cos(angle: Angle, label: &str, symbols: &mut Symbols) -> (Poly, Poly) {
    match angle.quarter_turns() {
        Some(k) => quarter_turn(k, Poly::int(0), Poly::int(1)),
        None => {
            let id = symbols.add_angle(
                AngleKind::Constant {
                    radians: angle.radians(),
                },
                label,
            );
            let info = symbols.angle(id);
            (Poly::var(info.sin), Poly::var(info.cos))
        }
    }
}

/// (sin, cos) of `x + k·π/2` from (sin x, cos x) (rule `exact_constants`).
fn quarter_turn(k: i64, s: Poly, c: Poly) -> (Poly, Poly) {
    match k.rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

fn mat_mul(a: &[[Poly; 3]; 3], b: &[[Poly; 3]; 3], sy: &Symbols) -> [[Poly; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..3)
                .fold(Poly::zero(), |acc, k| acc.add(&a[i][k].mul_raw(&b[k][j])))
                .reduce(sy)
        })
    })
}

fn mat_vec(a: &[[Poly; 3]; 3], x: &[Poly; 3], sy: &Symbols) -> [Poly; 3] {
    std::array::from_fn(|i| {
        (0..3)
            .fold(Poly::zero(), |acc, k| acc.add(&a[i][k].mul_raw(&x[k])))
            .reduce(sy)
    })
}

fn mat_t_vec(a: &[[Poly; 3]; 3], x: &[Poly; 3], sy: &Symbols) -> [Poly; 3] {
    std::array::from_fn(|i| {
        (0..3)
            .fold(Poly::zero(), |acc, k| acc.add(&a[k][i].mul_raw(&x[k])))
            .reduce(sy)
    })
}

fn dot(a: &[Poly], b: &[Poly], sy: &Symbols) -> Poly {
    a.iter()
        .zip(b)
        .fold(Poly::zero(), |acc, (x, y)| acc.add(&x.mul_raw(y)))
        .reduce(sy)
}

/// Derives every closed form of `robot`.
pub fn derive(robot: &RobotDescription) -> Result<Derived, DeriveError> {
    let n = robot.dof();
    let mut sy = Symbols::new();
    let mut joint_vars = Vec::with_capacity(n);
    let mut links = Vec::with_capacity(n);

    // DH transform of each joint.
    for (i, joint) in robot.joints.iter().enumerate() {
        let label = (i + 1).to_string();
        let (st, ct, d) = match joint.kind {
            JointKind::Revolute => {
                let (k, offset) = match joint.theta.quarter_turns() {
                    Some(k) => (k, 0.0),
                    None => (0, joint.theta.radians()),
                };
                let id = sy.add_angle(AngleKind::Joint { joint: i, offset }, &label);
                let info = sy.angle(id);
                joint_vars.push(JointVars::Revolute {
                    sin: info.sin,
                    cos: info.cos,
                });
                let (st, ct) = quarter_turn(k, Poly::var(info.sin), Poly::var(info.cos));
                (st, ct, Poly::constant(exact(i + 1, "d", joint.d)?))
            }
            JointKind::Prismatic => {
                let q = sy.add_position(i);
                joint_vars.push(JointVars::Prismatic { position: q });
                let (st, ct) = constant_sin_cos(joint.theta, &format!("theta{label}"), &mut sy);
                let d = Poly::var(q).add(&Poly::constant(exact(i + 1, "offset", joint.d)?));
                (st, ct, d)
            }
        };
        let (sa, ca) = constant_sin_cos(joint.alpha, &format!("alpha{label}"), &mut sy);
        let a = Poly::constant(exact(i + 1, "a", joint.a)?);
        let R = [
            [ct.clone(), st.neg().mul(&ca, &sy), st.mul(&sa, &sy)],
            [st.clone(), ct.mul(&ca, &sy), ct.neg().mul(&sa, &sy)],
            [Poly::zero(), sa.clone(), ca.clone()],
        ];
        let p = [a.mul(&ct, &sy), a.mul(&st, &sy), d];
        links.push(Frame { R, p });
    }
    let velocities: Vec<Var> = (0..n).map(|i| sy.add_velocity(i)).collect();

    // Base-frame pose of every DH frame: frames[0] is the base, frames[i] is frame i.
    let identity: [[Poly; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| Poly::int(i64::from(i == j))));
    let mut frames = vec![Frame {
        R: identity,
        p: std::array::from_fn(|_| Poly::zero()),
    }];
    for link in &links {
        let prev = frames.last().expect("the base frame is always there");
        let R = mat_mul(&prev.R, &link.R, &sy);
        let step = mat_vec(&prev.R, &link.p, &sy);
        let p = std::array::from_fn(|k| prev.p[k].add(&step[k]));
        frames.push(Frame { R, p });
    }

    let mut M: Vec<Vec<Poly>> = vec![vec![Poly::zero(); n]; n];
    let mut U = Poly::zero();
    let gravity: Vec<Rational> = robot
        .gravity
        .iter()
        .map(|&x| exact(0, "gravity", x))
        .collect::<Result<_, _>>()?;
    for (i, joint) in robot.joints.iter().enumerate() {
        let frame = &frames[i + 1];
        let mass = exact(i + 1, "link.mass", joint.link.mass)?;
        let com: Vec<Poly> = joint
            .link
            .com
            .iter()
            .map(|&x| exact(i + 1, "link.com", x).map(Poly::constant))
            .collect::<Result<_, _>>()?;
        let com: [Poly; 3] = std::array::from_fn(|k| com[k].clone());
        let offset = mat_vec(&frame.R, &com, &sy);
        let p_c: [Poly; 3] = std::array::from_fn(|k| frame.p[k].add(&offset[k]));
        let inertia = inertia_tensor(i + 1, &joint.link.inertia, &mass)?;

        // U = −m g₀ · p_c
        for k in 0..3 {
            U = U.sub(&p_c[k].scale(&(&mass * &gravity[k])));
        }

        // Linear Jacobian columns ∂p_c/∂q_j; angular columns: joint j's axis z_{j−1} in frame i.
        let Jv: Vec<[Poly; 3]> = (0..n)
            .map(|j| {
                std::array::from_fn(|k| {
                    if j <= i {
                        p_c[k].d_dq(j, &sy)
                    } else {
                        Poly::zero()
                    }
                })
            })
            .collect();
        let Jw: Vec<[Poly; 3]> = (0..n)
            .map(|j| {
                if j > i || robot.joints[j].kind == JointKind::Prismatic {
                    return std::array::from_fn(|_| Poly::zero());
                }
                let axis: [Poly; 3] = std::array::from_fn(|k| frames[j].R[k][2].clone());
                mat_t_vec(&frame.R, &axis, &sy)
            })
            .collect();
        let IJw: Vec<[Poly; 3]> = Jw
            .iter()
            .map(|w| {
                std::array::from_fn(|r| {
                    (0..3).fold(Poly::zero(), |acc, k| acc.add(&w[k].scale(&inertia[r][k])))
                })
            })
            .collect();
        for a in 0..=i {
            for b in a..=i {
                let term = dot(&Jv[a], &Jv[b], &sy)
                    .scale(&mass)
                    .add(&dot(&Jw[a], &IJw[b], &sy));
                M[a][b] = M[a][b].add(&term);
            }
        }
    }
    let M: Vec<Vec<Poly>> = (0..n)
        .map(|a| (0..n).map(|b| M[a.min(b)][a.max(b)].clone()).collect())
        .collect();
    let U = U.reduce(&sy);
    let g: Vec<Poly> = (0..n).map(|j| U.d_dq(j, &sy)).collect();

    // dM[k][i][j] = ∂M_ij/∂q_k
    let dM: Vec<Vec<Vec<Poly>>> = (0..n)
        .map(|k| {
            (0..n)
                .map(|i| (0..n).map(|j| M[i][j].d_dq(k, &sy)).collect())
                .collect()
        })
        .collect();
    let half = rational::ratio(1, 2);
    let qd: Vec<Poly> = velocities.iter().map(|&v| Poly::var(v)).collect();
    let C: Vec<Vec<Poly>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    (0..n)
                        .fold(Poly::zero(), |acc, k| {
                            let christoffel = dM[k][i][j].add(&dM[j][i][k]).sub(&dM[i][j][k]);
                            acc.add(&christoffel.mul_raw(&qd[k]))
                        })
                        .scale(&half)
                        .reduce(&sy)
                })
                .collect()
        })
        .collect();
    let p: Vec<Poly> = (0..n).map(|i| dot(&M[i], &qd, &sy)).collect();
    let T = dot(&p, &qd, &sy).scale(&half);
    let beta: Vec<Poly> = (0..n)
        .map(|j| {
            let ct_qd = (0..n).fold(Poly::zero(), |acc, i| acc.add(&C[i][j].mul_raw(&qd[i])));
            g[j].sub(&ct_qd).reduce(&sy)
        })
        .collect();
    Ok(Derived {
        symbols: sy,
        n,
        joint_vars,
        M,
        C,
        g,
        T,
        U,
        p,
        beta,
    })
}

/// The inertia tensor about the centre of mass in exact arithmetic (a cylinder's moments
/// m r²/2 and m(3r² + L²)/12 computed from its exact length and radius).
fn inertia_tensor(
    joint: usize,
    inertia: &Inertia,
    mass: &Rational,
) -> Result<[[Rational; 3]; 3], DeriveError> {
    match *inertia {
        Inertia::Tensor(t) => {
            let mut out: [[Rational; 3]; 3] = Default::default();
            for (r, row) in t.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    out[r][c] = exact(joint, "link.inertia", x)?;
                }
            }
            Ok(out)
        }
        Inertia::Cylinder {
            length,
            radius,
            axis,
        } => {
            let l = exact(joint, "link.cylinder.length", length)?;
            let r = exact(joint, "link.cylinder.radius", radius)?;
            let r2 = &r * &r;
            let transverse = mass * (rational::int(3) * &r2 + &l * &l) / rational::int(12);
            let axial = mass * r2 / rational::int(2);
            let mut out: [[Rational; 3]; 3] = Default::default();
            for (k, row) in out.iter_mut().enumerate() {
                row[k] = transverse.clone();
            }
            out[axis.index()][axis.index()] = axial;
            Ok(out)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_constant_is_an_error_naming_joint_and_key() {
        // Descriptions are validated when parsed; one built in code can still hold a NaN.
        let mut robot = RobotDescription::parse(
            "one",
            "gravity = [0.0, 0.0, -9.81]\n[[joint]]\nkind = \"revolute\"\na = 0.5\nalpha = 0\nd = 0.0\n[joint.link]\nmass = 1.0\ncom = [0.0, 0.0, 0.0]\ncylinder = { length = 0.5, radius = 0.1, axis = \"x\" }\n",
            "one.toml",
        )
        .expect("valid");
        robot.joints[0].a = f64::NAN;
        let error = derive(&robot).unwrap_err().to_string();
        assert_eq!(error, "joint 1: `a`: NaN is not a finite number");
        robot.joints[0].a = 0.5;
        robot.gravity[2] = f64::INFINITY;
        let error = derive(&robot).unwrap_err().to_string();
        assert_eq!(error, "`gravity`: inf is not a finite number");
    }
}
