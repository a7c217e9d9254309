//! The generator's own time, as a build script runs it: group `generate`, one id per built-in
//! robot, `dynamics_gen::generate_source` (derivation, simplification, the choice of forms,
//! emission) on the compiled-in description.
//!
//! With Cargo's default profiles a build script and its dependencies are compiled at
//! opt-level 0, so the root `Cargo.toml` compiles `dynamics-gen` and the crates only it uses
//! (big integers, syn, quote, prettyplease, toml, roxmltree) at opt-level 0 with debug
//! assertions in the `bench` profile too: these figures are the ones a user's `cargo build`
//! sees. With `[profile.dev.build-override] opt-level = 3` in the user's manifest the
//! generator runs several times faster (docs/performance.md has both).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use dynamics::robots;

fn generate(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    // About a second per robot and call: few samples, enough to see the spread.
    group.sample_size(10);
    for builtin in robots::BUILTIN {
        let description = builtin
            .description()
            .expect("built-in descriptions are valid");
        let label = builtin.file();
        group.bench_function(BenchmarkId::from_parameter(builtin.name), |b| {
            b.iter(|| dynamics_gen::generate_source(&description, &label).expect("generates"))
        });
    }
    group.finish();
}

criterion_group!(benches, generate);
criterion_main!(benches);
