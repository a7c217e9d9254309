//! The chain at one configuration, for the recursions: each joint's axis and each link's
//! spatial inertia, in the base frame at the base origin. Everything else is velocity-level
//! recursion over these.

use super::spatial::{Motion, SpatialInertia, cross, dot, scale};
use crate::chain::kinematics::walk;
use crate::chain::{ChainJoint, JointType, Transform};

/// Joint i and link i at one configuration q.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct LinkPose {
    /// The joint's unit motion s_i: `(z, o × z)` for a revolute joint (a unit rotation about
    /// its axis z through the point o), `(0, z)` for a prismatic one. Link i's velocity is
    /// V_i = V_{i−1} + s_i q̇_i.
    pub axis: Motion,
    /// Link i's spatial inertia about the base origin.
    pub inertia: SpatialInertia,
}

/// Fills `poses[i]` for every joint of `chain` at the joint positions `q` (\[rad\] or \[m\]).
/// The three slices have the chain's length.
pub(crate) fn link_poses(chain: &[ChainJoint], q: &[f64], poses: &mut [LinkPose]) {
    walk(chain, q, |i, joint, body| {
        poses[i] = LinkPose {
            axis: match joint.joint_type {
                JointType::Revolute => Motion {
                    ang: joint.axis,
                    lin: cross(joint.origin, joint.axis),
                },
                JointType::Prismatic => Motion {
                    ang: [0.0; 3],
                    lin: joint.axis,
                },
            },
            inertia: link_inertia(&chain[i], body),
        };
    });
}

/// Link i's spatial inertia about the base origin, given its body frame in the base frame:
/// J = R I_c Rᵀ + m(|c|² 1 − c cᵀ), h = m c with c the centre of mass in the base frame.
fn link_inertia(joint: &ChainJoint, body: &Transform) -> SpatialInertia {
    let b = &joint.body;
    let com = body.apply(b.com);
    let r = &body.rotation;
    // R I_c: its columns are R times the columns of I_c (I_c is symmetric, so its rows).
    let r_i = b.inertia.map(|row| body.rotate(row));
    let c2 = dot(com, com);
    // (R I_c Rᵀ)_ab = Σ_k (R I_c)_ak R_bk, column k of R I_c being r_i[k]; then Steiner's
    // m(|c|² δ_ab − c_a c_b). Symmetric: the upper triangle, mirrored.
    let entry = |a: usize, bb: usize| {
        let rotated = r_i[0][a] * r[bb][0] + r_i[1][a] * r[bb][1] + r_i[2][a] * r[bb][2];
        let steiner = b.mass * (if a == bb { c2 } else { 0.0 } - com[a] * com[bb]);
        rotated + steiner
    };
    let (xx, yy, zz) = (entry(0, 0), entry(1, 1), entry(2, 2));
    let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
    let rotational = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
    SpatialInertia {
        mass: b.mass,
        first_moment: scale(b.mass, com),
        rotational,
    }
}

/// Fills `velocities[i]` with link i's spatial velocity V_i = Σ_{j≤i} s_j q̇_j for the joint
/// velocities `qd` (\[rad/s\] or \[m/s\]).
pub(crate) fn link_velocities(poses: &[LinkPose], qd: &[f64], velocities: &mut [Motion]) {
    let mut v = Motion::ZERO;
    for ((pose, &qd), out) in poses.iter().zip(qd).zip(velocities.iter_mut()) {
        v = v.add(pose.axis.scale(qd));
        *out = v;
    }
}
