//! The desired joint motion of one run: a Cartesian path through the elbow arm's inverse
//! kinematics, or a joint-space path, sampled as q_d, q̇_d, q̈_d of an N-joint arm.

use super::{JointPath, JointReference, TrajectoryError};
use crate::kinematics::JointMotion;

/// The desired joint motion of one run.
#[derive(Debug, Clone, PartialEq)]
pub enum DesiredMotion {
    /// A Cartesian path of the elbow arm (3 joints), mapped by its inverse kinematics.
    Cartesian(JointReference),
    /// A joint-space path.
    Joint(JointPath),
}

impl DesiredMotion {
    /// The number of joints it moves.
    pub fn joints(&self) -> usize {
        match self {
            DesiredMotion::Cartesian(_) => 3,
            DesiredMotion::Joint(path) => path.joints(),
        }
    }

    /// q_d, q̇_d, q̈_d at `t` \[s\] for an N-joint arm; a Cartesian path's angles each within π
    /// of `near` (the previous sample, so that q_d is continuous where a joint crosses ±π,
    /// [`JointReference::sample_near`]). An error names the time when the Cartesian path leaves
    /// the workspace or nears a singularity, or when N is not the path's number of joints.
    /// Allocation-free.
    pub fn sample_near<const N: usize>(
        &self,
        t: f64,
        near: &[f64; N],
    ) -> Result<JointMotion<N>, TrajectoryError> {
        let dimension = TrajectoryError::Dimension {
            path: self.joints(),
            arm: N,
        };
        match self {
            DesiredMotion::Joint(path) => path.sample(t).ok_or(dimension),
            DesiredMotion::Cartesian(reference) => {
                let near: &[f64; 3] = near.as_slice().try_into().map_err(|_| dimension.clone())?;
                let sample = reference.sample_near(t, near)?;
                let convert = |x: [f64; 3]| <[f64; N]>::try_from(x.as_slice());
                match (convert(sample.q), convert(sample.qd), convert(sample.qdd)) {
                    (Ok(q), Ok(qd), Ok(qdd)) => Ok(JointMotion { q, qd, qdd }),
                    _ => Err(dimension),
                }
            }
        }
    }
}
