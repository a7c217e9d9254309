//! A log replayed through the detector, and what the joints' friction costs a detector cycle.
//!
//! Group `replay`: ids `ROBOT-MODEL`, one whole `detector::replay::replay` of a 13 s, 1 kHz log
//! held in memory (13 001 rows of the 7-joint `panda7-pick` run, as `detector run --log` writes
//! them): parsing each row, the core's `Monitor` (observer, residuals, combined detector) and
//! formatting the time series row (to a sink), with the generated model and the generic
//! Newton–Euler path. 13 s of log over this time is the speed-up over real time.
//!
//! Group `friction`: ids `ROBOT-MODEL/observe` for one `Monitor::observe` (one sample: the
//! estimate, M, C, g, T and the friction at (q, q̇̂), both residuals, the detector, the
//! observer's input) and `ROBOT-MODEL/friction` for the friction τ̂_F(q̇̂) alone, on arms with
//! friction and armature: the generated `scara`, the Panda that `examples/controller-loop`
//! generates from its URDF with friction and armature, and the Newton–Euler path of the
//! recorded Panda (`detector/tests/data/logs/panda7.toml`, the same drives). A frictionless
//! model's friction is a constant zero, so the second over the first is what friction adds to
//! a cycle.

use std::hint::black_box;
use std::path::Path;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use detector::choice::{EstimatorKind, ModelChoice};
use detector::experiment::Setup;
use detector::log::{LogReader, write_rows};
use detector::replay::{ThresholdFile, replay};
use detector::robot::Robot;
use detector::scenario::Scenario;
use detector_core::monitor::Monitor;
use detector_core::residual::{EnergyResidual, MomentumResidual};
use dynamics::generated::{Panda7, Scara};
use dynamics::{DynamicsModel, NewtonEuler};

/// The `panda7-pick` run as a log, and the settings and thresholds it detected with.
fn panda_log(setup: &Setup<Panda7, 7>) -> (Vec<u8>, ThresholdFile) {
    let scenario = Scenario::load("panda7-pick").expect("built-in");
    let run = setup
        .run(&scenario, EstimatorKind::Observer)
        .expect("the scenario runs");
    let mut log = Vec::new();
    write_rows(&run.rows, false, &mut log).expect("written to memory");
    (log, ThresholdFile::of_run(&run))
}

/// Times a whole replay of `log` on `model` under the id `label`.
fn bench_replay<M: DynamicsModel<7> + Clone>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    model: &M,
    log: &[u8],
    thresholds: &ThresholdFile,
) {
    group.bench_function(label, |b| {
        b.iter(|| {
            let mut reader = LogReader::<_, 7>::new(black_box(log), "panda7-pick.csv")
                .expect("the log's header");
            replay(model.clone(), &mut reader, thresholds, &mut std::io::sink())
                .expect("replays")
                .samples
        })
    });
}

fn replays(c: &mut Criterion) {
    let robot = Robot::resolve("panda7", None).expect("built-in");
    let setup = Setup::new(&robot, ModelChoice::Generated, Panda7, None).expect("setup");
    let (log, thresholds) = panda_log(&setup);
    let newton_euler = NewtonEuler::<7>::new(robot.description()).expect("7 joints");
    let mut group = c.benchmark_group("replay");
    group.sample_size(20);
    bench_replay(&mut group, "panda7-generated", &Panda7, &log, &thresholds);
    bench_replay(
        &mut group,
        "panda7-newton-euler",
        &newton_euler,
        &log,
        &thresholds,
    );
    group.finish();
}

/// Times one `Monitor::observe` and one friction call of `model` under `label`, over 1024
/// samples of a smooth motion through zero velocity (the band of the smoothed sign included).
fn bench_friction<M: DynamicsModel<N> + Clone, const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    model: &M,
) {
    const SAMPLES: usize = 1024;
    let samples: Vec<([f64; N], [f64; N])> = (0..SAMPLES)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let q = std::array::from_fn(|i| 0.3 + 0.4 * (t * (1.0 + i as f64 * 0.3)).sin());
            (q, model.gravity(&q))
        })
        .collect();
    let mut monitor = Monitor::new(
        model.clone(),
        EstimatorKind::Observer
            .estimator::<N>(50.0)
            .expect("positive gain"),
        EnergyResidual::new(50.0).expect("positive gain"),
        MomentumResidual::new([50.0; N]).expect("positive gains"),
        1.0,
    );
    let mut i = 0;
    group.bench_function(BenchmarkId::new(label, "observe"), |b| {
        b.iter(|| {
            i = (i + 1) & (SAMPLES - 1);
            let (q, tau) = black_box(&samples[i]);
            monitor
                .observe(q, tau, black_box(1e-3))
                .expect("positive definite")
        })
    });
    let velocities: Vec<[f64; N]> = (0..SAMPLES)
        .map(|k| std::array::from_fn(|i| 0.05 * ((k as f64) * 0.01 + i as f64).sin()))
        .collect();
    group.bench_function(BenchmarkId::new(label, "friction"), |b| {
        b.iter(|| {
            i = (i + 1) & (SAMPLES - 1);
            model.friction(black_box(&velocities[i]))
        })
    });
}

fn friction(c: &mut Criterion) {
    let logged_panda =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("detector/tests/data/logs/panda7.toml");
    let description =
        dynamics::description::RobotDescription::load(logged_panda).expect("the recorded Panda");
    assert!(description.has_drives());
    let panda = NewtonEuler::<7>::new(&description).expect("7 joints");
    let mut group = c.benchmark_group("friction");
    bench_friction(&mut group, "scara-generated", &Scara);
    bench_friction(
        &mut group,
        "panda7-drives-generated",
        &controller_loop::panda::Panda,
    );
    bench_friction(&mut group, "panda7-drives-newton-euler", &panda);
    group.finish();
}

criterion_group!(benches, replays, friction);
criterion_main!(benches);
