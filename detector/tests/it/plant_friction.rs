//! The lab's plant with joint friction (τ_F of the paper's eq. 1), on the 6-joint PUMA 560 and
//! the 7-joint Panda of the recorded logs (`tests/data/logs/`: friction from the URDFs'
//! `<dynamics damping friction>`, armature from the wrappers), in the built-in pick-and-place
//! scenarios (links 5 % heavier than the model, two pushes each), each run also written as a
//! log the way `detector run --log` writes it:
//! - with the friction in the model, every push is detected and nothing else, on the
//!   scenario's thresholds and on thresholds calibrated on a collision-free run; and the pushes'
//!   log, replayed with the run's own settings and thresholds, senses what the run sensed;
//! - with the plant's friction missing from the model, σ follows the friction's power that the
//!   model does not explain, and the calibrated thresholds miss the pushes while the
//!   scenario's raise false alarms.

use detector::choice::EstimatorKind;
use detector::detection::Detections;
use detector::experiment::{ArmRequest, ArmTask, NominalModel, RunOutcome, Setup, dispatch};
use detector::log::{LogReader, write_rows};
use detector::replay::{
    CalibrationRequest, DEFAULT_ARMING_DELAY, DEFAULT_GAIN, DEFAULT_MARGIN, Detection,
    MonitorSettings, ThresholdFile, TorqueSide, calibrate, replay,
};
use detector::scenario::{BUILTIN, Scenario};
use dynamics::friction::JointFriction;
use std::path::{Path, PathBuf};

fn logs_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/logs")
}

/// A built-in scenario's text with `edits` applied (each `from` present once).
fn edited(name: &str, edits: &[(&str, &str)]) -> String {
    let mut text = BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap()
        .1
        .to_owned();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "`{from}` in {name}");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The pick-and-place scenario of `arm` on the robot described by `robot`, with its pushes, and
/// without them (cut at the first `[[force]]`). The plant integrates 8 RK4 substeps per sample:
/// the PUMA's dry friction, F_c/ε = 2 600 N·m·s/rad at its base, is stiff for 2.
fn pick(arm: &str, robot: &Path, plant: &str) -> (Scenario, Scenario) {
    let robot_key = format!("robot = {:?}", robot.to_str().unwrap());
    let plant_section = format!("[plant]\nmass_scale = 1.05\n{plant}");
    let text = match arm {
        "puma560" => edited(
            "puma560-pick",
            &[
                ("robot = \"puma560\"", &robot_key),
                ("plant_substeps = 2", "plant_substeps = 8"),
                ("[plant]\nmass_scale = 1.05\n", &plant_section),
                ("link = \"link3\"", "link = \"puma560_link3\""),
                ("link = \"link6\"", "link = \"puma560_link6\""),
            ],
        ),
        "panda7" => edited(
            "panda7-pick",
            &[
                ("robot = \"panda7\"", &robot_key),
                ("plant_substeps = 2", "plant_substeps = 8"),
                ("[plant]\nmass_scale = 1.05\n", &plant_section),
            ],
        ),
        other => panic!("no scenario for {other}"),
    };
    let free = &text[..text.find("[[force]]").unwrap()];
    let free = free[..free.rfind("\n#").unwrap_or(free.len())].to_owned();
    let parse = |text: &str, source| Scenario::parse(text, source).expect("the scenario parses");
    (
        parse(free.as_str(), "free.toml"),
        parse(&text, "pushes.toml"),
    )
}

/// A run's log, as `detector run --log` writes it, opened for reading.
fn log_of<const N: usize>(outcome: &RunOutcome<N>, name: &str) -> LogReader<&'static [u8], N> {
    let mut bytes = Vec::new();
    write_rows(&outcome.rows, false, &mut bytes).expect("written to memory");
    LogReader::new(&*bytes.leak(), name).expect("the run's log reads")
}

/// What the pipeline found on one arm.
struct Found {
    /// The pushes' run on the scenario's own thresholds.
    run: Detections,
    /// The pushes' windows [s].
    pushes: Vec<(f64, f64)>,
    /// Thresholds calibrated on the collision-free run's log.
    calibrated: ThresholdFile,
    /// The pushes' log replayed on them.
    replayed: Vec<Detection>,
    /// The peak over the collision-free run, after the arming delay, of the friction power the
    /// model does not explain, Σᵢ (τ_F,plant − τ̂_F)ᵢ(q̇) q̇ᵢ \[W\], at the plant's velocity.
    unexplained_power: f64,
}

/// Runs both scenarios, calibrates on the free run's log and replays the pushes' log.
struct Pipeline {
    free: Scenario,
    pushes: Scenario,
    /// The plant's joint friction.
    plant_friction: Vec<JointFriction>,
}

