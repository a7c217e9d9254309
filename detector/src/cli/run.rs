//! `detector run`: one scenario, simulated and written out.

/// Arguments of `detector run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {}

/// Runs `detector run`.
pub fn run(_args: RunArgs) -> anyhow::Result<()> {
    anyhow::bail!("`run` is not implemented yet")
}
