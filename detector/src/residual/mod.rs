//! Collision-detection residuals as streaming filters (paper §3): the scalar energy residual σ
//! (eq. 11) and the vector momentum residual r (eq. 15).
//!
//! Both are sampled at the controller's rate. The commanded torque τ_m is held constant over
//! each sample interval (zero-order hold), so each update integrates over the interval that
//! ends at the new sample with the torque that was *held* during it, `tau_held`, and the
//! trapezoidal rule for the terms that vary with the state; the residual's own feedback term
//! (`+ σ`, `+ r` in the integrals) is integrated by the trapezoidal rule too, which makes the
//! discrete residual the bilinear (Tustin) image of the first-order filters (12) and (16):
//! unconditionally stable for any gain and sample time. A forward-Euler sum with the *new*
//! torque instead charges the interval with the wrong torque exactly where the controller's
//! torque jumps, and leaves several watts on σ at 1 kHz around the desired-velocity jumps.

pub mod energy;
pub mod momentum;

pub use energy::EnergyResidual;
pub use momentum::MomentumResidual;

/// A residual gain that is not a positive finite number.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("residual gain `{name}` must be a positive finite number, got {value}")]
pub struct GainError {
    /// Name of the gain (`k_sigma`, `k_r[1]`, ...).
    pub name: String,
    /// The rejected value.
    pub value: f64,
}

/// Checks that a gain is positive and finite.
pub(crate) fn check_gain(name: impl Into<String>, value: f64) -> Result<f64, GainError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GainError {
            name: name.into(),
            value,
        })
    }
}
