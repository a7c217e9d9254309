//! One scenario's closed loop (the paper's Fig. 1): plant, contact points, encoders, the
//! core's detector cycle and the desired motion, built once and simulated under any forces,
//! encoders and collision detector.

use super::ExperimentError;
use super::setup::{NominalModel, Setup};
use crate::choice::EstimatorKind;
use crate::scenario::{JointValues, Scenario};
use crate::sensor::{Encoders, SensorSection};
use crate::simulation::{Contacts, ForceSchedule, Plant, Row, State, simulate};
use crate::trajectory::{DesiredMotion, JointPath, JointReference, Trajectory};
use detector_core::collision::{Arming, Detector, EnergyThreshold};
use detector_core::control::{FeedbackLinearization, Reference};
use detector_core::cycle::DetectorCycle;
use detector_core::residual::{EnergyResidual, MomentumResidual};
use dynamics::friction::JointFriction;
use dynamics::number::Short;
use dynamics::{DynamicsModel, NewtonEuler};

/// The largest h·k/λ the plant's RK4 steps take, for a step h \[s\], a friction slope k
/// \[N·m·s/rad\] and an inertia λ \[kg·m²\] about the joint: within RK4's stability interval on
/// the real axis (2.78), with a margin.
const RK4_STIFFNESS_LIMIT: f64 = 2.5;

/// The plant's joint friction: the robot description's, with what `[plant.friction]` gives
/// instead, steep enough to integrate: the steepest slope of τ_F(q̇), F_v + F_c/ε, over the
/// smallest inertia the arm presents (2λ₁, the smallest eigenvalue of M over its joint space),
/// times the RK4 step, within [`RK4_STIFFNESS_LIMIT`].
fn plant_friction<M: NominalModel<N>, const N: usize>(
    setup: &Setup<M, N>,
    scenario: &Scenario,
) -> Result<[JointFriction; N], String> {
    let description = setup.robot().description();
    let mut friction: [JointFriction; N] = std::array::from_fn(|i| description.joints[i].friction);
    let given = &scenario.plant.friction;
    for (key, values, set) in [
        (
            "plant.friction.viscous",
            &given.viscous,
            (|f: &mut JointFriction, x| f.viscous = x) as fn(&mut JointFriction, f64),
        ),
        ("plant.friction.coulomb", &given.coulomb, |f, x| {
            f.coulomb = x
        }),
        ("plant.friction.width", &given.width, |f, x| f.width = x),
    ] {
        if let Some(values) = values {
            let values: [f64; N] = values.array().ok_or_else(|| {
                format!(
                    "`{key}`: {} values for an arm of {N} joints",
                    values.values().len()
                )
            })?;
            for (f, x) in friction.iter_mut().zip(values) {
                set(f, x);
            }
        }
    }
    let timing = scenario.timing();
    let step = timing.dt() / f64::from(timing.plant_substeps.max(1));
    let inertia = 2.0 * setup.bounds().lambda1.value;
    for (i, f) in friction.iter().enumerate() {
        let slope = f.viscous + f.coulomb / f.width;
        let stiffness = step * slope / inertia;
        if stiffness > RK4_STIFFNESS_LIMIT {
            let substeps =
                (f64::from(timing.plant_substeps.max(1)) * stiffness / RK4_STIFFNESS_LIMIT).ceil();
            return Err(format!(
                "`plant.friction`: joint {}'s friction changes by up to {} N·m per rad/s, too steep for the plant's RK4 steps of {} s on an arm whose smallest inertia is {} kg·m²: raise `plant_substeps` to at least {} or widen `plant.friction.width`",
                i + 1,
                Short::of(slope),
                Short::of(step),
                Short::of(inertia),
                Short::of(substeps)
            ));
        }
    }
    Ok(friction)
}

/// The true arm's dynamics: the nominal model itself where the plant is exactly the nominal
/// arm (no mass scaling, the description's friction), so that a generated model simulates
/// itself; otherwise the generic path on the plant's own description (its masses scaled, its
/// friction the plant's).
#[derive(Debug, Clone)]
enum PlantModel<M, const N: usize> {
    Nominal(M),
    Own(NewtonEuler<N>),
}

