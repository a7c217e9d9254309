//! [`NewtonEuler`]: the generic path for a chain whose number of joints N is known at compile
//! time. Every call works on stack arrays and never allocates.

use super::aba::{self, ArticulatedStep};
use super::derivatives::{self, LinkMotion};
use super::kinematics::{LinkPose, link_poses, link_velocities};
use super::spatial::{Force, Motion};
use super::{coriolis, crba, drive, energy, modified, momentum, rnea};
use crate::chain::Chain;
use crate::model::{DynamicsModel, InverseDynamicsDerivatives, Mcgt};

/// The dynamics of an N-joint chain computed numerically by recursions over its links:
/// recursive Newton–Euler for τ, C q̇ + g and g, the composite-rigid-body algorithm for M,
/// the O(n²) recursion of Echeandia & Wensing (2021) for the Christoffel C, composite momenta
/// for p and β (see [`super`]); and the modified Newton–Euler of De Luca & Ferrajoli (2009),
/// M q̈ + C v + g, as [`NewtonEuler::modified_newton_euler`].
///
/// ```
/// use dynamics::{DynamicsModel, NewtonEuler, robots};
///
/// let arm = NewtonEuler::<3>::new(&robots::builtin("elbow3r").unwrap()).unwrap();
/// let g = arm.gravity(&[0.0; 3]);
/// assert!((g[1] - 58.86).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonEuler<const N: usize> {
    chain: Chain<N>,
}

impl<const N: usize> NewtonEuler<N> {
    /// The model of a chain.
    pub const fn from_chain(chain: Chain<N>) -> Self {
        NewtonEuler { chain }
    }

    /// The model of `description`, which must have exactly N joints.
    #[cfg(feature = "std")]
    pub fn new(
        description: &dynamics_gen::description::RobotDescription,
    ) -> Result<Self, super::NewtonEulerError> {
        Ok(NewtonEuler::from_chain(Chain::from_description(
            description,
        )?))
    }

    /// The chain it computes.
    pub fn chain(&self) -> &Chain<N> {
        &self.chain
    }

    /// M(q) q̈ + C(q, q̇) v + g(q) \[N·m or N\] by the modified Newton–Euler algorithm, for an
    /// auxiliary velocity `v` (\[rad/s\] or \[m/s\]); C is the factorization of
    /// [`DynamicsModel::coriolis_matrix`].
    pub fn modified_newton_euler(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        v: &[f64; N],
        qdd: &[f64; N],
    ) -> [f64; N] {
        let poses = self.poses(q);
        let mut forces = [Force::ZERO; N];
        let mut tau = [0.0; N];
        modified::modified_newton_euler(
            &poses,
            qd,
            v,
            qdd,
            self.chain.gravity,
            &mut forces,
            &mut tau,
        );
        tau
    }

    fn poses(&self, q: &[f64; N]) -> [LinkPose; N] {
        let mut poses = [LinkPose::default(); N];
        link_poses(&self.chain.joints, q, &mut poses);
        poses
    }

    fn velocities(poses: &[LinkPose; N], qd: &[f64; N]) -> [Motion; N] {
        let mut velocities = [Motion::ZERO; N];
        link_velocities(poses, qd, &mut velocities);
        velocities
    }

    fn momentum_and_coriolis_transpose(
        poses: &[LinkPose; N],
        qd: &[f64; N],
    ) -> ([f64; N], [f64; N]) {
        let velocities = Self::velocities(poses, qd);
        let (mut p, mut ct_qd) = ([0.0; N], [0.0; N]);
        momentum::momentum_and_coriolis_transpose(poses, &velocities, &mut p, &mut ct_qd);
        (p, ct_qd)
    }
}

impl<const N: usize> DynamicsModel<N> for NewtonEuler<N> {
    fn mass_matrix(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        crba::mass_matrix(&self.poses(q), m.as_flattened_mut());
        drive::add_armature_to_diagonal(&self.chain.joints, m.as_flattened_mut());
        m
    }

