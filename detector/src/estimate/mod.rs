//! Joint-velocity estimators behind one trait: the reduced-order observer of paper §4 (eq. 19),
//! backward finite differences (the usual practice the paper compares with), and the true
//! velocity (a reference that reads the plant's state, for tests and baselines).

pub mod finite_difference;
pub mod observer;
pub mod true_velocity;

pub use finite_difference::FiniteDifference;
pub use observer::ReducedOrderObserver;
pub use true_velocity::TrueVelocity;

use crate::linalg::NotPositiveDefinite;
use dynamics::Mcgt;

/// What a joint-velocity estimator is given at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Joint positions from the encoders [rad].
    pub q: [f64; N],
    /// The plant's true joint velocity [rad/s]. Only [`TrueVelocity`] reads it: it is the
    /// reference an estimator is judged against, not a sensor.
    pub qd_true: [f64; N],
}

/// A joint-velocity estimator q̇̂, run once per sample.
pub trait VelocityEstimator<const N: usize> {
    /// The estimator's name as the command line spells it (`observer`, ...).
    fn name(&self) -> &'static str;

    /// Forgets the past: the next [`estimate`](Self::estimate) is the first sample.
    fn reset(&mut self);

    /// The estimate q̇̂ [rad/s] at a new sample, `dt` [s] after the previous one (ignored on
    /// the first sample).
    fn estimate(&mut self, measurement: &Measurement<N>, dt: f64) -> [f64; N];

    /// Hands the estimator what the cycle computed at this sample: the nominal model's terms
    /// at (q, q̇̂) and the total joint torque τ_tot [N·m] that acts until the next sample
    /// (commanded torque plus the external-torque estimate). Estimators that do not use a
    /// model ignore it.
    fn input(
        &mut self,
        _terms: &Mcgt<N>,
        _tau_total: &[f64; N],
    ) -> Result<(), NotPositiveDefinite> {
        Ok(())
    }
}
