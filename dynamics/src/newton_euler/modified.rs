//! The modified Newton–Euler algorithm of De Luca & Ferrajoli (2009), O(n) per call:
//! M(q) q̈ + C(q, q̇) v + g(q) for an auxiliary velocity v, with a factorization C for which
//! Ṁ = C + Cᵀ (paper eq. 4). n calls with v = e_j give C column by column, O(n²).
//!
//! The recursion is the Newton–Euler one with every product of two velocities split between
//! q̇ and v. In spatial form, with J_i link i's Jacobian (V_i = J_i q̇) and I_i its inertia about
//! the base origin, the factorization is
//!
//! C(q, q̇) = Σ_i J_iᵀ (I_i J̇_i + V_i ×* I_i J_i),
//!
//! and since d/dt I_i = V_i ×* I_i − I_i V_i× and (V×*)ᵀ = −V×,
//! C + Cᵀ = Σ_i (J_iᵀ I_i J̇_i + J̇_iᵀ I_i J_i + J_iᵀ (d/dt I_i) J_i) = Ṁ. With v = q̇ the recursion
//! is the ordinary Newton–Euler one, so C q̇ is the usual Coriolis and centrifugal torque.

use super::kinematics::LinkPose;
use super::rnea::{backward, gravity_as_base_acceleration};
use super::spatial::{Force, Motion, Vec3};

/// M(q) q̈ + C(q, q̇) v + g(q) \[N·m or N\] for joint velocities `qd`, auxiliary velocities `v`,
/// accelerations `qdd` and gravity `gravity` \[m/s²\] in the base frame. `forces` is workspace;
/// every slice has the chain's length.
///
/// Forward, for each link i: V_i = V_{i−1} + s_i q̇_i, W_i = W_{i−1} + s_i v_i (= J_i v),
/// A_i = A_{i−1} + s_i q̈_i + (V_i × s_i) v_i (= J_i q̈ + J̇_i v, A_0 = (0, −g₀)),
/// F_i = I_i A_i + V_i ×* I_i W_i. Backward: τ_i = s_iᵀ Σ_{k≥i} F_k.
pub(crate) fn modified_newton_euler(
    poses: &[LinkPose],
    qd: &[f64],
    v: &[f64],
    qdd: &[f64],
    gravity: Vec3,
    forces: &mut [Force],
    tau: &mut [f64],
) {
    let mut velocity = Motion::ZERO;
    let mut auxiliary = Motion::ZERO;
    let mut acceleration = gravity_as_base_acceleration(gravity);
    for ((((pose, &qd), &v), &qdd), force) in
        poses.iter().zip(qd).zip(v).zip(qdd).zip(forces.iter_mut())
    {
        let s = pose.axis;
        velocity = velocity.add(s.scale(qd));
        auxiliary = auxiliary.add(s.scale(v));
        acceleration = acceleration
            .add(s.scale(qdd))
            .add(velocity.cross_motion(s).scale(v));
        let inertia = &pose.inertia;
        *force = inertia
            .apply(acceleration)
            .add(velocity.cross_force(inertia.apply(auxiliary)));
    }
    backward(poses, forces, tau);
}

/// C(q, q̇) \[N·m·s or N·s\] into `c`, stored by rows (`c[k * n + j]` = C_kj), from the link
/// velocities V_i of [`link_velocities`](super::kinematics::link_velocities).
///
/// Column j is the modified Newton–Euler with v = e_j, q̈ = 0 and no gravity. Its forward pass
/// is zero before link j and constant after it — W_i = s_j and A_i = V_j × s_j for i ≥ j — so
/// it reduces to F_i = I_i (V_j × s_j) + V_i ×* I_i s_j for i ≥ j and the backward pass.
pub(crate) fn coriolis_matrix(poses: &[LinkPose], velocities: &[Motion], c: &mut [f64]) {
    let n = poses.len();
    for j in 0..n {
        let s_j = poses[j].axis;
        let s_j_rate = velocities[j].cross_motion(s_j);
        let mut total = Force::ZERO;
        for k in (0..n).rev() {
            if k >= j {
                let inertia = &poses[k].inertia;
                total = total
                    .add(inertia.apply(s_j_rate))
                    .add(velocities[k].cross_force(inertia.apply(s_j)));
            }
            c[k * n + j] = poses[k].axis.dot(total);
        }
    }
}
