//! A controller's 1 kHz loop with the detector core, on the Panda generated from its URDF by
//! this crate's build script.
//!
//! Each tick: read the encoders q, [`Monitor::sense`] (velocity estimate q̇̂, the model's M, C,
//! g and friction at (q, q̇̂), the residuals σ and r, the detection signal), compute the torque
//! τ_m (computed torque on a reference, eq. 24, with the friction compensated), hand it to
//! [`Monitor::apply`] (the observer's input τ_m − τ̂_F + r, eq. 19) and to the drives. On a
//! detection the controller reacts: it stops tracking and holds the arm against gravity and
//! friction only, so that the arm yields to what it hit.
//!
//! The loop runs twice: a collision-free pass sets the thresholds (a margin of 2 over the
//! largest |σ| and |rᵢ| after the arming delay, as `detector calibrate` does on a log), then a
//! pass with a push on the forearm. The arm is simulated here (the same model, quantized
//! encoders, a 0.1 ms integration step); on a robot, `Arm::read_encoders` and
//! `Arm::apply_torque` are the driver's, and the loop waits for the next 1 ms tick.
//!
//! Run: `cargo run --release -p controller-loop --example controller_loop`.

use controller_loop::panda::Panda;
use detector_core::collision::{
    Arming, Combined, Detector, EnergyThreshold, MomentumThresholds, ThresholdError,
};
use detector_core::control::{FeedbackLinearization, Reference};
use detector_core::estimate::{Estimator, ReducedOrderObserver};
use detector_core::monitor::Monitor;
use detector_core::residual::{EnergyResidual, MomentumResidual};
use dynamics::DynamicsModel;
use dynamics::linalg::cholesky_solve;

const N: usize = 7;
/// The control period [s].
const DT: f64 = 1e-3;
/// The home pose [rad].
const HOME: [f64; N] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
/// Each pass [s].
const DURATION: f64 = 4.0;
/// The detector stays silent while the observer settles from q̇̂ = 0 [s].
const ARMING_DELAY: f64 = 0.25;
/// The push: an external torque on joint 4 (the elbow) [N·m], from 2.0 s to 2.3 s.
const PUSH: (f64, f64, usize, f64) = (2.0, 2.3, 3, 6.0);

/// The reference: joints 1, 2 and 4 swing about the home pose (0.25 Hz, 0.3 rad).
fn reference(t: f64) -> Reference<N> {
    let w = 2.0 * std::f64::consts::PI * 0.25;
    let (s, c) = (w * t).sin_cos();
    let amplitude = |i: usize| if [0, 1, 3].contains(&i) { 0.3 } else { 0.0 };
    Reference {
        q: std::array::from_fn(|i| HOME[i] + amplitude(i) * s),
        qd: std::array::from_fn(|i| amplitude(i) * w * c),
        qdd: std::array::from_fn(|i| -amplitude(i) * w * w * s),
    }
}

/// The simulated arm: the generated model with its friction, an external torque, encoders of
/// 2¹⁹ counts per turn.
struct Arm {
    q: [f64; N],
    qd: [f64; N],
    t: f64,
    tau: [f64; N],
}

impl Arm {
    fn new() -> Arm {
        Arm {
            q: HOME,
            qd: [0.0; N],
            t: 0.0,
            tau: [0.0; N],
        }
    }

    fn read_encoders(&self) -> [f64; N] {
        let count = 2.0 * std::f64::consts::PI / f64::from(1 << 19);
        self.q.map(|q| (q / count).round() * count)
    }

    fn apply_torque(&mut self, tau: &[f64; N]) {
        self.tau = *tau;
    }

    /// One control period in ten semi-implicit Euler steps, pushed if `pushed`.
    fn advance(&mut self, pushed: bool) {
        let model = Panda;
        let steps = 10;
        let h = DT / f64::from(steps);
        for _ in 0..steps {
            let terms = model.mcgt(&self.q, &self.qd);
            let friction = model.friction(&self.qd);
            let coriolis = dynamics::linalg::mat_vec(&terms.c, &self.qd);
            let (start, end, joint, torque) = PUSH;
            let external = |i: usize| {
                let on = pushed && (start..end).contains(&self.t);
                if on && i == joint { torque } else { 0.0 }
            };
            let rhs: [f64; N] = std::array::from_fn(|i| {
                self.tau[i] + external(i) - coriolis[i] - terms.g[i] - friction[i]
            });
            let qdd = cholesky_solve(&terms.m, &rhs).expect("M is positive definite");
            for ((q, qd), qdd) in self.q.iter_mut().zip(&mut self.qd).zip(qdd) {
                *qd += h * qdd;
                *q += h * *qd;
            }
            self.t += h;
        }
    }
}

