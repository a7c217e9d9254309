//! `NewtonEuler<N>` never allocates per call: a counting global allocator watches every
//! `DynamicsModel` method and the two recursions.

use std::hint::black_box;

use dynamics::{DynamicsModel, MassScaled, NewtonEuler, robots};

use symdyn_test_support::allocator::{Counting, allocations};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn newton_euler_calls_do_not_allocate() {
    let robot = robots::builtin("elbow3r").expect("built-in");
    let arm = NewtonEuler::<3>::new(&robot).expect("three joints");
    let scaled = MassScaled::new(arm.clone(), 1.05).expect("valid scale");
    let (q, qd, qdd) = ([0.3, -0.7, 1.1], [0.5, -0.5, 1.0], [1.0, 2.0, -3.0]);
    // The counter sees allocations at all (so a zero below means something).
    assert!(allocations(|| drop(black_box(vec![1.0_f64; 3]))) > 0);
    let count = allocations(|| {
        black_box(arm.mass_matrix(black_box(&q)));
        black_box(arm.coriolis_matrix(&q, &qd));
        black_box(arm.gravity(&q));
        black_box(arm.kinetic_energy(&q, &qd));
        black_box(arm.potential_energy(&q));
        black_box(arm.momentum(&q, &qd));
        black_box(arm.beta(&q, &qd));
        black_box(arm.mcgt(&q, &qd));
        black_box(arm.inverse_dynamics(&q, &qd, &qdd));
        black_box(arm.modified_newton_euler(&q, &qd, &qd, &qdd));
        black_box(arm.mass_matrix_inverse(&q));
        black_box(arm.forward_dynamics(&q, &qd, &qdd));
        black_box(scaled.mcgt(&q, &qd));
        black_box(scaled.beta(&q, &qd));
        black_box(arm.inverse_dynamics_derivatives(&q, &qd, &qdd));
        black_box(arm.forward_dynamics_derivatives(&q, &qd, &qdd));
        black_box(scaled.inverse_dynamics_derivatives(&q, &qd, &qdd));
        black_box(scaled.forward_dynamics_derivatives(&q, &qd, &qdd));
        black_box(scaled.mass_matrix_inverse(&q));
        black_box(scaled.forward_dynamics(&q, &qd, &qdd));
    });
    assert_eq!(count, 0, "the fixed-size Newton–Euler path allocated");
}
