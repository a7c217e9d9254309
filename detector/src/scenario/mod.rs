//! Scenarios as data: the robot, gains, threshold, observer bounds, sample rate, encoders,
//! plant mass scale, duration, initial state, the desired path with its phase labels and the
//! applied forces with their contact points, read from TOML. The paper's three variants and the
//! pick-and-place tasks of the 6- and 7-joint arms are built into the binary ([`BUILTIN`]); any
//! other file works the same way.
//!
//! Every key is required unless documented as optional, unknown keys are errors, and values
//! are checked against the robot (one value per joint, frames it has): an error names the
//! scenario and the key. This module reads and assembles; each part checks itself:
//!
//! - `timing`: the top-level `duration`, `sample_rate_hz`, `plant_substeps`;
//! - `sections`: `[plant]`, `[controller]`, `[residual]`, `[observer]`, `[detection]`,
//!   `[identification]`;
//! - `initial`: `[initial]`, against the robot;
//! - `trajectory`: `[trajectory]`, against the robot;
//! - `forces`: the `[[force]]` tables, against the robot's frames;
//! - `[sensor]`: [`SensorSection::validate`];
//! - `joint_values`: one value per joint in every per-joint key;
//! - `check`, `error`: what a check finds ([`SectionError`]) and the error naming the scenario
//!   ([`ScenarioError`]).

mod check;
mod error;
mod forces;
mod initial;
mod joint_values;
mod sections;
mod timing;
mod trajectory;

pub use check::SectionError;
pub use error::ScenarioError;
pub use initial::InitialSection;
pub use joint_values::JointValues;
pub use sections::{
    ControllerSection, DEFAULT_MOMENTUM_FLOOR, DEFAULT_MOMENTUM_MARGIN, DetectionSection,
    IdentificationSection, ObserverSection, PlantSection, ResidualSection,
};
pub use timing::{DEFAULT_PLANT_SUBSTEPS, DEFAULT_SAMPLE_RATE_HZ, MAX_DURATION};

use crate::detection::Phase;
use crate::robot::{DEFAULT_ROBOT, Robot};
use crate::sensor::SensorSection;
use crate::simulation::{AppliedForce, ForceSchedule, Timing};
use crate::trajectory::Trajectory;
use dynamics::description::toml_error::one_line;
use serde::Deserialize;
use std::io::Read as _;
use std::path::Path;

/// The built-in scenarios, by name, as TOML text.
pub const BUILTIN: &[(&str, &str)] = &[
    ("ideal", include_str!("../../scenarios/ideal.toml")),
    ("uncertain", include_str!("../../scenarios/uncertain.toml")),
    ("compliant", include_str!("../../scenarios/compliant.toml")),
    (
        "puma560-pick",
        include_str!("../../scenarios/puma560-pick.toml"),
    ),
    (
        "puma560-pick-ideal",
        include_str!("../../scenarios/puma560-pick-ideal.toml"),
    ),
    (
        "panda7-pick",
        include_str!("../../scenarios/panda7-pick.toml"),
    ),
    (
        "panda7-pick-ideal",
        include_str!("../../scenarios/panda7-pick-ideal.toml"),
    ),
];

/// The start-up stretch of a run \[s\] (x̂₂(0) = 0 against q̇(0) ≠ 0): the observer converges
/// within a few 1/k₀ and σ's start-up event decays within 5/k_σ = 0.1 s; the momentum
/// calibration searches the force-free run from here on, figures scale their y axes and the
/// summary reports the velocity error from here on.
pub const STARTUP_END: f64 = 0.25;

/// The largest scenario file read \[bytes\], as for robot descriptions: 16 MiB, far beyond any
/// scenario (the built-in ones are about 4 KiB), so that a wrong path (`/dev/zero`) fails at
/// once.
pub const MAX_FILE_BYTES: u64 = dynamics::description::MAX_FILE_BYTES;