impl<M: NominalModel<N>, const N: usize> PlantModel<M, N> {
    fn new(
        setup: &Setup<M, N>,
        mass_scale: f64,
        friction: [JointFriction; N],
    ) -> Result<Self, String> {
        let description = setup.robot().description();
        let nominal_friction = description.joints.iter().map(|joint| joint.friction);
        if mass_scale == 1.0 && nominal_friction.eq(friction) {
            return Ok(PlantModel::Nominal(setup.model().clone()));
        }
        let mut own = description
            .with_mass_scale(mass_scale)
            .map_err(|error| error.to_string())?;
        for (joint, friction) in own.joints.iter_mut().zip(friction) {
            joint.friction = friction;
        }
        NewtonEuler::new(&own)
            .map(PlantModel::Own)
            .map_err(|error| error.to_string())
    }
}

/// One scenario's closed loop (plant, contacts, encoders, detector cycle, desired motion),
/// built once and simulated under any forces, encoders and collision detector.
pub(super) struct ClosedLoop<'a, M, const N: usize> {
    scenario: &'a Scenario,
    estimator: EstimatorKind,
    model: &'a M,
    plant_model: PlantModel<M, N>,
    contacts: Contacts<N>,
    k0: f64,
    q0: [f64; N],
    qd0: [f64; N],
    desired: DesiredMotion<N>,
    energy: EnergyResidual<N>,
    momentum: MomentumResidual<N>,
    controller: FeedbackLinearization<N>,
    arming: Arming,
}

