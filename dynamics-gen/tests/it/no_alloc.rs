//! A counting global allocator proves that the generated functions never allocate.

use std::hint::black_box;

use dynamics::{DynamicsModel, Elbow3R};

use symdyn_test_support::allocator::{Counting, allocations};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn the_counter_counts() {
    assert!(allocations(|| drop(black_box(vec![1.0f64; 3]))) >= 1);
}

#[test]
fn generated_functions_do_not_allocate() {
    let states = [
        ([0.1, -0.7, 2.3], [0.5, -0.5, 1.0]),
        ([1e7, f64::NAN, -3.0], [0.0, 4.0, -4.0]),
    ];
    let arm = black_box(Elbow3R);
    let count = allocations(|| {
        for (q, qd) in &states {
            let (q, qd) = (black_box(q), black_box(qd));
            black_box(arm.mass_matrix(q));
            black_box(arm.coriolis_matrix(q, qd));
            black_box(arm.gravity(q));
            black_box(arm.kinetic_energy(q, qd));
            black_box(arm.potential_energy(q));
            black_box(arm.momentum(q, qd));
            black_box(arm.beta(q, qd));
            black_box(arm.mcgt(q, qd));
            black_box(arm.mass_matrix_inverse(q));
            black_box(arm.forward_dynamics(q, qd, qd));
            black_box(arm.inverse_dynamics_derivatives(q, qd, qd));
            black_box(arm.forward_dynamics_derivatives(q, qd, qd));
            black_box(arm.friction_slope(qd));
        }
    });
    assert_eq!(count, 0);
}
