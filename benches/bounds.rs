//! The observer-gain bounds of the Table 1 arm over its joint space (paper eqs. 3, 5, 23),
//! which every `detector run` computes once.
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use detector::bounds::{DEFAULT_GRID_POINTS, JointSpace, observer_bounds};
use dynamics::{Elbow3R, NewtonEuler, robots};

fn bounds(c: &mut Criterion) {
    let description = robots::builtin("elbow3r").expect("built-in elbow3r");
    let model = NewtonEuler::<3>::new(&description).expect("a 3-joint arm");
    let space = JointSpace::<3>::revolute(DEFAULT_GRID_POINTS).expect("valid space");
    let mut group = c.benchmark_group("bounds");
    group.sample_size(10);
    group.bench_function("observer_bounds/newton-euler", |b| {
        b.iter(|| observer_bounds(black_box(&model), black_box(&space)))
    });
    group.bench_function("observer_bounds/generated", |b| {
        b.iter(|| observer_bounds(black_box(&Elbow3R), black_box(&space)))
    });
    group.finish();
}

criterion_group!(benches, bounds);
criterion_main!(benches);
