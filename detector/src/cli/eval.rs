//! `detector eval`: one state through a dynamics model, printed as JSON.

/// Arguments of `detector eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {}

/// Runs `detector eval`.
pub fn run(_args: EvalArgs) -> anyhow::Result<()> {
    anyhow::bail!("`eval` is not implemented yet")
}
