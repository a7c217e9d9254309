//! Forward kinematics of the chain at one configuration: each joint's axis and each link's
//! spatial inertia, in the base frame at the base origin. Everything else is velocity-level
//! recursion over these.

use dynamics_gen::description::JointKind;

use super::chain::JointConstants;
use super::spatial::{Motion, SpatialInertia, Vec3, add, cross, dot, scale};

/// Joint i and link i at one configuration q.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct LinkPose {
    /// The joint's unit motion s_i: `(z_{i−1}, o_{i−1} × z_{i−1})` for a revolute joint (a unit
    /// rotation about the axis z_{i−1} through the origin o_{i−1} of DH frame i−1),
    /// `(0, z_{i−1})` for a prismatic one. Link i's velocity is V_i = V_{i−1} + s_i q̇_i.
    pub axis: Motion,
    /// Link i's spatial inertia about the base origin.
    pub inertia: SpatialInertia,
}

/// Fills `poses[i]` for every joint of `chain` at the joint positions `q` (\[rad\] or \[m\]).
/// The three slices have the chain's length.
pub(crate) fn link_poses(chain: &[JointConstants], q: &[f64], poses: &mut [LinkPose]) {
    // DH frame i−1: its axes as columns (x, y, z) and its origin, in the base frame.
    let (mut x, mut y, mut z): (Vec3, Vec3, Vec3) =
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let mut origin: Vec3 = [0.0; 3];
    for ((joint, &q), pose) in chain.iter().zip(q).zip(poses.iter_mut()) {
        let ((sin_theta, cos_theta), d) = match joint.kind {
            JointKind::Revolute => ((q + joint.theta).sin_cos(), joint.d),
            JointKind::Prismatic => ((joint.sin_theta, joint.cos_theta), q + joint.d),
        };
        pose.axis = match joint.kind {
            JointKind::Revolute => Motion {
                ang: z,
                lin: cross(origin, z),
            },
            JointKind::Prismatic => Motion {
                ang: [0.0; 3],
                lin: z,
            },
        };
        // Frame i = frame i−1 · Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i).
        let x_i = add(scale(cos_theta, x), scale(sin_theta, y));
        let y_rz = add(scale(-sin_theta, x), scale(cos_theta, y));
        let y_i = add(scale(joint.cos_alpha, y_rz), scale(joint.sin_alpha, z));
        let z_i = add(scale(-joint.sin_alpha, y_rz), scale(joint.cos_alpha, z));
        origin = add(origin, add(scale(d, z), scale(joint.a, x_i)));
        (x, y, z) = (x_i, y_i, z_i);
        pose.inertia = link_inertia(joint, [x, y, z], origin);
    }
}

/// Link i's spatial inertia about the base origin, given DH frame i's axes (columns of R_i)
/// and origin in the base frame: J = R_i I_c R_iᵀ + m(|c|² 1 − c cᵀ), h = m c.
fn link_inertia(joint: &JointConstants, axes: [Vec3; 3], origin: Vec3) -> SpatialInertia {
    let rotate = |v: Vec3| {
        add(
            add(scale(v[0], axes[0]), scale(v[1], axes[1])),
            scale(v[2], axes[2]),
        )
    };
    let com = add(origin, rotate(joint.com));
    // R I_c: its columns are R times the columns of I_c (I_c is symmetric, so its rows).
    let r_i = joint.inertia.map(rotate);
    let c2 = dot(com, com);
    // (R I_c Rᵀ)_ab = Σ_k (R I_c)_ak R_bk, column k of R I_c being r_i[k]; then Steiner's
    // m(|c|² δ_ab − c_a c_b). Symmetric: the upper triangle, mirrored.
    let entry = |a: usize, b: usize| {
        let rotated = r_i[0][a] * axes[0][b] + r_i[1][a] * axes[1][b] + r_i[2][a] * axes[2][b];
        let steiner = joint.mass * (if a == b { c2 } else { 0.0 } - com[a] * com[b]);
        rotated + steiner
    };
    let (xx, yy, zz) = (entry(0, 0), entry(1, 1), entry(2, 2));
    let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
    let rotational = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
    SpatialInertia {
        mass: joint.mass,
        first_moment: scale(joint.mass, com),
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
