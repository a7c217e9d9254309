//! Closed-form inverse kinematics of the elbow arm: the four solutions
//! (shoulder front/back × elbow up/down) and the branch of a given configuration.

use std::f64::consts::PI;
use std::fmt;

use serde::Deserialize;

use super::{ElbowArm, KinematicsError};

/// Slack on cos θ₃ accepted at the boundary of the workspace before a target counts as
/// unreachable (a target that far out is clamped onto the boundary).
const REACH_TOLERANCE: f64 = 1e-10;

/// Inverse condition number below which [`ElbowArm::branch`] calls a configuration singular.
const BRANCH_TOLERANCE: f64 = 1e-9;

/// Which side of the axis of joint 1 the arm reaches over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shoulder {
    /// The arm plane points at the target: u > 0, q₁ = atan2(p_y, p_x) − offset₁.
    Front,
    /// The arm reaches back over the shoulder: u < 0, q₁ = atan2(−p_y, −p_x) − offset₁.
    Back,
}

/// Which side of the shoulder–tip line the elbow lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// The elbow is above the shoulder–tip line (larger base z).
    Up,
    /// The elbow is below the shoulder–tip line.
    Down,
}

/// One of the four inverse-kinematics solutions. In a scenario file:
/// `branch = { shoulder = "front", elbow = "up" }`.
///
/// The paper's experiment (DESIGN §4: q₁ > 0 and q₃ < 0 at p = (0.4, 0.2, 0.7) m) runs on
/// shoulder front, elbow up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Branch {
    /// Front or back.
    pub shoulder: Shoulder,
    /// Up or down.
    pub elbow: Elbow,
}

impl Branch {
    /// The four branches.
    pub const ALL: [Branch; 4] = [
        Branch::new(Shoulder::Front, Elbow::Up),
        Branch::new(Shoulder::Front, Elbow::Down),
        Branch::new(Shoulder::Back, Elbow::Up),
        Branch::new(Shoulder::Back, Elbow::Down),
    ];

    /// The branch with this shoulder and elbow.
    pub const fn new(shoulder: Shoulder, elbow: Elbow) -> Branch {
        Branch { shoulder, elbow }
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let shoulder = match self.shoulder {
            Shoulder::Front => "front",
            Shoulder::Back => "back",
        };
        let elbow = match self.elbow {
            Elbow::Up => "up",
            Elbow::Down => "down",
        };
        write!(f, "shoulder {shoulder}, elbow {elbow}")
    }
}

/// `x` wrapped into (−π, π].
fn wrap_angle(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI { y - 2.0 * PI } else { y }
}

impl ElbowArm {
    /// The joint angles q [rad], each in (−π, π], that put the end effector at `p` [m]
    /// (base frame) on `branch`. At the boundary of the workspace the two elbow branches
    /// coincide. Errors: a non-finite target, a target out of reach, a target on the axis
    /// of joint 1 (q₁ undetermined).
    pub fn inverse(&self, p: &[f64; 3], branch: Branch) -> Result<[f64; 3], KinematicsError> {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFinite {
                name: "target position p [m]",
                value: *p,
            });
        }
        let (min, max) = self.reach();
        let radial = p[0].hypot(p[1]);
        if radial <= f64::EPSILON * max {
            return Err(KinematicsError::OnShoulderAxis { p: *p });
        }
        let (u, theta1) = match branch.shoulder {
            Shoulder::Front => (radial, p[1].atan2(p[0])),
            Shoulder::Back => (-radial, (-p[1]).atan2(-p[0])),
        };
        let v = self.twist_sign * (p[2] - self.d1);
        let distance2 = u * u + v * v;
        let cos3 = (distance2 - self.a2 * self.a2 - self.a3 * self.a3) / (2.0 * self.a2 * self.a3);
        if cos3.abs() > 1.0 + REACH_TOLERANCE {
            return Err(KinematicsError::Unreachable {
                p: *p,
                distance: distance2.sqrt(),
                min,
                max,
            });
        }
        let cos3 = cos3.clamp(-1.0, 1.0);
        // Elbow up ⇔ σ · sign(u) · sin θ₃ < 0 (the elbow on the side of larger base z).
        let up_sign = -self.twist_sign * u.signum();
        let sin3 = match branch.elbow {
            Elbow::Up => up_sign,
            Elbow::Down => -up_sign,
        } * (1.0 - cos3 * cos3).sqrt();
        let theta3 = sin3.atan2(cos3);
        let theta2 = v.atan2(u) - (self.a3 * sin3).atan2(self.a2 + self.a3 * cos3);
        let theta = [theta1, theta2, theta3];
        Ok(std::array::from_fn(|i| {
            wrap_angle(theta[i] - self.offsets[i])
        }))
    }

    /// All four inverse-kinematics solutions of `p` [m], in the order of [`Branch::ALL`].
    pub fn inverse_all(&self, p: &[f64; 3]) -> Result<[[f64; 3]; 4], KinematicsError> {
        let mut solutions = [[0.0; 3]; 4];
        for (solution, branch) in solutions.iter_mut().zip(Branch::ALL) {
            *solution = self.inverse(p, branch)?;
        }
        Ok(solutions)
    }

    /// The inverse-kinematics branch that configuration `q` [rad] lies on; an error at (or
    /// within an inverse condition number of 1e-9 of) a singularity, where it is undefined, or
    /// for a non-finite `q`.
    pub fn branch(&self, q: &[f64; 3]) -> Result<Branch, KinematicsError> {
        if !q.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFinite {
                name: "configuration q [rad]",
                value: *q,
            });
        }
        let inverse_condition = self.inverse_condition(q);
        if inverse_condition < BRANCH_TOLERANCE {
            return Err(KinematicsError::Singular {
                q: *q,
                inverse_condition,
                limit: BRANCH_TOLERANCE,
            });
        }
        let t = self.trig(q);
        let shoulder = if t.u > 0.0 {
            Shoulder::Front
        } else {
            Shoulder::Back
        };
        let elbow = if self.twist_sign * t.u.signum() * t.s3 < 0.0 {
            Elbow::Up
        } else {
            Elbow::Down
        };
        Ok(Branch::new(shoulder, elbow))
    }
}
