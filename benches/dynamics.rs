//! Generated vs generic dynamics of the Table 1 arm (DESIGN §6).
use criterion::{Criterion, criterion_group, criterion_main};

fn elbow3r(_c: &mut Criterion) {}

criterion_group!(benches, elbow3r);
criterion_main!(benches);
