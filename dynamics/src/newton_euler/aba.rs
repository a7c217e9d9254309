//! The articulated-body algorithm (Featherstone 1983; *Rigid Body Dynamics Algorithms*, 2008,
//! §7.3), O(n): the forward dynamics q̈ of M q̈ = τ − τ_F − C q̇ − g without forming M, and
//! M⁻¹ column by column on one factorization of the articulated inertias, O(n²).
//!
//! In the spatial vectors of the base frame at the base origin, like the other recursions: the
//! joint axes s_i and rigid inertias I_i of [`LinkPose`] need no frame changes, and the
//! velocity-product acceleration of joint i is c_i = (V_i × s_i) q̇_i. The joints' armature
//! adds to each joint's D_i = s_iᵀ I^A_i s_i, as it adds to M's diagonal.

use super::kinematics::LinkPose;
use super::rnea::gravity_as_base_acceleration;
use super::spatial::{Force, Motion, SpatialInertia, Vec3};

/// A 6 × 6 symmetric inertia acting on a motion `(ω, v_O)` to give a force `(n_O, f)`: the
/// articulated inertia of a subtree, which is not a rigid body's in general.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ArticulatedInertia([[f64; 6]; 6]);

impl ArticulatedInertia {
    /// The rigid inertia `[[J, ĥ], [ĥᵀ, m 1]]` ([`SpatialInertia::apply`] as a matrix).
    fn rigid(inertia: &SpatialInertia) -> Self {
        let (j, h, m) = (&inertia.rotational, inertia.first_moment, inertia.mass);
        let hat = [[0.0, -h[2], h[1]], [h[2], 0.0, -h[0]], [-h[1], h[0], 0.0]];
        let mut a = [[0.0; 6]; 6];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] = j[r][c];
                a[r][c + 3] = hat[r][c];
                a[r + 3][c] = hat[c][r];
            }
            a[r + 3][r + 3] = m;
        }
        ArticulatedInertia(a)
    }

    fn apply(&self, v: Motion) -> Force {
        let x = [v.ang[0], v.ang[1], v.ang[2], v.lin[0], v.lin[1], v.lin[2]];
        let row = |r: usize| (0..6).map(|c| self.0[r][c] * x[c]).sum::<f64>();
        Force {
            ang: [row(0), row(1), row(2)],
            lin: [row(3), row(4), row(5)],
        }
    }

    /// `self += other − k u uᵀ`: a child's articulated inertia handed to its parent, with the
    /// part its joint carries taken out.
    fn add_projected(&mut self, other: &ArticulatedInertia, u: Force, k: f64) {
        let u = [u.ang[0], u.ang[1], u.ang[2], u.lin[0], u.lin[1], u.lin[2]];
        for r in 0..6 {
            for c in 0..6 {
                self.0[r][c] += other.0[r][c] - k * u[r] * u[c];
            }
        }
    }
}

/// What the passes leave for joint i: the articulated inertia's part ([`factor`]) and the
/// bias's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ArticulatedStep {
    /// I^A_i, the articulated inertia of the subtree from link i.
    inertia: ArticulatedInertia,
    /// U_i = I^A_i s_i.
    u: Force,
    /// 1 / D_i, D_i = s_iᵀ U_i + I_a,i.
    inverse_d: f64,
    /// The velocity-product acceleration c_i = (V_i × s_i) q̇_i.
    bias_acceleration: Motion,
    /// The articulated bias force p^A_i of the subtree.
    bias: Force,
    /// u_i = τ_i − s_iᵀ p^A_i.
    torque: f64,
}

impl ArticulatedStep {
    /// I^a c: the child's inertia as its parent sees it, (I^A − U Uᵀ/D), applied to `c`.
    fn handed_apply(&self, c: Motion) -> Force {
        let projected = c.dot(self.u) * self.inverse_d;
        self.inertia.apply(c).add(self.u.scale(-projected))
    }
}

/// The backward pass on the inertias alone: I^A_i = I_i + Σ_children (I^A − U Uᵀ/D), U_i and
/// 1/D_i, with `armature[i]` added to D_i.
fn factor(poses: &[LinkPose], armature: &[f64], steps: &mut [ArticulatedStep]) {
    let mut child: Option<&ArticulatedStep> = None;
    for ((pose, &armature), step) in poses.iter().zip(armature).zip(steps.iter_mut()).rev() {
        let mut inertia = ArticulatedInertia::rigid(&pose.inertia);
        if let Some(child) = child {
            inertia.add_projected(&child.inertia, child.u, child.inverse_d);
        }
        step.u = inertia.apply(pose.axis);
        step.inverse_d = 1.0 / (pose.axis.dot(step.u) + armature);
        step.inertia = inertia;
        child = Some(step);
    }
}

