//! One pass of the detector over a log: the core's [`Monitor`] fed with each sample's encoder
//! positions and applied torque, streaming, in constant memory whatever the log's length. The
//! same pass calibrates ([`super::calibrate`]) and replays ([`replay`]).

use super::decimate::Decimated;
use super::settings::MonitorSettings;
use super::thresholds::ThresholdFile;
use crate::choice::EstimatorKind;
use crate::log::{LogError, LogReader, LogSample};
use detector_core::collision::{Arming, Combined, Detector, EnergyThreshold, MomentumThresholds};
use detector_core::estimate::{Estimator, VelocityEstimator};
use detector_core::monitor::{Monitor, Sensed};
use detector_core::residual::{EnergyResidual, MomentumResidual};
use dynamics::DynamicsModel;
use dynamics::linalg::NotPositiveDefinite;
use dynamics::number::Short;
use std::io::{Read, Write};

/// Why a pass over a log failed.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The log cannot be read (its message names the file, the line and the column).
    #[error(transparent)]
    Log(#[from] LogError),
    /// The settings are out of range.
    #[error("{0}")]
    Settings(String),
    /// The estimator reads a measured velocity that the log does not have.
    #[error(
        "log `{file}`: --estimator true-velocity reads the log's measured velocity, and it has no `qd1` … `qd{joints}` columns"
    )]
    NoVelocity {
        /// The log.
        file: String,
        /// The robot's joints.
        joints: usize,
    },
    /// The nominal model's M(q) is not positive definite at a sample.
    #[error("log `{file}`, line {line} (t = {t} s): the model's {error}")]
    Model {
        /// The log.
        file: String,
        /// The sample's line.
        line: u64,
        /// Its time, short.
        t: Short,
        /// What failed.
        error: NotPositiveDefinite,
    },
    /// The velocity estimate or a residual is no longer finite at a sample.
    #[error(
        "log `{file}`, line {line} (t = {t} s): the velocity estimate and the residuals are no longer finite: the estimator diverged. The observer's step is explicit in the model's friction, stable only while Δt·(F_v + F_c/ε) is below (2 + k0·Δt) times the joint's inertia: on a joint with steep friction and little inertia check the description's armature and friction `width`, or use --estimator finite-difference"
    )]
    Diverged {
        /// The log.
        file: String,
        /// The sample's line.
        line: u64,
        /// Its time, short.
        t: Short,
    },
    /// A result could not be written.
    #[error("cannot write {what}: {error}")]
    Write {
        /// What was being written.
        what: &'static str,
        /// The I/O error.
        error: std::io::Error,
    },
}

/// The core's monitor on `model` as `settings` say, with `detector`.
pub fn monitor<M: DynamicsModel<N>, const N: usize>(
    model: M,
    settings: &MonitorSettings,
    detector: Detector<N>,
) -> Result<Monitor<M, Estimator<N>, N>, ReplayError> {
    settings.validate(N).map_err(ReplayError::Settings)?;
    let invalid = |error: &dyn std::fmt::Display| ReplayError::Settings(error.to_string());
    let k_r: [f64; N] = std::array::from_fn(|i| settings.k_r[i]);
    let estimator = settings
        .estimator
        .estimator(settings.k0)
        .map_err(|e| invalid(&e))?;
    Ok(Monitor::new(
        model,
        estimator,
        EnergyResidual::new(settings.k_sigma).map_err(|e| invalid(&e))?,
        MomentumResidual::new(k_r).map_err(|e| invalid(&e))?,
        f64::INFINITY,
    )
    .with_detector(
        detector,
        Arming::new(settings.arming_delay).map_err(|e| invalid(&e))?,
    ))
}

/// Samples handed from the reading thread to the detector's at a time.
const BATCH: usize = 256;

/// Batches in flight: being read, waiting, being run through the monitor.
const BATCHES: usize = 3;

/// A batch of samples with their lines, and the error that ended the log if one did.
type Batch<const N: usize> = (Vec<(u64, LogSample<N>)>, Option<LogError>);

