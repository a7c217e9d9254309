//! What a run chooses: the velocity estimator and the collision detector of the core, and the
//! dynamics model, by the names the command line, the scenario files and the reports spell
//! them. The names are clap's [`ValueEnum`] names (the variants in kebab-case), which serde's
//! match.

use clap::ValueEnum;
use detector_core::collision::{
    Combined, Detector, EnergyThreshold, MomentumThresholds, ThresholdError,
};
use detector_core::estimate::{Estimator, FiniteDifference, ReducedOrderObserver, TrueVelocity};
use detector_core::residual::GainError;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Writes the name clap gives `value`, padded as `f` asks (`{:<18}`).
fn write_name<T: ValueEnum>(value: &T, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    let name = value.to_possible_value().expect("every variant has a name");
    f.pad(name.get_name())
}

/// The velocity estimators a run can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, ValueEnum)]
pub enum EstimatorKind {
    /// The reduced-order observer (eq. 19) fed with τ_m − τ̂_F + r.
    Observer,
    /// Backward finite differences of the encoder positions.
    FiniteDifference,
    /// A measured velocity: the plant's true one in a run (a reference, not a sensor), the
    /// log's `qd` columns in a replay.
    TrueVelocity,
}

impl EstimatorKind {
    /// The estimator of this kind; `k0` \[1/s\] is the observer's gain (unused by the others).
    pub fn estimator<const N: usize>(self, k0: f64) -> Result<Estimator<N>, GainError> {
        Ok(match self {
            EstimatorKind::Observer => Estimator::Observer(ReducedOrderObserver::new(k0)?),
            EstimatorKind::FiniteDifference => Estimator::FiniteDifference(FiniteDifference::new()),
            EstimatorKind::TrueVelocity => Estimator::TrueVelocity(TrueVelocity::new()),
        })
    }
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_name(self, f)
    }
}

/// The collision detectors a run can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DetectorKind {
    /// |σ| ≥ ρ (eq. 25), the paper's.
    #[default]
    Energy,
    /// |rᵢ| ≥ ρᵢ for some joint.
    Momentum,
    /// Either.
    Combined,
}

impl DetectorKind {
    /// Whether the detector reads the momentum thresholds.
    pub const fn uses_momentum(self) -> bool {
        !matches!(self, DetectorKind::Energy)
    }

    /// The gain \[1/s\] of the slowest residual filter the detector reads: k_σ \[1/s\] for
    /// `energy`, the smallest of the diagonal `k_r` \[1/s\] for `momentum`, the smaller of both
    /// for `combined`. An event is explained by a force up to five of its time constants
    /// after the force ends.
    pub fn grace_gain<const N: usize>(self, k_sigma: f64, k_r: &[f64; N]) -> f64 {
        let k_r_min = k_r.iter().copied().fold(f64::INFINITY, f64::min);
        match self {
            DetectorKind::Energy => k_sigma,
            DetectorKind::Momentum => k_r_min,
            DetectorKind::Combined => k_r_min.min(k_sigma),
        }
    }

    /// The detector of this kind with the energy threshold ρ \[W\] and the momentum thresholds
    /// ρᵢ \[N·m\] (each read only by the detectors that use it, but all checked).
    pub fn detector<const N: usize>(
        self,
        energy_threshold: f64,
        momentum_thresholds: [f64; N],
    ) -> Result<Detector<N>, ThresholdError> {
        let energy = EnergyThreshold::new(energy_threshold)?;
        let momentum = MomentumThresholds::new(momentum_thresholds)?;
        Ok(match self {
            DetectorKind::Energy => Detector::Energy(energy),
            DetectorKind::Momentum => Detector::Momentum(momentum),
            DetectorKind::Combined => Detector::Combined(Combined { energy, momentum }),
        })
    }
}

impl fmt::Display for DetectorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_name(self, f)
    }
}

/// Which dynamics model runs the controller, observer, residuals and plant (and what
/// `detector eval` evaluates), by the name the command line and the reports spell it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ModelChoice {
    /// The model generated at build time from the robot's description in `dynamics/robots/`
    /// (built-in robots only).
    #[default]
    Generated,
    /// The generic recursive Newton–Euler path.
    NewtonEuler,
}

impl fmt::Display for ModelChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_name(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each kind maps to the core's detector of that kind with the given thresholds (how each
    /// one fires is the core's test).
    #[test]
    fn each_kind_builds_its_detector() {
        let energy = EnergyThreshold::new(8.0).unwrap();
        let momentum = MomentumThresholds::new([1.0, 2.0]).unwrap();
        let detector = |kind: DetectorKind| kind.detector(8.0, [1.0, 2.0]).unwrap();
        assert_eq!(detector(DetectorKind::Energy), Detector::Energy(energy));
        assert_eq!(
            detector(DetectorKind::Momentum),
            Detector::Momentum(momentum)
        );
        assert_eq!(
            detector(DetectorKind::Combined),
            Detector::Combined(Combined { energy, momentum })
        );
        assert_eq!(DetectorKind::Combined.to_string(), "combined");
    }

    #[test]
    fn every_threshold_is_checked_whichever_the_detector() {
        let error = DetectorKind::Energy
            .detector(8.0, [1.0, f64::NAN])
            .unwrap_err();
        assert_eq!(error.name.to_string(), "momentum[1]");
        let error = DetectorKind::Momentum.detector(-1.0, [1.0]).unwrap_err();
        assert_eq!(error.name.to_string(), "energy");
    }

    /// The names the command line parses are the ones the kinds print and, for the
    /// detectors, the ones scenario files and summaries spell.
    #[test]
    fn names_round_trip() {
        for kind in EstimatorKind::value_variants() {
            assert_eq!(EstimatorKind::from_str(&kind.to_string(), false), Ok(*kind));
        }
        let names: Vec<String> = EstimatorKind::value_variants()
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(names, ["observer", "finite-difference", "true-velocity"]);
        for kind in DetectorKind::value_variants() {
            let name = kind.to_string();
            assert_eq!(DetectorKind::from_str(&name, false), Ok(*kind));
            let json = serde_json::to_string(kind).unwrap();
            assert_eq!(json, format!("\"{name}\""));
            assert_eq!(serde_json::from_str::<DetectorKind>(&json).unwrap(), *kind);
        }
        assert!(DetectorKind::from_str("psychic", false).is_err());
        let names: Vec<String> = ModelChoice::value_variants()
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(names, ["generated", "newton-euler"]);
    }
}
