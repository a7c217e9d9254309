//! The joints' drives on the generic path: the armature adds I_a to M's diagonal and its
//! share to T, p and τ, and nothing to C, g, U or β; friction is the model of
//! `dynamics::friction`, apart from the rigid-body functions; a mass scaling leaves both alone.

use approx::assert_relative_eq;
use dynamics::description::RobotDescription;
use dynamics::friction::JointFriction;
use dynamics::{DynamicsModel, MassScaled, NewtonEuler, robots};

/// The built-in SCARA, whose joints (revolute and prismatic) all have friction and armature.
fn scara() -> RobotDescription {
    let scara = robots::builtin("scara").expect("built in");
    assert!(scara.has_drives());
    scara
}

fn states() -> Vec<([f64; 4], [f64; 4], [f64; 4])> {
    (0..20)
        .map(|k| {
            let x = f64::from(k);
            (
                [0.3 * x, -0.2 * x, 0.01 * x, 0.7 - 0.1 * x],
                [1.5 - 0.2 * x, 0.4 * x - 2.0, 0.02 - 0.003 * x, 0.1 * x],
                [0.5 * x - 3.0, 1.0, -0.2 * x, 2.0],
            )
        })
        .collect()
}

#[test]
fn armature_adds_to_the_diagonal_of_m_and_to_t_p_and_tau_only() {
    let description = scara();
    let armature: Vec<f64> = description.joints.iter().map(|j| j.armature).collect();
    let with = NewtonEuler::<4>::new(&description).expect("4 joints");
    let rigid = NewtonEuler::<4>::new(&description.rigid()).expect("4 joints");
    assert_eq!(with.armature().to_vec(), armature);
    assert_eq!(rigid.armature(), [0.0; 4]);
    for (q, qd, qdd) in states() {
        let (m, m_rigid) = (with.mass_matrix(&q), rigid.mass_matrix(&q));
        for i in 0..4 {
            for j in 0..4 {
                let added = if i == j { armature[i] } else { 0.0 };
                assert_relative_eq!(m[i][j], m_rigid[i][j] + added, epsilon = 1e-15);
            }
        }
        let rotors: f64 = (0..4).map(|i| 0.5 * armature[i] * qd[i] * qd[i]).sum();
        assert_relative_eq!(
            with.kinetic_energy(&q, &qd),
            rigid.kinetic_energy(&q, &qd) + rotors,
            max_relative = 1e-14
        );
        let (p, p_rigid) = (with.momentum(&q, &qd), rigid.momentum(&q, &qd));
        let (tau, tau_rigid) = (
            with.inverse_dynamics(&q, &qd, &qdd),
            rigid.inverse_dynamics(&q, &qd, &qdd),
        );
        for i in 0..4 {
            assert_relative_eq!(p[i], p_rigid[i] + armature[i] * qd[i], epsilon = 1e-14);
            assert_relative_eq!(tau[i], tau_rigid[i] + armature[i] * qdd[i], epsilon = 1e-13);
        }
        // Bit for bit: the drives add nothing to what does not depend on the rotors' inertia.
        assert_eq!(
            with.coriolis_matrix(&q, &qd),
            rigid.coriolis_matrix(&q, &qd)
        );
        assert_eq!(with.gravity(&q), rigid.gravity(&q));
        assert_eq!(with.beta(&q, &qd), rigid.beta(&q, &qd));
        assert_eq!(with.nle(&q, &qd), rigid.nle(&q, &qd));
        assert_eq!(with.potential_energy(&q), rigid.potential_energy(&q));
        // T = ½ q̇ᵀ M q̇ with the armature in M.
        let half_qd_m_qd: f64 = (0..4)
            .map(|i| (0..4).map(|j| 0.5 * qd[i] * m[i][j] * qd[j]).sum::<f64>())
            .sum();
        assert_relative_eq!(
            with.kinetic_energy(&q, &qd),
            half_qd_m_qd,
            max_relative = 1e-13
        );
    }
}

