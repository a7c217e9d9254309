//! `detector run`: one scenario, simulated and written out.

use detector::choice::{DetectorKind, EstimatorKind, ModelChoice};
use detector::experiment::{
    ArmRequest, ArmTask, DEFAULT_MAX_SAMPLES, NominalModel, Setup, dispatch,
};
use detector::report::{OutputDir, OutputFile, Summary, write_run};
use detector::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Arguments of `detector run`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Writes DIR/timeseries.csv (one row per sample), DIR/summary.json (pushes, \
events, false alarms, velocity error, isolated joints and force errors; also printed on stdout), \
DIR/velocity_error.svg (the paper's Fig. 3), DIR/detection.svg (Figs. 4/5/8), DIR/force.svg (the \
estimated end-effector force against the applied one) and, for the momentum and combined detectors, \
DIR/momentum.svg (r against ±ρ_i). Nothing is written if the run fails. DIR is written whole or not at all: it must be new, empty or an earlier output folder of detector (which it replaces, stale files included); a folder holding other files is refused, never deleted.

With --log FILE, the run is also written to FILE as a log of the robot's joints (docs/logs.md: \
t, q1…qN, tau1…tauN): what a real robot's driver would have recorded, so that every scenario is \
also a log. FILE is written whole or not at all, put in place right after DIR; an existing FILE \
is refused (a log is data: it is replaced only with --force-log), and so are a folder, a link or \
a named pipe there.

The momentum thresholds are the scenario's `detection.momentum_thresholds`, or else calibrated on a \
run of the same scenario without its forces: margin × the largest |r_i| after the start-up \
(`detection.momentum_margin`, default 2), never below `detection.momentum_floor` (default 0.1 N·m).

Joints: the scenario's robot has 1 to 7 joints (the lab's arrays have their size fixed at compile \
time; a larger robot is refused when the scenario is read); the observer bounds of an arm of more \
than 3 joints come from random samples (`observer.bound_samples`)."
)]
pub struct RunArgs {
    /// A built-in scenario (`ideal`, `uncertain`, `compliant` on the Table 1 arm; `puma560-pick`,
    /// `panda7-pick` and their `-ideal` variants) or the path of a scenario TOML file (see
    /// detector/scenarios/ideal.toml for every key, docs/arms.md for other arms).
    pub scenario: String,
    /// Velocity estimator: the reduced-order observer (eq. 19), backward finite differences, or
    /// the plant's true velocity (a reference).
    #[arg(long, value_enum, default_value_t = EstimatorKind::Observer)]
    pub estimator: EstimatorKind,
    /// Collision detector: `energy` thresholds |σ| ≥ ρ (eq. 25, the paper's), `momentum` each
    /// |r_i| ≥ ρ_i, `combined` fires when either fires [default: the scenario's
    /// `detection.detector`, else energy].
    #[arg(long, value_enum)]
    pub detector: Option<DetectorKind>,
    /// Keep the detector silent for the first SECONDS after t = 0 (removes the start-up alarm)
    /// [default: the scenario's `detection.arming_delay`, else 0].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub arming_delay: Option<String>,
    /// Subtract from r its value 5/K_r before each new contact's first detection (a model
    /// error's bias) when isolating joints and estimating the force (sets the scenario's
    /// `identification.bias_compensation`).
    #[arg(long)]
    pub bias_compensation: bool,
    /// Dynamics model of the controller, observer, residuals and plant: the closed form
    /// generated at build time, or the generic recursive Newton–Euler path (any description)
    /// [default: generated when the scenario's robot has a built-in generated model, else
    /// newton-euler].
    #[arg(long, value_enum)]
    pub model: Option<ModelChoice>,
    /// Output folder [default: out/SCENARIO-ESTIMATOR, with -DETECTOR appended for another
    /// detector than energy, SCENARIO being the file stem for a path].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The most samples the run may have (duration × sample rate + 1).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_SAMPLES)]
    pub max_samples: usize,
    /// Also write the run as a log to FILE (docs/logs.md): per sample its time t, the encoder
    /// reading q̃ as q (the quantized, noisy positions the detector saw, not the plant's true
    /// ones), the commanded torque τ_m as tau (applied over [t_k, t_{k+1})), and with
    /// `--estimator true-velocity` the velocity it read as qd (a measured velocity).
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Replace the FILE of --log if it exists (a regular file).
    #[arg(long, requires = "log")]
    pub force_log: bool,
}