/// Runs `monitor` over every sample of `log`, calling `each` with the sample and what the
/// monitor sensed there; returns the number of samples.
///
/// The log is read on a second thread, 256 samples at a time, while this one runs the monitor
/// and `each` on the samples read before: reading the text takes as long as the rest, and the
/// two overlap on two cores. Three buffers go round between the two threads, so memory stays
/// the same whatever the log's length, and nothing is allocated per sample.
pub fn pass<M, R, const N: usize>(
    monitor: &mut Monitor<M, Estimator<N>, N>,
    estimator: EstimatorKind,
    log: &mut LogReader<R, N>,
    mut each: impl FnMut(&LogSample<N>, &Sensed<N>) -> Result<(), ReplayError>,
) -> Result<u64, ReplayError>
where
    M: DynamicsModel<N>,
    R: Read + Send,
{
    if estimator == EstimatorKind::TrueVelocity && !log.has_velocity() {
        return Err(ReplayError::NoVelocity {
            file: log.file().to_owned(),
            joints: N,
        });
    }
    let file = log.file().to_owned();
    std::thread::scope(|scope| {
        let (full, read) = std::sync::mpsc::sync_channel::<Batch<N>>(BATCHES);
        let (empty, to_fill) = std::sync::mpsc::sync_channel::<Vec<(u64, LogSample<N>)>>(BATCHES);
        for _ in 0..BATCHES {
            empty
                .send(Vec::with_capacity(BATCH))
                .expect("the receiver is here");
        }
        // The reader: fills the batches it is handed until the log ends or fails, or this
        // thread stops taking them (its channels dropped).
        scope.spawn(move || {
            while let Ok(mut batch) = to_fill.recv() {
                batch.clear();
                let mut ended = None;
                while batch.len() < BATCH {
                    match log.read_sample() {
                        Ok(Some(sample)) => batch.push((log.line(), sample)),
                        Ok(None) => {
                            ended = Some(None);
                            break;
                        }
                        Err(error) => {
                            ended = Some(Some(error));
                            break;
                        }
                    }
                }
                let last = ended.is_some();
                if full.send((batch, ended.flatten())).is_err() || last {
                    return;
                }
            }
        });
        let mut samples = 0;
        for (batch, error) in read {
            for (line, sample) in &batch {
                if let Some(qd) = &sample.qd {
                    monitor.estimator_mut().feed_velocity(qd);
                }
                let sensed =
                    monitor
                        .observe(&sample.q, &sample.tau, sample.dt)
                        .map_err(|error| ReplayError::Model {
                            file: file.clone(),
                            line: *line,
                            t: Short::of(sample.t),
                            error,
                        })?;
                let finite = sensed.sigma.is_finite()
                    && sensed.r.iter().chain(&sensed.qd_hat).all(|x| x.is_finite());
                if !finite {
                    return Err(ReplayError::Diverged {
                        file: file.clone(),
                        line: *line,
                        t: Short::of(sample.t),
                    });
                }
                each(sample, &sensed)?;
                samples += 1;
            }
            if let Some(error) = error {
                return Err(error.into());
            }
            // Back to the reader; it has stopped if the log ended.
            let _ = empty.send(batch);
        }
        Ok(samples)
    })
}

/// One detection: a stretch of samples where the detector fired, silent for no longer than one
/// time constant of its slowest residual (1/min(k_σ, K_r)) in between.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Detection {
    /// The first sample over a threshold \[s\].
    pub start: f64,
    /// The last one \[s\].
    pub end: f64,
    /// The joints whose |rᵢ| reached ρᵢ within it (1-based): where the contact is.
    pub joints: Vec<usize>,
}

/// What a replay found and keeps for its plots.
#[derive(Debug, Clone)]
pub struct Replay<const N: usize> {
    /// The detections, in time order.
    pub detections: Vec<Detection>,
    /// σ \[W\], decimated.
    pub sigma: Decimated<1>,
    /// r \[N·m or N\], decimated.
    pub r: Decimated<N>,
    /// The samples replayed.
    pub samples: u64,
    /// The first and last sample's times \[s\].
    pub span: (f64, f64),
}

