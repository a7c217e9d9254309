//! [`DynamicNewtonEuler`]: the generic path for a chain whose number of joints is known only
//! at run time (any description file), with `faer` matrices and columns. It runs the same
//! recursions as [`NewtonEuler`](super::NewtonEuler), on heap workspace.

use dynamics_gen::description::RobotDescription;
use faer::{Col, Mat};

use super::aba::{self, ArticulatedStep};
use super::derivatives::{self, LinkMotion};
use super::kinematics::{LinkPose, link_poses, link_velocities};
use super::spatial::{Force, Motion, Vec3};
use super::{NewtonEulerError, coriolis, crba, drive, energy, modified, momentum, rnea};
use crate::chain::{ChainJoint, joints_of};

/// The dynamics of an n-joint DH chain, n known at run time. Every method checks the length
/// of its arguments and returns [`NewtonEulerError::Length`] rather than panicking.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicNewtonEuler {
    robot: String,
    chain: Vec<ChainJoint>,
    /// Gravitational acceleration g₀ in the base frame \[m/s²\].
    gravity: Vec3,
}

/// Every quantity of one state (q, q̇), from [`DynamicNewtonEuler::evaluate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Inertia matrix M(q).
    pub m: Mat<f64>,
    /// Coriolis/centrifugal factorization C(q, q̇) with Ṁ = C + Cᵀ.
    pub c: Mat<f64>,
    /// Gravity torque g(q).
    pub g: Col<f64>,
    /// Kinetic energy T \[J\].
    pub t: f64,
    /// Potential energy U \[J\] (zero with every centre of mass at the base origin's height).
    pub u: f64,
    /// Generalized momentum p = M q̇.
    pub p: Col<f64>,
    /// β = g − Cᵀ q̇.
    pub beta: Col<f64>,
}

/// ∂τ/∂q and ∂τ/∂q̇ of one state, from [`DynamicNewtonEuler::inverse_dynamics_derivatives`]:
/// `[(i, j)]` = ∂τ_i/∂x_j.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseDerivatives {
    /// ∂τ/∂q.
    pub dtau_dq: Mat<f64>,
    /// ∂τ/∂q̇.
    pub dtau_dqd: Mat<f64>,
}

/// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹ of one state, from
/// [`DynamicNewtonEuler::forward_dynamics_derivatives`]: `[(i, j)]` = ∂q̈_i/∂x_j.
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardDerivatives {
    /// ∂q̈/∂q.
    pub dqdd_dq: Mat<f64>,
    /// ∂q̈/∂q̇, friction's slope included.
    pub dqdd_dqd: Mat<f64>,
    /// ∂q̈/∂τ = M⁻¹.
    pub minv: Mat<f64>,
}

/// The kinematics of one state: link poses and velocities.
struct State {
    poses: Vec<LinkPose>,
    velocities: Vec<Motion>,
}

impl DynamicNewtonEuler {
    /// The model of `description` (already validated, so this cannot fail).
    pub fn new(description: &RobotDescription) -> Self {
        DynamicNewtonEuler {
            robot: description.name.clone(),
            chain: joints_of(description).collect(),
            gravity: description.gravity,
        }
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.chain.len()
    }

    /// Inertia matrix M(q), n × n, for joint positions `q` (\[rad\] or \[m\]).
    pub fn mass_matrix(&self, q: &[f64]) -> Result<Mat<f64>, NewtonEulerError> {
        let poses = self.poses(q)?;
        Ok(self.square(|m| {
            crba::mass_matrix(&poses, m);
            drive::add_armature_to_diagonal(&self.chain, m);
        }))
    }

    /// The factorization C(q, q̇) of the modified Newton–Euler algorithm, Ṁ = C + Cᵀ.
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> Result<Mat<f64>, NewtonEulerError> {
        let state = self.state(q, qd)?;
        Ok(self.square(|c| coriolis::coriolis_matrix(&state.poses, &state.velocities, c)))
    }

    /// Gravity torque g(q).
    pub fn gravity(&self, q: &[f64]) -> Result<Col<f64>, NewtonEulerError> {
        let poses = self.poses(q)?;
        Ok(self.column(|g| rnea::gravity(&poses, self.gravity, g)))
    }

    /// Kinetic energy T = ½ q̇ᵀ M q̇ \[J\].
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64, NewtonEulerError> {
        let state = self.state(q, qd)?;
        Ok(self.kinetic_energy_of(&state, qd))
    }

    /// Potential energy U(q) \[J\], zero with every centre of mass at the base origin's height.
    pub fn potential_energy(&self, q: &[f64]) -> Result<f64, NewtonEulerError> {
        Ok(energy::potential_energy(&self.poses(q)?, self.gravity))
    }

