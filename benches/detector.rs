//! One detector cycle per estimator, one sample interval of the plant, and whole runs of the
//! shipped scenarios.
//!
//! Group `cycle`: ids `ESTIMATOR/ROBOT-MODEL`, one call of `DetectorCycle::step` after the
//! velocity sensor's reading is fed (velocity estimate, M, C, g, T of the nominal model at
//! (q, q̇̂), momentum residual, energy residual, controller eq. 24, observer input, the energy
//! threshold eq. 25), on the Table 1 arm (`elbow3r`, scenario `ideal`), the 6-joint `puma560`
//! (`puma560-pick`) and the 7-joint `panda7` (`panda7-pick`), with the generated model and the
//! generic Newton–Euler path side by side, the gains of each scenario. Group `plant`: one 1 ms
//! sample interval of the elbow arm's true plant (`free`, `pushed`). Group `simulation`: a
//! 13 s scenario's closed loop at 1 kHz (13 001 cycles, the RK4 plant, the recorded rows), ids
//! `ESTIMATOR/ROBOT-MODEL`; 13 s of real time over this time is the speed-up. Group `run`: the
//! same with the detection and identification that follow.

use std::hint::black_box;

use clap::ValueEnum as _;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use detector::choice::{EstimatorKind, ModelChoice};
use detector::experiment::{NominalModel, Setup};
use detector::robot::Robot;
use detector::scenario::Scenario;
use detector::simulation::{AppliedForce, ForceSchedule, ForceShape, Plant, State};
use detector::trajectory::{DesiredMotion, JointPath, JointReference, Trajectory};
use detector_core::control::{FeedbackLinearization, Reference};
use detector_core::cycle::DetectorCycle;
use detector_core::estimate::VelocityEstimator;
use detector_core::residual::{EnergyResidual, MomentumResidual};
use dynamics::generated::{Panda7, Puma560};
use dynamics::{Elbow3R, MassScaled, NewtonEuler};

/// Consecutive samples fed to the cycle (a power of two, cycled through with a mask).
const SAMPLES: usize = 1024;

/// The setup of the built-in `robot` with `model`.
fn setup<M: NominalModel<N>, const N: usize>(
    robot: &str,
    choice: ModelChoice,
    model: M,
) -> Setup<M, N> {
    let robot = Robot::resolve(robot, None).expect("built-in robot");
    Setup::new(&robot, choice, model, None).expect("built-in setup")
}

/// The Newton–Euler model of the built-in `robot`.
fn newton_euler<const N: usize>(robot: &str) -> NewtonEuler<N> {
    let robot = Robot::resolve(robot, None).expect("built-in robot");
    NewtonEuler::new(robot.description()).expect("the joint count")
}

/// Samples of `scenario`'s own motion, so the observer and residuals see what they see in a
/// run: the plant's (q, q̇) of a simulated run from t = 2 s and the desired joint motion at the
/// same instants.
fn samples<M: NominalModel<N>, const N: usize>(
    setup: &Setup<M, N>,
    scenario: &Scenario,
) -> Vec<(State<N>, Reference<N>)> {
    let outcome = setup
        .run(scenario, EstimatorKind::TrueVelocity)
        .expect("the scenario runs");
    let desired = match &scenario.trajectory {
        Trajectory::Joint(segments) => {
            let q0 = scenario.initial.q.as_ref().expect("a joint-space start");
            DesiredMotion::Joint(JointPath::new(q0.values(), segments).expect("a valid path"))
        }
        Trajectory::Cartesian(path) => DesiredMotion::Cartesian(JointReference::new(
            path.clone(),
            setup.kinematics().tip_inverse().expect("the elbow arm"),
            scenario.initial.branch.expect("a branch"),
        )),
    };
    outcome.rows[2000..2000 + SAMPLES]
        .iter()
        .map(|row| {
            let sample = desired
                .sample_near(row.t, &row.q_d)
                .expect("the path is regular");
            let reference = Reference {
                q: sample.q,
                qd: sample.qd,
                qdd: sample.qdd,
            };
            let state = State {
                q: row.q,
                qd: row.qd,
            };
            (state, reference)
        })
        .collect()
}

/// Times one cycle of each estimator on `model` with `scenario`'s gains, under the ids
/// `ESTIMATOR/label`.
fn bench_cycles<M: NominalModel<N>, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    model: &M,
    scenario: &Scenario,
    k0: f64,
    samples: &[(State<N>, Reference<N>)],
) {
    let joints = |values: &detector::scenario::JointValues| values.array::<N>().expect("N values");
    for &kind in EstimatorKind::value_variants() {
        let mut cycle = DetectorCycle::new(
            model.clone(),
            kind.estimator(k0).expect("positive gain"),
            EnergyResidual::new(scenario.residual.k_sigma).expect("positive gain"),
            MomentumResidual::new(joints(&scenario.residual.k_r)).expect("positive gains"),
            FeedbackLinearization::new(
                joints(&scenario.controller.kp),
                joints(&scenario.controller.kd),
            )
            .expect("non-negative gains"),
            scenario.detection.threshold,
        );
        let mut i = 0;
        group.bench_function(BenchmarkId::new(kind.to_string(), label), |b| {
            b.iter(|| {
                i = (i + 1) & (SAMPLES - 1);
                let (state, reference) = black_box(&samples[i]);
                cycle.estimator_mut().feed_velocity(&state.qd);
                cycle.step(&state.q, reference, black_box(1e-3))
            })
        });
    }
}

