//! `detector run`: one scenario, simulated and written out.

use anyhow::Context as _;
use detector::estimate::EstimatorKind;
use detector::experiment::{ModelChoice, Setup};
use detector::report::{StagedFiles, stage_run};
use detector::scenario::Scenario;
use std::path::PathBuf;

/// Arguments of `detector run`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Writes DIR/timeseries.csv (one row per sample), DIR/summary.json (pushes, \
events, false alarms, velocity error; also printed on stdout), DIR/velocity_error.svg (the paper's \
Fig. 3) and DIR/detection.svg (Figs. 4/5/8). Nothing is written if the run fails."
)]
pub struct RunArgs {
    /// A built-in scenario (`ideal`, `uncertain`, `compliant`) or the path of a scenario TOML
    /// file (see detector/scenarios/ideal.toml for every key).
    pub scenario: String,
    /// Velocity estimator: the reduced-order observer (eq. 19), backward finite differences, or
    /// the plant's true velocity (a reference).
    #[arg(long, default_value = "observer", value_parser = ["observer", "finite-difference", "true-velocity"])]
    pub estimator: String,
    /// Collision detector: `energy` thresholds |σ| ≥ ρ (eq. 25). (`momentum` and `combined`
    /// are planned and rejected for now.)
    #[arg(long, default_value = "energy")]
    pub detector: String,
    /// Dynamics model of the controller, observer, residuals and plant: the closed form
    /// generated at build time, or the generic recursive Newton–Euler path.
    #[arg(long, default_value = ModelChoice::DEFAULT.name(), value_parser = ModelChoice::NAMES)]
    pub model: String,
    /// Output folder [default: out/SCENARIO-ESTIMATOR, SCENARIO being the file stem for a path].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Checks the `--detector` value: only `energy` exists so far.
pub fn check_detector(detector: &str) -> anyhow::Result<()> {
    match detector {
        "energy" => Ok(()),
        "momentum" | "combined" => anyhow::bail!(
            "--detector {detector}: not implemented yet (only `energy`, the paper's |σ| ≥ ρ, is available)"
        ),
        other => anyhow::bail!("--detector {other}: unknown detector (expected `energy`)"),
    }
}

/// Runs `detector run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    check_detector(&args.detector)?;
    let estimator: EstimatorKind = args.estimator.parse()?;
    let scenario = Scenario::load(&args.scenario)?;
    let out = args.out.unwrap_or_else(|| {
        let stem = std::path::Path::new(&args.scenario)
            .file_stem()
            .map_or_else(
                || scenario.name.clone(),
                |s| s.to_string_lossy().into_owned(),
            );
        PathBuf::from("out").join(format!("{stem}-{estimator}"))
    });
    let setup = Setup::new(args.model.parse()?)?;
    let outcome = setup.run(&scenario, estimator)?;
    let mut files = StagedFiles::new();
    let summary = stage_run(&mut files, &out, &outcome)?;
    files
        .commit()
        .with_context(|| format!("writing into `{}`", out.display()))?;
    print_stdout(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
}

/// Writes `text` to stdout; a closed pipe (`detector run ideal | head`) is not an error.
pub fn print_stdout(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(error) if error.kind() != std::io::ErrorKind::BrokenPipe => Err(error.into()),
        _ => Ok(()),
    }
}