impl<'a, M: NominalModel<N>, const N: usize> ClosedLoop<'a, M, N> {
    pub(super) fn new(
        setup: &'a Setup<M, N>,
        scenario: &'a Scenario,
        estimator: EstimatorKind,
        k0: f64,
    ) -> Result<Self, ExperimentError> {
        let setup_error = |message: String| ExperimentError::Setup {
            scenario: scenario.source.clone(),
            message,
        };
        let joints = |key: &str, values: &JointValues| -> Result<[f64; N], ExperimentError> {
            values.array().ok_or_else(|| {
                setup_error(format!(
                    "`{key}`: {} values for an arm of {N} joints",
                    values.values().len()
                ))
            })
        };
        let initial = &scenario.initial;
        let tip_inverse = setup.kinematics().tip_inverse();
        let (q0, branch) = match (&initial.q, &initial.position, tip_inverse) {
            (Some(q), _, _) => (joints("initial.q", q)?, None),
            (None, Some(position), Some(tip_inverse)) => {
                let branch = initial.branch.ok_or_else(|| {
                    setup_error("`initial.branch`: missing with `initial.position`".into())
                })?;
                let q = tip_inverse.inverse(position, branch).map_err(|error| {
                    ExperimentError::InitialPosition {
                        scenario: scenario.source.clone(),
                        error,
                    }
                })?;
                (q, Some(branch))
            }
            (None, _, _) => {
                return Err(setup_error(
                    "`initial`: give `initial.q` (or, for the elbow arm, `initial.position` and `initial.branch`)".into(),
                ));
            }
        };
        let qd0 = match &initial.velocity {
            Some(velocity) => joints("initial.velocity", velocity)?,
            None => [0.0; N],
        };
        let desired = match &scenario.trajectory {
            Trajectory::Joint(segments) => DesiredMotion::Joint(
                JointPath::new(&q0, segments)
                    .map_err(|error| setup_error(format!("`trajectory`: {error}")))?,
            ),
            Trajectory::Cartesian(path) => {
                let Some(tip_inverse) = tip_inverse else {
                    return Err(setup_error(format!(
                        "`trajectory`: a Cartesian path needs the elbow arm, and robot `{}` is not one",
                        setup.robot().name()
                    )));
                };
                // The branch of q(0) when the scenario gives q(0) itself.
                let branch = match branch {
                    Some(branch) => branch,
                    None => tip_inverse.branch(&q0).map_err(|error| {
                        setup_error(format!(
                            "`initial.q`: no inverse-kinematics branch for the Cartesian path: {error}"
                        ))
                    })?,
                };
                // The loop maps the path to the joint space at every sample and stops with the
                // time of the first point out of reach or too close to a singularity.
                DesiredMotion::Cartesian(JointReference::new(path.clone(), tip_inverse, branch))
            }
        };
        let tip = setup.robot().tip_frame();
        let tip_point = setup
            .point(tip, [0.0; 3])
            .ok_or_else(|| setup_error(format!("frame `{tip}`: not a frame of a moving link")))?;
        let force_points = scenario
            .force
            .iter()
            .enumerate()
            .map(|(i, force)| {
                let frame = force.link.as_deref().unwrap_or(tip);
                setup
                    .point(frame, force.point.unwrap_or([0.0; 3]))
                    .ok_or_else(|| {
                        setup_error(format!(
                            "`force[{i}].link` = {frame:?}: not a frame of a moving link of robot `{}`",
                            setup.robot().name()
                        ))
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let plant_friction = plant_friction(setup, scenario).map_err(setup_error)?;
        Ok(ClosedLoop {
            scenario,
            estimator,
            model: setup.model(),
            plant_model: PlantModel::new(setup, scenario.plant.mass_scale, plant_friction)
                .map_err(setup_error)?,
            contacts: Contacts::new(tip_point, force_points),
            k0,
            q0,
            qd0,
            desired,
            energy: EnergyResidual::new(scenario.residual.k_sigma)
                .map_err(|error| setup_error(error.to_string()))?,
            momentum: MomentumResidual::new(joints("residual.k_r", &scenario.residual.k_r)?)
                .map_err(|error| setup_error(error.to_string()))?,
            controller: FeedbackLinearization::new(
                joints("controller.kp", &scenario.controller.kp)?,
                joints("controller.kd", &scenario.controller.kd)?,
            )
            .map_err(|error| setup_error(error.to_string()))?
            .compensating_friction(scenario.controller.compensate_friction),
            arming: Arming::new(scenario.detection.arming_delay)
                .map_err(|error| setup_error(error.to_string()))?,
        })
    }

    /// The scenario it runs.
    pub(super) fn scenario(&self) -> &'a Scenario {
        self.scenario
    }

    pub(super) fn setup_error(&self, message: String) -> ExperimentError {
        ExperimentError::Setup {
            scenario: self.scenario.source.clone(),
            message,
        }
    }

    /// Where the forces act.
    pub(super) fn contacts(&self) -> &Contacts<N> {
        &self.contacts
    }

    /// One run from the initial state under `forces`, read by encoders as `sensor` describes,
    /// with `detector`.
    pub(super) fn simulate(
        &self,
        forces: &ForceSchedule,
        sensor: &SensorSection,
        detector: Detector<N>,
    ) -> Result<Vec<Row<N>>, ExperimentError> {
        match &self.plant_model {
            PlantModel::Nominal(model) => {
                self.simulate_with(model.clone(), forces, sensor, detector)
            }
            PlantModel::Own(model) => self.simulate_with(model.clone(), forces, sensor, detector),
        }
    }

    /// [`Self::simulate`] with the true arm's dynamics `plant_model`.
    fn simulate_with<P: DynamicsModel<N>>(
        &self,
        plant_model: P,
        forces: &ForceSchedule,
        sensor: &SensorSection,
        detector: Detector<N>,
    ) -> Result<Vec<Row<N>>, ExperimentError> {
        let scenario = self.scenario;
        let initial = State {
            q: self.q0,
            qd: self.qd0,
        };
        let mut plant = Plant::new(plant_model, self.contacts.clone(), initial);
        let estimator = self
            .estimator
            .estimator(self.k0)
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
        // Each Cartesian q_d taken within π of the previous one (of q(0) first): continuous
        // where a joint of the path crosses ±π.
        let mut previous = self.q0;
        let desired = |t: f64| {
            self.desired.sample_near(t, &previous).map(|s| {
                previous = s.q;
                Reference {
                    q: s.q,
                    qd: s.qd,
                    qdd: s.qdd,
                }
            })
        };
        simulate(
            &mut plant,
            &mut cycle,
            &mut encoders,
            forces,
            desired,
            &scenario.timing(),
        )
        .map_err(|error| ExperimentError::Simulation {
            scenario: scenario.source.clone(),
            estimator: self.estimator,
            error,
        })
    }

    /// The paper's detector, Π(σ) of eq. 25 with the scenario's threshold ρ.
    pub(super) fn energy_detector(&self) -> Detector<N> {
        Detector::Energy(EnergyThreshold {
            threshold: self.scenario.detection.threshold,
        })
    }

    pub(super) fn forces(&self) -> Result<ForceSchedule, ExperimentError> {
        self.scenario
            .forces()
            .map_err(|error| self.setup_error(error.to_string()))
    }
}
