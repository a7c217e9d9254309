//! The partial derivatives ∂τ/∂q and ∂τ/∂q̇ of the recursive Newton–Euler algorithm, exactly
//! and in O(n²), in the spatial vectors of the base frame at its origin (the analytical
//! derivatives of Carpentier & Mansard, RSS 2018, written for this frame).
//!
//! Turning joint j by δq_j turns every body of its subtree (links k ≥ j) about the joint's
//! axis S_j: each vector fixed in those bodies changes by S_j × (motions), S_j ×* (forces), and
//! each inertia by S_j ×* I − I S_j× (the derivative of a rotation). The links' velocities and
//! accelerations (`rnea`) are sums over their joints, V_k = Σ_{l≤k} S_l q̇_l and
//! A_k = A_0 + Σ_{l≤k} (S_l q̈_l + (V_l × S_l) q̇_l), so that, with W_k = V_k − V_{j−1},
//! B_k = A_k − A_{j−1} and Ψ_j = V_{j−1} × S_j (the rate of S_j), for k ≥ j:
//!
//! - ∂V_k/∂q_j = S_j × W_k, ∂A_k/∂q_j = S_j × B_k + Ψ_j × W_k;
//! - ∂V_k/∂q̇_j = S_j, ∂A_k/∂q̇_j = S_j × W_k + Ψ_j.
//!
//! Each link's force f_k = I_k A_k + V_k ×* I_k V_k follows by the product rule, and
//! τ_i = S_iᵀ Σ_{k≥i} f_k gives ∂τ_i/∂q_j = (S_j × S_i)ᵀ F_i [i ≥ j] + S_iᵀ Σ_{k≥max(i,j)} ∂f_k.
//! The armature's I_a q̈ depends on neither q nor q̇.

use super::kinematics::LinkPose;
use super::rnea::gravity_as_base_acceleration;
use super::spatial::{Force, Motion, SpatialInertia, Vec3};

/// What the forward pass leaves for link k.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct LinkMotion {
    /// V_k.
    velocity: Motion,
    /// A_k (gravity as the base's acceleration).
    acceleration: Motion,
    /// F_k = Σ_{l≥k} f_l, the force the joint transmits.
    subtree_force: Force,
}

/// The rate of the inertia `inertia` turned by `s`, applied to `x`: S ×* (I x) − I (S × x).
fn turned(inertia: &SpatialInertia, s: Motion, x: Motion) -> Force {
    s.cross_force(inertia.apply(x))
        .add(inertia.apply(s.cross_motion(x)).scale(-1.0))
}

fn difference(a: Motion, b: Motion) -> Motion {
    a.add(b.scale(-1.0))
}

/// ∂τ/∂q into `dtau_dq` and ∂τ/∂q̇ into `dtau_dqd` (n × n by rows, `[i·n + j]` = ∂τ_i/∂x_j) for
/// the joint velocities `qd` and accelerations `qdd` under `gravity` \[m/s²\]; `links` is
/// workspace. Every slice has the chain's length (n, or n² for the matrices).
pub(crate) fn inverse_dynamics_derivatives(
    poses: &[LinkPose],
    qd: &[f64],
    qdd: &[f64],
    gravity: Vec3,
    links: &mut [LinkMotion],
    dtau_dq: &mut [f64],
    dtau_dqd: &mut [f64],
) {
    let n = poses.len();
    let base = gravity_as_base_acceleration(gravity);
    let mut velocity = Motion::ZERO;
    let mut acceleration = base;
    for (((pose, &qd), &qdd), link) in poses.iter().zip(qd).zip(qdd).zip(links.iter_mut()) {
        let s = pose.axis;
        velocity = velocity.add(s.scale(qd));
        acceleration = acceleration
            .add(s.scale(qdd))
            .add(velocity.cross_motion(s).scale(qd));
        link.velocity = velocity;
        link.acceleration = acceleration;
    }
    let mut total = Force::ZERO;
    for (pose, link) in poses.iter().zip(links.iter_mut()).rev() {
        let inertia = &pose.inertia;
        let force = inertia
            .apply(link.acceleration)
            .add(link.velocity.cross_force(inertia.apply(link.velocity)));
        total = total.add(force);
        link.subtree_force = total;
    }
    for j in 0..n {
        let s_j = poses[j].axis;
        let (before_v, before_a) = match j {
            0 => (Motion::ZERO, base),
            _ => (links[j - 1].velocity, links[j - 1].acceleration),
        };
        let rate = before_v.cross_motion(s_j);
        // Backward over the subtree of j: the sums Σ_{k≥i} ∂f_k for i ≥ j.
        let (mut d_force_q, mut d_force_qd) = (Force::ZERO, Force::ZERO);
        for i in (j..n).rev() {
            let (pose, link) = (&poses[i], &links[i]);
            let inertia = &pose.inertia;
            let (v, a) = (link.velocity, link.acceleration);
            let w = difference(v, before_v);
            let i_v = inertia.apply(v);
            // ∂f/∂q_j: the inertia turned, the accelerations and velocities changed.
            let dv = s_j.cross_motion(w);
            let da = s_j
                .cross_motion(difference(a, before_a))
                .add(rate.cross_motion(w));
            let df_q = turned(inertia, s_j, a)
                .add(inertia.apply(da))
                .add(dv.cross_force(i_v))
                .add(v.cross_force(turned(inertia, s_j, v).add(inertia.apply(dv))));
            // ∂f/∂q̇_j.
            let da = s_j.cross_motion(w).add(rate);
            let df_qd = inertia
                .apply(da)
                .add(s_j.cross_force(i_v))
                .add(v.cross_force(inertia.apply(s_j)));
            d_force_q = d_force_q.add(df_q);
            d_force_qd = d_force_qd.add(df_qd);
            let s_i = pose.axis;
            dtau_dq[i * n + j] = s_j.cross_motion(s_i).dot(link.subtree_force) + s_i.dot(d_force_q);
            dtau_dqd[i * n + j] = s_i.dot(d_force_qd);
        }
        // The joints before j carry the whole subtree of j.
        for i in 0..j {
            let s_i = poses[i].axis;
            dtau_dq[i * n + j] = s_i.dot(d_force_q);
            dtau_dqd[i * n + j] = s_i.dot(d_force_qd);
        }
    }
}
