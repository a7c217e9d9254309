//! `summary.json`: what a run found: the pushes and whether each was detected, the
//! events and whether each was correct, the counts, and the velocity-estimation error; and
//! beyond the paper the detector used, its momentum thresholds, and for each push the error of
//! its force estimate, for each event the joints it loads and the force that explains it.

use crate::bounds::BoundsMethod;
use crate::calibration::MomentumCalibration;
use crate::detection::{Event, Push};
use crate::experiment::RunOutcome;
use crate::identification::{EventIdentification, PushIdentification};
use crate::sensor::SensorSection;
use serde::Serialize;

/// A push with how well its force was identified.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PushSummary {
    /// Whether and when it was detected.
    #[serde(flatten)]
    pub push: Push,
    /// Its force errors.
    #[serde(flatten)]
    pub identification: PushIdentification,
}

/// An event with its isolation and identification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventSummary {
    /// When, where and whether correct.
    #[serde(flatten)]
    pub event: Event,
    /// Joints and force.
    #[serde(flatten)]
    pub identification: EventIdentification,
}

/// Statistics of the velocity-estimation error ‖q̇ − q̇̂‖ \[rad/s\] over a stretch of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Root mean square of ‖ε‖ \[rad/s\].
    pub rms: f64,
    /// Largest ‖ε‖ \[rad/s\].
    pub max: f64,
}

/// The observer bounds of a run (eqs. 3, 5) and how they were found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundsSummary {
    /// Grid or random samples, with their count and the safety margin applied.
    #[serde(flatten)]
    pub method: BoundsMethod,
    /// λ₁ \[kg·m²\], margin applied.
    pub lambda1: f64,
    /// λ₂ \[kg·m²\], margin applied.
    pub lambda2: f64,
    /// c̄₀ \[kg·m²\], margin applied.
    pub c0_bar: f64,
}

/// The contents of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// The robot's name.
    pub robot: String,
    /// Velocity estimator.
    pub estimator: String,
    /// Detector (`energy`: |σ| ≥ ρ, eq. 25; `momentum`: |rᵢ| ≥ ρᵢ; `combined`: either).
    pub detector: String,
    /// Dynamics model used by the controller, observer and residuals.
    pub model: String,
    /// Threshold ρ \[W\].
    pub threshold: f64,
    /// Momentum thresholds ρᵢ \[N·m\] (momentum and combined detectors, and isolation); null
    /// for an energy run whose scenario gives none.
    pub momentum_thresholds: Option<Vec<f64>>,
    /// How they were calibrated on a force-free run; absent when the scenario gives them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub momentum_calibration: Option<MomentumCalibration>,
    /// Time after t = 0 during which the detector is silent \[s\].
    pub arming_delay: f64,
    /// Whether the events' joints and forces are bias-compensated.
    pub bias_compensation: bool,
    /// Controller sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Plant mass scale (true masses ÷ nominal).
    pub mass_scale: f64,
    /// Energy residual gain k_σ \[1/s\].
    pub k_sigma: f64,
    /// Observer gain k₀ \[1/s\] (reported for every estimator; only the observer uses it).
    pub k0: f64,
    /// The observer bounds k₀ of eq. 23 comes from (unless the scenario gives `observer.k0`).
    pub bounds: BoundsSummary,
    /// The joint encoders: resolution \[counts/rev\] (`null`: exact), noise \[rad\] and its seed.
    pub sensor: SensorSection,
    /// Duration \[s\].
    pub duration: f64,
    /// Every applied force and its outcome.
    pub pushes: Vec<PushSummary>,
    /// Every maximal interval where the detector fires.
    pub events: Vec<EventSummary>,
    /// Number of incorrect events.
    pub false_alarms: usize,
    /// Number of pushes not detected.
    pub missed: usize,
    /// RMS of ‖q̇ − q̇̂‖ over the whole run \[rad/s\].
    pub velocity_error_rms: f64,
    /// Largest ‖q̇ − q̇̂‖ over the whole run \[rad/s\] (the start-up error when x̂₂(0) = 0).
    pub velocity_error_max: f64,
    /// The same after the start-up, from `startup_end` on.
    pub velocity_error_after_startup: ErrorStats,
    /// End of the start-up stretch \[s\] excluded above.
    pub startup_end: f64,
}

