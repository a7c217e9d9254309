//! The fixed cost of the generated models' trigonometry: criterion group `trig`, one id per
//! batch width of `dynamics::trig` (`sin_cos/1`, `sin_cos2/2`, `sin_cos4/4`, and the pair a
//! 5- or 6-angle model calls, `sin_cos4+sin_cos2/6`), beside `std`'s `f64::sin_cos` (`std/1`).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use dynamics::trig;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pre-generated angles (a power of two, cycled through with a mask).
const STATES: usize = 64;

fn bench_trig(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(2023);
    let pi = std::f64::consts::PI;
    let angles: Vec<[f64; 6]> = (0..STATES)
        .map(|_| std::array::from_fn(|_| rng.random_range(-pi..pi)))
        .collect();
    let mut i = 0;
    let mut next = || {
        i = (i + 1) & (STATES - 1);
        black_box(&angles[i])
    };
    let mut group = c.benchmark_group("trig");
    group.bench_function(BenchmarkId::new("std", 1), |b| {
        b.iter(|| next()[0].sin_cos())
    });
    group.bench_function(BenchmarkId::new("sin_cos", 1), |b| {
        b.iter(|| trig::sin_cos(next()[0]))
    });
    group.bench_function(BenchmarkId::new("sin_cos2", 2), |b| {
        b.iter(|| {
            let x = next();
            trig::sin_cos2([x[0], x[1]])
        })
    });
    group.bench_function(BenchmarkId::new("sin_cos4", 4), |b| {
        b.iter(|| {
            let x = next();
            trig::sin_cos4([x[0], x[1], x[2], x[3]])
        })
    });
    group.bench_function(BenchmarkId::new("sin_cos4+sin_cos2", 6), |b| {
        b.iter(|| {
            let x = next();
            (
                trig::sin_cos4([x[0], x[1], x[2], x[3]]),
                trig::sin_cos2([x[4], x[5]]),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench_trig);
criterion_main!(benches);
