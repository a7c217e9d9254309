//! Generalized momentum p = M(q) q̇ (paper eq. 9) and Cᵀ(q, q̇) q̇, which β = g − Cᵀq̇ of paper
//! eq. 14 needs, in one O(n) backward pass.
//!
//! With P̄_j = Σ_{i≥j} I_i V_i the momentum of the links that joint j carries:
//! p_j = s_jᵀ P̄_j, and, for the factorization of [`modified`](super::modified),
//! Cᵀq̇ = Σ_i (J̇_iᵀ I_i V_i − J_iᵀ I_i (V_i × V_i)) = Σ_i J̇_iᵀ I_i V_i, i.e.
//! (Cᵀq̇)_j = (V_j × s_j)ᵀ P̄_j. Cᵀq̇ = Ṁq̇ − Cq̇ is the same for every factorization.

use super::kinematics::LinkPose;
use super::spatial::{Force, Motion};

/// p = M(q) q̇ into `p` \[kg·m²/s or kg·m/s\] and Cᵀ(q, q̇) q̇ into `ct_qd` \[N·m or N\], from the
/// joint velocities' link velocities V_i of
/// [`link_velocities`](super::kinematics::link_velocities).
pub(crate) fn momentum_and_coriolis_transpose(
    poses: &[LinkPose],
    velocities: &[Motion],
    p: &mut [f64],
    ct_qd: &mut [f64],
) {
    let mut carried = Force::ZERO;
    for (((pose, &v), p), ct_qd) in poses
        .iter()
        .zip(velocities)
        .zip(p.iter_mut())
        .zip(ct_qd.iter_mut())
        .rev()
    {
        carried = carried.add(pose.inertia.apply(v));
        *p = pose.axis.dot(carried);
        *ct_qd = v.cross_motion(pose.axis).dot(carried);
    }
}
