//! Every candidate form of every function — closed, recursive and mixed — computes the same
//! quantity: each is run by the interpreter of its straight-line program on seeded states and
//! compared with the first candidate (the closed form where there is one) and with the generic
//! Newton–Euler path of `dynamics`.

use crate::common::{assert_close, norm, random_chain, states};
use dynamics::{DynamicsModel, NewtonEuler};
use dynamics_gen::description::UrdfOptions;
use dynamics_gen::internals::Budget;
use dynamics_gen::internals::Forms;
use dynamics_gen::internals::Program;
use dynamics_gen::internals::{Arithmetic, interpret};
use dynamics_gen::{FunctionKind, RobotDescription};

const TOL: f64 = 1e-12;

/// The value of `kind` by the generic path at one state, in the interpreter's output order.
fn generic<const N: usize>(
    model: &NewtonEuler<N>,
    kind: FunctionKind,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
    tau: &[f64; N],
) -> Vec<f64> {
    match kind {
        FunctionKind::MassMatrix => model.mass_matrix(q).as_flattened().to_vec(),
        FunctionKind::CoriolisMatrix => model.coriolis_matrix(q, qd).as_flattened().to_vec(),
        FunctionKind::Gravity => model.gravity(q).to_vec(),
        FunctionKind::KineticEnergy => vec![model.kinetic_energy(q, qd)],
        FunctionKind::PotentialEnergy => vec![model.potential_energy(q)],
        FunctionKind::Momentum => model.momentum(q, qd).to_vec(),
        FunctionKind::Beta => model.beta(q, qd).to_vec(),
        FunctionKind::Nle => model.nle(q, qd).to_vec(),
        FunctionKind::InverseDynamics => model.inverse_dynamics(q, qd, qdd).to_vec(),
        FunctionKind::MassMatrixInverse => model.mass_matrix_inverse(q).as_flattened().to_vec(),
        FunctionKind::ForwardDynamics => model.forward_dynamics(q, qd, tau).to_vec(),
        FunctionKind::InverseDynamicsDerivatives => {
            let d = model.inverse_dynamics_derivatives(q, qd, qdd);
            [d.dtau_dq, d.dtau_dqd]
                .as_flattened()
                .as_flattened()
                .to_vec()
        }
        FunctionKind::ForwardDynamicsDerivatives => {
            let d = model.forward_dynamics_derivatives(q, qd, tau);
            [d.dqdd_dq, d.dqdd_dqd, d.minv]
                .as_flattened()
                .as_flattened()
                .to_vec()
        }
        FunctionKind::FrictionSlope => model.friction_slope(qd).to_vec(),
        FunctionKind::Friction => model.friction(qd).to_vec(),
        FunctionKind::Armature => model.armature().to_vec(),
        FunctionKind::Mcgt => {
            let f = model.mcgt(q, qd);
            let mut v = f.m.as_flattened().to_vec();
            v.extend(f.c.as_flattened());
            v.extend(f.g);
            v.push(f.t);
            v
        }
    }
}

/// ‖M‖_F ‖M⁻¹‖_F, an upper bound of M's condition number, by the generic path.
fn condition<const N: usize>(model: &NewtonEuler<N>, q: &[f64; N]) -> f64 {
    norm(model.mass_matrix(q).as_flattened()) * norm(model.mass_matrix_inverse(q).as_flattened())
}

/// Every candidate of every function of `robot`, with every closed form whatever the budget
/// would keep, against the first candidate and the generic path on `count` states.
fn every_form_agrees<const N: usize>(robot: &RobotDescription, seed: u64, count: usize) {
    let (symbols, _) = dynamics_gen::internals::joint_symbols(robot);
    let model = dynamics_gen::internals::ChainModel::new(robot, &symbols).expect("finite");
    let p = dynamics_gen::internals::pipeline_within(robot, model, &Budget::UNLIMITED)
        .expect("derivable");
    let forms = Forms::new(&p.simplifier.symbols, &p.closed, &p.model);
    for &kind in FunctionKind::ALL {
        let drive = matches!(
            kind,
            FunctionKind::Friction | FunctionKind::FrictionSlope | FunctionKind::Armature
        );
        assert!(
            drive || forms.candidates(kind).len() >= 2,
            "{kind}: a closed and a recursive form"
        );
    }
    every_form_of_pipeline_agrees::<N>(robot, &p, seed, count);
}

