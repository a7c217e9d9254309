//! `detector paper`: every experiment of the paper, and the report.

/// Arguments of `detector paper`.
#[derive(Debug, clap::Args)]
pub struct PaperArgs {}

/// Runs `detector paper`.
pub fn run(_args: PaperArgs) -> anyhow::Result<()> {
    println!("detector paper: the experiments are not implemented yet");
    Ok(())
}
