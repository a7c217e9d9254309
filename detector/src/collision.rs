//! Collision detectors behind one trait: the collision signal Π at one sample from the
//! residuals of that sample.
//!
//! - [`EnergyThreshold`], the paper's eq. 25: Π = |σ| ≥ ρ. Blind to forces that do no work:
//!   a push orthogonal to the motion or on an arm at rest (the paper's limitations L1/L2).
//! - [`MomentumThresholds`]: Π = ∃ i, |rᵢ| ≥ ρᵢ, one threshold per joint \[N·m\]. r ≈ τ_ext
//!   (eq. 16) sees every force with a component in the range of Jᵀ, moving or not, which is
//!   the step the paper's conclusion names.
//! - [`Combined`]: either of the two.
//!
//! [`Arming`] keeps a detector silent for a while after a reset, so that the start-up
//! transient of the estimators (x̂₂(0) = 0 while q̇(0) ≠ 0) is not reported as a collision.
//!
//! The momentum thresholds a scenario does not give are *calibrated* (see
//! [`MomentumCalibration`]): the same scenario is run without its forces and each ρᵢ is a
//! margin over the largest |rᵢ| of that force-free run after the start-up, never below a floor.

use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// A collision detector: the signal Π at one sample.
pub trait CollisionDetector<const N: usize> {
    /// The detector's name as the command line spells it (`energy`, ...).
    fn name(&self) -> &'static str;

    /// Π: whether the energy residual `sigma` \[W\] (eq. 11) and the momentum residual `r`
    /// \[N·m\] (eq. 15) of one sample indicate a collision.
    fn fires(&self, sigma: f64, r: &[f64; N]) -> bool;
}

/// Eq. 25: |σ| ≥ ρ with the threshold ρ \[W\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyThreshold {
    /// ρ \[W\].
    pub threshold: f64,
}

impl<const N: usize> CollisionDetector<N> for EnergyThreshold {
    fn name(&self) -> &'static str {
        DetectorKind::Energy.name()
    }

    fn fires(&self, sigma: f64, _r: &[f64; N]) -> bool {
        sigma.abs() >= self.threshold
    }
}

/// |rᵢ| ≥ ρᵢ for some joint i, with one threshold ρᵢ \[N·m\] per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentumThresholds<const N: usize> {
    /// ρᵢ \[N·m\], joint by joint.
    pub thresholds: [f64; N],
}

impl<const N: usize> MomentumThresholds<N> {
    /// Which joints carry a torque above their threshold: |rᵢ| ≥ ρᵢ (isolation, Haddadin et
    /// al. 2017 §IV), `r` \[N·m\].
    pub fn joints_over(&self, r: &[f64; N]) -> [bool; N] {
        std::array::from_fn(|i| r[i].abs() >= self.thresholds[i])
    }
}

impl<const N: usize> CollisionDetector<N> for MomentumThresholds<N> {
    fn name(&self) -> &'static str {
        DetectorKind::Momentum.name()
    }

    fn fires(&self, _sigma: f64, r: &[f64; N]) -> bool {
        self.joints_over(r).contains(&true)
    }
}

/// Fires when the energy or the momentum detector fires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Combined<const N: usize> {
    /// |σ| ≥ ρ.
    pub energy: EnergyThreshold,
    /// |rᵢ| ≥ ρᵢ.
    pub momentum: MomentumThresholds<N>,
}

impl<const N: usize> CollisionDetector<N> for Combined<N> {
    fn name(&self) -> &'static str {
        DetectorKind::Combined.name()
    }

    fn fires(&self, sigma: f64, r: &[f64; N]) -> bool {
        self.energy.fires(sigma, r) || self.momentum.fires(sigma, r)
    }
}

/// The detectors a run can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, serde::Deserialize)]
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
    /// Every detector, in the order the command line lists them.
    pub const ALL: [DetectorKind; 3] = [
        DetectorKind::Energy,
        DetectorKind::Momentum,
        DetectorKind::Combined,
    ];

    /// The name the command line, the scenario files and the reports use.
    pub const fn name(self) -> &'static str {
        match self {
            DetectorKind::Energy => "energy",
            DetectorKind::Momentum => "momentum",
            DetectorKind::Combined => "combined",
        }
    }

    /// Whether the detector reads the momentum thresholds.
    pub const fn uses_momentum(self) -> bool {
        !matches!(self, DetectorKind::Energy)
    }
}

