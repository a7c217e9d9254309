//! The composite-rigid-body algorithm (Walker & Orin 1982; Featherstone 2008, §6.2), O(n²):
//! the inertia matrix M(q) of paper eq. 1.

use super::kinematics::LinkPose;
use super::spatial::SpatialInertia;

/// M(q) \[kg·m², kg·m or kg\] into `m`, stored by rows (`m[i * n + j]` = M_ij).
///
/// Joint i moving alone with unit speed carries the composite body of links i..n, whose
/// spatial inertia is Ī_i = Σ_{k≥i} I_k; its momentum Ī_i s_i, projected on a joint j ≤ i that
/// carries all of it, is M_ji = s_jᵀ Ī_i s_i (= M_ij).
pub(crate) fn mass_matrix(poses: &[LinkPose], m: &mut [f64]) {
    let n = poses.len();
    let mut composite = SpatialInertia::default();
    for i in (0..n).rev() {
        composite = composite.add(poses[i].inertia);
        let momentum = composite.apply(poses[i].axis);
        for j in 0..=i {
            let m_ij = poses[j].axis.dot(momentum);
            m[i * n + j] = m_ij;
            m[j * n + i] = m_ij;
        }
    }
}