/// As [`every_form_agrees`], with the closed forms that pipeline `p` derived.
fn every_form_of_pipeline_agrees<const N: usize>(
    robot: &RobotDescription,
    p: &dynamics_gen::internals::Pipeline,
    seed: u64,
    count: usize,
) {
    let forms = Forms::new(&p.simplifier.symbols, &p.closed, &p.model);
    let reference = NewtonEuler::<N>::new(robot).expect("N joints");
    let symbols = &p.simplifier.symbols;
    for &kind in FunctionKind::ALL {
        let candidates = forms.candidates(kind);
        let programs: Vec<_> = candidates
            .iter()
            .map(|&form| Program::new(forms.build(form), form))
            .collect();
        for (q, qd) in states::<N>(robot, seed, count) {
            let qdd: [f64; N] = std::array::from_fn(|i| qd[(i + 1) % N] - 0.5 * qd[i]);
            let scale = norm(reference.mass_matrix(&q).as_flattened()) * norm(&qd).max(1.0).powi(2)
                + norm(&reference.gravity(&q))
                + reference.potential_energy(&q).abs()
                + 1.0;
            // The torque of (q, q̇, q̈), so that the forward dynamics is q̈.
            let id = reference.inverse_dynamics(&q, &qd, &qdd);
            let friction = reference.friction(&qd);
            let tau: [f64; N] = std::array::from_fn(|i| id[i] + friction[i]);
            let scale = match kind {
                // A solve with M loses up to cond(M) times the rounding of its inputs.
                FunctionKind::MassMatrixInverse => {
                    condition(&reference, &q)
                        * norm(reference.mass_matrix_inverse(&q).as_flattened())
                }
                FunctionKind::ForwardDynamics => condition(&reference, &q) * (norm(&qdd) + 1.0),
                // ∂τ/∂q has M's derivatives times q̈ and C's times q̇; −M⁻¹ of that, and M⁻¹.
                FunctionKind::InverseDynamicsDerivatives => scale * (norm(&qdd) + 1.0),
                FunctionKind::ForwardDynamicsDerivatives => {
                    let minv = norm(reference.mass_matrix_inverse(&q).as_flattened());
                    condition(&reference, &q) * minv * (scale * (norm(&qdd) + 1.0) + 1.0)
                }
                _ => scale,
            };
            let expected = generic(&reference, kind, &q, &qd, &qdd, &tau);
            let arguments: [(&str, &[f64]); 4] =
                [("q", &q), ("qd", &qd), ("qdd", &qdd), ("tau", &tau)];
            let run = |program| interpret(program, symbols, &arguments, Arithmetic::default());
            let first = run(&programs[0]);
            for program in &programs {
                let got = run(program);
                let what = format!("{} {kind} [{}]", robot.name, program.form);
                // Every form of C, and the generic path's, is the Christoffel factorization:
                // equal entry by entry.
                assert_close(&what, &got, &first, scale, TOL);
                assert_close(&what, &got, &expected, scale, TOL);
            }
        }
    }
}

#[test]
fn every_form_of_the_table1_arm_agrees() {
    every_form_agrees::<3>(&crate::common::elbow3r(), 11, 200);
}

#[test]
fn every_form_of_random_chains_agrees() {
    for seed in 0..4 {
        every_form_agrees::<4>(&random_chain(seed, 4), 20 + seed, 50);
    }
}

#[test]
fn every_form_of_general_chains_agrees() {
    // Arbitrary twists and offsets, prismatic joints, full inertia tensors; the closed forms
    // within the generator's own budget.
    for seed in 0..2 {
        let robot = crate::common::random_general_chain(50 + seed, 5);
        let p = dynamics_gen::internals::pipeline(&robot).expect("derivable");
        every_form_of_pipeline_agrees::<5>(&robot, &p, 30 + seed, 30);
    }
}

/// A URDF arm whose joints turn and slide along axes that are no coordinate axis.
const TILTED_AXES: &str = r#"<robot name="tilted">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0.05 0.02 0.2" rpy="0.1 -0.4 0.3"/>
      <mass value="3"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0.002" iyy="0.035" iyz="-0.001" izz="0.01"/>
    </inertial>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0.15 -0.01 0.03"/>
      <mass value="2"/>
      <inertia ixx="0.005" ixy="0.0002" ixz="0" iyy="0.02" iyz="0.0003" izz="0.02"/>
    </inertial>
  </link>
  <link name="slider">
    <inertial>
      <origin xyz="0.02 0.01 -0.03"/>
      <mass value="0.7"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0001" iyy="0.003" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0.6 0.8"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.02 0 0.4" rpy="1.2 0.3 0"/>
    <axis xyz="0.48 0 0.64"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="fore"/><child link="slider"/>
    <origin xyz="0.3 0 0.05" rpy="0 0 0.5"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.1" upper="0.1" velocity="0.5" effort="20"/>
  </joint>
