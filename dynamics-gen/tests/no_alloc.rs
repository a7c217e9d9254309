//! A counting global allocator proves that the generated functions never allocate.

#![allow(unsafe_code, reason = "a global allocator is an unsafe impl")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use dynamics::{DynamicsModel, Elbow3R};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: defers every call to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn the_counter_counts() {
    assert!(allocations_during(|| drop(black_box(vec![1.0f64; 3]))) >= 1);
}

#[test]
fn generated_functions_do_not_allocate() {
    let states = [
        ([0.1, -0.7, 2.3], [0.5, -0.5, 1.0]),
        ([1e7, f64::NAN, -3.0], [0.0, 4.0, -4.0]),
    ];
    let arm = black_box(Elbow3R);
    let count = allocations_during(|| {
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
        }
    });
    assert_eq!(count, 0);
}