/// What one pass saw.
struct Pass {
    /// The largest |σ| [W] and |rᵢ| [N·m] after the arming delay.
    peak_sigma: f64,
    peak_r: [f64; N],
    /// The first detection: its time [s] and the joints over their thresholds (1-based).
    detection: Option<(f64, Vec<usize>)>,
}

/// The loop, one pass, with `detector` (its thresholds) and a push if `pushed`.
fn control_loop(detector: Detector<N>, thresholds: MomentumThresholds<N>, pushed: bool) -> Pass {
    // k0 as eq. 23 gives it for this arm at 2.2 rad/s (`detector calibrate`'s default); the
    // residual gains 50 1/s (time constant 20 ms).
    let observer = ReducedOrderObserver::new(117.6).expect("a positive gain");
    let mut monitor = Monitor::new(
        Panda,
        Estimator::Observer(observer),
        EnergyResidual::new(50.0).expect("a positive gain"),
        MomentumResidual::new([50.0; N]).expect("positive gains"),
        f64::MAX,
    )
    .with_detector(detector, Arming::new(ARMING_DELAY).expect("a delay"));
    let controller = FeedbackLinearization::new([400.0; N], [40.0; N]).expect("gains");
    let mut arm = Arm::new();
    let mut pass = Pass {
        peak_sigma: 0.0,
        peak_r: [0.0; N],
        detection: None,
    };
    let ticks = (DURATION / DT).round() as usize;
    for k in 0..ticks {
        let t = k as f64 * DT;
        let q = arm.read_encoders();
        let sensed = monitor.sense(&q, DT);
        if t >= ARMING_DELAY {
            pass.peak_sigma = pass.peak_sigma.max(sensed.sigma.abs());
            for (peak, r) in pass.peak_r.iter_mut().zip(sensed.r) {
                *peak = peak.max(r.abs());
            }
        }
        if sensed.collision && pass.detection.is_none() {
            let joints = thresholds.joints_over(&sensed.r);
            let joints = (1..=N).filter(|&j| joints[j - 1]).collect();
            pass.detection = Some((t, joints));
        }
        let tau = match pass.detection {
            // The reaction: no more tracking, gravity and friction only.
            Some(_) => std::array::from_fn(|i| sensed.terms.g[i] + sensed.friction[i]),
            None => controller.torque(
                &sensed.terms,
                &sensed.friction,
                &q,
                &sensed.qd_hat,
                &reference(t),
            ),
        };
        monitor
            .apply(&sensed, &tau)
            .expect("M is positive definite");
        arm.apply_torque(&tau);
        arm.advance(pushed);
    }
    pass
}

/// The combined detector with ρ = 2 max |σ| and ρᵢ = 2 max |rᵢ| of a free pass, floored at
/// 0.1 W and 0.1 N·m.
fn calibrated(free: &Pass) -> Result<(Detector<N>, MomentumThresholds<N>), ThresholdError> {
    let energy = EnergyThreshold::new((2.0 * free.peak_sigma).max(0.1))?;
    let momentum = MomentumThresholds::new(free.peak_r.map(|r| (2.0 * r).max(0.1)))?;
    Ok((Detector::Combined(Combined { energy, momentum }), momentum))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The free pass only records the peaks: its thresholds are never reached.
    let never = MomentumThresholds::new([f64::MAX; N])?;
    let silent = Detector::Momentum(never);
    let free = control_loop(silent, never, false);
    println!(
        "free pass: max |sigma| = {:.3} W, max |r| = {:.3?} N·m",
        free.peak_sigma, free.peak_r
    );
    let (detector, thresholds) = calibrated(&free)?;
    let pushed = control_loop(detector, thresholds, true);
    let (start, end, joint, torque) = PUSH;
    println!(
        "pushed pass: {torque} N·m on joint {} from {start} s to {end} s",
        joint + 1
    );
    match pushed.detection {
        Some((t, _)) if t < start => {
            return Err(format!("a false alarm at t = {t:.3} s, before the push").into());
        }
        Some((t, joints)) => println!(
            "collision detected at t = {t:.3} s ({:.0} ms after the push's onset), joints {joints:?}: holding against gravity",
            (t - start) * 1e3
        ),
        None => return Err("the push was not detected".into()),
    }
    Ok(())
}