/// The cycles of one arm: `robot` in `scenario`, its generated model and Newton–Euler.
fn bench_arm<G: NominalModel<N>, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    robot: &str,
    scenario: &str,
    generated: G,
) {
    let scenario = Scenario::load(scenario).expect("built-in scenario");
    let setup = setup(robot, ModelChoice::Generated, generated);
    let samples = samples(&setup, &scenario);
    let k0 = setup.k0(&scenario).expect("observer gain");
    let newton_euler = newton_euler::<N>(robot);
    let generated_label = format!("{robot}-generated");
    let newton_euler_label = format!("{robot}-newton-euler");
    bench_cycles(
        group,
        &generated_label,
        setup.model(),
        &scenario,
        k0,
        &samples,
    );
    bench_cycles(
        group,
        &newton_euler_label,
        &newton_euler,
        &scenario,
        k0,
        &samples,
    );
}

fn cycle(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle");
    bench_arm(&mut group, "elbow3r", "ideal", Elbow3R);
    bench_arm(&mut group, "puma560", "puma560-pick", Puma560);
    bench_arm(&mut group, "panda7", "panda7-pick", Panda7);
    group.finish();
}

/// Times `scenario` on `setup` with `kind`, closed loop alone (`simulation`) or the whole run.
fn bench_run<M: NominalModel<N>, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    setup: &Setup<M, N>,
    scenario: &Scenario,
    kind: EstimatorKind,
    whole_run: bool,
) {
    let label = format!("{}-{}", setup.robot().name(), setup.model_name());
    group.bench_function(BenchmarkId::new(kind.to_string(), label), |b| {
        b.iter(|| {
            let scenario = black_box(scenario);
            if whole_run {
                setup.run(scenario, kind).map(|outcome| outcome.rows.len())
            } else {
                setup.simulate(scenario, kind).map(|rows| rows.len())
            }
            .expect("the scenario runs")
        })
    });
}

/// The 13 s `ideal` scenario on the elbow arm with both models and both estimators, and the
/// 13 s pick-and-place of the 6- and 7-joint arms with the generated model and the observer:
/// closed loop alone (group `simulation`) and the whole run with detection and identification
/// (group `run`).
fn simulation(c: &mut Criterion) {
    let ideal = Scenario::load("ideal").expect("built-in");
    let puma_pick = Scenario::load("puma560-pick").expect("built-in");
    let panda_pick = Scenario::load("panda7-pick").expect("built-in");
    let elbow_generated = setup("elbow3r", ModelChoice::Generated, Elbow3R);
    let elbow_newton_euler = setup(
        "elbow3r",
        ModelChoice::NewtonEuler,
        newton_euler::<3>("elbow3r"),
    );
    let puma = setup("puma560", ModelChoice::Generated, Puma560);
    let panda = setup("panda7", ModelChoice::Generated, Panda7);
    for (name, whole_run) in [("simulation", false), ("run", true)] {
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        for kind in [EstimatorKind::Observer, EstimatorKind::FiniteDifference] {
            bench_run(&mut group, &elbow_generated, &ideal, kind, whole_run);
            bench_run(&mut group, &elbow_newton_euler, &ideal, kind, whole_run);
        }
        let observer = EstimatorKind::Observer;
        bench_run(&mut group, &puma, &puma_pick, observer, whole_run);
        bench_run(&mut group, &panda, &panda_pick, observer, whole_run);
        group.finish();
    }
}

/// One sample interval of the elbow arm's true plant (`plant_substeps` RK4 steps of the +5 %
/// plant, 4 stages each) without and with a force at the end effector, from states of the
/// `ideal` run.
fn plant(c: &mut Criterion) {
    let scenario = Scenario::load("ideal").expect("built-in");
    let setup = setup("elbow3r", ModelChoice::Generated, Elbow3R);
    let samples = samples(&setup, &scenario);
    let timing = scenario.timing();
    let model = MassScaled::new(Elbow3R, 1.05).expect("positive scale");
    let tip = setup.robot().tip_frame();
    // The elbow arm's closed-form end effector: cloning it does not allocate.
    let tip = setup.point(tip, [0.0; 3]).expect("the end effector");
    let push = |force: [f64; 3]| {
        ForceSchedule::new(vec![AppliedForce {
            name: "push".into(),
            shape: ForceShape::Pulse,
            start: 0.0,
            end: 1.0,
            force: Some(force),
            rate: None,
            link: None,
            point: None,
        }])
        .expect("valid force")
    };
    let mut group = c.benchmark_group("plant");
    for (label, forces) in [
        ("free", push([0.0; 3])),
        ("pushed", push([-30.0, 0.0, 0.0])),
    ] {
        let mut i = 0;
        group.bench_function(label, |b| {
            b.iter(|| {
                i = (i + 1) & (SAMPLES - 1);
                let (state, _) = &samples[i];
                let mut plant = Plant::new(model.clone(), tip.clone(), *state);
                plant
                    .advance(
                        &forces,
                        black_box(&[1.0, -2.0, 0.5]),
                        0.5,
                        0.5 + timing.dt(),
                        timing.plant_substeps,
                    )
                    .expect("positive definite");
                *plant.state()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, cycle, plant, simulation);
criterion_main!(benches);
