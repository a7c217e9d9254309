//! `NewtonEuler<N>` never allocates per call: a counting global allocator watches every
//! `DynamicsModel` method and the two recursions.

#![allow(unsafe_code, reason = "a global allocator is an unsafe trait")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use dynamics::{DynamicsModel, MassScaled, NewtonEuler, robots};

/// Counts the allocations made by the current thread (tests run on several threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The number of allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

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
        black_box(scaled.mcgt(&q, &qd));
        black_box(scaled.beta(&q, &qd));
    });
    assert_eq!(count, 0, "the fixed-size Newton–Euler path allocated");
}
