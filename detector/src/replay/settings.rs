//! How the detector runs on a log: the velocity estimator and its gain, the residuals' gains,
//! the arming delay, and which side of the drives the log's torque was measured on. Chosen at
//! calibration and kept with the thresholds, so that a replay runs exactly as the calibration
//! did.

use crate::bounds::{BoundsError, ObserverBounds};
use crate::choice::EstimatorKind;
use dynamics::number::Short;
use serde::{Deserialize, Serialize};

/// The joint-speed bound v_max of the observer's gain (eq. 23) \[rad/s\] for a description
/// without velocity limits: the paper's.
pub const DEFAULT_V_MAX: f64 = 4.0;

/// The bound η on the estimation error of eq. 23 \[rad/s\]: the paper's.
pub const DEFAULT_ETA: f64 = 1.0;

/// The residuals' gains k_σ and K_r \[1/s\] unless given: the paper's (k_σ = K_r = 50).
pub const DEFAULT_GAIN: f64 = 50.0;

/// The arming delay unless given \[s\]: the end of the estimators' start-up in the scenarios.
pub const DEFAULT_ARMING_DELAY: f64 = crate::scenario::STARTUP_END;

/// The joint-speed bound v_max of eq. 23 for the arm of `description` \[rad/s\]: its largest
/// velocity limit, or [`DEFAULT_V_MAX`] when it gives none.
pub fn speed_bound(description: &dynamics::description::RobotDescription) -> f64 {
    description
        .joints
        .iter()
        .filter_map(|joint| joint.limits.velocity)
        .reduce(f64::max)
        .unwrap_or(DEFAULT_V_MAX)
}

/// Which torque a log's `tau` columns hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum TorqueSide {
    /// The drive torque, motor side (commanded, or from the motor currents): friction and the
    /// rotors' inertia are still in it, and the model's friction and armature take them out.
    #[default]
    Motor,
    /// A joint-torque sensor's reading, link side: friction and armature are already out, and
    /// the detector runs on the rigid bodies alone.
    Link,
}

/// The settings the detector runs a log with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonitorSettings {
    /// The velocity estimator: `observer` (eq. 19) or `finite-difference` on the encoder
    /// positions, or `true-velocity`, the log's `qd` columns (a velocity the driver measured).
    #[serde(with = "estimator_name")]
    pub estimator: EstimatorKind,
    /// The observer's gain k₀ \[1/s\] (eq. 23 by default).
    pub k0: f64,
    /// The energy residual's gain k_σ \[1/s\] (eq. 11).
    pub k_sigma: f64,
    /// The momentum residual's gains K_r \[1/s\] (eq. 15), one per joint.
    pub k_r: Vec<f64>,
    /// How long the detector stays silent after the log's first sample \[s\] (the estimator's
    /// start-up).
    pub arming_delay: f64,
    /// Which torque the log holds.
    pub torque: TorqueSide,
}

impl MonitorSettings {
    /// What `detector calibrate` runs with unless told otherwise, on an arm of `description`
    /// with the observer `bounds`: the observer with k₀ of eq. 23 at the arm's
    /// [`speed_bound`] and η = [`DEFAULT_ETA`], residual gains [`DEFAULT_GAIN`], the arming
    /// delay [`DEFAULT_ARMING_DELAY`], and the log's `torque`.
    pub fn defaults<const N: usize>(
        bounds: &ObserverBounds<N>,
        description: &dynamics::description::RobotDescription,
        torque: TorqueSide,
    ) -> Result<MonitorSettings, BoundsError> {
        Ok(MonitorSettings {
            estimator: EstimatorKind::Observer,
            k0: bounds.k0(speed_bound(description), DEFAULT_ETA)?,
            k_sigma: DEFAULT_GAIN,
            k_r: vec![DEFAULT_GAIN; N],
            arming_delay: DEFAULT_ARMING_DELAY,
            torque,
        })
    }

    /// Gains that are positive and finite, one K_r per joint of an N-joint arm, an arming
    /// delay finite and ≥ 0; the error names the key.
    pub fn validate(&self, joints: usize) -> Result<(), String> {
        let positive = |key: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "`settings.{key}` = {}: must be a positive finite number",
                    Short::of(x)
                ))
            }
        };
        positive("k0", self.k0)?;
        positive("k_sigma", self.k_sigma)?;
        if self.k_r.len() != joints {
            return Err(format!(
                "`settings.k_r`: {} values for an arm of {joints} joints",
                self.k_r.len()
            ));
        }
        for (i, &k) in self.k_r.iter().enumerate() {
            positive(&format!("k_r[{i}]"), k)?;
        }
        if !(self.arming_delay.is_finite() && self.arming_delay >= 0.0) {
            return Err(format!(
                "`settings.arming_delay` = {}: must be a finite number of seconds ≥ 0",
                Short::of(self.arming_delay)
            ));
        }
        Ok(())
    }
}

/// The estimator by its command-line name (`observer`, `finite-difference`, `true-velocity`).
mod estimator_name {
    use crate::choice::EstimatorKind;
    use clap::ValueEnum;
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(kind: &EstimatorKind, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&kind.to_string())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<EstimatorKind, D::Error> {
        let name = String::deserialize(d)?;
        EstimatorKind::from_str(&name, false).map_err(|_| {
            D::Error::custom(format!(
                "unknown estimator `{name}`, expected `observer`, `finite-difference` or `true-velocity`"
            ))
        })
    }
}
