//! The thresholds file that `detector calibrate` writes and `detector replay` reads: the
//! thresholds of σ and of each rᵢ, the settings they hold under, and where they come from.
//!
//! ```toml
//! [settings]
//! estimator = "observer"
//! k0 = 103.5
//! k_sigma = 50.0
//! k_r = [50.0, 50.0, 50.0]
//! arming_delay = 0.25
//! torque = "motor"
//!
//! [thresholds]
//! sigma = 3.2            # ρ [W]
//! r = [4.1, 3.8, 0.9]    # ρᵢ [N·m or N]
//!
//! [calibration]
//! log = "free.csv"
//! robot = "robots/arm.urdf"
//! margin = 2.0
//! from = 0.25
//! samples = 8000
//! peak_sigma = 1.6
//! peak_r = [2.05, 1.9, 0.45]
//! ```

use super::settings::{MonitorSettings, TorqueSide};
use crate::experiment::RunOutcome;
use dynamics::number::Short;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The largest thresholds file that is read \[bytes\].
const MAX_FILE_BYTES: u64 = 1 << 20;

/// Thresholds, their settings and their provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThresholdFile {
    /// What the detector runs with.
    pub settings: MonitorSettings,
    /// The thresholds.
    pub thresholds: Thresholds,
    /// How they were found, when `detector calibrate` found them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<Calibration>,
}

/// The thresholds of the combined detector: it fires when |σ| ≥ ρ or some |rᵢ| ≥ ρᵢ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thresholds {
    /// ρ \[W\].
    pub sigma: f64,
    /// ρᵢ \[N·m or N\], one per joint.
    pub r: Vec<f64>,
}

/// Where thresholds come from: a margin over the peaks of a collision-free log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// The collision-free log, as given.
    pub log: String,
    /// The robot, as given.
    pub robot: String,
    /// The factor over the peaks.
    pub margin: f64,
    /// The first time that counted \[s\] (the arming delay after the log's start).
    pub from: f64,
    /// The samples that counted.
    pub samples: u64,
    /// The largest |σ| \[W\].
    pub peak_sigma: f64,
    /// The largest |rᵢ| \[N·m or N\].
    pub peak_r: Vec<f64>,
}

impl ThresholdFile {
    /// Reads and checks the thresholds file at `path` for an arm of `joints` joints: every
    /// error names the file and the key.
    pub fn load(path: &Path, joints: usize) -> Result<ThresholdFile, String> {
        let name = path.display();
        let file = crate::input::open_regular(path)
            .map_err(|error| format!("thresholds `{name}`: cannot open it: {error}"))?;
        let mut text = String::new();
        use std::io::Read as _;
        file.take(MAX_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|error| format!("thresholds `{name}`: cannot read it: {error}"))?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(format!(
                "thresholds `{name}`: larger than {MAX_FILE_BYTES} bytes: not a thresholds file"
            ));
        }
        let parsed: ThresholdFile = toml::from_str(&text).map_err(|error| {
            format!(
                "thresholds `{name}`: {}",
                dynamics::description::toml_error::one_line(&text, &error)
            )
        })?;
        parsed
            .validate(joints)
            .map_err(|problem| format!("thresholds `{name}`: {problem}"))?;
        Ok(parsed)
    }

    /// Settings and thresholds of an arm of `joints` joints, each in its range.
    pub fn validate(&self, joints: usize) -> Result<(), String> {
        self.settings.validate(joints)?;
        let positive = |key: String, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "`{key}` = {}: must be a positive finite number",
                    Short::of(x)
                ))
            }
        };
        positive("thresholds.sigma".to_owned(), self.thresholds.sigma)?;
        if self.thresholds.r.len() != joints {
            return Err(format!(
                "`thresholds.r`: {} values for an arm of {joints} joints",
                self.thresholds.r.len()
            ));
        }
        for (i, &rho) in self.thresholds.r.iter().enumerate() {
            positive(format!("thresholds.r[{i}]"), rho)?;
        }
        Ok(())
    }

    /// The settings and thresholds a lab run detected with (`detector run`; the combined
    /// detector's, or for a run that thresholds σ alone, momentum thresholds never reached):
    /// replayed with them, the run's log gives the run's detections.
    pub fn of_run<const N: usize>(run: &RunOutcome<N>) -> ThresholdFile {
        ThresholdFile {
            settings: MonitorSettings {
                estimator: run.estimator,
                k0: run.k0,
                k_sigma: run.k_sigma,
                k_r: run.k_r.to_vec(),
                arming_delay: run.arming_delay,
                torque: TorqueSide::Motor,
            },
            thresholds: Thresholds {
                sigma: run.threshold,
                r: run.momentum_thresholds.unwrap_or([f64::MAX; N]).to_vec(),
            },
            calibration: None,
        }
    }

    /// The file's text: a comment line, then the tables.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("plain tables of numbers and strings serialize");
        let comment = if self.calibration.is_some() {
            "Collision thresholds calibrated by `detector calibrate` on a collision-free log: \
             each a margin over the peak after the arming delay."
        } else {
            "Collision thresholds and the settings they hold under."
        };
        format!("# {comment}\n\n{body}")
    }
}