    fn coriolis_matrix(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        let poses = self.poses(q);
        let mut c = [[0.0; N]; N];
        coriolis::coriolis_matrix(&poses, &Self::velocities(&poses, qd), c.as_flattened_mut());
        c
    }

    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        let mut g = [0.0; N];
        rnea::gravity(&self.poses(q), self.chain.gravity, &mut g);
        g
    }

    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        let poses = self.poses(q);
        let mut t = energy::kinetic_energy(&poses, &Self::velocities(&poses, qd));
        drive::add_armature_kinetic_energy(&self.chain.joints, qd, &mut t);
        t
    }

    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        energy::potential_energy(&self.poses(q), self.chain.gravity)
    }

    /// C q̇ + g by the recursive Newton–Euler algorithm with q̈ = 0, O(n).
    fn nle(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self.inverse_dynamics(q, qd, &[0.0; N])
    }

    /// τ = M q̈ + C q̇ + g by the recursive Newton–Euler algorithm, O(n).
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        let poses = self.poses(q);
        let mut forces = [Force::ZERO; N];
        let mut tau = [0.0; N];
        rnea::inverse_dynamics(&poses, qd, qdd, self.chain.gravity, &mut forces, &mut tau);
        drive::add_armature_times(&self.chain.joints, qdd, &mut tau);
        tau
    }

    fn momentum(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut p = Self::momentum_and_coriolis_transpose(&self.poses(q), qd).0;
        drive::add_armature_times(&self.chain.joints, qd, &mut p);
        p
    }

    fn beta(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let poses = self.poses(q);
        let (_, ct_qd) = Self::momentum_and_coriolis_transpose(&poses, qd);
        let mut beta = [0.0; N];
        rnea::gravity(&poses, self.chain.gravity, &mut beta);
        for (b, ct_qd) in beta.iter_mut().zip(ct_qd) {
            *b -= ct_qd;
        }
        beta
    }

    fn mcgt(&self, q: &[f64; N], qd: &[f64; N]) -> Mcgt<N> {
        let poses = self.poses(q);
        let velocities = Self::velocities(&poses, qd);
        let mut out = Mcgt {
            m: [[0.0; N]; N],
            c: [[0.0; N]; N],
            g: [0.0; N],
            t: energy::kinetic_energy(&poses, &velocities),
        };
        crba::mass_matrix(&poses, out.m.as_flattened_mut());
        drive::add_armature_to_diagonal(&self.chain.joints, out.m.as_flattened_mut());
        drive::add_armature_kinetic_energy(&self.chain.joints, qd, &mut out.t);
        coriolis::coriolis_matrix(&poses, &velocities, out.c.as_flattened_mut());
        rnea::gravity(&poses, self.chain.gravity, &mut out.g);
        out
    }

    /// M⁻¹ by the articulated-body algorithm on unit torques, O(n²).
    fn mass_matrix_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut steps = [ArticulatedStep::default(); N];
        let mut minv = [[0.0; N]; N];
        aba::mass_matrix_inverse(
            &self.poses(q),
            &self.armature(),
            &mut steps,
            minv.as_flattened_mut(),
        );
        minv
    }

    /// q̈ by the articulated-body algorithm, O(n).
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let friction = self.friction(qd);
        let tau = core::array::from_fn::<f64, N, _>(|i| tau[i] - friction[i]);
        let mut steps = [ArticulatedStep::default(); N];
        let mut qdd = [0.0; N];
        aba::forward_dynamics(
            &self.poses(q),
            &self.armature(),
            qd,
            &tau,
            self.chain.gravity,
            &mut steps,
            &mut qdd,
        );
        qdd
    }

    /// ∂τ/∂q and ∂τ/∂q̇ differentiated through the Newton–Euler recursion, O(n²).
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> InverseDynamicsDerivatives<N> {
        let mut links = [LinkMotion::default(); N];
        let mut out = InverseDynamicsDerivatives {
            dtau_dq: [[0.0; N]; N],
            dtau_dqd: [[0.0; N]; N],
        };
        derivatives::inverse_dynamics_derivatives(
            &self.poses(q),
            qd,
            qdd,
            self.chain.gravity,
            &mut links,
            out.dtau_dq.as_flattened_mut(),
            out.dtau_dqd.as_flattened_mut(),
        );
        out
    }

    fn friction_slope(&self, qd: &[f64; N]) -> [f64; N] {
        let mut slope = [0.0; N];
        drive::friction_slope(&self.chain.joints, qd, &mut slope);
        slope
    }

    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        let mut tau_f = [0.0; N];
        drive::friction(&self.chain.joints, qd, &mut tau_f);
        tau_f
    }

    fn armature(&self) -> [f64; N] {
        self.chain.joints.map(|joint| joint.armature)
    }
}
