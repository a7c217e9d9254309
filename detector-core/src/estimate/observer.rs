//! The reduced-order velocity observer of paper §4 (Cristofaro & De Luca 2023), eq. 19 with
//! k(y) = k₀ y, so ∂k/∂y = k₀ I:
//!
//! M(y) ż = −C(y, x̂₂) x̂₂ − g(y) − k₀ M(y) x̂₂ + τ_tot,   x̂₂ = z + k₀ y,
//!
//! with y = q the measured position, x̂₂ = q̇̂ the velocity estimate, x̂₂(0) = 0, and τ_tot the
//! commanded torque less the model's friction τ̂_F(x̂₂) (eq. 1) plus the momentum residual r as
//! a virtual sensor of τ_ext. The error
//! ε = q̇ − q̇̂ then obeys ε̇ = −k₀ ε + M⁻¹(C(q̇)q̇ − C(q̇̂)q̇̂), exponentially stable for k₀ as
//! large as eq. 23 asks.
//!
//! Sampled form, over the interval [t_{k−1}, t_k]: the model acceleration
//! a = M⁻¹(τ_tot − C x̂₂ − g) is taken at the interval's start (the torque is held over it),
//! and the gain term k₀ x̂₂ by the trapezoidal rule, which leaves k₀ (y_k − y_{k−1}) — the exact
//! integral of k₀ ẏ — as the only way the measurement enters:
//!
//! x̂₂,k (1 + k₀Δt/2) = z_{k−1} + k₀ y_k + Δt a_{k−1} − (k₀Δt/2) x̂₂,k−1,   z_k = x̂₂,k − k₀ y_k.
//!
//! A forward-Euler step on the gain term would leave a lag of Δt q̈/2, the same error as a
//! finite difference; this one leaves Δt·(change of q̈ over the interval)/(2k₀).
#![allow(non_snake_case)]

use super::VelocityEstimator;
use crate::parameter::ParameterName;
use crate::residual::{GainError, check_gain};
use dynamics::Mcgt;
use dynamics::linalg::{NotPositiveDefinite, cholesky_solve, mat_vec};

/// The reduced-order observer with gain k₀ \[1/s\].
#[derive(Debug, Clone)]
pub struct ReducedOrderObserver<const N: usize> {
    k0: f64,
    /// Observer state z = x̂₂ − k₀ y \[rad/s\], `None` before the first sample.
    z: Option<[f64; N]>,
    /// The latest estimate x̂₂ \[rad/s\].
    qd_hat: [f64; N],
    /// The model acceleration a = M⁻¹(τ_tot − C x̂₂ − g) \[rad/s²\] given by the latest
    /// [`input`](VelocityEstimator::input), used on the next interval.
    acceleration: [f64; N],
}

impl<const N: usize> ReducedOrderObserver<N> {
    /// An observer with gain `k0` = k₀ \[1/s\] (eq. 23 gives a value that guarantees convergence
    /// for ‖q̇‖ ≤ v_max and ‖ε‖ < η).
    pub fn new(k0: f64) -> Result<Self, GainError> {
        Ok(ReducedOrderObserver {
            k0: check_gain(ParameterName::scalar("k0"), k0)?,
            z: None,
            qd_hat: [0.0; N],
            acceleration: [0.0; N],
        })
    }

    /// The gain k₀ \[1/s\].
    pub fn gain(&self) -> f64 {
        self.k0
    }
}

impl<const N: usize> VelocityEstimator<N> for ReducedOrderObserver<N> {
    fn reset(&mut self) {
        self.z = None;
        self.qd_hat = [0.0; N];
        self.acceleration = [0.0; N];
    }

    fn estimate(&mut self, q: &[f64; N], dt: f64) -> [f64; N] {
        let y = q;
        let k0 = self.k0;
        let qd_hat = match self.z {
            // x̂₂(0) = 0.
            None => [0.0; N],
            Some(z) => {
                let half = 0.5 * k0 * dt;
                let inverse = 1.0 / (1.0 + half);
                core::array::from_fn(|i| {
                    (z[i] + k0 * y[i] + dt * self.acceleration[i] - half * self.qd_hat[i]) * inverse
                })
            }
        };
        self.z = Some(core::array::from_fn(|i| qd_hat[i] - k0 * y[i]));
        self.qd_hat = qd_hat;
        qd_hat
    }

    /// Computes a = M⁻¹(τ_tot − C x̂₂ − g) from the terms at (y, x̂₂), for the next interval.
    fn input(&mut self, terms: &Mcgt<N>, tau_total: &[f64; N]) -> Result<(), NotPositiveDefinite> {
        let coriolis = mat_vec(&terms.c, &self.qd_hat);
        let rhs: [f64; N] = core::array::from_fn(|i| tau_total[i] - coriolis[i] - terms.g[i]);
        self.acceleration = cholesky_solve(&terms.m, &rhs)?;
        Ok(())
    }
}
