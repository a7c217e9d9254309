//! One detector cycle per estimator (DESIGN §6) and whole runs of the paper's experiment.
//!
//! Group `cycle`: ids `ESTIMATOR/MODEL`, one call of `DetectorCycle::step` (velocity estimate,
//! M, C, g, T of the nominal model at (q, q̇̂), momentum residual, energy residual, controller
//! eq. 24, observer input), with the generated model and the generic Newton–Euler path side by
//! side. Group `simulation`: the 13 s `ideal` scenario at 1 kHz (13 001 cycles plus the RK4
//! plant), ids `ESTIMATOR/MODEL`; 13 s of real time over this time is the speed-up.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use detector::control::{FeedbackLinearization, Reference};
use detector::cycle::DetectorCycle;
use detector::estimate::{Estimator, EstimatorKind, Measurement};
use detector::experiment::{ModelChoice, Setup};
use detector::residual::{EnergyResidual, MomentumResidual};
use detector::scenario::Scenario;
use detector::trajectory::JointReference;
use dynamics::{DynamicsModel, Elbow3R, NewtonEuler, robots};

/// Consecutive samples fed to the cycle (a power of two, cycled through with a mask).
const SAMPLES: usize = 1024;

/// Samples of the `ideal` scenario's own motion, so the observer and residuals see what they
/// see in a run: the plant's (q, q̇) of a simulated run from t = 2 s (the circle of phase B, with
/// push B1) and the desired joint motion at the same instants.
fn samples(setup: &Setup, scenario: &Scenario) -> Vec<(Measurement<3>, Reference<3>)> {
    let outcome = setup
        .run(scenario, EstimatorKind::TrueVelocity)
        .expect("the scenario runs");
    let reference = JointReference::new(
        scenario.trajectory.clone(),
        *setup.arm(),
        scenario.initial.branch,
    );
    outcome.rows[2000..2000 + SAMPLES]
        .iter()
        .map(|row| {
            let desired = reference.sample(row.t).expect("the path is regular");
            let reference = Reference {
                q: desired.q,
                qd: desired.qd,
                qdd: desired.qdd,
            };
            (
                Measurement {
                    q: row.q,
                    qd_true: row.qd,
                },
                reference,
            )
        })
        .collect()
}

/// Times one cycle of each estimator on `model` under the ids `ESTIMATOR/label`.
fn bench_cycles<M: DynamicsModel<3> + Clone>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    model: &M,
    samples: &[(Measurement<3>, Reference<3>)],
) {
    for kind in EstimatorKind::ALL {
        let mut cycle = DetectorCycle::new(
            model.clone(),
            Estimator::new(kind, 103.5).expect("positive gain"),
            EnergyResidual::new(50.0).expect("positive gain"),
            MomentumResidual::new([50.0; 3]).expect("positive gains"),
            FeedbackLinearization::new([70.0; 3], [70.0; 3]).expect("non-negative gains"),
            8.0,
        );
        let mut i = 0;
        group.bench_function(BenchmarkId::new(kind.name(), label), |b| {
            b.iter(|| {
                i = (i + 1) & (SAMPLES - 1);
                let (measurement, reference) = black_box(&samples[i]);
                cycle.step(measurement, reference, black_box(1e-3))
            })
        });
    }
}

fn cycle(c: &mut Criterion) {
    let scenario = Scenario::load("ideal").expect("built-in");
    let samples = samples(
        &Setup::new(ModelChoice::Generated).expect("built-in arm"),
        &scenario,
    );
    let description = robots::builtin("elbow3r").expect("built-in");
    let newton_euler = NewtonEuler::<3>::new(&description).expect("three joints");
    let mut group = c.benchmark_group("cycle");
    bench_cycles(&mut group, "generated", &Elbow3R, &samples);
    bench_cycles(&mut group, "newton-euler", &newton_euler, &samples);
    group.finish();
}

fn simulation(c: &mut Criterion) {
    let scenario = Scenario::load("ideal").expect("built-in");
    let mut group = c.benchmark_group("simulation");
    group.sample_size(10);
    for choice in [ModelChoice::Generated, ModelChoice::NewtonEuler] {
        let setup = Setup::new(choice).expect("built-in arm");
        for kind in [EstimatorKind::Observer, EstimatorKind::FiniteDifference] {
            group.bench_function(BenchmarkId::new(kind.name(), choice.name()), |b| {
                b.iter(|| {
                    setup
                        .run(black_box(&scenario), kind)
                        .expect("the scenario runs")
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, cycle, simulation);
criterion_main!(benches);
