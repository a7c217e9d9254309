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
use crate::residual::GainError;
use dynamics::Mcgt;
use std::fmt;
use std::str::FromStr;

/// What a joint-velocity estimator is given at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Joint positions from the encoders \[rad\].
    pub q: [f64; N],
    /// The plant's true joint velocity \[rad/s\]. Only [`TrueVelocity`] reads it: it is the
    /// reference an estimator is judged against, not a sensor.
    pub qd_true: [f64; N],
}

/// A joint-velocity estimator q̇̂, run once per sample.
pub trait VelocityEstimator<const N: usize> {
    /// The estimator's name as the command line spells it (`observer`, ...).
    fn name(&self) -> &'static str;

    /// Forgets the past: the next [`estimate`](Self::estimate) is the first sample.
    fn reset(&mut self);

    /// The estimate q̇̂ \[rad/s\] at a new sample, `dt` \[s\] after the previous one (ignored on
    /// the first sample).
    fn estimate(&mut self, measurement: &Measurement<N>, dt: f64) -> [f64; N];

    /// Hands the estimator what the cycle computed at this sample: the nominal model's terms
    /// at (q, q̇̂) and the total joint torque τ_tot \[N·m\] that acts until the next sample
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

/// The velocity estimators a run can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EstimatorKind {
    /// The reduced-order observer (eq. 19) fed with τ_m + r.
    Observer,
    /// Backward finite differences of the encoder positions.
    FiniteDifference,
    /// The plant's true velocity (a reference, not a sensor).
    TrueVelocity,
}

impl EstimatorKind {
    /// Every estimator, in the order the command line lists them.
    pub const ALL: [EstimatorKind; 3] = [
        EstimatorKind::Observer,
        EstimatorKind::FiniteDifference,
        EstimatorKind::TrueVelocity,
    ];

    /// The name the command line and the reports use.
    pub fn name(self) -> &'static str {
        match self {
            EstimatorKind::Observer => "observer",
            EstimatorKind::FiniteDifference => "finite-difference",
            EstimatorKind::TrueVelocity => "true-velocity",
        }
    }
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An estimator name that is not one of [`EstimatorKind::ALL`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown estimator `{0}` (expected observer, finite-difference or true-velocity)")]
pub struct UnknownEstimator(pub String);

impl FromStr for EstimatorKind {
    type Err = UnknownEstimator;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        EstimatorKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name)
            .ok_or_else(|| UnknownEstimator(name.to_owned()))
    }
}

/// Any of the estimators, chosen at run time.
#[derive(Debug, Clone)]
pub enum Estimator<const N: usize> {
    /// The reduced-order observer.
    Observer(ReducedOrderObserver<N>),
    /// Backward finite differences.
    FiniteDifference(FiniteDifference<N>),
    /// The true velocity.
    TrueVelocity(TrueVelocity),
}

impl<const N: usize> Estimator<N> {
    /// The estimator `kind`; `k0` \[1/s\] is the observer's gain (unused by the others).
    pub fn new(kind: EstimatorKind, k0: f64) -> Result<Self, GainError> {
        Ok(match kind {
            EstimatorKind::Observer => Estimator::Observer(ReducedOrderObserver::new(k0)?),
            EstimatorKind::FiniteDifference => Estimator::FiniteDifference(FiniteDifference::new()),
            EstimatorKind::TrueVelocity => Estimator::TrueVelocity(TrueVelocity),
        })
    }
}

impl<const N: usize> VelocityEstimator<N> for Estimator<N> {
    fn name(&self) -> &'static str {
        match self {
            Estimator::Observer(e) => e.name(),
            Estimator::FiniteDifference(e) => e.name(),
            Estimator::TrueVelocity(e) => VelocityEstimator::<N>::name(e),
        }
    }

    fn reset(&mut self) {
        match self {
            Estimator::Observer(e) => e.reset(),
            Estimator::FiniteDifference(e) => e.reset(),
            Estimator::TrueVelocity(e) => VelocityEstimator::<N>::reset(e),
        }
    }

    fn estimate(&mut self, measurement: &Measurement<N>, dt: f64) -> [f64; N] {
        match self {
            Estimator::Observer(e) => e.estimate(measurement, dt),
            Estimator::FiniteDifference(e) => e.estimate(measurement, dt),
            Estimator::TrueVelocity(e) => e.estimate(measurement, dt),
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
