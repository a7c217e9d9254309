//! Generated vs generic dynamics of every built-in arm with a benchmark: criterion groups
//! `elbow3r` (the Table 1 arm), `puma560` (6 joints), `panda7` (7 joints, full inertia
//! tensors) and `panda7_urdf` (the same arm from its URDF, in the file's frames), ids
//! `QUANTITY/MODEL` so that the generated model and `NewtonEuler<N>` sit side by side in one
//! report. Quantities: M, C, g, T, C q̇ + g (`nle`), τ (`tau`), β, the fused M, C, g, T of one
//! state (`mcgt`, the work of one detector cycle), M⁻¹ (`minv`), the forward dynamics q̈
//! (`fd`), and the derivatives of the inverse (`did`: ∂τ/∂q, ∂τ/∂q̇) and forward dynamics
//! (`dfd`: ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹).

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use dynamics::generated::{Panda7, Panda7Urdf, Puma560};
use dynamics::{DynamicsModel, Elbow3R, NewtonEuler, robots};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pre-generated states (a power of two, cycled through with a mask).
const STATES: usize = 64;

/// One state: q ∈ [−π, π] rad, q̇ ∈ [−4, 4] rad/s (the paper's v_max), q̈ ∈ [−4, 4] rad/s².
type State<const N: usize> = ([f64; N], [f64; N], [f64; N]);

/// Seeded random states.
fn states<const N: usize>() -> Vec<State<N>> {
    let mut rng = ChaCha8Rng::seed_from_u64(2023);
    let pi = std::f64::consts::PI;
    (0..STATES)
        .map(|_| {
            let q = std::array::from_fn(|_| rng.random_range(-pi..pi));
            let qd = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
            let qdd = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
            (q, qd, qdd)
        })
        .collect()
}

/// Keeps `value` observable without moving it: criterion's `b.iter` black-boxes a returned
/// value by moving it, which copies a matrix right after the stores that wrote it.
#[inline(always)]
fn keep<T>(value: &T) {
    black_box(value);
}

/// A quantity timed.
#[derive(Clone, Copy)]
enum Quantity {
    M,
    C,
    G,
    T,
    Nle,
    Tau,
    Beta,
    Mcgt,
    Minv,
    Fd,
    Did,
    Dfd,
}

impl Quantity {
    const ALL: [Quantity; 12] = [
        Quantity::M,
        Quantity::C,
        Quantity::G,
        Quantity::T,
        Quantity::Nle,
        Quantity::Tau,
        Quantity::Beta,
        Quantity::Mcgt,
        Quantity::Minv,
        Quantity::Fd,
        Quantity::Did,
        Quantity::Dfd,
    ];

    /// The first part of its benchmark ids.
    fn id(self) -> &'static str {
        match self {
            Quantity::M => "M",
            Quantity::C => "C",
            Quantity::G => "g",
            Quantity::T => "T",
            Quantity::Nle => "nle",
            Quantity::Tau => "tau",
            Quantity::Beta => "beta",
            Quantity::Mcgt => "mcgt",
            Quantity::Minv => "minv",
            Quantity::Fd => "fd",
            Quantity::Did => "did",
            Quantity::Dfd => "dfd",
        }
    }
}

/// Times `quantity` of `model` under the id `quantity/label`.
fn bench_quantity<const N: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    quantity: Quantity,
    label: &str,
    model: &impl DynamicsModel<N>,
    states: &[State<N>],
) {
    let mut i = 0;
    let mut state = || {
        i = (i + 1) & (STATES - 1);
        black_box(&states[i])
    };
    let id = BenchmarkId::new(quantity.id(), label);
    match quantity {
        Quantity::M => {
            group.bench_function(id, |b| b.iter(|| keep(&model.mass_matrix(&state().0))))
        }
        Quantity::C => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, _) = state();
                keep(&model.coriolis_matrix(q, qd));
            })
        }),
        Quantity::G => group.bench_function(id, |b| b.iter(|| keep(&model.gravity(&state().0)))),
        Quantity::T => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, _) = state();
                keep(&model.kinetic_energy(q, qd));
            })
        }),
        Quantity::Nle => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, _) = state();
                keep(&model.nle(q, qd));
            })
        }),
        Quantity::Tau => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, qdd) = state();
                keep(&model.inverse_dynamics(q, qd, qdd));
            })
        }),
        Quantity::Beta => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, _) = state();
                keep(&model.beta(q, qd));
            })
        }),
        Quantity::Mcgt => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, _) = state();
                keep(&model.mcgt(q, qd));
            })
        }),
        Quantity::Minv => group.bench_function(id, |b| {
            b.iter(|| keep(&model.mass_matrix_inverse(&state().0)))
        }),
        // The third part of a state as the torque [N·m].
        Quantity::Fd => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, tau) = state();
                keep(&model.forward_dynamics(q, qd, tau));
            })
        }),
        Quantity::Did => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, qdd) = state();
                keep(&model.inverse_dynamics_derivatives(q, qd, qdd));
            })
        }),
        Quantity::Dfd => group.bench_function(id, |b| {
            b.iter(|| {
                let (q, qd, tau) = state();
                keep(&model.forward_dynamics_derivatives(q, qd, tau));
            })
        }),
    };
}

/// The group `name`: the generated model and `NewtonEuler<N>` of the built-in `name`.
fn bench_arm<const N: usize>(c: &mut Criterion, name: &str, generated: &impl DynamicsModel<N>) {
    let robot = robots::builtin(name).expect("a built-in robot");
    let newton_euler = NewtonEuler::<N>::new(&robot).expect("N joints");
    let states = states::<N>();
    let mut group = c.benchmark_group(name);
    // Each quantity's two models back to back, so that the machine's drift over the minutes
    // of a run falls on both sides of a ratio alike.
    for quantity in Quantity::ALL {
        bench_quantity(&mut group, quantity, "generated", generated, &states);
        bench_quantity(&mut group, quantity, "newton-euler", &newton_euler, &states);
    }
    group.finish();
}

fn elbow3r(c: &mut Criterion) {
    bench_arm::<3>(c, "elbow3r", &Elbow3R);
}

fn puma560(c: &mut Criterion) {
    bench_arm::<6>(c, "puma560", &Puma560);
}

fn panda7(c: &mut Criterion) {
    bench_arm::<7>(c, "panda7", &Panda7);
}

fn panda7_urdf(c: &mut Criterion) {
    bench_arm::<7>(c, "panda7_urdf", &Panda7Urdf);
}

criterion_group!(benches, elbow3r, puma560, panda7, panda7_urdf);
criterion_main!(benches);
