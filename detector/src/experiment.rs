//! One run of a scenario end to end (the paper's Fig. 1): the desired path mapped to the
//! joint space, the true plant (the nominal model with the scenario's mass scale), its joint
//! encoders, the digital detector cycle with the chosen velocity estimator and collision
//! detector, the detections found in the result, and the isolation and identification of each
//! event.
//!
//! Momentum thresholds the scenario does not give are calibrated first, on a run of the same
//! scenario without its forces ([`crate::collision::MomentumCalibration`]): what a user does
//! on a real arm by recording its task once without contact. That run draws its encoder noise
//! from the next seed (`sensor.seed + 1`), so that the thresholds are not fitted to the very
//! noise of the run they judge.

use crate::bounds::{
    BoundsError, DEFAULT_GRID_POINTS, JointSpace, ObserverBounds, observer_bounds,
};
use crate::collision::{
    Arming, Detector, DetectorKind, EnergyThreshold, MomentumCalibration, MomentumThresholds,
};
use crate::control::{FeedbackLinearization, Reference};
use crate::cycle::DetectorCycle;
use crate::detection::{Detections, Phase, detect};
use crate::estimate::{Estimator, EstimatorKind};
use crate::identification::{Identification, identify};
use crate::kinematics::{ElbowArm, KinematicsError};
use crate::residual::{EnergyResidual, MomentumResidual};
use crate::scenario::Scenario;
use crate::sensor::{Encoders, SensorSection};
use crate::simulation::{
    ContactPoint, ForceSchedule, Plant, Row, SimulationError, State, simulate_with_sensor,
};
use crate::trajectory::JointReference;
use dynamics::{DynamicsModel, Elbow3R, MassScaled};

/// Why a run could not be set up or did not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    /// The initial position is out of reach on the chosen branch.
    #[error("scenario `{scenario}`: `initial.position`: {error}")]
    InitialPosition {
        /// Scenario name.
        scenario: String,
        /// The inverse kinematics' error.
        error: KinematicsError,
    },
    /// A scenario value the blocks reject (a gain, the mass scale, a force).
    #[error("scenario `{scenario}`: {message}")]
    Setup {
        /// Scenario name.
        scenario: String,
        /// What was rejected.
        message: String,
    },
    /// The simulation stopped.
    #[error("scenario `{scenario}` with the {estimator}: {error}")]
    Simulation {
        /// Scenario name.
        scenario: String,
        /// Estimator used.
        estimator: EstimatorKind,
        /// Why it stopped.
        error: SimulationError,
    },
}

/// The end effector of the elbow arm is where the scenario's forces act.
impl ContactPoint<3> for ElbowArm {
    fn position(&self, q: &[f64; 3]) -> [f64; 3] {
        self.forward(q)
    }

    fn jacobian(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        ElbowArm::jacobian(self, q)
    }
}

/// Everything one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome<const N: usize> {
    /// Scenario name.
    pub scenario: String,
    /// Estimator used.
    pub estimator: EstimatorKind,
    /// Name of the nominal dynamics model (`generated`, `newton-euler`).
    pub model: String,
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
    pub identification: Identification,
}

/// One scenario's closed loop (plant, encoders, detector cycle, desired motion), built once
/// and simulated under any forces, encoders and collision detector.
struct ClosedLoop<'a, M> {
    scenario: &'a Scenario,
    estimator: EstimatorKind,
    model: &'a M,
    plant_model: MassScaled<M>,
    arm: ElbowArm,
    k0: f64,
    q0: [f64; 3],
    reference: JointReference,
    energy: EnergyResidual<3>,
    momentum: MomentumResidual<3>,
    controller: FeedbackLinearization<3>,
    arming: Arming,
}

