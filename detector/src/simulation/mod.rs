//! Ground truth and the sampled loop (the paper's Fig. 1): a continuous-time plant integrated
//! by RK4, and the digital detector cycle running at a fixed sample rate with a zero-order
//! hold on the commanded torque.
//!
//! At each sample t_k = k/f_s the encoders give q̃(t_k) (exact, or quantized and noisy:
//! [`crate::sensor`]) and a velocity sensor the plant's true q̇(t_k), which only the
//! true-velocity estimator reads; the cycle estimates q̇̂, updates r and σ, and commands τ_m,k,
//! which the plant then receives unchanged over [t_k, t_{k+1}].

pub mod contact;
pub mod force;
pub mod plant;

pub use contact::{ContactModel, Contacts};
pub use force::{AppliedForce, ForceError, ForceSchedule, ForceShape, Side};
pub use plant::{NonFiniteAcceleration, Plant, State};

use crate::sensor::Encoders;
use detector_core::control::Reference;
use detector_core::cycle::DetectorCycle;
use detector_core::estimate::VelocityEstimator;
use detector_core::parameter::{Short, Shorts};
use dynamics::DynamicsModel;
use dynamics::linalg::{NotPositiveDefinite, all_finite, dot, norm};

/// A joint speed ‖q̇‖ \[rad/s\] above which a run is declared diverged: far beyond any motion
/// of a real arm, so reaching it means the closed loop went unstable.
pub const DIVERGENCE_SPEED: f64 = 1.0e3;

/// The timing of a sampled run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Controller sample rate f_s \[Hz\].
    pub sample_rate_hz: f64,
    /// RK4 steps of the plant per sample interval.
    pub plant_substeps: u32,
    /// Duration of the run \[s\]; the last sample is the last one at or before it.
    pub duration: f64,
}

impl Timing {
    /// The sample interval Δt = 1/f_s \[s\].
    pub fn dt(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    /// The number of sample intervals in the run (saturating: check [`samples`](Self::samples)
    /// first).
    pub fn intervals(&self) -> usize {
        // Exact for the scenario values (13 s at 1 kHz is 13000), robust to their rounding.
        (self.duration * self.sample_rate_hz + 1e-9).floor() as usize
    }

    /// The number of samples, t = 0 included, as a float: it may be beyond any memory (or
    /// NaN for a timing that is not finite).
    pub fn samples(&self) -> f64 {
        (self.duration * self.sample_rate_hz + 1e-9).floor() + 1.0
    }

    /// The instant of sample `k` \[s\], computed as k/f_s so that it lands exactly on times
    /// written in a scenario.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 / self.sample_rate_hz
    }
}

/// Everything recorded at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row<const N: usize> {
    /// Time \[s\].
    pub t: f64,
    /// True joint positions \[rad\].
    pub q: [f64; N],
    /// The encoder reading q̃ \[rad\]: the (quantized, noisy) positions the digital loop saw,
    /// [`q`](Self::q) itself with exact encoders.
    pub q_measured: [f64; N],
    /// True joint velocities \[rad/s\].
    pub qd: [f64; N],
    /// Estimated joint velocities \[rad/s\].
    pub qd_hat: [f64; N],
    /// Desired joint positions \[rad\].
    pub q_d: [f64; N],
    /// Commanded torque \[N·m\], held until the next sample.
    pub tau_m: [f64; N],
    /// External joint torque τ_ext = Σ Jₖᵀ fₖ \[N·m\].
    pub tau_ext: [f64; N],
    /// The external forces summed \[N\], base frame (each acts at its own point).
    pub f_ext: [f64; 3],
    /// End-effector position \[m\], base frame.
    pub p_ee: [f64; 3],
    /// Energy residual σ \[W\].
    pub sigma: f64,
    /// External power P_ext = q̇ᵀ τ_ext \[W\].
    pub p_ext: f64,
    /// Momentum residual r \[N·m\].
    pub r: [f64; N],
    /// Collision signal Π(σ) (eq. 25).
    pub collision: bool,
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The state or an output became non-finite or absurdly fast.
    #[error("simulation diverged at t = {time:.4} s: {what}")]
    Diverged {
        /// When it was noticed \[s\].
        time: f64,
        /// What was found.
        what: String,
    },
    /// The desired motion could not be mapped to joint space.
    #[error("desired motion undefined at t = {time:.4} s: {message}")]
    Reference {
        /// When \[s\].
        time: f64,
        /// The trajectory's error message.
        message: String,
    },
    /// The timing is not usable.
    #[error("invalid timing: {0}")]
    Timing(String),
}

