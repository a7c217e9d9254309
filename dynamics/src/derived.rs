//! The defaults of the derived [`DynamicsModel`] methods, computed from the required ones (M,
//! C, g, T, U): what a model gets without a derivation of its own. The generic and the
//! generated models override each with a faster one; these stay the definitions. A model
//! without friction or armature needs neither: their defaults are zero.

use crate::DynamicsModel;
use crate::linalg::{cholesky_inverse, cholesky_solve, mat_mul, mat_t_vec, mat_vec};
use crate::model::{ForwardDynamicsDerivatives, InverseDynamicsDerivatives, Mcgt};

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

/// ∂τ/∂q and ∂τ/∂q̇ by central differences of `inverse_dynamics`, each variable xⱼ stepped by
/// hⱼ = ε^⅓ max(1, |xⱼ|) (ε the machine epsilon, hⱼ ≈ 6·10⁻⁶): the truncation error h² f‴/6
/// and the rounding ε f/h balance there, about 10⁻¹⁰ of the torque's scale.
pub fn inverse_dynamics_derivatives<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) -> InverseDynamicsDerivatives<N> {
    InverseDynamicsDerivatives {
        dtau_dq: central_differences(q, |q| model.inverse_dynamics(q, qd, qdd)),
        dtau_dqd: central_differences(qd, |qd| model.inverse_dynamics(q, qd, qdd)),
    }
}

/// ε^⅓ = 2^(−52/3), the relative step of [`central_differences`] (a constant: `core` has no
/// cube root).
const CUBE_ROOT_OF_EPSILON: f64 = 6.055_454_452_393_339_5e-6;

/// `[i][j]` = ∂fᵢ/∂xⱼ at `x` by central differences (steps as
/// [`inverse_dynamics_derivatives`]).
fn central_differences<const N: usize>(
    x: &[f64; N],
    f: impl Fn(&[f64; N]) -> [f64; N],
) -> [[f64; N]; N] {
    let mut d = [[0.0; N]; N];
    for j in 0..N {
        let h = CUBE_ROOT_OF_EPSILON * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        // The step actually taken, after rounding x ± h.
        let step = plus[j] - minus[j];
        let (fp, fm) = (f(&plus), f(&minus));
        for (row, (fp, fm)) in d.iter_mut().zip(fp.iter().zip(&fm)) {
            row[j] = (fp - fm) / step;
        }
    }
    d
}

/// ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ from the model's own functions: at q̈ = `forward_dynamics(q, qd,
/// tau)`, ∂q̈/∂q = −M⁻¹ ∂τ/∂q and ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + diag(dτ_F/dq̇)), differentiating
/// M q̈ = τ − τ_F − n at fixed τ.
pub fn forward_dynamics_derivatives<const N: usize, M: DynamicsModel<N> + ?Sized>(
    model: &M,
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
) -> ForwardDynamicsDerivatives<N> {
    let qdd = model.forward_dynamics(q, qd, tau);
    let d = model.inverse_dynamics_derivatives(q, qd, &qdd);
    let minv = model.mass_matrix_inverse(q);
    let slope = model.friction_slope(qd);
    let mut dtau_dqd = d.dtau_dqd;
    for (i, row) in dtau_dqd.iter_mut().enumerate() {
        row[i] += slope[i];
    }
    let negated = |m: [[f64; N]; N]| m.map(|row| row.map(|x| -x));
    ForwardDynamicsDerivatives {
        dqdd_dq: negated(mat_mul(&minv, &d.dtau_dq)),
        dqdd_dqd: negated(mat_mul(&minv, &dtau_dqd)),
        minv,
    }
}

/// No friction.
pub fn friction<const N: usize, M: DynamicsModel<N> + ?Sized>(
    _model: &M,
    _qd: &[f64; N],
) -> [f64; N] {
    [0.0; N]
}

/// No friction, no slope.
pub fn friction_slope<const N: usize, M: DynamicsModel<N> + ?Sized>(
    _model: &M,
    _qd: &[f64; N],
) -> [f64; N] {
    [0.0; N]
}

/// No armature.
pub fn armature<const N: usize, M: DynamicsModel<N> + ?Sized>(_model: &M) -> [f64; N] {
    [0.0; N]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_the_cube_root_of_epsilon() {
        assert_eq!(CUBE_ROOT_OF_EPSILON, f64::EPSILON.cbrt());
    }
}