impl<'a, M: DynamicsModel<3> + Clone> ClosedLoop<'a, M> {
    fn new(
        scenario: &'a Scenario,
        estimator: EstimatorKind,
        model: &'a M,
        arm: &ElbowArm,
        k0: f64,
    ) -> Result<Self, ExperimentError> {
        let setup = |message: String| ExperimentError::Setup {
            scenario: scenario.name.clone(),
            message,
        };
        let branch = scenario.initial.branch;
        let q0 = arm
            .inverse(&scenario.initial.position, branch)
            .map_err(|error| ExperimentError::InitialPosition {
                scenario: scenario.name.clone(),
                error,
            })?;
        Ok(ClosedLoop {
            scenario,
            estimator,
            model,
            plant_model: MassScaled::new(model.clone(), scenario.plant.mass_scale)
                .map_err(|error| setup(error.to_string()))?,
            arm: *arm,
            k0,
            q0,
            // The loop maps the path to the joint space at every sample and stops with the
            // time of the first point out of reach or too close to a singularity.
            reference: JointReference::new(scenario.trajectory.clone(), *arm, branch),
            energy: EnergyResidual::new(scenario.residual.k_sigma)
                .map_err(|error| setup(error.to_string()))?,
            momentum: MomentumResidual::new(scenario.residual.k_r)
                .map_err(|error| setup(error.to_string()))?,
            controller: FeedbackLinearization::new(scenario.controller.kp, scenario.controller.kd)
                .map_err(|error| setup(error.to_string()))?,
            arming: Arming::new(scenario.detection.arming_delay)
                .map_err(|error| setup(error.to_string()))?,
        })
    }

    fn setup_error(&self, message: String) -> ExperimentError {
        ExperimentError::Setup {
            scenario: self.scenario.name.clone(),
            message,
        }
    }

    /// One run from the initial state under `forces`, read by encoders as `sensor` describes,
    /// with `detector`.
    fn simulate(
        &self,
        forces: &ForceSchedule,
        sensor: &SensorSection,
        detector: Detector<3>,
    ) -> Result<Vec<Row<3>>, ExperimentError> {
        let scenario = self.scenario;
        let mut plant = Plant::new(
            self.plant_model.clone(),
            self.arm,
            State {
                q: self.q0,
                qd: scenario.initial.velocity,
            },
        );
        let estimator = Estimator::new(self.estimator, self.k0)
            .map_err(|error| self.setup_error(error.to_string()))?;
        let mut cycle = DetectorCycle::new(
            self.model.clone(),
            estimator,
            self.energy.clone(),
            self.momentum.clone(),
            self.controller,
            scenario.detection.threshold,
        )
        .with_detector(detector, self.arming);
        let mut encoders =
            Encoders::new(sensor).map_err(|error| self.setup_error(error.to_string()))?;
        // Each q_d taken within π of the previous one (of q(0) first): continuous where a
        // joint of the path crosses ±π.
        let mut previous = self.q0;
        let desired = |t: f64| {
            self.reference.sample_near(t, &previous).map(|s| {
                previous = s.q;
                Reference {
                    q: s.q,
                    qd: s.qd,
                    qdd: s.qdd,
                }
            })
        };
        simulate_with_sensor(
            &mut plant,
            &mut cycle,
            &mut encoders,
            forces,
            desired,
            &scenario.timing(),
        )
        .map_err(|error| ExperimentError::Simulation {
            scenario: scenario.name.clone(),
            estimator: self.estimator,
            error,
        })
    }

    /// The paper's detector, Π(σ) of eq. 25 with the scenario's threshold ρ.
    fn energy_detector(&self) -> Detector<3> {
        Detector::Energy(EnergyThreshold {
            threshold: self.scenario.detection.threshold,
        })
    }

    fn forces(&self) -> Result<ForceSchedule, ExperimentError> {
        self.scenario
            .forces()
            .map_err(|error| self.setup_error(error.to_string()))
    }
}

/// Simulates `scenario`'s closed loop alone (the paper's Fig. 1: plant, encoders, detector
/// cycle with the velocity estimator `estimator` and the energy detector Π(σ) of eq. 25), the
/// other arguments as for [`run`]: the rows [`run`] records for a scenario with the energy
/// detector, without the calibration, detection and identification that follow.
pub fn simulate<M: DynamicsModel<3> + Clone>(
    scenario: &Scenario,
    estimator: EstimatorKind,
    model: &M,
    arm: &ElbowArm,
    k0: f64,
) -> Result<Vec<Row<3>>, ExperimentError> {
    let closed_loop = ClosedLoop::new(scenario, estimator, model, arm, k0)?;
    closed_loop.simulate(
        &closed_loop.forces()?,
        &scenario.sensor,
        closed_loop.energy_detector(),
    )
}