impl fmt::Display for DetectorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl DetectorKind {
    /// The gain \[1/s\] of the slowest residual filter the detector reads: k_σ \[1/s\] for
    /// `energy`, the smallest of the diagonal `k_r` \[1/s\] for `momentum`, the smaller of both
    /// for `combined`. An event is explained by a force up to five of its time constants
    /// after the force ends ([`crate::detection::detect`]).
    pub fn grace_gain<const N: usize>(self, k_sigma: f64, k_r: &[f64; N]) -> f64 {
        let k_r_min = k_r.iter().copied().fold(f64::INFINITY, f64::min);
        match self {
            DetectorKind::Energy => k_sigma,
            DetectorKind::Momentum => k_r_min,
            DetectorKind::Combined => k_r_min.min(k_sigma),
        }
    }
}

/// A detector name that is not one of [`DetectorKind::ALL`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown detector `{0}` (expected energy, momentum or combined)")]
pub struct UnknownDetector(pub String);

impl FromStr for DetectorKind {
    type Err = UnknownDetector;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        DetectorKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name)
            .ok_or_else(|| UnknownDetector(name.to_owned()))
    }
}

/// A threshold that is not a positive finite number.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("threshold `{name}` must be a positive finite number, got {value}")]
pub struct ThresholdError {
    /// Which threshold (`energy`, `momentum[1]`, ...).
    pub name: String,
    /// The rejected value.
    pub value: f64,
}

fn check_threshold(name: impl Into<String>, value: f64) -> Result<f64, ThresholdError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ThresholdError {
            name: name.into(),
            value,
        })
    }
}

/// Any of the detectors, chosen at run time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Detector<const N: usize> {
    /// |σ| ≥ ρ.
    Energy(EnergyThreshold),
    /// |rᵢ| ≥ ρᵢ.
    Momentum(MomentumThresholds<N>),
    /// Either.
    Combined(Combined<N>),
}

impl<const N: usize> Detector<N> {
    /// The detector `kind` with the energy threshold ρ \[W\] and the momentum thresholds ρᵢ
    /// \[N·m\] (each read only by the detectors that use it, but all checked).
    pub fn new(
        kind: DetectorKind,
        energy_threshold: f64,
        momentum_thresholds: [f64; N],
    ) -> Result<Self, ThresholdError> {
        let energy = EnergyThreshold {
            threshold: check_threshold("energy", energy_threshold)?,
        };
        for (i, &rho) in momentum_thresholds.iter().enumerate() {
            check_threshold(format!("momentum[{i}]"), rho)?;
        }
        let momentum = MomentumThresholds {
            thresholds: momentum_thresholds,
        };
        Ok(match kind {
            DetectorKind::Energy => Detector::Energy(energy),
            DetectorKind::Momentum => Detector::Momentum(momentum),
            DetectorKind::Combined => Detector::Combined(Combined { energy, momentum }),
        })
    }

    /// Which of the detectors this is.
    pub fn kind(&self) -> DetectorKind {
        match self {
            Detector::Energy(_) => DetectorKind::Energy,
            Detector::Momentum(_) => DetectorKind::Momentum,
            Detector::Combined(_) => DetectorKind::Combined,
        }
    }
}

impl<const N: usize> CollisionDetector<N> for Detector<N> {
    fn name(&self) -> &'static str {
        self.kind().name()
    }

    fn fires(&self, sigma: f64, r: &[f64; N]) -> bool {
        match self {
            Detector::Energy(d) => CollisionDetector::<N>::fires(d, sigma, r),
            Detector::Momentum(d) => d.fires(sigma, r),
            Detector::Combined(d) => d.fires(sigma, r),
        }
    }
}

/// Keeps a detector silent for `delay` \[s\] after a reset: Π is forced low on the samples
/// before the first one at or after `delay`. A delay of 0 arms at once (the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arming {
    delay: f64,
    /// Time since the first sample after the reset \[s\], `None` before it.
    elapsed: Option<f64>,
}

impl Arming {
    /// Arms `delay` \[s\] after the first sample; `delay` must be finite and ≥ 0.
    pub fn new(delay: f64) -> Result<Self, ThresholdError> {
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(ThresholdError {
                name: "arming_delay".into(),
                value: delay,
            });
        }
        Ok(Arming {
            delay,
            elapsed: None,
        })
    }

    /// Armed from the first sample.
    pub const IMMEDIATE: Arming = Arming {
        delay: 0.0,
        elapsed: None,
    };

    /// The delay \[s\].
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Forgets the past: the next [`step`](Self::step) is t = 0.
    pub fn reset(&mut self) {
        self.elapsed = None;
    }

    /// Advances to a new sample `dt` \[s\] after the previous one (ignored on the first) and
    /// tells whether the detector is armed there. Sample times k·dt that equal the delay up to
    /// rounding count as reached.
    pub fn step(&mut self, dt: f64) -> bool {
        let elapsed = self.elapsed.map_or(0.0, |t| t + dt);
        self.elapsed = Some(elapsed);
        elapsed >= self.delay - 0.5 * dt.max(0.0)
    }
}

