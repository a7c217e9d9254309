//! Joint-velocity estimators behind one trait: the reduced-order observer of paper §4 (eq. 19),
//! backward finite differences (the usual practice the paper compares with), and the velocity
//! a sensor reads, fed from outside (a reference).

pub mod finite_difference;
pub mod observer;
pub mod true_velocity;

pub use finite_difference::FiniteDifference;
pub use observer::ReducedOrderObserver;
pub use true_velocity::TrueVelocity;

use dynamics::Mcgt;
use dynamics::linalg::NotPositiveDefinite;

/// A joint-velocity estimator q̇̂, run once per sample on the encoder positions.
pub trait VelocityEstimator<const N: usize> {
    /// Forgets the past: the next [`estimate`](Self::estimate) is the first sample.
    fn reset(&mut self);

    /// Hands the estimator a joint-velocity sensor's reading q̇ \[rad/s\] for the next
    /// [`estimate`](Self::estimate). Only [`TrueVelocity`] reads it; the others ignore it.
    fn feed_velocity(&mut self, _qd: &[f64; N]) {}

    /// The estimate q̇̂ \[rad/s\] at a new sample from the encoder positions `q` \[rad\], `dt`
    /// \[s\] after the previous sample (ignored on the first).
    fn estimate(&mut self, q: &[f64; N], dt: f64) -> [f64; N];

    /// Hands the estimator what the cycle computed at this sample: the nominal model's terms
    /// at (q, q̇̂) and the total joint torque τ_tot \[N·m\] that acts until the next sample
    /// (commanded torque less the model's friction, plus the external-torque estimate).
    /// Estimators that do not use a model ignore it.
    fn input(
        &mut self,
        _terms: &Mcgt<N>,
        _tau_total: &[f64; N],
    ) -> Result<(), NotPositiveDefinite> {
        Ok(())
    }
}

/// Any of the estimators, chosen at run time.
#[derive(Debug, Clone)]
pub enum Estimator<const N: usize> {
    /// The reduced-order observer.
    Observer(ReducedOrderObserver<N>),
    /// Backward finite differences.
    FiniteDifference(FiniteDifference<N>),
    /// The velocity a sensor reads.
    TrueVelocity(TrueVelocity<N>),
}

impl<const N: usize> VelocityEstimator<N> for Estimator<N> {
    fn reset(&mut self) {
        match self {
            Estimator::Observer(e) => e.reset(),
            Estimator::FiniteDifference(e) => e.reset(),
            Estimator::TrueVelocity(e) => e.reset(),
        }
    }

    fn feed_velocity(&mut self, qd: &[f64; N]) {
        match self {
            Estimator::Observer(e) => e.feed_velocity(qd),
            Estimator::FiniteDifference(e) => e.feed_velocity(qd),
            Estimator::TrueVelocity(e) => e.feed_velocity(qd),
        }
    }

    fn estimate(&mut self, q: &[f64; N], dt: f64) -> [f64; N] {
        match self {
            Estimator::Observer(e) => e.estimate(q, dt),
            Estimator::FiniteDifference(e) => e.estimate(q, dt),
            Estimator::TrueVelocity(e) => e.estimate(q, dt),
        }
    }

    fn input(&mut self, terms: &Mcgt<N>, tau_total: &[f64; N]) -> Result<(), NotPositiveDefinite> {
        match self {
            Estimator::Observer(e) => e.input(terms, tau_total),
            Estimator::FiniteDifference(e) => e.input(terms, tau_total),
            Estimator::TrueVelocity(e) => e.input(terms, tau_total),
        }
    }
}