/// One scenario: the file's keys, its robot resolved, and what errors call it.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name, used in reports.
    pub name: String,
    /// Optional: one line for reports.
    pub description: String,
    /// Optional (`robot`, default [`DEFAULT_ROBOT`], the Table 1 arm): the arm, a built-in
    /// robot by name or a description file by path (relative to the scenario's folder).
    pub robot: Robot,
    /// Duration \[s\].
    pub duration: f64,
    /// Optional: sample rate of the controller, observer and residuals \[Hz\], default
    /// [`DEFAULT_SAMPLE_RATE_HZ`].
    pub sample_rate_hz: f64,
    /// Optional: RK4 steps of the plant per sample interval, default [`DEFAULT_PLANT_SUBSTEPS`].
    pub plant_substeps: u32,
    /// The true robot.
    pub plant: PlantSection,
    /// Controller gains.
    pub controller: ControllerSection,
    /// Residual gains.
    pub residual: ResidualSection,
    /// Observer bounds.
    pub observer: ObserverSection,
    /// Detection threshold and detector.
    pub detection: DetectionSection,
    /// Optional: isolation and identification.
    pub identification: IdentificationSection,
    /// Initial state.
    pub initial: InitialSection,
    /// Desired motion with phase labels: a Cartesian path of the end effector or a
    /// joint-space path.
    pub trajectory: Trajectory,
    /// Optional: forces at points of the links (`[[force]]` tables).
    pub force: Vec<AppliedForce>,
    /// Optional: the joint encoders' resolution and noise (absent: exact readings).
    pub sensor: SensorSection,
    /// Not a key: what errors call the scenario, the built-in name or the file's path as given.
    pub source: String,
}

/// A scenario file's keys, as TOML has them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    robot: Option<String>,
    duration: f64,
    #[serde(default = "timing::default_sample_rate_hz")]
    sample_rate_hz: f64,
    #[serde(default = "timing::default_plant_substeps")]
    plant_substeps: u32,
    plant: PlantSection,
    controller: ControllerSection,
    residual: ResidualSection,
    observer: ObserverSection,
    detection: DetectionSection,
    #[serde(default)]
    identification: IdentificationSection,
    initial: InitialSection,
    trajectory: Trajectory,
    #[serde(default)]
    force: Vec<AppliedForce>,
    #[serde(default)]
    sensor: SensorSection,
}

