//! The integration tests of `detector`: one test binary, a module per topic.

mod arm_kinematics;
mod arm_scenarios;
mod arms;
mod arms_cli;
mod beyond;
mod beyond_cli;
mod bounds;
mod cli_run;
mod common;
mod eval;
mod experiment;
mod fuzz_scenarios;
mod joint_trajectory;
mod kinematics;
mod log_format;
mod no_allocation;
mod observer;
mod paper_table;
mod plant_friction;
mod quadrature;
mod recorded_logs;
mod reliability;
mod replay_cli;
mod residuals;
mod sensor;
mod sweep;
mod trajectory;

/// Counts each thread's allocations for the no-allocation tests (thread-local, so the other
/// tests running at the same time do not disturb a count).
#[global_allocator]
static ALLOCATOR: symdyn_test_support::allocator::Counting =
    symdyn_test_support::allocator::Counting;
