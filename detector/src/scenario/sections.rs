//! The tables of a scenario file: `[plant]`, `[controller]`, `[residual]`, `[observer]`,
//! `[detection]`, `[identification]`, `[initial]`.

use super::JointValues;
use crate::calibration::MomentumCalibration;
use crate::choice::DetectorKind;
use crate::kinematics::{Branch, Elbow, Shoulder};
use dynamics::description::fixed_array;
use serde::Deserialize;

/// Calibrated momentum thresholds are this factor over the largest force-free |rᵢ|.
pub const DEFAULT_MOMENTUM_MARGIN: f64 = 2.0;
/// The smallest calibrated momentum threshold \[N·m\]: below it r at 1 kHz is numerical
/// residue (its discretization error), not a property of the task.
pub const DEFAULT_MOMENTUM_FLOOR: f64 = 0.1;

fn default_momentum_margin() -> f64 {
    DEFAULT_MOMENTUM_MARGIN
}

fn default_momentum_floor() -> f64 {
    DEFAULT_MOMENTUM_FLOOR
}

/// `[plant]`: the true robot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSection {
    /// True link masses and inertia tensors ÷ the nominal ones (1.05 is the paper's +5 %).
    pub mass_scale: f64,
}

/// `[controller]`: eq. 24.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// Diagonal of K_p \[1/s²\], one per joint.
    pub kp: JointValues,
    /// Diagonal of K_d \[1/s\], one per joint.
    pub kd: JointValues,
}

/// `[residual]`: eqs. 11 and 15.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResidualSection {
    /// Energy residual gain k_σ \[1/s\].
    pub k_sigma: f64,
    /// Diagonal of the momentum residual gain K_r \[1/s\], one per joint.
    pub k_r: JointValues,
}

/// `[observer]`: eqs. 19–23.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverSection {
    /// Bound on the joint speed v_max \[rad/s\] (eq. 20).
    pub v_max: f64,
    /// Bound η \[rad/s\] on the estimation error (eq. 22).
    pub eta: f64,
    /// Optional: k₀ \[1/s\] instead of eq. 23's c̄₀(v_max + η)/(2λ₁).
    #[serde(default)]
    pub k0: Option<f64>,
    /// Optional: random samples of the joint space for the bounds λ₁, λ₂, c̄₀ of an arm of
    /// more than 3 joints (default [`crate::bounds::DEFAULT_SAMPLES`]; arms of up to 3 joints
    /// are searched on a grid and do not read it).
    #[serde(default)]
    pub bound_samples: Option<usize>,
}

/// `[detection]`: eq. 25 and the detectors beyond it ([`detector_core::collision`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionSection {
    /// Threshold ρ \[W\] of the energy residual.
    pub threshold: f64,
    /// Optional: the detector, `energy` (default, eq. 25), `momentum` or `combined`.
    #[serde(default)]
    pub detector: DetectorKind,
    /// Optional: thresholds ρᵢ \[N·m\] of the momentum residual, one per joint. When absent
    /// they are calibrated on a force-free run of the scenario ([`DetectionSection::calibration`]).
    #[serde(default)]
    pub momentum_thresholds: Option<JointValues>,
    /// Optional: calibrated ρᵢ = margin × the largest force-free |rᵢ|, default
    /// [`DEFAULT_MOMENTUM_MARGIN`].
    #[serde(default = "default_momentum_margin")]
    pub momentum_margin: f64,
    /// Optional: the smallest calibrated ρᵢ \[N·m\], default [`DEFAULT_MOMENTUM_FLOOR`].
    #[serde(default = "default_momentum_floor")]
    pub momentum_floor: f64,
    /// Optional: the detector stays silent for this long after t = 0 \[s\], default 0 (the
    /// paper: armed from the start, so the start-up transient is reported).
    #[serde(default)]
    pub arming_delay: f64,
}

impl DetectionSection {
    /// How missing momentum thresholds are calibrated: the margin and floor of this section,
    /// searched from the later of the start-up's end ([`super::STARTUP_END`]) and the arming
    /// delay.
    pub fn calibration(&self) -> MomentumCalibration {
        MomentumCalibration {
            margin: self.momentum_margin,
            floor: self.momentum_floor,
            from: super::STARTUP_END.max(self.arming_delay),
        }
    }
}

/// `[identification]`: isolation and identification of the contact force
/// ([`crate::identification`]).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentificationSection {
    /// Optional: subtract from r its value 5/K_r before each new contact's first event (its
    /// bias from a model error) before isolating the joints and estimating the force; default
    /// false.
    #[serde(default)]
    pub bias_compensation: bool,
}

/// `[initial]`: the state at t = 0, q(0) given as joint values (any arm) or as the elbow arm's
/// end-effector position on an inverse-kinematics branch.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// q(0) \[rad or m\], one per joint; or else `position` and `branch`.
    #[serde(default)]
    pub q: Option<JointValues>,
    /// The elbow arm's end effector at t = 0 \[m\], base frame; q(0) is its inverse kinematics
    /// on `branch`.
    #[serde(default, deserialize_with = "fixed_array::deserialize_optional")]
    pub position: Option<[f64; 3]>,
    /// Inverse-kinematics branch of q(0) and of a Cartesian path, with `position`.
    #[serde(default, deserialize_with = "optional_branch")]
    pub branch: Option<Branch>,
    /// Optional: joint velocity q̇(0) \[rad/s or m/s\], one per joint, default zero. Every
    /// estimator starts from q̇̂(0) = 0.
    #[serde(default)]
    pub velocity: Option<JointValues>,
}

/// `initial.branch = { shoulder = "front", elbow = "up" }`: how a scenario file writes a
/// [`Branch`].
#[derive(Deserialize)]
#[serde(remote = "Branch", rename = "Branch", deny_unknown_fields)]
struct BranchSection {
    #[serde(with = "ShoulderName")]
    shoulder: Shoulder,
    #[serde(with = "ElbowName")]
    elbow: Elbow,
}

/// `front` or `back`.
#[derive(Deserialize)]
#[serde(remote = "Shoulder", rename = "Shoulder", rename_all = "lowercase")]
enum ShoulderName {
    Front,
    Back,
}

/// `up` or `down`.
#[derive(Deserialize)]
#[serde(remote = "Elbow", rename = "Elbow", rename_all = "lowercase")]
enum ElbowName {
    Up,
    Down,
}

/// A branch as a scenario writes it.
#[derive(Deserialize)]
#[serde(transparent)]
struct BranchKey(#[serde(with = "BranchSection")] Branch);

fn optional_branch<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<Branch>, D::Error> {
    Ok(Option::<BranchKey>::deserialize(deserializer)?.map(|key| key.0))
}
