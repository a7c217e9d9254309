//! `detector replay`: the detector on a robot's log, with calibrated thresholds.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::robot_arg::LogRobot;
use anyhow::Context as _;
use detector::choice::{EstimatorKind, ModelChoice};
use detector::experiment::{ArmRequest, ArmTask, NominalModel, Setup, dispatch};
use detector::log::LogReader;
use detector::replay::{
    ReplayError, ReplaySummary, ThresholdFile, momentum_svg, replay, sigma_svg,
};
use detector::report::OutputDir;

/// Arguments of `detector replay`.
#[derive(Debug, clap::Args)]
#[command(after_help = "\
Runs the detector (the `detector-core` a controller links) over a log of the robot with the \
thresholds and settings of a `detector calibrate` file: the combined detector (|σ| ≥ ρ or some \
|rᵢ| ≥ ρᵢ) and the joints over their thresholds (isolation). Writes DIR/summary.json (the \
detections: start, end, joints), DIR/timeseries.csv (t, σ, r, q̇̂, flags) and DIR/sigma.svg, \
DIR/momentum.svg; streams the log in constant memory. Joints: 1 to 7.")]
pub struct ReplayArgs {
    /// The log (CSV, docs/logs.md).
    log: PathBuf,
    #[command(flatten)]
    robot: LogRobot,
    /// The thresholds file `detector calibrate` wrote.
    #[arg(long, value_name = "TH.toml")]
    thresholds: PathBuf,
    /// The output folder [default: out/replay-LOG].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Another velocity estimator than the thresholds file's (`true-velocity`: the log's qd
    /// columns, a velocity the driver measured).
    #[arg(long, value_enum)]
    estimator: Option<EstimatorKind>,
    /// The nominal model: generated (built-in robots) or newton-euler [default: generated when
    /// the robot has one].
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
}

/// Runs `detector replay`.
pub fn run(args: ReplayArgs) -> anyhow::Result<()> {
    let description = args.robot.load()?;
    let mut thresholds =
        ThresholdFile::load(&args.thresholds, description.dof()).map_err(anyhow::Error::msg)?;
    if let Some(estimator) = args.estimator {
        thresholds.settings.estimator = estimator;
    }
    let robot = args.robot.of(description, thresholds.settings.torque)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .log
            .file_stem()
            .map_or_else(|| "log".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out").join(format!("replay-{stem}"))
    });
    let mut files = super::output_dir(&out)?;
    let request = ArmRequest {
        robot: &robot,
        model: args.model,
        bound_samples: None,
        max_samples: usize::MAX,
    };
    let task = ReplayTask {
        args: &args,
        thresholds: &thresholds,
        files: &mut files,
    };
    let summary = dispatch(request, task)??;
    files.commit()?;
    super::stdout::print(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
}

struct ReplayTask<'a> {
    args: &'a ReplayArgs,
    thresholds: &'a ThresholdFile,
    files: &'a mut OutputDir,
}

impl ArmTask for ReplayTask<'_> {
    type Output = anyhow::Result<ReplaySummary>;

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output {
        let args = self.args;
        let mut log = LogReader::<_, N>::open(&args.log)?;
        let mut outcome = None;
        self.files.write_with(Path::new("timeseries.csv"), |file| {
            let mut buffered = std::io::BufWriter::with_capacity(1 << 16, file);
            match replay(
                setup.model().clone(),
                &mut log,
                self.thresholds,
                &mut buffered,
            ) {
                Err(ReplayError::Write { error, .. }) => return Err(error),
                result => outcome = Some(result),
            }
            buffered.flush()
        })?;
        let replayed = outcome.expect("the replay ran")?;
        let title = setup.robot().name();
        let thresholds = &self.thresholds.thresholds;
        self.files.write(
            Path::new("sigma.svg"),
            sigma_svg(title, &replayed, thresholds)?.as_bytes(),
        )?;
        self.files.write(
            Path::new("momentum.svg"),
            momentum_svg(title, &replayed, thresholds)?.as_bytes(),
        )?;
        let summary = ReplaySummary::new(
            &replayed,
            self.thresholds,
            [
                &args.log.display().to_string(),
                &args.robot.robot,
                &setup.model_name(),
                &args.thresholds.display().to_string(),
            ],
        );
        self.files.write(
            Path::new("summary.json"),
            serde_json::to_string_pretty(&summary)
                .context("summary.json")?
                .as_bytes(),
        )?;
        Ok(summary)
    }
}