/// Runs `scenario` with the velocity estimator `estimator`, the nominal dynamics `model`
/// (named `model_name` in reports) for the controller, observer and residuals, the same model
/// scaled by the scenario's mass scale as the plant, the elbow kinematics `arm`, and the
/// observer gain `k0` \[1/s\]; the collision detector, its thresholds and arming delay, and
/// bias compensation come from the scenario's `[detection]` and `[identification]`.
pub fn run<M: DynamicsModel<3> + Clone>(
    scenario: &Scenario,
    estimator: EstimatorKind,
    model: &M,
    model_name: &str,
    arm: &ElbowArm,
    k0: f64,
) -> Result<RunOutcome<3>, ExperimentError> {
    let closed_loop = ClosedLoop::new(scenario, estimator, model, arm, k0)?;
    let forces = closed_loop.forces()?;
    let detection = &scenario.detection;
    let threshold = detection.threshold;
    let paper_detector = closed_loop.energy_detector();
    let needs_thresholds = detection.detector.uses_momentum();
    let (momentum_thresholds, momentum_calibration) = match detection.momentum_thresholds {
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
        Some(thresholds) => Detector::new(detection.detector, threshold, thresholds)
            .map_err(|error| closed_loop.setup_error(format!("`detection`: {error}")))?,
        None => paper_detector,
    };
    let rows = closed_loop.simulate(&forces, &scenario.sensor, detector)?;
    let phases = scenario.phases();
    let grace_gain = detection
        .detector
        .grace_gain(scenario.residual.k_sigma, &scenario.residual.k_r);
    let detections = detect(&rows, forces.forces(), &phases, grace_gain);
    // Bias compensation latches r five time constants of its filter before an event: a step
    // contact that takes r above its threshold at all does so within them.
    let baseline_lookback =
        5.0 / DetectorKind::Momentum.grace_gain(scenario.residual.k_sigma, &scenario.residual.k_r);
    let identification = identify(
        &rows,
        &detections,
        forces.forces(),
        arm,
        momentum_thresholds
            .map(|thresholds| MomentumThresholds { thresholds })
            .as_ref(),
        scenario.identification.bias_compensation,
        baseline_lookback,
    );
    Ok(RunOutcome {
        scenario: scenario.name.clone(),
        estimator,
        model: model_name.to_owned(),
        threshold,
        detector: detection.detector,
        momentum_thresholds,
        momentum_calibration,
        arming_delay: detection.arming_delay,
        sample_rate_hz: scenario.sample_rate_hz,
        mass_scale: scenario.plant.mass_scale,
        k_sigma: scenario.residual.k_sigma,
        k_r: scenario.residual.k_r,
        k0,
        sensor: scenario.sensor,
        phases,
        rows,
        detections,
        identification,
    })
}

/// Which dynamics model runs the controller, observer, residuals and plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    /// The closed form generated at build time from `dynamics/robots/elbow3r.toml`.
    Generated,
    /// The generic recursive Newton–Euler path.
    NewtonEuler,
}

impl ModelChoice {
    /// The model used unless another is asked for.
    pub const DEFAULT: ModelChoice = ModelChoice::Generated;
    /// Every model's name, as the command line spells it.
    pub const NAMES: [&'static str; 2] = ["generated", "newton-euler"];

    /// The name the command line and the reports use.
    pub const fn name(self) -> &'static str {
        match self {
            ModelChoice::Generated => "generated",
            ModelChoice::NewtonEuler => "newton-euler",
        }
    }
}

/// A model name that is not one of [`ModelChoice::NAMES`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown model `{0}` (expected `generated` or `newton-euler`)")]
pub struct UnknownModel(pub String);

impl std::str::FromStr for ModelChoice {
    type Err = UnknownModel;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        match name {
            "generated" => Ok(ModelChoice::Generated),
            "newton-euler" => Ok(ModelChoice::NewtonEuler),
            other => Err(UnknownModel(other.to_owned())),
        }
    }
}

/// The nominal model, whichever was chosen.
#[derive(Debug, Clone)]
enum Nominal {
    Generated(Elbow3R),
    NewtonEuler(Box<dynamics::NewtonEuler<3>>),
}

