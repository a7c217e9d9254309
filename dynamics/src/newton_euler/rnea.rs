//! The recursive Newton–Euler algorithm (Luh, Walker & Paul 1980), O(n), in spatial form
//! (Featherstone 2008, §5.3): τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (paper eq. 1 without external
//! and friction torques), and its special case g(q).

use super::kinematics::LinkPose;
use super::spatial::{Force, Motion, Vec3, scale};

/// The base's spatial acceleration that stands for gravity g₀ \[m/s²\]: `(0, −g₀)`. Accelerating
/// the base upwards by −g₀ loads every link exactly as gravity does.
pub(crate) fn gravity_as_base_acceleration(gravity: Vec3) -> Motion {
    Motion {
        ang: [0.0; 3],
        lin: scale(-1.0, gravity),
    }
}

/// τ = M(q) q̈ + C(q, q̇) q̇ + g(q) \[N·m or N\] for the joint velocities `qd` and accelerations
/// `qdd`, with gravity `gravity` \[m/s²\] in the base frame. `forces` is workspace; every slice
/// has the chain's length.
///
/// Forward, for each link i: V_i = V_{i−1} + s_i q̇_i, A_i = A_{i−1} + s_i q̈_i + (V_i × s_i) q̇_i
/// (A_0 = (0, −g₀)), F_i = I_i A_i + V_i ×* I_i V_i. Backward: τ_i = s_iᵀ Σ_{k≥i} F_k.
pub(crate) fn inverse_dynamics(
    poses: &[LinkPose],
    qd: &[f64],
    qdd: &[f64],
    gravity: Vec3,
    forces: &mut [Force],
    tau: &mut [f64],
) {
    let mut velocity = Motion::ZERO;
    let mut acceleration = gravity_as_base_acceleration(gravity);
    for (((pose, &qd), &qdd), force) in poses.iter().zip(qd).zip(qdd).zip(forces.iter_mut()) {
        let s = pose.axis;
        velocity = velocity.add(s.scale(qd));
        acceleration = acceleration
            .add(s.scale(qdd))
            .add(velocity.cross_motion(s).scale(qd));
        let inertia = &pose.inertia;
        *force = inertia
            .apply(acceleration)
            .add(velocity.cross_force(inertia.apply(velocity)));
    }
    backward(poses, forces, tau);
}

/// Gravity torque g(q) \[N·m or N\]: the Newton–Euler recursion with q̇ = q̈ = 0, where every
/// link's acceleration is the base's (0, −g₀), so g_i = s_iᵀ Σ_{k≥i} I_k (0, −g₀).
pub(crate) fn gravity(poses: &[LinkPose], gravity: Vec3, g: &mut [f64]) {
    let base = gravity_as_base_acceleration(gravity).lin;
    let mut total = Force::ZERO;
    for (pose, g) in poses.iter().zip(g.iter_mut()).rev() {
        total = total.add(pose.inertia.apply_linear(base));
        *g = pose.axis.dot(total);
    }
}

/// The backward pass: `tau[i]` = s_iᵀ Σ_{k≥i} `forces[k]`, the force the joint's motor
/// transmits projected on its axis.
pub(crate) fn backward(poses: &[LinkPose], forces: &[Force], tau: &mut [f64]) {
    let mut total = Force::ZERO;
    for ((pose, force), tau) in poses.iter().zip(forces).zip(tau.iter_mut()).rev() {
        total = total.add(*force);
        *tau = pose.axis.dot(total);
    }
}
