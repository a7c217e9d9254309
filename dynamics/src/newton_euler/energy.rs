//! Kinetic and potential energy (paper eq. 7), O(n).

use super::kinematics::LinkPose;
use super::spatial::{Motion, Vec3, dot};

/// T = ½ Σ_i V_iᵀ I_i V_i = ½ q̇ᵀ M(q) q̇ \[J\], from the link velocities V_i of
/// [`link_velocities`](super::kinematics::link_velocities).
pub(crate) fn kinetic_energy(poses: &[LinkPose], velocities: &[Motion]) -> f64 {
    0.5 * poses
        .iter()
        .zip(velocities)
        .map(|(pose, &v)| v.dot(pose.inertia.apply(v)))
        .sum::<f64>()
}

/// U = −Σ_i m_i g₀ · c_i \[J\] with g₀ = `gravity` \[m/s²\] in the base frame and c_i link i's
/// centre of mass: zero when every centre of mass is at the height of the base origin
/// (measured along g₀), so that g(q) = (∂U/∂q)ᵀ.
pub(crate) fn potential_energy(poses: &[LinkPose], gravity: Vec3) -> f64 {
    -poses
        .iter()
        .map(|pose| dot(gravity, pose.inertia.first_moment))
        .sum::<f64>()
}