/// What every run of the Table 1 arm shares: the nominal model, the arm's kinematics and the
/// observer bounds computed over its joint space (computed once).
#[derive(Debug, Clone)]
pub struct Setup {
    choice: ModelChoice,
    nominal: Nominal,
    arm: ElbowArm,
    bounds: ObserverBounds<3>,
}

/// Why the shared setup could not be built (a broken built-in description or model).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("setting up the elbow3r arm: {0}")]
pub struct SetupError(pub String);

impl Setup {
    /// The Table 1 arm (`elbow3r`) with the chosen nominal model.
    pub fn new(choice: ModelChoice) -> Result<Setup, SetupError> {
        let description = dynamics::robots::builtin("elbow3r")
            .ok_or_else(|| SetupError("the built-in robot `elbow3r` is missing".into()))?;
        let arm =
            ElbowArm::from_description(&description).map_err(|e| SetupError(e.to_string()))?;
        let nominal = match choice {
            ModelChoice::Generated => Nominal::Generated(Elbow3R),
            ModelChoice::NewtonEuler => Nominal::NewtonEuler(Box::new(
                dynamics::NewtonEuler::<3>::new(&description)
                    .map_err(|e| SetupError(e.to_string()))?,
            )),
        };
        let space =
            JointSpace::revolute(DEFAULT_GRID_POINTS).map_err(|e| SetupError(e.to_string()))?;
        let bounds = match &nominal {
            Nominal::Generated(model) => observer_bounds(model, &space),
            Nominal::NewtonEuler(model) => observer_bounds(model.as_ref(), &space),
        }
        .map_err(|e| SetupError(format!("observer bounds: {e}")))?;
        Ok(Setup {
            choice,
            nominal,
            arm,
            bounds,
        })
    }

    /// The nominal model's name.
    pub fn model_name(&self) -> &'static str {
        self.choice.name()
    }

    /// The observer bounds of the nominal model.
    pub fn bounds(&self) -> &ObserverBounds<3> {
        &self.bounds
    }

    /// The arm's kinematics.
    pub fn arm(&self) -> &ElbowArm {
        &self.arm
    }

    /// The observer gain of `scenario` \[1/s\]: its `observer.k0` if given, else eq. 23,
    /// k₀ = c̄₀(v_max + η)/(2λ₁) with the scenario's v_max and η.
    pub fn k0(&self, scenario: &Scenario) -> Result<f64, BoundsError> {
        match scenario.observer.k0 {
            Some(k0) => Ok(k0),
            None => self
                .bounds
                .k0(scenario.observer.v_max, scenario.observer.eta),
        }
    }

    /// Runs `scenario` with `estimator` (see [`run`]).
    pub fn run(
        &self,
        scenario: &Scenario,
        estimator: EstimatorKind,
    ) -> Result<RunOutcome<3>, ExperimentError> {
        let k0 = self.scenario_k0(scenario)?;
        let name = self.model_name();
        match &self.nominal {
            Nominal::Generated(model) => run(scenario, estimator, model, name, &self.arm, k0),
            Nominal::NewtonEuler(model) => {
                run(scenario, estimator, model.as_ref(), name, &self.arm, k0)
            }
        }
    }

    /// Simulates the closed loop of `scenario` with `estimator` alone (see [`simulate`]).
    pub fn simulate(
        &self,
        scenario: &Scenario,
        estimator: EstimatorKind,
    ) -> Result<Vec<Row<3>>, ExperimentError> {
        let k0 = self.scenario_k0(scenario)?;
        match &self.nominal {
            Nominal::Generated(model) => simulate(scenario, estimator, model, &self.arm, k0),
            Nominal::NewtonEuler(model) => {
                simulate(scenario, estimator, model.as_ref(), &self.arm, k0)
            }
        }
    }

    /// [`Setup::k0`] as an error of the run.
    fn scenario_k0(&self, scenario: &Scenario) -> Result<f64, ExperimentError> {
        self.k0(scenario).map_err(|error| ExperimentError::Setup {
            scenario: scenario.name.clone(),
            message: format!("observer gain: {error}"),
        })
    }
}
