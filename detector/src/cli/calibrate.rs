//! `detector calibrate`: collision thresholds from a collision-free log of a robot.

use std::path::PathBuf;

use anyhow::Context as _;
use detector::choice::{EstimatorKind, ModelChoice};
use detector::experiment::{ArmRequest, ArmTask, NominalModel, Setup, dispatch};
use detector::log::LogReader;
use detector::replay::{
    CalibrationRequest, DEFAULT_ARMING_DELAY, DEFAULT_ETA, DEFAULT_GAIN, DEFAULT_MARGIN,
    MonitorSettings, TorqueSide, calibrate, speed_bound,
};
use detector::report::OutputFile;
use detector::robot::Robot;

use super::robot_arg::LogRobot;

/// Arguments of `detector calibrate`.
#[derive(Debug, clap::Args)]
#[command(after_help = "\
Runs the detector (the `detector-core` a controller links) over a collision-free log of the \
robot and writes thresholds for σ and for each rᵢ: a margin over the largest |σ| and |rᵢ| after \
the arming delay (at least 0.1 W and 0.1 N·m), with the settings they hold under and where \
they come from. `detector replay` reads them. The log: CSV with the header \
t,q1,…,qn,tau1,…,taun (docs/logs.md). Joints: 1 to 7.")]
pub struct CalibrateArgs {
    /// The collision-free log (CSV, docs/logs.md).
    log: PathBuf,
    #[command(flatten)]
    robot: LogRobot,
    /// The thresholds file to write (TOML); an existing file is refused unless --force.
    #[arg(long, value_name = "TH.toml")]
    out: PathBuf,
    /// Replace an existing --out file.
    #[arg(long)]
    force: bool,
    /// The velocity estimator: the observer (eq. 19) or finite differences on the log's
    /// positions, or `true-velocity`, the log's qd columns (a velocity the driver measured).
    #[arg(long, value_enum, default_value_t = EstimatorKind::Observer)]
    estimator: EstimatorKind,
    /// The observer's gain k₀ [1/s] [default: eq. 23, k₀ = c̄₀(v_max + η)/(2λ₁)].
    #[arg(long, value_name = "K0")]
    k0: Option<f64>,
    /// The joint-speed bound v_max of eq. 23 [rad/s] [default: the description's largest
    /// velocity limit, else 4].
    #[arg(long, value_name = "V")]
    v_max: Option<f64>,
    /// The estimation-error bound η of eq. 23 [rad/s].
    #[arg(long, value_name = "ETA", default_value_t = DEFAULT_ETA)]
    eta: f64,
    /// The energy residual's gain k_σ [1/s] (eq. 11).
    #[arg(long, value_name = "K", default_value_t = DEFAULT_GAIN)]
    k_sigma: f64,
    /// The momentum residual's gain K_r [1/s] (eq. 15), one for every joint.
    #[arg(long, value_name = "K", default_value_t = DEFAULT_GAIN)]
    k_r: f64,
    /// Leave out the first SECONDS of the log (the estimator's start-up).
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_ARMING_DELAY)]
    arming_delay: f64,
    /// The thresholds are this factor over the peaks.
    #[arg(long, value_name = "F", default_value_t = DEFAULT_MARGIN)]
    margin: f64,
    /// What the log's tau columns hold: the drive torque (motor side, friction still in it) or
    /// a joint-torque sensor's (link side: the detector runs on the rigid bodies alone).
    #[arg(long, value_enum, default_value_t = TorqueSide::Motor)]
    torque: TorqueSide,
    /// The nominal model: generated (built-in robots) or newton-euler [default: generated when
    /// the robot has one].
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
}

/// Runs `detector calibrate`.
pub fn run(args: CalibrateArgs) -> anyhow::Result<()> {
    let mut out = OutputFile::new(&args.out, args.force, "--force")?;
    let robot = args.robot.robot(args.torque)?;
    let request = ArmRequest {
        robot: &robot,
        model: args.model,
        bound_samples: None,
        max_samples: usize::MAX,
    };
    let file = dispatch(
        request,
        CalibrateTask {
            args: &args,
            robot: &robot,
        },
    )??;
    let text = file.to_toml();
    out.write_with(|file| file.write_all(text.as_bytes()))?;
    out.commit()?;
    super::stdout::print(&text)
}

struct CalibrateTask<'a> {
    args: &'a CalibrateArgs,
    robot: &'a Robot,
}

impl ArmTask for CalibrateTask<'_> {
    type Output = anyhow::Result<detector::replay::ThresholdFile>;

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output {
        let args = self.args;
        let v_max = args
            .v_max
            .unwrap_or_else(|| speed_bound(self.robot.description()));
        let k0 = match args.k0 {
            Some(k0) => k0,
            None => setup
                .bounds()
                .k0(v_max, args.eta)
                .context("the observer's gain (eq. 23)")?,
        };
        let settings = MonitorSettings {
            estimator: args.estimator,
            k0,
            k_sigma: args.k_sigma,
            k_r: vec![args.k_r; N],
            arming_delay: args.arming_delay,
            torque: args.torque,
        };
        let mut log = LogReader::<_, N>::open(&args.log)?;
        let request = CalibrationRequest {
            settings,
            margin: args.margin,
            log: args.log.display().to_string(),
            robot: args.robot.robot.clone(),
        };
        Ok(calibrate(setup.model().clone(), &mut log, &request)?)
    }
}
