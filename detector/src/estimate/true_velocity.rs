//! The plant's true joint velocity, as if the robot had perfect tachometers: the reference the
//! other estimators are measured against.

use super::{Measurement, VelocityEstimator};

/// Returns [`Measurement::qd_true`] unchanged.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrueVelocity;

impl<const N: usize> VelocityEstimator<N> for TrueVelocity {
    fn name(&self) -> &'static str {
        "true-velocity"
    }

    fn reset(&mut self) {}

    fn estimate(&mut self, measurement: &Measurement<N>, _dt: f64) -> [f64; N] {
        measurement.qd_true
    }
}
