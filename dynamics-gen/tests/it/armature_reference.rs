//! The armature against an independent computation: two arms with realistic drives, the
//! URDF + wrapper pairs of the MuJoCo logs' arms, `detector/tests/data/logs/` (the PUMA 560 with the Toolbox's J_m G² on every joint, the
//! Panda with MuJoCo Menagerie's 0.1 kg·m²), loaded as users load them, against Pinocchio
//! 4.1 with `model.armature` set from the same wrappers (`tests/robots/reference/*_drives.json`,
//! written by `make_drives_reference.py`). The generic Newton–Euler path and the lowered
//! programs (the generated code, run by their interpreter) give Pinocchio's M (armature on the
//! diagonal), C, g, T and p (armature included), U, β, C q̇ + g and τ (armature included, as
//! Pinocchio's `rnea`) to 1e-12 relative, the measure of every Pinocchio reference
//! ([`pinocchio::TOL`]: max |x − y| / max |y| per quantity, a few thousand ulps of the
//! quantity's largest entry; the worst seen is 7.6e-15). Leaving out one joint's armature
//! misses by orders more (the Panda without joint 4's: M 4.7e-2, T 5.2e-2, p 8.7e-2,
//! τ 3.4e-4); `armature_matters` checks every joint's, so that the comparison cannot pass
//! without the armature. The friction the URDFs' `<dynamics>` give is what Pinocchio's parser
//! reads from them too.

use crate::common::interpreted;
use crate::common::pinocchio::{self, QUANTITIES, State, TOL, relative_error};
use dynamics::{DynamicsModel, NewtonEuler};
use dynamics_gen::RobotDescription;
use serde_json::Value;

