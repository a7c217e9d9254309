//! The defaults of the derived [`DynamicsModel`] methods, computed from the required ones (M,
//! C, g, T, U): what a model gets without a derivation of its own. The generic and the
//! generated models override each with a faster one; these stay the definitions. A model
//! without friction or armature needs neither: their defaults are zero.

use crate::DynamicsModel;
use crate::linalg::{cholesky_inverse, cholesky_solve, mat_t_vec, mat_vec};
use crate::model::Mcgt;

/// p = M q̇ (paper eq. 9).
pub fn momentum<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
) -> [f64; N] {
    mat_vec(&model.mass_matrix(q), qd)
}

/// β = g − Cᵀ q̇ (paper eq. 14).
pub fn beta<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
) -> [f64; N] {
    let ct_qd = mat_t_vec(&model.coriolis_matrix(q, qd), qd);
    let g = model.gravity(q);
    core::array::from_fn(|j| g[j] - ct_qd[j])
}

/// C q̇ + g.
pub fn nle<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
) -> [f64; N] {
    let c_qd = mat_vec(&model.coriolis_matrix(q, qd), qd);
    let g = model.gravity(q);
    core::array::from_fn(|i| c_qd[i] + g[i])
}

/// τ = M q̈ + C q̇ + g (paper eq. 1 without friction and external torques).
pub fn inverse_dynamics<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) -> [f64; N] {
    let m_qdd = mat_vec(&model.mass_matrix(q), qdd);
    let n = model.nle(q, qd);
    core::array::from_fn(|i| m_qdd[i] + n[i])
}

/// M, C, g and T, one call each.
pub fn mcgt<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
) -> Mcgt<N> {
    Mcgt {
        m: model.mass_matrix(q),
        c: model.coriolis_matrix(q, qd),
        g: model.gravity(q),
        t: model.kinetic_energy(q, qd),
    }
}

/// M⁻¹ from the factorization M = L D Lᵀ, a column per unit vector; NaN everywhere when M is
/// not positive definite.
pub fn mass_matrix_inverse<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
) -> [[f64; N]; N] {
    cholesky_inverse(&model.mass_matrix(q)).unwrap_or([[f64::NAN; N]; N])
}

/// q̈ solving M q̈ = τ − τ_F(q̇) − C q̇ − g by the factorization M = L D Lᵀ; NaN everywhere
/// when M is not positive definite.
pub fn forward_dynamics<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
) -> [f64; N] {
    let nle = model.nle(q, qd);
    let friction = model.friction(qd);
    let rhs = core::array::from_fn(|i| tau[i] - friction[i] - nle[i]);
    cholesky_solve(&model.mass_matrix(q), &rhs).unwrap_or([f64::NAN; N])
}

/// No friction.
pub fn friction<const N: usize, M: DynamicsModel<N> + ?Sized>(
    _model: &M,
    _qd: &[f64; N],
) -> [f64; N] {
    [0.0; N]
}

/// No armature.
pub fn armature<const N: usize, M: DynamicsModel<N> + ?Sized>(_model: &M) -> [f64; N] {
    [0.0; N]
}