    /// Generalized momentum p = M(q) q̇.
    pub fn momentum(&self, q: &[f64], qd: &[f64]) -> Result<Col<f64>, NewtonEulerError> {
        let state = self.state(q, qd)?;
        Ok(self.momentum_of(&state, qd))
    }

    /// β(q, q̇) = g(q) − Cᵀ(q, q̇) q̇ (paper eq. 14).
    pub fn beta(&self, q: &[f64], qd: &[f64]) -> Result<Col<f64>, NewtonEulerError> {
        let state = self.state(q, qd)?;
        Ok(self.beta_of(&state))
    }

    /// τ = M(q) q̈ + C(q, q̇) q̇ + g(q) by the recursive Newton–Euler algorithm.
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<Col<f64>, NewtonEulerError> {
        self.check("qd", qd)?;
        self.check("qdd", qdd)?;
        let poses = self.poses(q)?;
        let mut forces = vec![Force::ZERO; self.dof()];
        Ok(self.column(|tau| {
            rnea::inverse_dynamics(&poses, qd, qdd, self.gravity, &mut forces, tau);
            drive::add_armature_times(&self.chain, qdd, tau);
        }))
    }

    /// M⁻¹(q) by the articulated-body algorithm on unit torques, O(n²).
    pub fn mass_matrix_inverse(&self, q: &[f64]) -> Result<Mat<f64>, NewtonEulerError> {
        let poses = self.poses(q)?;
        let armature = self.armature_values();
        let mut steps = vec![ArticulatedStep::default(); self.dof()];
        Ok(self.square(|minv| aba::mass_matrix_inverse(&poses, &armature, &mut steps, minv)))
    }

    /// Forward dynamics q̈ solving M q̈ = τ − τ_F(q̇) − C q̇ − g for the drive torques `tau`, by
    /// the articulated-body algorithm, O(n).
    pub fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<Col<f64>, NewtonEulerError> {
        self.check("qd", qd)?;
        self.check("tau", tau)?;
        let poses = self.poses(q)?;
        let mut tau_f = vec![0.0; self.dof()];
        drive::friction(&self.chain, qd, &mut tau_f);
        let tau: Vec<f64> = tau.iter().zip(&tau_f).map(|(t, f)| t - f).collect();
        let armature = self.armature_values();
        let mut steps = vec![ArticulatedStep::default(); self.dof()];
        Ok(self.column(|qdd| {
            aba::forward_dynamics(&poses, &armature, qd, &tau, self.gravity, &mut steps, qdd)
        }))
    }

    /// ∂τ/∂q and ∂τ/∂q̇ (n × n each) differentiated through the Newton–Euler recursion,
    /// O(n²).
    pub fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<InverseDerivatives, NewtonEulerError> {
        self.check("qd", qd)?;
        self.check("qdd", qdd)?;
        let poses = self.poses(q)?;
        let n = self.dof();
        let mut links = vec![LinkMotion::default(); n];
        let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        derivatives::inverse_dynamics_derivatives(
            &poses,
            qd,
            qdd,
            self.gravity,
            &mut links,
            &mut dq,
            &mut dqd,
        );
        let matrix = |rows: &[f64]| Mat::from_fn(n, n, |i, j| rows[i * n + j]);
        Ok(InverseDerivatives {
            dtau_dq: matrix(&dq),
            dtau_dqd: matrix(&dqd),
        })
    }

    /// ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ of the forward dynamics at the drive torques `tau`: at
    /// q̈ = [`Self::forward_dynamics`], ∂q̈/∂q = −M⁻¹ ∂τ/∂q and
    /// ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + diag(dτ_F/dq̇)).
    pub fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<ForwardDerivatives, NewtonEulerError> {
        let qdd = self.forward_dynamics(q, qd, tau)?;
        let qdd: Vec<f64> = qdd.iter().copied().collect();
        let d = self.inverse_dynamics_derivatives(q, qd, &qdd)?;
        let minv = self.mass_matrix_inverse(q)?;
        let mut slope = vec![0.0; self.dof()];
        drive::friction_slope(&self.chain, qd, &mut slope);
        let dtau_dqd = Mat::from_fn(self.dof(), self.dof(), |i, j| {
            d.dtau_dqd[(i, j)] + if i == j { slope[i] } else { 0.0 }
        });
        Ok(ForwardDerivatives {
            dqdd_dq: -(&minv * &d.dtau_dq),
            dqdd_dqd: -(&minv * &dtau_dqd),
            minv,
        })
    }

    /// Joint friction τ_F(q̇) (`dynamics::friction`).
    pub fn friction(&self, qd: &[f64]) -> Result<Col<f64>, NewtonEulerError> {
        self.check("qd", qd)?;
        Ok(self.column(|tau_f| drive::friction(&self.chain, qd, tau_f)))
    }