impl Scenario {
    /// A built-in scenario by name, or else a scenario file at that path (refused unread
    /// beyond [`MAX_FILE_BYTES`], and unopened if it is not a regular file: a named pipe or a
    /// device, [`crate::input::open_regular`]); a description path in its `robot` is relative
    /// to the file's folder.
    pub fn load(name_or_path: &str) -> Result<Scenario, ScenarioError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(name, _)| *name == name_or_path) {
            return Scenario::parse(text, name);
        }
        let not_found = |error: std::io::Error| ScenarioError::NotFound {
            name: name_or_path.to_owned(),
            builtins: BUILTIN
                .iter()
                .map(|(name, _)| *name)
                .collect::<Vec<_>>()
                .join(", "),
            message: error.to_string(),
        };
        let mut text = String::new();
        crate::input::open_regular(Path::new(name_or_path))
            .and_then(|file| file.take(MAX_FILE_BYTES + 1).read_to_string(&mut text))
            .map_err(not_found)?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(ScenarioError::TooLarge {
                scenario: name_or_path.to_owned(),
                limit: MAX_FILE_BYTES,
            });
        }
        Scenario::parse_in(&text, name_or_path, Path::new(name_or_path).parent())
    }

    /// Parses and validates TOML text; `source` names it in errors (and becomes
    /// [`source`](Self::source)); a description path in its `robot` is relative to the working
    /// directory.
    pub fn parse(text: &str, source: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse_in(text, source, None)
    }

    /// [`parse`](Self::parse) with a description path in `robot` relative to `folder`.
    pub fn parse_in(
        text: &str,
        source: &str,
        folder: Option<&Path>,
    ) -> Result<Scenario, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|error| ScenarioError::Parse {
            scenario: source.to_owned(),
            message: one_line(text, &error),
        })?;
        let spec = file.robot.as_deref().unwrap_or(DEFAULT_ROBOT);
        let robot = Robot::resolve(spec, folder).map_err(|error| ScenarioError::Parse {
            scenario: source.to_owned(),
            message: error.to_string(),
        })?;
        let scenario = Scenario {
            name: file.name,
            description: file.description,
            robot,
            duration: file.duration,
            sample_rate_hz: file.sample_rate_hz,
            plant_substeps: file.plant_substeps,
            plant: file.plant,
            controller: file.controller,
            residual: file.residual,
            observer: file.observer,
            detection: file.detection,
            identification: file.identification,
            initial: file.initial,
            trajectory: file.trajectory,
            force: file.force,
            sensor: file.sensor,
            source: source.to_owned(),
        };
        scenario.check_lengths(Some(text))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The per-joint keys with their values.
    fn joint_values(&self) -> Vec<(&'static str, &JointValues)> {
        let mut keys = vec![
            ("controller.kp", &self.controller.kp),
            ("controller.kd", &self.controller.kd),
            ("residual.k_r", &self.residual.k_r),
        ];
        let optional = [
            (
                "detection.momentum_thresholds",
                &self.detection.momentum_thresholds,
            ),
            ("initial.q", &self.initial.q),
            ("initial.velocity", &self.initial.velocity),
            ("plant.friction.viscous", &self.plant.friction.viscous),
            ("plant.friction.coulomb", &self.plant.friction.coulomb),
            ("plant.friction.width", &self.plant.friction.width),
        ];
        keys.extend(
            optional
                .into_iter()
                .filter_map(|(key, values)| values.as_ref().map(|values| (key, values))),
        );
        keys
    }

    /// One value per joint in every per-joint key; with `text`, an error names the line.
    fn check_lengths(&self, text: Option<&str>) -> Result<(), ScenarioError> {
        let (joints, robot) = (self.robot.joints(), self.robot.name());
        for (key, values) in self.joint_values() {
            if let Some(message) = values.length_error(key, joints, robot, text) {
                return Err(ScenarioError::Parse {
                    scenario: self.source.clone(),
                    message,
                });
            }
        }
        Ok(())
    }

    /// Checks every value's range, and the values that depend on the robot (one per joint,
    /// frames it has, the elbow arm for Cartesian paths), section by section in file order,
    /// naming the scenario by its [`source`](Self::source).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.check_lengths(None)?;
        let named = |error| ScenarioError::in_scenario(&self.source, error);
        timing::validate(&self.timing()).map_err(named)?;
        self.plant.validate().map_err(named)?;
        self.controller.validate().map_err(named)?;
        self.residual.validate().map_err(named)?;
        self.observer.validate().map_err(named)?;
        self.detection.validate().map_err(named)?;
        self.initial.validate(&self.robot).map_err(named)?;
        trajectory::validate(&self.trajectory, &self.robot).map_err(named)?;
        self.sensor
            .validate()
            .map_err(|error| named(SectionError::from(error)))?;
        forces::validate(&self.force, &self.robot).map_err(named)
    }

    /// The run's timing.
    pub fn timing(&self) -> Timing {
        Timing {
            sample_rate_hz: self.sample_rate_hz,
            plant_substeps: self.plant_substeps,
            duration: self.duration,
        }
    }

    /// The forces as a schedule (validated by [`validate`](Self::validate)).
    pub fn forces(&self) -> Result<ForceSchedule, crate::simulation::ForceError> {
        ForceSchedule::new(self.force.clone())
    }

    /// The phases of the path: consecutive segments with the same label merged, unlabelled
    /// segments labelled `-`, and the rest after the path's end (if the run is longer) part
    /// of the last phase.
    pub fn phases(&self) -> Vec<Phase> {
        let mut phases: Vec<Phase> = Vec::new();
        for (start, end, phase) in self.trajectory.segments() {
            let label = phase.unwrap_or("-").to_owned();
            match phases.last_mut() {
                Some(last) if last.label == label => last.end = end,
                _ => phases.push(Phase { label, start, end }),
            }
        }
        if let Some(last) = phases.last_mut() {
            last.end = last.end.max(self.duration);
        }
        phases
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choice::DetectorKind;

    #[test]
    fn builtins_parse_and_have_their_phases() {
        let labels = |scenario: &Scenario| -> Vec<String> {
            scenario.phases().into_iter().map(|p| p.label).collect()
        };
        for (name, _) in BUILTIN {
            let scenario = Scenario::load(name).unwrap();
            assert_eq!(&scenario.name, name);
            if ["ideal", "uncertain", "compliant"].contains(name) {
                assert_eq!(scenario.robot.name(), "elbow3r");
                assert_eq!(labels(&scenario), ["A", "B", "C", "D", "E", "F", "G"]);
                assert_eq!(scenario.force.len(), 4);
            } else {
                let task = [
                    "home", "approach", "pick", "lift", "transfer", "place", "retreat", "return",
                    "home",
                ];
                assert_eq!(labels(&scenario), task, "{name}");
                assert_eq!(scenario.trajectory.duration(), 13.0, "{name}");
                assert_eq!(scenario.force.len(), 2, "{name}");
            }
        }
    }

    fn ideal_with(from: &str, to: &str) -> Result<Scenario, ScenarioError> {
        let text = BUILTIN[0].1;
        assert!(text.contains(from), "{from}");
        Scenario::parse(&text.replacen(from, to, 1), "edited")
    }

    #[test]
    fn errors_name_the_key() {
        let message = |from, to| ideal_with(from, to).unwrap_err().to_string();
        assert!(message("threshold = 8.0", "threshold = -8.0").contains("`detection.threshold`"));
        assert!(message("threshold = 8.0", "treshold = 8.0").contains("treshold"));
        assert!(
            message("kd = [70.0, 70.0, 70.0]", "kd = [70.0, -1.0, 70.0]")
                .contains("`controller.kd[1]`")
        );
        assert!(message("plant_substeps = 2", "plant_substeps = 0").contains("`plant_substeps`"));
        assert!(message("end = 2.8", "end = 2.1").contains("`force[0]`"));
        assert!(message("duration = 13.0", "duration = \"long\"").contains("duration"));
        assert!(message("name = \"ideal\"\n", "").contains("name"));
    }

    /// Control characters of a file (ESC, BEL, NUL), raw or written as TOML escapes, reach no
    /// message raw: the excerpt of a line, an unknown key, a `robot` path, a force's name.
    #[test]
    fn control_characters_of_the_file_are_escaped_in_messages() {
        let cases = [
            ("threshold = 8.0", "threshold = 8.0\u{1b}[31m\u{7}\u{0}"),
            (
                "threshold = 8.0",
                "threshold = 8.0\n\"\\u001b[2J\\u0000\" = 1",
            ),
            (
                "name = \"ideal\"",
                "name = \"ideal\"\nrobot = \"\\u0007no\\u001bfile.toml\"",
            ),
            (
                "name = \"B1\"\nshape = \"pulse\"\nstart = 2.2\nend = 2.8",
                "name = \"\\u001b]0;B1\\u0007\"\nshape = \"pulse\"\nstart = 2.2\nend = 2.1",
            ),
        ];
        for (from, to) in cases {
            let message = ideal_with(from, to).unwrap_err().to_string();
            assert!(!message.chars().any(char::is_control), "{message:?}");
            assert!(
                message.contains("\\u{1b}") || message.contains("\\u{7}"),
                "{message}"
            );
        }
    }

    /// The optional detection and identification keys that `ideal.toml` documents in comments
    /// parse when uncommented; absent, they default to the paper's detector.
    #[test]
    fn documented_detection_keys_parse() {
        let defaults = Scenario::load("ideal").unwrap();
        assert_eq!(defaults.detection.detector, DetectorKind::Energy);
        assert_eq!(defaults.detection.momentum_thresholds, None);
        assert_eq!(defaults.detection.arming_delay, 0.0);
        assert!(!defaults.identification.bias_compensation);
        let text = BUILTIN[0]
            .1
            .replace("# detector = \"energy\"", "detector = \"combined\"")
            .replace("# momentum_", "momentum_")
            .replace("# arming_delay = 0.0", "arming_delay = 0.5")
            .replace("# [identification]", "[identification]")
            .replace("# bias_compensation = false", "bias_compensation = true");
        let scenario = Scenario::parse(&text, "uncommented").unwrap();
        let detection = &scenario.detection;
        assert_eq!(detection.detector, DetectorKind::Combined);
        assert_eq!(
            detection
                .momentum_thresholds
                .as_ref()
                .and_then(|t| t.array()),
            Some([3.0, 10.0, 2.0])
        );
        assert_eq!(detection.momentum_margin, DEFAULT_MOMENTUM_MARGIN);
        assert_eq!(detection.momentum_floor, DEFAULT_MOMENTUM_FLOOR);
        assert_eq!(detection.arming_delay, 0.5);
        // The force-free calibration starts where the detector is armed, if that is later
        // than the start-up's end.
        assert_eq!(detection.calibration().from, 0.5);
        assert_eq!(defaults.detection.calibration().from, STARTUP_END);
        assert!(scenario.identification.bias_compensation);
    }

    #[test]
    fn parse_errors_are_one_line_with_the_offending_line() {
        let error = ideal_with("threshold = 8.0", "threshold = 8.0\ndetector = \"psychic\"")
            .unwrap_err()
            .to_string();
        assert_eq!(error.lines().count(), 1, "{error}");
        assert!(error.contains("(`detector = \"psychic\""), "{error}");
        assert!(error.contains("line "), "{error}");
    }

    #[test]
    fn unknown_scenario_lists_the_builtins() {
        let error = Scenario::load("no-such-scenario.toml")
            .unwrap_err()
            .to_string();
        assert!(error.contains("ideal, uncertain, compliant"), "{error}");
    }
}