impl ArmTask for Pipeline {
    type Output = Found;

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Found {
        let free = setup
            .run(&self.free, EstimatorKind::Observer)
            .expect("the free run");
        let pushes = setup
            .run(&self.pushes, EstimatorKind::Observer)
            .expect("the pushes' run");
        let request = CalibrationRequest {
            settings: MonitorSettings::defaults(
                setup.bounds(),
                setup.robot().description(),
                TorqueSide::Motor,
            )
            .expect("finite bounds"),
            margin: DEFAULT_MARGIN,
            log: "free.csv".into(),
            robot: setup.robot().name().into(),
        };
        let calibrated = calibrate(
            setup.model().clone(),
            &mut log_of(&free, "free.csv"),
            &request,
        )
        .expect("calibrates");
        let replayed = replay(
            setup.model().clone(),
            &mut log_of(&pushes, "pushes.csv"),
            &calibrated,
            &mut std::io::sink(),
        )
        .expect("replays")
        .detections;
        let unexplained_power = free
            .rows
            .iter()
            .filter(|row| row.t >= DEFAULT_ARMING_DELAY)
            .map(|row| {
                let modelled = setup.model().friction(&row.qd);
                (0..N)
                    .map(|i| (self.plant_friction[i].torque(row.qd[i]) - modelled[i]) * row.qd[i])
                    .sum::<f64>()
                    .abs()
            })
            .fold(0.0, f64::max);
        Found {
            pushes: self
                .pushes
                .forces()
                .expect("forces")
                .forces()
                .iter()
                .map(|f| (f.start, f.end))
                .collect(),
            run: pushes.detections,
            calibrated,
            replayed,
            unexplained_power,
        }
    }
}

/// The logs' description of `arm` (its friction and armature).
fn drives(arm: &str) -> PathBuf {
    logs_folder().join(format!("{arm}.toml"))
}

/// The joint friction of a description file.
fn friction_of(robot: &Path) -> Vec<JointFriction> {
    dynamics::description::RobotDescription::load(robot)
        .expect("loads")
        .joints
        .iter()
        .map(|joint| joint.friction)
        .collect()
}

fn pipeline(arm: &str, robot: &Path, plant: &str, plant_friction: Vec<JointFriction>) -> Found {
    let (free, pushes) = pick(arm, robot, plant);
    let robot = pushes.robot.clone();
    let request = ArmRequest {
        robot: &robot,
        model: None,
        bound_samples: pushes.observer.bound_samples,
        max_samples: usize::MAX,
    };
    dispatch(
        request,
        Pipeline {
            free,
            pushes,
            plant_friction,
        },
    )
    .expect("sets up")
}

/// Every push has a detection that starts within it, and every detection starts within a push
/// or the settling of the residuals after it (five time constants, 5/K).
fn assert_every_push_and_nothing_else(arm: &str, pushes: &[(f64, f64)], found: &[Detection]) {
    let settle = 5.0 / DEFAULT_GAIN;
    for &(start, end) in pushes {
        assert!(
            found.iter().any(|d| start <= d.start && d.start <= end),
            "{arm}: the push at {start} s is missed: {found:?}"
        );
    }
    for detection in found {
        assert!(
            pushes
                .iter()
                .any(|&(start, end)| start <= detection.start && detection.start <= end + settle),
            "{arm}: a false alarm at {} s",
            detection.start
        );
    }
}

fn with_friction_in_the_model(arm: &str) {
    let robot = drives(arm);
    let found = pipeline(arm, &robot, "", friction_of(&robot));
    assert_eq!(found.pushes.len(), 2);
    assert_eq!(
        (found.run.missed, found.run.false_alarms),
        (0, 0),
        "{arm}: on the scenario's thresholds: {:?}",
        found.run.events
    );
    assert_every_push_and_nothing_else(arm, &found.pushes, &found.replayed);
}

#[test]
fn with_its_friction_in_the_model_every_push_on_the_puma_is_detected_and_nothing_else() {
    with_friction_in_the_model("puma560");
}

#[test]
fn with_its_friction_in_the_model_every_push_on_the_panda_is_detected_and_nothing_else() {
    with_friction_in_the_model("panda7");
}

/// The pushes' run with the friction in the model, and its log replayed with the run's own
/// settings and thresholds: per sample the same σ, r, q̇̂ and detection flag.
struct RunAndReplay {
    pushes: Scenario,
}