    /// The joints' armature I_a \[kg·m² or kg\].
    pub fn armature(&self) -> Col<f64> {
        Col::from_fn(self.dof(), |i| self.chain[i].armature)
    }

    /// M(q) q̈ + C(q, q̇) v + g(q) by the modified Newton–Euler algorithm, for an auxiliary
    /// velocity `v`.
    pub fn modified_newton_euler(
        &self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        qdd: &[f64],
    ) -> Result<Col<f64>, NewtonEulerError> {
        self.check("qd", qd)?;
        self.check("v", v)?;
        self.check("qdd", qdd)?;
        let poses = self.poses(q)?;
        let mut forces = vec![Force::ZERO; self.dof()];
        Ok(self.column(|tau| {
            modified::modified_newton_euler(&poses, qd, v, qdd, self.gravity, &mut forces, tau)
        }))
    }

    /// M, C, g, T, U, p and β of one state, sharing its kinematics.
    pub fn evaluate(&self, q: &[f64], qd: &[f64]) -> Result<Evaluation, NewtonEulerError> {
        let state = self.state(q, qd)?;
        Ok(Evaluation {
            m: self.square(|m| {
                crba::mass_matrix(&state.poses, m);
                drive::add_armature_to_diagonal(&self.chain, m);
            }),
            c: self.square(|c| coriolis::coriolis_matrix(&state.poses, &state.velocities, c)),
            g: self.column(|g| rnea::gravity(&state.poses, self.gravity, g)),
            t: self.kinetic_energy_of(&state, qd),
            u: energy::potential_energy(&state.poses, self.gravity),
            p: self.momentum_of(&state, qd),
            beta: self.beta_of(&state),
        })
    }

    fn armature_values(&self) -> Vec<f64> {
        self.chain.iter().map(|joint| joint.armature).collect()
    }

    fn check(&self, argument: &'static str, values: &[f64]) -> Result<(), NewtonEulerError> {
        if values.len() == self.dof() {
            Ok(())
        } else {
            Err(NewtonEulerError::Length {
                robot: self.robot.clone(),
                argument,
                expected: self.dof(),
                found: values.len(),
            })
        }
    }

    fn poses(&self, q: &[f64]) -> Result<Vec<LinkPose>, NewtonEulerError> {
        self.check("q", q)?;
        let mut poses = vec![LinkPose::default(); self.dof()];
        link_poses(&self.chain, q, &mut poses);
        Ok(poses)
    }

    fn state(&self, q: &[f64], qd: &[f64]) -> Result<State, NewtonEulerError> {
        self.check("qd", qd)?;
        let poses = self.poses(q)?;
        let mut velocities = vec![Motion::ZERO; self.dof()];
        link_velocities(&poses, qd, &mut velocities);
        Ok(State { poses, velocities })
    }

    fn momentum_and_coriolis_transpose(&self, state: &State) -> (Vec<f64>, Vec<f64>) {
        let (mut p, mut ct_qd) = (vec![0.0; self.dof()], vec![0.0; self.dof()]);
        momentum::momentum_and_coriolis_transpose(
            &state.poses,
            &state.velocities,
            &mut p,
            &mut ct_qd,
        );
        (p, ct_qd)
    }

    fn kinetic_energy_of(&self, state: &State, qd: &[f64]) -> f64 {
        let mut t = energy::kinetic_energy(&state.poses, &state.velocities);
        drive::add_armature_kinetic_energy(&self.chain, qd, &mut t);
        t
    }

    fn momentum_of(&self, state: &State, qd: &[f64]) -> Col<f64> {
        let (mut p, _) = self.momentum_and_coriolis_transpose(state);
        drive::add_armature_times(&self.chain, qd, &mut p);
        Col::from_fn(self.dof(), |i| p[i])
    }

    fn beta_of(&self, state: &State) -> Col<f64> {
        let (_, ct_qd) = self.momentum_and_coriolis_transpose(state);
        let g = self.column(|g| rnea::gravity(&state.poses, self.gravity, g));
        Col::from_fn(self.dof(), |i| g[i] - ct_qd[i])
    }

    /// An n × n matrix filled by `fill` in row-major order.
    fn square(&self, fill: impl FnOnce(&mut [f64])) -> Mat<f64> {
        let n = self.dof();
        let mut rows = vec![0.0; n * n];
        fill(&mut rows);
        Mat::from_fn(n, n, |i, j| rows[i * n + j])
    }

    /// An n-column filled by `fill`.
    fn column(&self, fill: impl FnOnce(&mut [f64])) -> Col<f64> {
        let mut values = vec![0.0; self.dof()];
        fill(&mut values);
        Col::from_fn(self.dof(), |i| values[i])
    }
}
