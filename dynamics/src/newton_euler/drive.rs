//! The joints' drives on the generic path: the armature's part of M, T, p and τ (I_a on M's
//! diagonal), and friction. The rigid-body recursions know nothing of them; both front ends
//! add these to what the recursions return. A joint without armature adds nothing (not even
//! a zero), so that an arm without any computes the rigid-body results bit for bit.

use crate::chain::ChainJoint;

/// M += diag(I_a) for M stored by rows.
pub(super) fn add_armature_to_diagonal(joints: &[ChainJoint], m: &mut [f64]) {
    let n = joints.len();
    for (i, joint) in joints.iter().enumerate() {
        if joint.armature != 0.0 {
            m[i * n + i] += joint.armature;
        }
    }
}

/// T += ½ Σ I_a q̇².
pub(super) fn add_armature_kinetic_energy(joints: &[ChainJoint], qd: &[f64], t: &mut f64) {
    for (joint, qd) in joints.iter().zip(qd) {
        if joint.armature != 0.0 {
            *t += 0.5 * joint.armature * qd * qd;
        }
    }
}

/// out += I_a ∘ x (p with x = q̇, τ with x = q̈).
pub(super) fn add_armature_times(joints: &[ChainJoint], x: &[f64], out: &mut [f64]) {
    for ((joint, x), out) in joints.iter().zip(x).zip(out) {
        if joint.armature != 0.0 {
            *out += joint.armature * x;
        }
    }
}

/// τ_F of every joint at `qd` (`dynamics::friction`).
pub(super) fn friction(joints: &[ChainJoint], qd: &[f64], out: &mut [f64]) {
    for ((joint, &qd), out) in joints.iter().zip(qd).zip(out) {
        *out = joint.friction.torque(qd);
    }
}

/// dτ_F/dq̇ of every joint at `qd` (`dynamics::friction::JointFriction::slope`).
pub(super) fn friction_slope(joints: &[ChainJoint], qd: &[f64], out: &mut [f64]) {
    for ((joint, &qd), out) in joints.iter().zip(qd).zip(out) {
        *out = joint.friction.slope(qd);
    }
}