impl ArmTask for RunAndReplay {
    type Output = ();

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) {
        let run = setup
            .run(&self.pushes, EstimatorKind::Observer)
            .expect("the pushes' run");
        let own = ThresholdFile::of_run(&run);
        let mut timeseries = Vec::new();
        let replayed = replay(
            setup.model().clone(),
            &mut log_of(&run, "pushes.csv"),
            &own,
            &mut timeseries,
        )
        .expect("replays");
        assert_eq!(replayed.samples, run.rows.len() as u64);
        // The run steps by 1/f_s, the replay by the difference of the log's times k/f_s: the two
        // steps agree to 2 ulp(13 s) = 3.6e-15 s, 3.6e-12 of a step. r and σ are contracting
        // filters of a balance of torques (eq. 15) and of powers (eq. 11) times the step, q̇̂ of
        // accelerations: each differs by that order relative to the terms it balances (the
        // drive torque, its power, the velocity). Allowed: 1e-9 of their peaks, a thousand
        // times that.
        let text = String::from_utf8(timeseries).expect("UTF-8");
        let mut lines = text.lines();
        assert!(lines.next().expect("a header").starts_with("t,sigma,r1,"));
        let peak = |f: &dyn Fn(&detector::simulation::Row<N>) -> f64| {
            run.rows.iter().map(|row| f(row).abs()).fold(0.0, f64::max)
        };
        let sigma_scale = peak(&|row| (0..N).map(|i| row.tau_m[i] * row.qd_hat[i]).sum());
        let r_scale: [f64; N] = std::array::from_fn(|i| peak(&|row| row.tau_m[i]));
        let qd_scale: [f64; N] = std::array::from_fn(|i| peak(&|row| row.qd_hat[i]));
        for (row, line) in run.rows.iter().zip(lines) {
            let fields: Vec<&str> = line.split(',').collect();
            let value = |column: usize| fields[column].parse::<f64>().expect("a number");
            let at = format!("t = {} s", row.t);
            let close = |got: f64, want: f64, scale: f64, what: &str| {
                assert!(
                    (got - want).abs() <= 1e-9 * scale,
                    "{what} at {at}: replayed {got}, run {want}"
                );
            };
            close(value(0), row.t, 1.0, "t");
            close(value(1), row.sigma, sigma_scale, "σ");
            for i in 0..N {
                close(value(2 + i), row.r[i], r_scale[i], "r");
                close(value(2 + N + i), row.qd_hat[i], qd_scale[i], "q̇̂");
            }
            assert_eq!(fields[2 + 2 * N] == "1", row.collision, "the flag at {at}");
        }
        assert!(
            run.rows.iter().any(|row| row.collision),
            "the pushes are detected"
        );
    }
}

#[test]
fn a_run_with_plant_friction_replayed_from_its_log_senses_what_the_run_sensed() {
    let (_, pushes) = pick("puma560", &drives("puma560"), "");
    let robot = pushes.robot.clone();
    let request = ArmRequest {
        robot: &robot,
        model: None,
        bound_samples: None,
        max_samples: usize::MAX,
    };
    dispatch(request, RunAndReplay { pushes }).expect("sets up");
}

/// The PUMA's wrapper of the recorded logs with every joint's friction set to none, written to
/// a scratch folder: the model without the friction the plant has.
fn frictionless_puma(dir: &Path) -> PathBuf {
    let wrapper = std::fs::read_to_string(drives("puma560")).expect("readable");
    let urdf = logs_folder().join("puma560.urdf");
    let mut text = wrapper.replacen(
        "urdf = \"puma560.urdf\"",
        &format!("urdf = {:?}", urdf.to_str().unwrap()),
        1,
    );
    text.push_str("\n[friction]\n");
    for joint in 1..=6 {
        text.push_str(&format!(
            "puma560_joint{joint} = {{ viscous = 0.0, coulomb = 0.0 }}\n"
        ));
    }
    let path = dir.join("puma560.toml");
    std::fs::write(&path, text).expect("written");
    path
}

#[test]
fn without_the_plants_friction_in_the_model_sigma_drifts_and_the_thresholds_fail() {
    let dir = crate::common::scratch("plant-friction");
    let robot = frictionless_puma(&dir);
    let plant_friction = friction_of(&drives("puma560"));
    let list = |f: fn(&JointFriction) -> f64| {
        let values: Vec<String> = plant_friction.iter().map(|j| f(j).to_string()).collect();
        values.join(", ")
    };
    let plant = format!(
        "\n[plant.friction]\nviscous = [{}]\ncoulomb = [{}]\n",
        list(|j| j.viscous),
        list(|j| j.coulomb)
    );
    let found = pipeline("puma560", &robot, &plant, plant_friction);
    std::fs::remove_dir_all(&dir).unwrap();
    // σ (eq. 11) is a unit-gain first-order filter, time constant 1/k_σ = 20 ms, of the power
    // the model does not explain; the friction's power varies over the path's segments
    // (0.5 s and longer), which the filter passes nearly whole: half its peak is a loose floor.
    let calibration = found.calibrated.calibration.as_ref().expect("calibrated");
    assert!(
        calibration.peak_sigma >= 0.5 * found.unexplained_power,
        "σ peaks at {} W on the free run, the unexplained friction power at {} W",
        calibration.peak_sigma,
        found.unexplained_power
    );
    let settle = 5.0 / DEFAULT_GAIN;
    let missed = found
        .pushes
        .iter()
        .filter(|&&(start, end)| {
            !found
                .replayed
                .iter()
                .any(|d| start <= d.start && d.start <= end)
        })
        .count();
    let false_alarms = found
        .replayed
        .iter()
        .filter(|d| {
            !found
                .pushes
                .iter()
                .any(|&(start, end)| start <= d.start && d.start <= end + settle)
        })
        .count();
    assert!(
        missed + false_alarms > 0,
        "calibrated thresholds σ {} W, r {:?}: every push detected, nothing else",
        found.calibrated.thresholds.sigma,
        found.calibrated.thresholds.r
    );
    assert!(
        found.run.missed + found.run.false_alarms > 0,
        "the scenario's thresholds: every push detected, nothing else"
    );
}