/// Replays `log` on `model` with the thresholds and settings of `file` (the combined
/// detector: |σ| ≥ ρ or some |rᵢ| ≥ ρᵢ), writing one row per sample to `timeseries`
/// (`t,sigma,r1…rN,qd_hat1…qd_hatN,collision,over1…overN`).
pub fn replay<M, R, W, const N: usize>(
    model: M,
    log: &mut LogReader<R, N>,
    file: &ThresholdFile,
    timeseries: &mut W,
) -> Result<Replay<N>, ReplayError>
where
    M: DynamicsModel<N>,
    R: Read + Send,
    W: Write,
{
    file.validate(N).map_err(ReplayError::Settings)?;
    let momentum = MomentumThresholds::new(std::array::from_fn(|i| file.thresholds.r[i]))
        .map_err(|e| ReplayError::Settings(e.to_string()))?;
    let energy = EnergyThreshold::new(file.thresholds.sigma)
        .map_err(|e| ReplayError::Settings(e.to_string()))?;
    let mut monitor = monitor(
        model,
        &file.settings,
        Detector::Combined(Combined { energy, momentum }),
    )?;
    let written = |error| ReplayError::Write {
        what: "timeseries.csv",
        error,
    };
    timeseries
        .write_all(timeseries_header::<N>().as_bytes())
        .map_err(written)?;
    let mut out = Replay {
        detections: Vec::new(),
        sigma: Decimated::default(),
        r: Decimated::default(),
        samples: 0,
        span: (f64::NAN, f64::NAN),
    };
    // A detection ends once the detector has been silent for one time constant of its slowest
    // residual: the flicker of a residual settling back through its threshold belongs to the
    // detection before it.
    let settings = &file.settings;
    let hold = 1.0
        / settings
            .k_r
            .iter()
            .copied()
            .fold(settings.k_sigma, f64::min);
    let mut open: Option<(Detection, [bool; N])> = None;
    let mut row = Row::default();
    out.samples = pass(
        &mut monitor,
        file.settings.estimator,
        log,
        |sample, sensed| {
            if out.span.0.is_nan() {
                out.span.0 = sample.t;
            }
            out.span.1 = sample.t;
            let over = momentum.joints_over(&sensed.r);
            if let Some((detection, _)) = &open
                && sample.t - detection.end > hold
            {
                out.detections.push(close(open.take()));
            }
            if sensed.collision {
                match &mut open {
                    Some((detection, joints)) => {
                        detection.end = sample.t;
                        joints.iter_mut().zip(over).for_each(|(j, o)| *j |= o);
                    }
                    None => {
                        let detection = Detection {
                            start: sample.t,
                            end: sample.t,
                            joints: Vec::new(),
                        };
                        open = Some((detection, over));
                    }
                }
            }
            out.sigma.push(sample.t, &[sensed.sigma]);
            out.r.push(sample.t, &sensed.r);
            row.write(timeseries, sample.t, sensed, &over)
                .map_err(written)
        },
    )?;
    if open.is_some() {
        out.detections.push(close(open));
    }
    Ok(out)
}

/// The detection being closed, with its joints listed.
fn close<const N: usize>(open: Option<(Detection, [bool; N])>) -> Detection {
    let (mut detection, joints) = open.expect("an open detection");
    detection.joints = (1..=N).filter(|&j| joints[j - 1]).collect();
    detection
}

/// The header of `timeseries.csv`.
pub fn timeseries_header<const N: usize>() -> String {
    let mut header = String::from("t,sigma");
    for i in 1..=N {
        header += &format!(",r{i}");
    }
    for i in 1..=N {
        header += &format!(",qd_hat{i}");
    }
    header += ",collision";
    for i in 1..=N {
        header += &format!(",over{i}");
    }
    header.push('\n');
    header
}

/// A row of `timeseries.csv` built in a buffer kept from row to row.
#[derive(Default)]
struct Row {
    line: Vec<u8>,
    number: ryu::Buffer,
}

impl Row {
    fn write<W: Write, const N: usize>(
        &mut self,
        out: &mut W,
        t: f64,
        sensed: &Sensed<N>,
        over: &[bool; N],
    ) -> std::io::Result<()> {
        self.line.clear();
        let mut number = |line: &mut Vec<u8>, x: f64, first: bool| {
            if !first {
                line.push(b',');
            }
            line.extend_from_slice(self.number.format(x).as_bytes());
        };
        number(&mut self.line, t, true);
        number(&mut self.line, sensed.sigma, false);
        for &r in &sensed.r {
            number(&mut self.line, r, false);
        }
        for &qd in &sensed.qd_hat {
            number(&mut self.line, qd, false);
        }
        for flag in std::iter::once(sensed.collision).chain(over.iter().copied()) {
            self.line
                .extend_from_slice(if flag { b",1" } else { b",0" });
        }
        self.line.push(b'\n');
        out.write_all(&self.line)
    }
}