/// How momentum thresholds that a scenario does not give are derived from a force-free run of
/// that scenario: ρᵢ = max(`margin` · max_{t ≥ `from`} |rᵢ(t)|, `floor`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MomentumCalibration {
    /// Factor over the largest force-free |rᵢ|.
    pub margin: f64,
    /// Smallest threshold \[N·m\].
    pub floor: f64,
    /// Start of the stretch of the force-free run that is searched \[s\] (after the start-up).
    pub from: f64,
}

impl MomentumCalibration {
    /// The thresholds ρᵢ \[N·m\] from the force-free residuals `r` \[N·m\] at times `t` \[s\].
    pub fn thresholds<'a, const N: usize>(
        &self,
        samples: impl IntoIterator<Item = (f64, &'a [f64; N])>,
    ) -> [f64; N] {
        let mut peak = [0.0f64; N];
        for (t, r) in samples {
            if t >= self.from {
                for (peak, r) in peak.iter_mut().zip(r) {
                    *peak = peak.max(r.abs());
                }
            }
        }
        peak.map(|p| (self.margin * p).max(self.floor))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_detector_fires_on_its_own_residual() {
        let detector = |kind| Detector::new(kind, 8.0, [1.0, 2.0]).unwrap();
        let energy = detector(DetectorKind::Energy);
        let momentum = detector(DetectorKind::Momentum);
        let combined = detector(DetectorKind::Combined);
        // Energy alone: |σ| ≥ ρ inclusive, r ignored.
        assert!(energy.fires(-8.0, &[0.0, 0.0]));
        assert!(!energy.fires(7.9, &[5.0, 5.0]));
        // Momentum alone: any joint at or above its own threshold.
        assert!(momentum.fires(0.0, &[0.0, -2.0]));
        assert!(!momentum.fires(100.0, &[0.99, 1.99]));
        // Combined: either.
        assert!(combined.fires(8.0, &[0.0, 0.0]));
        assert!(combined.fires(0.0, &[-1.0, 0.0]));
        assert!(!combined.fires(7.9, &[0.99, 1.99]));
        assert_eq!(combined.name(), "combined");
    }

    #[test]
    fn rejects_bad_thresholds_by_name() {
        let error = Detector::new(DetectorKind::Energy, 8.0, [1.0, f64::NAN]).unwrap_err();
        assert_eq!(error.name, "momentum[1]");
        let error = Detector::<1>::new(DetectorKind::Momentum, -1.0, [1.0]).unwrap_err();
        assert_eq!(error.name, "energy");
        assert!(Arming::new(-0.1).is_err());
        assert!(Arming::new(f64::INFINITY).is_err());
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_listed() {
        for kind in DetectorKind::ALL {
            assert_eq!(kind.name().parse::<DetectorKind>().unwrap(), kind);
        }
        let error = "psychic".parse::<DetectorKind>().unwrap_err().to_string();
        assert!(
            error.contains("psychic") && error.contains("combined"),
            "{error}"
        );
    }

    #[test]
    fn arming_silences_the_samples_before_the_delay() {
        let dt = 1e-3;
        let mut arming = Arming::new(0.1).unwrap();
        let armed: Vec<bool> = (0..=200).map(|_| arming.step(dt)).collect();
        // Samples 0..=99 (t < 0.1 s) silent, from sample 100 (t = 0.1 s) on armed.
        assert!(armed[..100].iter().all(|a| !a));
        assert!(armed[100..].iter().all(|a| *a));
        arming.reset();
        assert!(!arming.step(dt));
        assert!(Arming::IMMEDIATE.clone().step(dt));
    }

    #[test]
    fn calibration_takes_a_margin_over_the_peak_after_the_start_up() {
        let calibration = MomentumCalibration {
            margin: 2.0,
            floor: 0.2,
            from: 0.25,
        };
        let samples = [(0.0, [50.0, 50.0]), (0.3, [-1.5, 0.01]), (0.4, [1.0, 0.05])];
        let thresholds = calibration.thresholds(samples.iter().map(|(t, r)| (*t, r)));
        assert_eq!(thresholds, [3.0, 0.2]);
    }
}
