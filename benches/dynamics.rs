//! Generated vs generic dynamics of the Table 1 arm (DESIGN §6): criterion group `elbow3r`,
//! ids `QUANTITY/MODEL` so that the two paths sit side by side in one report.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use dynamics::{DynamicsModel, NewtonEuler, robots};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pre-generated states (a power of two, cycled through with a mask).
const STATES: usize = 64;

/// Seeded random states of the arm: q ∈ [−π, π] rad, q̇ ∈ [−4, 4] rad/s (v_max of §4).
fn states() -> Vec<([f64; 3], [f64; 3])> {
    let mut rng = ChaCha8Rng::seed_from_u64(2023);
    let pi = std::f64::consts::PI;
    (0..STATES)
        .map(|_| {
            let q = std::array::from_fn(|_| rng.random_range(-pi..pi));
            let qd = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
            (q, qd)
        })
        .collect()
}

/// Times M, C, g, T, β and the fused M, C, g, T of `model` under the ids `QUANTITY/label`.
fn bench_model(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    model: &impl DynamicsModel<3>,
    states: &[([f64; 3], [f64; 3])],
) {
    let state = |i: &mut usize| {
        *i = (*i + 1) & (STATES - 1);
        black_box(&states[*i])
    };
    let mut i = 0;
    group.bench_function(BenchmarkId::new("M", label), |b| {
        b.iter(|| model.mass_matrix(&state(&mut i).0))
    });
    group.bench_function(BenchmarkId::new("C", label), |b| {
        b.iter(|| {
            let (q, qd) = state(&mut i);
            model.coriolis_matrix(q, qd)
        })
    });
    group.bench_function(BenchmarkId::new("g", label), |b| {
        b.iter(|| model.gravity(&state(&mut i).0))
    });
    group.bench_function(BenchmarkId::new("T", label), |b| {
        b.iter(|| {
            let (q, qd) = state(&mut i);
            model.kinetic_energy(q, qd)
        })
    });
    group.bench_function(BenchmarkId::new("beta", label), |b| {
        b.iter(|| {
            let (q, qd) = state(&mut i);
            model.beta(q, qd)
        })
    });
    group.bench_function(BenchmarkId::new("mcgt", label), |b| {
        b.iter(|| {
            let (q, qd) = state(&mut i);
            model.mcgt(q, qd)
        })
    });
}

fn elbow3r(c: &mut Criterion) {
    let robot = robots::builtin("elbow3r").expect("built-in elbow3r");
    let newton_euler = NewtonEuler::<3>::new(&robot).expect("three joints");
    let states = states();
    let mut group = c.benchmark_group("elbow3r");
    bench_model(&mut group, "generated", &dynamics::Elbow3R, &states);
    bench_model(&mut group, "newton-euler", &newton_euler, &states);
    group.finish();
}

criterion_group!(benches, elbow3r);
criterion_main!(benches);