/// A wrapper of the logs' arms, loaded as a user loads a robot file.
fn wrapper(file: &str) -> RobotDescription {
    let path = format!(
        "{}/../detector/tests/data/logs/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    RobotDescription::load(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The reference's per-joint list `key` (`armature`, `damping`, `friction`).
fn per_joint<const N: usize>(reference: &Value, key: &str) -> [f64; N] {
    pinocchio::entries(reference, key)
        .try_into()
        .expect("one number per joint")
}

/// The description matches what Pinocchio was given: joints, armature, friction.
fn same_drives<const N: usize>(robot: &RobotDescription, reference: &Value) {
    let names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
    assert_eq!(names, pinocchio::joints(reference), "{}", robot.name);
    let armature = per_joint::<N>(reference, "armature");
    let (damping, coulomb) = (
        per_joint::<N>(reference, "damping"),
        per_joint::<N>(reference, "friction"),
    );
    for (i, joint) in robot.joints.iter().enumerate() {
        // The same decimal strings, read by two parsers: the same doubles.
        assert_eq!(joint.armature, armature[i], "{}: armature", joint.name);
        assert_eq!(
            joint.friction.viscous, damping[i],
            "{}: damping",
            joint.name
        );
        assert_eq!(
            joint.friction.coulomb, coulomb[i],
            "{}: friction",
            joint.name
        );
        assert!(
            armature[i] > 0.0,
            "{}: every joint has armature",
            joint.name
        );
    }
}

/// `model`'s drives: its armature is the reference's, and its friction at the reference
/// velocities F_v q̇ + F_c sign(q̇) with Pinocchio's coefficients (the velocities are all out of
/// the band of the smoothed sign, checked).
fn drives_of_model<const N: usize>(
    name: &str,
    robot: &RobotDescription,
    model: &impl DynamicsModel<N>,
    reference: &Value,
) {
    assert_eq!(
        model.armature(),
        per_joint::<N>(reference, "armature"),
        "{name}"
    );
    let (damping, coulomb) = (
        per_joint::<N>(reference, "damping"),
        per_joint::<N>(reference, "friction"),
    );
    for State { qd, .. } in pinocchio::states::<N>(reference) {
        for (i, joint) in robot.joints.iter().enumerate() {
            assert!(qd[i].abs() > joint.friction.width, "{name}: q̇ in the band");
        }
        let want: [f64; N] =
            std::array::from_fn(|i| damping[i] * qd[i] + coulomb[i] * qd[i].signum());
        let error = relative_error(&model.friction(&qd), &want);
        assert!(error <= TOL, "{name}: friction relative error {error:e}");
    }
}

/// The armature matters at the reference states, and is all that separates the arm from its
/// rigid bodies: Pinocchio's M minus our rigid M is diag(I_a), Pinocchio's T minus our rigid T
/// is ½ Σ I_a q̇², Pinocchio's τ minus our rigid τ is I_a q̈, each to [`TOL`] of the
/// quantity; and every I_a is more than 10⁶ [`TOL`] of max |M| (the smallest, 0.1 kg·m², is
/// 2 % of the largest max |M|, 4.9 kg·m²), so an M without any one joint's armature fails the
/// comparison with Pinocchio, and so does a T without the armature's ½ Σ I_a q̇².
fn armature_matters<const N: usize>(robot: &RobotDescription, reference: &Value) {
    let rigid = NewtonEuler::<N>::new(&robot.rigid()).expect("N joints");
    let armature = per_joint::<N>(reference, "armature");
    for (k, State { q, qd, qdd, values }) in
        pinocchio::states::<N>(reference).into_iter().enumerate()
    {
        let m = pinocchio::entries(values, "M");
        let m_scale = m.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        let m_rigid = rigid.mass_matrix(&q);
        for i in 0..N {
            assert!(
                armature[i] > 1e6 * TOL * m_scale,
                "{}, state {k}: joint {i}'s armature is negligible",
                robot.name
            );
            for j in 0..N {
                let drive = if i == j { armature[i] } else { 0.0 };
                let error = (m[i * N + j] - m_rigid[i][j] - drive).abs() / m_scale;
                assert!(
                    error <= TOL,
                    "{}, state {k}: M[{i}][{j}] − rigid M[{i}][{j}] is not the armature ({error:e})",
                    robot.name
                );
            }
        }
        let t = pinocchio::entries(values, "T")[0];
        let t_drive: f64 = (0..N).map(|i| 0.5 * armature[i] * qd[i] * qd[i]).sum();
        assert!(t_drive > 1e6 * TOL * t, "{}, state {k}: T", robot.name);
        let error = (t - rigid.kinetic_energy(&q, &qd) - t_drive).abs() / t;
        assert!(
            error <= TOL,
            "{}, state {k}: T − rigid T ({error:e})",
            robot.name
        );
        let tau = pinocchio::entries(values, "tau");
        let tau_rigid = rigid.inverse_dynamics(&q, &qd, &qdd);
        let got: [f64; N] = std::array::from_fn(|i| tau_rigid[i] + armature[i] * qdd[i]);
        let error = relative_error(&got, &tau);
        assert!(
            error <= TOL,
            "{}, state {k}: τ − rigid τ ({error:e})",
            robot.name
        );
    }
}

/// Everything above for the wrapper `file` (N joints) against `reference_file`; the worst
/// relative error per quantity of the generic path and of the lowered programs is printed
/// (shown with `--nocapture`).
fn matches_pinocchio<const N: usize>(file: &str, reference_file: &str) {
    let robot = wrapper(file);
    assert!(robot.has_drives());
    let reference = pinocchio::reference(reference_file);
    same_drives::<N>(&robot, &reference);
    armature_matters::<N>(&robot, &reference);
    let generic = NewtonEuler::<N>::new(&robot).expect("N joints");
    let lowered = interpreted::<N>(&robot);
    let generic_name = format!("NewtonEuler<{N}> of {file}");
    let lowered_name = format!("the lowered programs of {file}");
    drives_of_model(&generic_name, &robot, &generic, &reference);
    drives_of_model(&lowered_name, &robot, &lowered, &reference);
    pinocchio::assert_matches(&generic_name, &generic, &reference);
    pinocchio::assert_matches(&lowered_name, &lowered, &reference);
    let worst_of = |errors: Vec<[f64; 9]>| {
        errors
            .iter()
            .fold([0.0_f64; 9], |w, e| std::array::from_fn(|i| w[i].max(e[i])))
    };
    let worst = [
        worst_of(pinocchio::errors(&generic, &reference)),
        worst_of(pinocchio::errors(&lowered, &reference)),
    ];
    for (path, errors) in ["generic", "lowered"].iter().zip(&worst) {
        let line: Vec<String> = QUANTITIES
            .iter()
            .zip(errors)
            .map(|((what, _), e)| format!("{what} {e:.1e}"))
            .collect();
        eprintln!("{file}, {path}: {}", line.join(", "));
    }
}

#[test]
fn puma560_with_armature_matches_pinocchio() {
    matches_pinocchio::<6>("puma560.toml", "puma560_drives.json");
}

#[test]
fn panda7_with_armature_matches_pinocchio() {
    matches_pinocchio::<7>("panda7.toml", "panda7_drives.json");
}
