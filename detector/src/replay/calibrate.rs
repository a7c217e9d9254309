//! Thresholds from a collision-free log: the detector's residuals over the whole log, and each
//! threshold a margin over the largest |σ| or |rᵢ| after the arming delay, never below a
//! floor. What a user does on a real arm: record the task once without contact.

use super::run::{ReplayError, monitor, pass};
use super::settings::MonitorSettings;
use super::thresholds::{Calibration, ThresholdFile, Thresholds};
use crate::calibration::Peaks;
use crate::log::LogReader;
use detector_core::collision::{Detector, EnergyThreshold};
use dynamics::DynamicsModel;
use std::io::Read;

/// The thresholds are this factor over the peaks, by default (the lab's calibration of
/// momentum thresholds on a force-free run uses the same).
pub const DEFAULT_MARGIN: f64 = crate::scenario::DEFAULT_MOMENTUM_MARGIN;

/// The smallest energy threshold \[W\]: below it σ is numerical residue, not a property of
/// the task.
pub const SIGMA_FLOOR: f64 = 0.1;

/// The smallest momentum threshold \[N·m or N\] (the lab's floor).
pub const R_FLOOR: f64 = crate::scenario::DEFAULT_MOMENTUM_FLOOR;

/// What a calibration is given besides the log.
#[derive(Debug, Clone)]
pub struct CalibrationRequest {
    /// What the detector runs with.
    pub settings: MonitorSettings,
    /// The factor over the peaks (> 1).
    pub margin: f64,
    /// The log, as the user named it.
    pub log: String,
    /// The robot, as the user named it.
    pub robot: String,
}

/// Calibrates thresholds on the collision-free `log` with `model`: ρ = max(margin · max |σ|,
/// [`SIGMA_FLOOR`]), ρᵢ = max(margin · max |rᵢ|, [`R_FLOOR`]), the maxima over the samples
/// from the arming delay after the log's first one.
pub fn calibrate<M: DynamicsModel<N>, R: Read + Send, const N: usize>(
    model: M,
    log: &mut LogReader<R, N>,
    request: &CalibrationRequest,
) -> Result<ThresholdFile, ReplayError> {
    if !(request.margin.is_finite() && request.margin >= 1.0) {
        return Err(ReplayError::Settings(format!(
            "--margin {}: must be a finite factor ≥ 1 over the peaks",
            dynamics::number::Short::of(request.margin)
        )));
    }
    // The pass only gathers the residuals: a detector that never fires.
    let silent = Detector::Energy(EnergyThreshold {
        threshold: f64::INFINITY,
    });
    let settings = &request.settings;
    let mut monitor = monitor(model, settings, silent)?;
    let mut peaks: Option<Peaks<N>> = None;
    pass(&mut monitor, settings.estimator, log, |sample, sensed| {
        let peaks = peaks.get_or_insert_with(|| Peaks::new(sample.t + settings.arming_delay));
        peaks.observe(sample.t, sensed.sigma, &sensed.r);
        Ok(())
    })?;
    let peaks = peaks.expect("a log has at least two samples");
    if peaks.samples == 0 {
        return Err(ReplayError::Settings(format!(
            "log `{}`: no sample after the arming delay of {} s: a calibration needs a log longer than that",
            log.file(),
            dynamics::number::Short::of(settings.arming_delay)
        )));
    }
    Ok(ThresholdFile {
        settings: settings.clone(),
        thresholds: Thresholds {
            sigma: (request.margin * peaks.sigma).max(SIGMA_FLOOR),
            r: peaks
                .r
                .iter()
                .map(|&p| (request.margin * p).max(R_FLOOR))
                .collect(),
        },
        calibration: Some(Calibration {
            log: request.log.clone(),
            robot: request.robot.clone(),
            margin: request.margin,
            from: peaks.from,
            samples: peaks.samples,
            peak_sigma: peaks.sigma,
            peak_r: peaks.r.to_vec(),
        }),
    })
}