/// q̈ for the joint torques `tau` (friction already subtracted), velocities `qd` and gravity
/// `gravity` \[m/s²\] in the base frame; `steps` is workspace. Every slice has the chain's
/// length.
///
/// Forward: V_i = V_{i−1} + s_i q̇_i, c_i = (V_i × s_i) q̇_i, p_i = V_i ×* I_i V_i. Backward:
/// U_i = I^A_i s_i, D_i = s_iᵀ U_i + I_a,i, u_i = τ_i − s_iᵀ p^A_i, and the parent gains
/// I^a = I^A_i − U_i U_iᵀ/D_i and p^A_i + I^a c_i + U_i u_i/D_i. Forward again from
/// A_0 = (0, −g₀): A' = A_{i−1} + c_i, q̈_i = (u_i − U_iᵀ A')/D_i, A_i = A' + s_i q̈_i.
pub(crate) fn forward_dynamics(
    poses: &[LinkPose],
    armature: &[f64],
    qd: &[f64],
    tau: &[f64],
    gravity: Vec3,
    steps: &mut [ArticulatedStep],
    qdd: &mut [f64],
) {
    factor(poses, armature, steps);
    let mut velocity = Motion::ZERO;
    for ((pose, &qd), step) in poses.iter().zip(qd).zip(steps.iter_mut()) {
        velocity = velocity.add(pose.axis.scale(qd));
        step.bias_acceleration = velocity.cross_motion(pose.axis).scale(qd);
        step.bias = velocity.cross_force(pose.inertia.apply(velocity));
    }
    let mut child: Option<&ArticulatedStep> = None;
    for ((pose, &tau), step) in poses.iter().zip(tau).zip(steps.iter_mut()).rev() {
        if let Some(child) = child {
            step.bias = step
                .bias
                .add(child.bias)
                .add(child.handed_apply(child.bias_acceleration))
                .add(child.u.scale(child.torque * child.inverse_d));
        }
        step.torque = tau - pose.axis.dot(step.bias);
        child = Some(step);
    }
    let mut acceleration = gravity_as_base_acceleration(gravity);
    for ((pose, step), qdd) in poses.iter().zip(steps.iter()).zip(qdd.iter_mut()) {
        let a = acceleration.add(step.bias_acceleration);
        *qdd = (step.torque - a.dot(step.u)) * step.inverse_d;
        acceleration = a.add(pose.axis.scale(*qdd));
    }
}

/// M⁻¹ by rows into `minv` (n × n): one backward pass on the inertias ([`factor`]), then per
/// column j the forward dynamics of τ = e_j at rest without gravity, q̈ = M⁻¹ e_j, whose bias
/// forces are the U_i u_i/D_i alone. `steps` is workspace of the chain's length.
pub(crate) fn mass_matrix_inverse(
    poses: &[LinkPose],
    armature: &[f64],
    steps: &mut [ArticulatedStep],
    minv: &mut [f64],
) {
    let n = poses.len();
    factor(poses, armature, steps);
    for j in 0..n {
        // Backward: p^A_i = Σ_children (p^A + U u/D), u_i = δ_ij − s_iᵀ p^A_i; the links
        // beyond j carry none.
        let mut bias = Force::ZERO;
        for i in (0..=j).rev() {
            let step = &mut steps[i];
            step.torque = if i == j { 1.0 } else { 0.0 } - poses[i].axis.dot(bias);
            bias = bias.add(step.u.scale(step.torque * step.inverse_d));
        }
        // Forward from rest: q̈_i = (u_i − U_iᵀ A_{i−1}) / D_i, A_i = A_{i−1} + s_i q̈_i, with
        // u_i = 0 beyond j.
        let mut acceleration = Motion::ZERO;
        for i in 0..n {
            let torque = if i <= j { steps[i].torque } else { 0.0 };
            let qdd = (torque - acceleration.dot(steps[i].u)) * steps[i].inverse_d;
            minv[i * n + j] = qdd;
            acceleration = acceleration.add(poses[i].axis.scale(qdd));
        }
    }
}
