//! The detector on logs that this project did not simulate: a PUMA 560 and a Franka Panda
//! recorded in MuJoCo (`tests/data/logs/`, `record_mujoco.py`: quantized encoders, joint
//! friction from the URDF's `<dynamics>` and armature, MuJoCo's dry friction a constraint
//! rather than the model's smoothed sign, pushes of 25–60 N on the links). Calibrated on one
//! collision-free log, the detector replays the pushes' log and a second collision-free log:
//! every push is detected within 20 ms of its onset, and nothing else is.

use detector::experiment::{ArmRequest, ArmTask, NominalModel, Setup, dispatch};
use detector::log::LogReader;
use detector::replay::{
    CalibrationRequest, DEFAULT_MARGIN, Detection, MonitorSettings, ThresholdFile, TorqueSide,
    calibrate, replay,
};
use detector::robot::Robot;
use std::path::{Path, PathBuf};

fn data(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/logs")
        .join(file)
}

/// A push of the ground truth.
struct Push {
    start: f64,
    end: f64,
}

fn pushes(arm: &str) -> Vec<Push> {
    let text = std::fs::read_to_string(data(&format!("{arm}-pushes.toml"))).expect("readable");
    let table: toml::Table = toml::from_str(&text).expect("TOML");
    table["push"]
        .as_array()
        .expect("[[push]]")
        .iter()
        .map(|push| Push {
            start: push["start"].as_float().expect("start"),
            end: push["end"].as_float().expect("end"),
        })
        .collect()
}

/// Calibrates on `ARM-free.csv`, then replays `ARM-pushes.csv` and `ARM-free2.csv`, on the
/// arm's description (with its drives) or, with `TorqueSide::Link`, on its rigid bodies alone.
struct Replays {
    torque: TorqueSide,
    arm: &'static str,
}

impl ArmTask for Replays {
    /// The thresholds, and the detections of the pushes' log and of the second free one.
    type Output = (ThresholdFile, Vec<Detection>, Vec<Detection>);

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output {
        let settings =
            MonitorSettings::defaults(setup.bounds(), setup.robot().description(), self.torque)
                .expect("finite bounds");
        let request = CalibrationRequest {
            settings,
            margin: DEFAULT_MARGIN,
            log: "free".into(),
            robot: self.arm.into(),
        };
        let open = |log: &str| {
            LogReader::<_, N>::open(&data(&format!("{}-{log}.csv", self.arm))).expect("a log")
        };
        let file =
            calibrate(setup.model().clone(), &mut open("free"), &request).expect("calibrates");
        let [pushes, free2] = ["pushes", "free2"].map(|log| {
            replay(
                setup.model().clone(),
                &mut open(log),
                &file,
                &mut std::io::sink(),
            )
            .expect("replays")
            .detections
        });
        (file, pushes, free2)
    }
}

fn replays(
    arm: &'static str,
    torque: TorqueSide,
) -> (ThresholdFile, Vec<Detection>, Vec<Detection>) {
    let description = dynamics::description::RobotDescription::load(data(&format!("{arm}.toml")))
        .expect("the logged arm's wrapper loads");
    assert!(description.has_drives());
    let description = match torque {
        TorqueSide::Motor => description,
        TorqueSide::Link => description.rigid(),
    };
    let robot = Robot::from_description(arm, description).expect("at most 7 joints");
    let request = ArmRequest {
        robot: &robot,
        model: None,
        bound_samples: None,
        max_samples: usize::MAX,
    };
    dispatch(request, Replays { torque, arm }).expect("sets up")
}

/// Every push detected within 20 ms of its onset, every detection within a push or the
/// settling of its residuals after it (five time constants, 5/50 s), and none on the second
/// collision-free log.
fn assert_every_push_and_nothing_else(arm: &'static str) {
    let (file, pushed, free) = replays(arm, TorqueSide::Motor);
    let truth = pushes(arm);
    for push in &truth {
        let first = pushed
            .iter()
            .find(|d| d.end >= push.start && d.start <= push.end)
            .unwrap_or_else(|| {
                panic!(
                    "{arm}: the push at {} s is missed ({:?})",
                    push.start, pushed
                )
            });
        let delay = first.start - push.start;
        assert!(
            (0.0..=0.020).contains(&delay),
            "{arm}: the push at {} s is detected {delay} s after its onset",
            push.start
        );
        assert!(
            !first.joints.is_empty(),
            "{arm}: no joint isolated at {} s",
            push.start
        );
    }
    let settle = 5.0 / 50.0;
    for detection in &pushed {
        assert!(
            truth
                .iter()
                .any(|p| detection.start >= p.start && detection.start <= p.end + settle),
            "{arm}: a false alarm at {} s (thresholds σ {} W, r {:?})",
            detection.start,
            file.thresholds.sigma,
            file.thresholds.r
        );
    }
    assert!(
        free.is_empty(),
        "{arm}: false alarms on the second collision-free log: {free:?}"
    );
}

#[test]
fn every_push_on_the_recorded_panda_is_detected_within_20_ms_and_nothing_else() {
    assert_every_push_and_nothing_else("panda7");
}

#[test]
fn every_push_on_the_recorded_puma_is_detected_within_20_ms_and_nothing_else() {
    assert_every_push_and_nothing_else("puma560");
}

/// The same PUMA logs on its rigid bodies alone (no friction, no armature in the model): the
/// thresholds calibrated over the unexplained friction are so high that pushes are missed or
/// seen late.
#[test]
fn without_its_drives_the_puma_model_misses_pushes_or_sees_them_late() {
    let (_, pushed, _) = replays("puma560", TorqueSide::Link);
    let late_or_missed = pushes("puma560")
        .iter()
        .filter(|push| {
            pushed
                .iter()
                .find(|d| d.end >= push.start && d.start <= push.end)
                .is_none_or(|d| d.start - push.start > 0.020)
        })
        .count();
    assert!(late_or_missed > 0, "{:?}", pushed);
}
