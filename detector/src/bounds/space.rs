//! The joint space the bounds are searched over, from a description: q₁ fixed at 0 (M and C do
//! not depend on it), every other joint between its position limits where the description
//! gives both, else over a full turn [−π, π] (a revolute joint: M and C are 2π-periodic in its
//! angle, so a range of a full turn or more is [−π, π] too); a prismatic joint needs limits.

use std::f64::consts::PI;

use super::BoundsError;
use dynamics::description::{JointKind, RobotDescription};

/// The search range [lo, hi] of each joint of `description` (\[rad\] or \[m\]), which must have
/// N joints.
pub fn search_ranges<const N: usize>(
    description: &RobotDescription,
) -> Result<[[f64; 2]; N], BoundsError> {
    if description.dof() != N {
        return Err(BoundsError::JointCount {
            expected: N,
            found: description.dof(),
        });
    }
    let mut ranges = [[0.0; 2]; N];
    for (i, (joint, range)) in description.joints.iter().zip(&mut ranges).enumerate() {
        if i == 0 {
            continue;
        }
        let limits = (joint.limits.lower, joint.limits.upper);
        *range = match (joint.kind(), limits) {
            (JointKind::Revolute, (Some(lo), Some(hi))) if hi - lo < 2.0 * PI => [lo, hi],
            (JointKind::Revolute, _) => [-PI, PI],
            (JointKind::Prismatic, (Some(lo), Some(hi))) => [lo, hi],
            (JointKind::Prismatic, _) => {
                return Err(BoundsError::UnboundedPrismatic {
                    joint: i + 1,
                    name: joint.name.clone(),
                });
            }
        };
    }
    Ok(ranges)
}