/// Error statistics over the rows with t ≥ `from` \[s\]; finite, however large the error.
pub fn velocity_error<const N: usize>(outcome: &RunOutcome<N>, from: f64) -> ErrorStats {
    let errors = || {
        outcome
            .rows
            .iter()
            .filter(|r| r.t >= from)
            .map(|r| error_norm(&r.qd, &r.qd_hat))
    };
    let (count, sum_sq, max) = errors().fold((0usize, 0.0, 0.0f64), |(n, s, m), e| {
        (n + 1, s + e * e, m.max(e))
    });
    let mut rms = if count == 0 {
        0.0
    } else {
        (sum_sq / count as f64).sqrt()
    };
    if !rms.is_finite() {
        // Errors near the limit of f64 overflow the sum of squares: scaled by the largest.
        let scaled: f64 = errors().map(|e| (e / max).powi(2)).sum();
        rms = max * (scaled / count as f64).sqrt();
    }
    ErrorStats { rms, max }
}

/// ‖q̇ − q̇̂‖ \[rad/s\], finite (at most `f64::MAX`) even where the sum of squares overflows.
fn error_norm<const N: usize>(qd: &[f64; N], qd_hat: &[f64; N]) -> f64 {
    let e: f64 = (0..N).map(|i| (qd[i] - qd_hat[i]).powi(2)).sum();
    let e = e.sqrt();
    if e.is_finite() {
        return e;
    }
    let largest = (0..N)
        .map(|i| (qd[i] - qd_hat[i]).abs())
        .fold(0.0, f64::max)
        .min(f64::MAX);
    let scaled: f64 = (0..N)
        .map(|i| ((qd[i] - qd_hat[i]) / largest).powi(2))
        .sum();
    (largest * scaled.sqrt()).min(f64::MAX)
}

impl Summary {
    /// The summary of a run; `startup_end` \[s\] bounds the start-up stretch excluded from
    /// [`velocity_error_after_startup`](Self::velocity_error_after_startup).
    pub fn of<const N: usize>(outcome: &RunOutcome<N>, startup_end: f64) -> Summary {
        let whole = velocity_error(outcome, f64::NEG_INFINITY);
        Summary {
            scenario: outcome.scenario.clone(),
            robot: outcome.robot.clone(),
            estimator: outcome.estimator.to_string(),
            detector: outcome.detector.to_string(),
            model: outcome.model.clone(),
            threshold: outcome.threshold,
            momentum_thresholds: outcome.momentum_thresholds.map(|t| t.to_vec()),
            momentum_calibration: outcome.momentum_calibration,
            arming_delay: outcome.arming_delay,
            bias_compensation: outcome.identification.bias_compensation,
            sample_rate_hz: outcome.sample_rate_hz,
            mass_scale: outcome.mass_scale,
            k_sigma: outcome.k_sigma,
            k0: outcome.k0,
            bounds: BoundsSummary {
                method: outcome.bounds_method,
                lambda1: outcome.bounds.lambda1.value,
                lambda2: outcome.bounds.lambda2.value,
                c0_bar: outcome.bounds.c0_bar.value,
            },
            sensor: outcome.sensor,
            duration: outcome.rows.last().map_or(0.0, |r| r.t),
            pushes: (outcome.detections.pushes.iter())
                .zip(&outcome.identification.pushes)
                .map(|(push, identification)| PushSummary {
                    push: push.clone(),
                    identification: *identification,
                })
                .collect(),
            events: (outcome.detections.events.iter())
                .zip(&outcome.identification.events)
                .map(|(event, identification)| EventSummary {
                    event: event.clone(),
                    identification: identification.clone(),
                })
                .collect(),
            false_alarms: outcome.detections.false_alarms,
            missed: outcome.detections.missed,
            velocity_error_rms: whole.rms,
            velocity_error_max: whole.max,
            velocity_error_after_startup: velocity_error(outcome, startup_end),
            startup_end,
        }
    }
}