#[test]
fn friction_is_viscous_plus_a_smoothed_coulomb_per_joint() {
    let description = scara();
    let model = NewtonEuler::<4>::new(&description).expect("4 joints");
    assert_eq!(
        NewtonEuler::<4>::new(&description.rigid())
            .expect("4 joints")
            .friction(&[1.0, -2.0, 0.3, 4.0]),
        [0.0; 4]
    );
    let friction: Vec<JointFriction> = description.joints.iter().map(|j| j.friction).collect();
    // The lift (joint 3, prismatic): F_v = 20 N·s/m, F_c = 15 N, ε = 0.005 m/s.
    assert_eq!(friction[2].viscous, 20.0);
    for qd in [
        [0.5, -0.5, 0.1, -1.0],
        [0.01, -0.02, 0.001, 0.005],
        [0.0; 4],
    ] {
        let tau_f = model.friction(&qd);
        for i in 0..4 {
            let f = friction[i];
            let sign = (qd[i] / f.width).clamp(-1.0, 1.0);
            assert_relative_eq!(
                tau_f[i],
                f.viscous * qd[i] + f.coulomb * sign,
                max_relative = 1e-15
            );
        }
    }
    // Beyond the band, exactly ±F_c + F_v q̇.
    let fast = model.friction(&[2.0, -2.0, 1.0, -1.0]);
    assert_eq!(fast[2], 20.0 * 1.0 + 15.0);
    assert_eq!(fast[1], 0.3 * -2.0 - 0.8);
}

#[test]
fn a_mass_scaling_leaves_friction_and_armature_alone() {
    let description = scara();
    let scale = 1.05;
    let scaled = MassScaled::new(NewtonEuler::<4>::new(&description).expect("4"), scale)
        .expect("valid scale");
    let heavier = NewtonEuler::<4>::new(&description.with_mass_scale(scale).expect("valid"))
        .expect("4 joints");
    assert_eq!(scaled.armature(), heavier.armature());
    for (q, qd, qdd) in states() {
        assert_eq!(scaled.friction(&qd), heavier.friction(&qd));
        let (m_a, m_b) = (scaled.mass_matrix(&q), heavier.mass_matrix(&q));
        for i in 0..4 {
            for j in 0..4 {
                assert_relative_eq!(m_a[i][j], m_b[i][j], epsilon = 1e-13);
            }
        }
        let (tau_a, tau_b) = (
            scaled.inverse_dynamics(&q, &qd, &qdd),
            heavier.inverse_dynamics(&q, &qd, &qdd),
        );
        let (p_a, p_b) = (scaled.momentum(&q, &qd), heavier.momentum(&q, &qd));
        for i in 0..4 {
            assert_relative_eq!(tau_a[i], tau_b[i], epsilon = 1e-12 * (1.0 + tau_b[i].abs()));
            assert_relative_eq!(p_a[i], p_b[i], epsilon = 1e-13 * (1.0 + p_b[i].abs()));
        }
        assert_relative_eq!(
            scaled.kinetic_energy(&q, &qd),
            heavier.kinetic_energy(&q, &qd),
            max_relative = 1e-13
        );
        // The functions not linear in the masses: from the scaled M, C, g on one side, the
        // articulated bodies of the heavier arm on the other (the lab's plant is the latter).
        let (a, b) = (
            scaled.forward_dynamics(&q, &qd, &tau_b),
            heavier.forward_dynamics(&q, &qd, &tau_b),
        );
        let (minv_a, minv_b) = (
            scaled.mass_matrix_inverse(&q),
            heavier.mass_matrix_inverse(&q),
        );
        let (d_a, d_b) = (
            scaled.forward_dynamics_derivatives(&q, &qd, &tau_b),
            heavier.forward_dynamics_derivatives(&q, &qd, &tau_b),
        );
        // Two solves with M agree to cond(M) times their inputs' rounding (10³ ulps allowed
        // for the sums), cond(M) ≤ ‖M‖_F ‖M⁻¹‖_F; the scaled ∂τ is exact too (`inertial`:
        // the arm's times the scale, the rotors' part zero).
        let frobenius =
            |m: &[[f64; 4]; 4]| m.as_flattened().iter().map(|x| x * x).sum::<f64>().sqrt();
        let minv_norm = frobenius(&minv_b);
        let rounding = 1e3 * f64::EPSILON * frobenius(&m_b) * minv_norm;
        for i in 0..4 {
            assert_relative_eq!(a[i], b[i], epsilon = rounding * (1.0 + b[i].abs()));
            for j in 0..4 {
                assert_relative_eq!(minv_a[i][j], minv_b[i][j], epsilon = rounding * minv_norm);
                let (x, y) = (d_a.dqdd_dq[i][j], d_b.dqdd_dq[i][j]);
                assert_relative_eq!(x, y, epsilon = rounding * (1.0 + frobenius(&d_b.dqdd_dq)));
                let (x, y) = (d_a.dqdd_dqd[i][j], d_b.dqdd_dqd[i][j]);
                assert_relative_eq!(x, y, epsilon = rounding * (1.0 + frobenius(&d_b.dqdd_dqd)));
            }
        }
    }
}
