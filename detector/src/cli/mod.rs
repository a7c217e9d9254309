//! Command-line parsing and the subcommands.

mod compare;
mod eval;
mod paper;
mod run;
mod sweep;

use clap::{Parser, Subcommand};

/// Sensorless collision detection on a serial arm: energy residual, momentum residual and a
/// reduced-order velocity observer (Gravina & Nunziante, 2023).
#[derive(Debug, Parser)]
#[command(name = "detector", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate M, C, g, T, U, p and β of one state and print them as JSON.
    Eval(eval::EvalArgs),
    /// Simulate one scenario and write its time series, summary and plots.
    Run(run::RunArgs),
    /// Run every experiment of the paper and write a report comparing with its results.
    Paper(paper::PaperArgs),
    /// Run the energy, momentum and combined detectors side by side on the built-in scenarios
    /// and print the detection and force-identification tables.
    Compare(compare::CompareArgs),
    /// Run a grid of thresholds × estimators × detectors × sensors × mass errors in parallel
    /// and write the trade-off between false alarms, missed pushes and detection delay.
    Sweep(sweep::SweepArgs),
}

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Eval(args) => eval::run(args),
        Command::Run(args) => run::run(args),
        Command::Paper(args) => paper::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Compare(args) => compare::run(args),
    }
}
