//! The run pipeline: the closed loop simulated (with a force-free calibration run first when
//! the detector needs momentum thresholds the scenario does not give), its events detected
//! and its contacts isolated and identified.

use super::closed_loop::ClosedLoop;
use super::setup::{NominalModel, Setup};
use super::{ExperimentError, RunOutcome};
use crate::choice::{DetectorKind, EstimatorKind};
use crate::detection::detect;
use crate::identification::identify;
use crate::scenario::Scenario;
use crate::sensor::SensorSection;
use crate::simulation::{ForceSchedule, Row};
use detector_core::collision::MomentumThresholds;

/// Simulates `scenario`'s closed loop alone (the paper's Fig. 1: plant, encoders, detector
/// cycle with the velocity estimator `estimator` and the energy detector Π(σ) of eq. 25), the
/// other arguments as for [`run`]: the rows [`run`] records for a scenario with the energy
/// detector, without the calibration, detection and identification that follow.
pub fn simulate<M: NominalModel<N>, const N: usize>(
    setup: &Setup<M, N>,
    scenario: &Scenario,
    estimator: EstimatorKind,
    k0: f64,
) -> Result<Vec<Row<N>>, ExperimentError> {
    let closed_loop = ClosedLoop::new(setup, scenario, estimator, k0)?;
    closed_loop.simulate(
        &closed_loop.forces()?,
        &scenario.sensor,
        closed_loop.energy_detector(),
    )
}

/// Runs `scenario` on the arm of `setup` with the velocity estimator `estimator`: its nominal
/// dynamics for the controller, observer and residuals, the same model scaled by the
/// scenario's mass scale as the plant, the forces at their points of the links, and the
/// observer gain `k0` \[1/s\]; the collision detector, its thresholds and arming delay, and
/// bias compensation come from the scenario's `[detection]` and `[identification]`.
pub fn run<M: NominalModel<N>, const N: usize>(
    setup: &Setup<M, N>,
    scenario: &Scenario,
    estimator: EstimatorKind,
    k0: f64,
) -> Result<RunOutcome<N>, ExperimentError> {
    let closed_loop = ClosedLoop::new(setup, scenario, estimator, k0)?;
    let forces = closed_loop.forces()?;
    let detection = &scenario.detection;
    let threshold = detection.threshold;
    let paper_detector = closed_loop.energy_detector();
    let needs_thresholds = detection.detector.uses_momentum();
    let given = match &detection.momentum_thresholds {
        Some(values) => Some(values.array::<N>().ok_or_else(|| {
            closed_loop.setup_error(format!(
                "`detection.momentum_thresholds`: {} values for an arm of {N} joints",
                values.values().len()
            ))
        })?),
        None => None,
    };
    let k_r = scenario
        .residual
        .k_r
        .array::<N>()
        .ok_or_else(|| closed_loop.setup_error(format!("`residual.k_r`: not {N} values")))?;
    let (momentum_thresholds, momentum_calibration) = match given {
        Some(thresholds) => (Some(thresholds), None),
        None if !needs_thresholds => (None, None),
        None => {
            let calibration = detection.calibration();
            let no_forces = ForceSchedule::new(Vec::new())
                .map_err(|error| closed_loop.setup_error(error.to_string()))?;
            let other_noise = SensorSection {
                seed: scenario.sensor.seed.wrapping_add(1),
                ..scenario.sensor
            };
            let force_free = closed_loop.simulate(&no_forces, &other_noise, paper_detector)?;
            let samples = force_free.iter().map(|row| (row.t, &row.r));
            (Some(calibration.thresholds(samples)), Some(calibration))
        }
    };
    let detector = match momentum_thresholds {
        Some(thresholds) => detection
            .detector
            .detector(threshold, thresholds)
            .map_err(|error| closed_loop.setup_error(format!("`detection`: {error}")))?,
        None => paper_detector,
    };
    let rows = closed_loop.simulate(&forces, &scenario.sensor, detector)?;
    let phases = scenario.phases();
    let grace_gain = detection
        .detector
        .grace_gain(scenario.residual.k_sigma, &k_r);
    let detections = detect(&rows, forces.forces(), &phases, grace_gain);
    // Bias compensation latches r five time constants of its filter before an event: a step
    // contact that takes r above its threshold at all does so within them.
    let baseline_lookback =
        5.0 / DetectorKind::Momentum.grace_gain(scenario.residual.k_sigma, &k_r);
    let identification = identify(
        &rows,
        &detections,
        &forces,
        closed_loop.contacts(),
        momentum_thresholds
            .map(|thresholds| MomentumThresholds { thresholds })
            .as_ref(),
        scenario.identification.bias_compensation,
        baseline_lookback,
    );
    Ok(RunOutcome {
        scenario: scenario.name.clone(),
        robot: setup.robot().name().to_owned(),
        estimator,
        model: setup.model_name(),
        bounds: *setup.bounds(),
        bounds_method: setup.bounds_method(),
        threshold,
        detector: detection.detector,
        momentum_thresholds,
        momentum_calibration,
        arming_delay: detection.arming_delay,
        sample_rate_hz: scenario.sample_rate_hz,
        mass_scale: scenario.plant.mass_scale,
        k_sigma: scenario.residual.k_sigma,
        k_r,
        k0,
        sensor: scenario.sensor,
        phases,
        rows,
        detections,
        identification,
    })
}
