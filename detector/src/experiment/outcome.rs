//! Everything one run produced: its parameters, rows, detections and identification.

use crate::bounds::{BoundsMethod, ObserverBounds};
use crate::calibration::MomentumCalibration;
use crate::choice::{DetectorKind, EstimatorKind};
use crate::detection::{Detections, Phase};
use crate::identification::Identification;
use crate::sensor::SensorSection;
use crate::simulation::Row;

/// Everything one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome<const N: usize> {
    /// Scenario name.
    pub scenario: String,
    /// The robot's name.
    pub robot: String,
    /// Estimator used.
    pub estimator: EstimatorKind,
    /// Name of the nominal dynamics model (`generated`, `newton-euler`).
    pub model: String,
    /// The observer bounds of the nominal model (eqs. 3, 5).
    pub bounds: ObserverBounds<N>,
    /// How they were found.
    pub bounds_method: BoundsMethod,
    /// Threshold ρ \[W\].
    pub threshold: f64,
    /// Collision detector.
    pub detector: DetectorKind,
    /// Momentum thresholds ρᵢ \[N·m\] of the momentum and combined detectors and of isolation:
    /// the scenario's, or calibrated when the detector reads them, else `None` (an energy run
    /// is one simulation, as in the paper, and its events are not isolated).
    pub momentum_thresholds: Option<[f64; N]>,
    /// How they were calibrated, `None` when the scenario gives them.
    pub momentum_calibration: Option<MomentumCalibration>,
    /// Time after t = 0 during which the detector is silent \[s\].
    pub arming_delay: f64,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Plant mass scale.
    pub mass_scale: f64,
    /// Energy residual gain k_σ \[1/s\].
    pub k_sigma: f64,
    /// Momentum residual gains, the diagonal of K_r \[1/s\].
    pub k_r: [f64; N],
    /// Observer gain k₀ \[1/s\].
    pub k0: f64,
    /// The joint encoders the digital loop read.
    pub sensor: SensorSection,
    /// The phases of the path.
    pub phases: Vec<Phase>,
    /// One row per sample.
    pub rows: Vec<Row<N>>,
    /// Events and pushes.
    pub detections: Detections,
    /// Isolation and identification of the events, force errors of the pushes.
    pub identification: Identification<N>,
}