/// `--arming-delay SECONDS`: a finite number ≥ 0.
pub fn arming_delay(text: &str) -> anyhow::Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(delay) if delay.is_finite() && delay >= 0.0 => Ok(delay),
        _ => anyhow::bail!("--arming-delay: must be a finite number of seconds ≥ 0, got `{text}`"),
    }
}

/// Runs `detector run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let arming = args.arming_delay.as_deref().map(arming_delay).transpose()?;
    let estimator = args.estimator;
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(detector) = args.detector {
        scenario.detection.detector = detector;
    }
    if let Some(delay) = arming {
        scenario.detection.arming_delay = delay;
    }
    scenario.identification.bias_compensation |= args.bias_compensation;
    let out = args.out.unwrap_or_else(|| {
        let stem = Path::new(&args.scenario).file_stem().map_or_else(
            || scenario.name.clone(),
            |s| s.to_string_lossy().into_owned(),
        );
        let detector = scenario.detection.detector;
        let suffix = match detector {
            DetectorKind::Energy => String::new(),
            other => format!("-{other}"),
        };
        PathBuf::from("out").join(format!("{stem}-{estimator}{suffix}"))
    });
    let mut files = super::output_dir(&out)?;
    let mut log = args
        .log
        .as_deref()
        .map(|path| log_file(path, args.force_log, &out))
        .transpose()?;
    let request = ArmRequest {
        robot: &scenario.robot,
        model: args.model,
        bound_samples: scenario.observer.bound_samples,
        max_samples: args.max_samples,
    };
    let task = RunTask {
        scenario: &scenario,
        estimator,
        files: &mut files,
        log: log.as_mut(),
    };
    let summary = dispatch(request, task)??;
    files.commit()?;
    if let Some(log) = log {
        log.commit().map_err(|error| {
            anyhow::anyhow!(
                "--log: {error}; the output folder `{}` is in place",
                out.display()
            )
        })?;
    }
    super::stdout::print(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
}

/// The log file of `--log path` (checked now, [`OutputFile::new`]; replaced if it exists with
/// `replace`), which must be outside the output folder `out` (that is replaced whole), with a
/// warning on stderr for every temporary file that an earlier command writing it left beside
/// it.
fn log_file(path: &Path, replace: bool, out: &Path) -> anyhow::Result<OutputFile> {
    if let (Ok(log), Ok(folder)) = (std::path::absolute(path), std::path::absolute(out))
        && log.starts_with(&folder)
    {
        anyhow::bail!(
            "--log: `{}` is inside the output folder `{}`, which is replaced whole: give a path outside it",
            path.display(),
            out.display()
        );
    }
    let file = OutputFile::new(path, replace, "--force-log")
        .map_err(|error| anyhow::anyhow!("--log: {error}"))?;
    for leftover in file.leftovers() {
        super::stdout::eprint_line(&format!(
            "warning: `{}` is the temporary file of an earlier detector writing `{}` that did not finish (killed): it can be deleted, unless that detector is still running",
            leftover.display(),
            path.display()
        ));
    }
    Ok(file)
}

/// One run on the scenario's arm, its outputs written into `files` and, if asked, its log
/// into `log`.
struct RunTask<'a> {
    scenario: &'a Scenario,
    estimator: EstimatorKind,
    files: &'a mut OutputDir,
    log: Option<&'a mut OutputFile>,
}

impl ArmTask for RunTask<'_> {
    type Output = anyhow::Result<Summary>;

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output {
        let outcome = setup.run(self.scenario, self.estimator)?;
        if let Some(log) = self.log {
            // The true-velocity estimator reads the plant's velocity as a sensor's: the log's
            // measured velocity.
            let velocity = self.estimator == EstimatorKind::TrueVelocity;
            log.write_with(|file| {
                detector::log::write_rows(&outcome.rows, velocity, std::io::BufWriter::new(file))
            })
            .map_err(|error| anyhow::anyhow!("--log: {error}"))?;
        }
        Ok(write_run(self.files, Path::new(""), &outcome)?)
    }
}
