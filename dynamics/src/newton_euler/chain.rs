//! The constants of a DH chain, taken once from a [`RobotDescription`] so that the recursions
//! read plain numbers: sines and cosines of the constant angles (exact for multiples of π/2),
//! offsets, and each link's inertial parameters in its DH frame.

use dynamics_gen::description::{JointKind, RobotDescription};

use super::spatial::Vec3;

/// One row of the DH table (`A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`) and the link it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointConstants {
    /// Revolute (θ_i = q_i + `theta`) or prismatic (d_i = q_i + `d`).
    pub kind: JointKind,
    /// Link length a_i \[m\].
    pub a: f64,
    /// sin α_i and cos α_i of the link twist.
    pub sin_alpha: f64,
    /// See `sin_alpha`.
    pub cos_alpha: f64,
    /// Link offset d_i [m]: constant for a revolute joint, the offset added to q_i for a
    /// prismatic one.
    pub d: f64,
    /// Joint angle θ_i [rad]: the offset added to q_i for a revolute joint (unused otherwise).
    pub theta: f64,
    /// sin θ_i and cos θ_i of a prismatic joint's constant angle (unused for a revolute one).
    pub sin_theta: f64,
    /// See `sin_theta`.
    pub cos_theta: f64,
    /// Link mass m_i \[kg\].
    pub mass: f64,
    /// Link centre of mass in DH frame i \[m\].
    pub com: Vec3,
    /// Link inertia about its centre of mass, axes of DH frame i \[kg·m²\].
    pub inertia: [[f64; 3]; 3],
}

impl JointConstants {
    /// The constants of every joint of `description`, base to tip.
    pub(crate) fn chain(description: &RobotDescription) -> impl Iterator<Item = JointConstants> {
        description.joints.iter().map(|joint| {
            let (sin_alpha, cos_alpha) = joint.alpha.sin_cos();
            let (sin_theta, cos_theta) = joint.theta.sin_cos();
            JointConstants {
                kind: joint.kind,
                a: joint.a,
                sin_alpha,
                cos_alpha,
                d: joint.d,
                theta: joint.theta.radians(),
                sin_theta,
                cos_theta,
                mass: joint.link.mass,
                com: joint.link.com,
                inertia: joint.link.inertia_tensor(),
            }
        })
    }
}