</robot>
"#;

#[test]
fn every_form_of_an_arm_with_tilted_axes_agrees() {
    let robot = RobotDescription::parse_urdf(
        "tilted",
        TILTED_AXES,
        "tilted.urdf",
        &UrdfOptions::default(),
    )
    .expect("valid URDF");
    every_form_agrees::<3>(&robot, 41, 100);
}

#[test]
fn every_form_of_the_puma560_agrees() {
    // Six joints, closed forms of M and C within budget: closed, recursive and mixed side
    // by side.
    let robot = dynamics::robots::builtin("puma560").expect("built in");
    every_form_agrees::<6>(&robot, 61, 20);
}

/// A 3-joint arm (modified DH) whose last link is `last_link` (TOML of `[joint.link]`).
fn wrist_arm(last_link: &str) -> RobotDescription {
    let toml = format!(
        "convention = \"modified\"\ngravity = [0.0, 0.0, -9.81]\n\
         [[joint]]\nkind = \"revolute\"\na = 0.0\nalpha = 0\nd = 0.3\n\
         [joint.link]\nmass = 3.0\ncom = [0.02, 0.01, -0.05]\n\
         inertia = [[0.03, 0.001, 0.002], [0.001, 0.04, 0.003], [0.002, 0.003, 0.02]]\n\
         [[joint]]\nkind = \"revolute\"\na = 0.0\nalpha = \"-pi/2\"\nd = 0.0\n\
         [joint.link]\nmass = 2.0\ncom = [0.2, 0.01, 0.02]\n\
         inertia = [[0.01, 0.002, 0.001], [0.002, 0.05, 0.001], [0.001, 0.001, 0.05]]\n\
         [[joint]]\nkind = \"revolute\"\na = 0.4\nalpha = \"pi/2\"\nd = 0.1\n\
         [joint.link]\n{last_link}\n"
    );
    RobotDescription::parse("wrist", &toml, "wrist.toml").expect("valid arm")
}

#[test]
fn a_rotor_at_the_tip_takes_no_trigonometry_of_its_angle() {
    // The last link symmetric about its joint's axis (z in modified DH): centre of mass on
    // the axis, equal transverse moments, no products of inertia.
    let rotor = wrist_arm(
        "mass = 1.0\ncom = [0.0, 0.0, 0.05]\n\
         inertia = [[0.004, 0.0, 0.0], [0.0, 0.004, 0.0], [0.0, 0.0, 0.002]]",
    );
    // The same link with unequal transverse moments depends on the angle.
    let unbalanced = wrist_arm(
        "mass = 1.0\ncom = [0.0, 0.0, 0.05]\n\
         inertia = [[0.004, 0.0, 0.0], [0.0, 0.0041, 0.0], [0.0, 0.0, 0.002]]",
    );
    let sin_cos = |robot: &RobotDescription, kind: FunctionKind| {
        let (symbols, _) = dynamics_gen::internals::joint_symbols(robot);
        let model = dynamics_gen::internals::ChainModel::new(robot, &symbols).expect("finite");
        let p = dynamics_gen::internals::pipeline_within(robot, model, &Budget::UNLIMITED)
            .expect("derivable");
        let forms = Forms::new(&p.simplifier.symbols, &p.closed, &p.model);
        let recursive = forms
            .candidates(kind)
            .into_iter()
            .find(|form| form.is_recursive())
            .expect("a recursive form");
        forms
            .build(recursive)
            .op_count(&p.simplifier.symbols)
            .sin_cos
    };
    for kind in [
        FunctionKind::MassMatrix,
        FunctionKind::Nle,
        FunctionKind::Mcgt,
    ] {
        assert_eq!(
            sin_cos(&unbalanced, kind),
            2,
            "{kind}: the angles of joints 2 and 3"
        );
        assert_eq!(
            sin_cos(&rotor, kind),
            1,
            "{kind}: the angle of joint 2 only"
        );
    }
    // Leaving the rotation out changes nothing: every form against the generic path.
    every_form_agrees::<3>(&rotor, 5, 100);
}