/// A matrix that is not positive definite, for a divergence message.
fn not_positive_definite(which: &str, error: NotPositiveDefinite) -> String {
    format!(
        "{which} inertia matrix not positive definite (pivot {} = {})",
        error.pivot,
        Short::rounded(error.value, 3)
    )
}

/// Runs the sampled loop from the plant's current state for `timing.duration`, the cycle
/// tracking `reference(t)` on the joint positions read through `encoders` (restarted from
/// their seed first; [`Encoders::exact`] for exact readings), and returns one [`Row`] per
/// sample (t = 0 included): the controller, estimators and residuals see the readings, the
/// rows record the true state and the readings. The estimator is fed the true velocity as a velocity sensor's
/// reading ([`VelocityEstimator::feed_velocity`]) before each sample. Stops with an error
/// naming the time at the first non-finite or diverging value: no row it returns holds a NaN.
pub fn simulate<P, K, M, E, R, Error, const N: usize>(
    plant: &mut Plant<P, K, N>,
    cycle: &mut DetectorCycle<M, E, N>,
    encoders: &mut Encoders<N>,
    forces: &ForceSchedule,
    mut reference: R,
    timing: &Timing,
) -> Result<Vec<Row<N>>, SimulationError>
where
    P: DynamicsModel<N>,
    K: ContactModel<N>,
    M: DynamicsModel<N>,
    E: VelocityEstimator<N>,
    R: FnMut(f64) -> Result<Reference<N>, Error>,
    Error: std::fmt::Display,
{
    if !(timing.sample_rate_hz.is_finite() && timing.sample_rate_hz > 0.0) {
        return Err(SimulationError::Timing(format!(
            "sample rate {} Hz must be positive and finite",
            Short::of(timing.sample_rate_hz)
        )));
    }
    if !(timing.duration.is_finite() && timing.duration >= 0.0) || timing.plant_substeps == 0 {
        return Err(SimulationError::Timing(format!(
            "duration {} s must be finite and ≥ 0, plant substeps {} ≥ 1",
            Short::of(timing.duration),
            timing.plant_substeps
        )));
    }
    let samples = timing.samples();
    let mut rows = Vec::new();
    if samples >= usize::MAX as f64 || rows.try_reserve_exact(samples as usize).is_err() {
        return Err(SimulationError::Timing(format!(
            "{} samples do not fit in memory",
            Short::of(samples)
        )));
    }
    let dt = timing.dt();
    let intervals = timing.intervals();
    cycle.reset();
    encoders.reset();
    for k in 0..=intervals {
        let t = timing.time(k);
        let diverged = |what: String| SimulationError::Diverged { time: t, what };
        let state = *plant.state();
        if !all_finite(&state.q) || !all_finite(&state.qd) || norm(&state.qd) > DIVERGENCE_SPEED {
            return Err(diverged(format!(
                "plant state q = {} rad, q̇ = {} rad/s (‖q̇‖ limit {DIVERGENCE_SPEED} rad/s)",
                Shorts::rounded(&state.q, 3),
                Shorts::rounded(&state.qd, 3)
            )));
        }
        let desired = reference(t).map_err(|error| SimulationError::Reference {
            time: t,
            message: error.to_string(),
        })?;
        let q = encoders.measure(&state.q);
        cycle.estimator_mut().feed_velocity(&state.qd);
        let output = cycle
            .step(&q, &desired, dt)
            .map_err(|error| diverged(not_positive_definite("nominal", error)))?;
        if !all_finite(&output.qd_hat)
            || !all_finite(&output.tau_m)
            || !all_finite(&output.r)
            || !output.sigma.is_finite()
        {
            return Err(diverged(format!(
                "detector outputs q̇̂ = {}, τ_m = {}, r = {}, σ = {}",
                Shorts::rounded(&output.qd_hat, 3),
                Shorts::rounded(&output.tau_m, 3),
                Shorts::rounded(&output.r, 3),
                Short::rounded(output.sigma, 3)
            )));
        }
        let f_ext = forces.at(t, Side::After);
        let tau_ext = plant
            .contact()
            .external_torque(&state.q, forces, t, Side::After);
        rows.push(Row {
            t,
            q: state.q,
            q_measured: q,
            qd: state.qd,
            qd_hat: output.qd_hat,
            q_d: desired.q,
            tau_m: output.tau_m,
            tau_ext,
            f_ext,
            p_ee: plant.contact().tip_position(&state.q),
            sigma: output.sigma,
            p_ext: dot(&state.qd, &tau_ext),
            r: output.r,
            collision: output.collision,
        });
        if k < intervals {
            plant
                .advance(
                    forces,
                    &output.tau_m,
                    t,
                    timing.time(k + 1),
                    timing.plant_substeps,
                )
                .map_err(|error| diverged(error.to_string()))?;
        }
    }
    Ok(rows)
}
