//! Scenarios on any arm: the `robot` key (a built-in or a description file relative to the
//! scenario), the nominal model it gets (generated where built in, Newton–Euler otherwise),
//! per-joint keys and frames checked against the robot, Cartesian segments only on the elbow
//! arm; each error one line naming the scenario and the key.

use crate::common;
use detector::choice::ModelChoice;
use detector::experiment::{ArmRequest, ArmTask, NominalModel, Setup, dispatch};
use detector::scenario::{BUILTIN, Scenario};

/// The scenario text of a built-in.
fn text(name: &str) -> &'static str {
    BUILTIN.iter().find(|(n, _)| *n == name).unwrap().1
}

/// `panda7-pick-ideal` with `from` replaced by `to`, parsed.
fn edited(from: &str, to: &str) -> Result<Scenario, String> {
    let text = text("panda7-pick-ideal");
    assert!(text.contains(from), "{from}");
    Scenario::parse(&text.replacen(from, to, 1), "edited.toml").map_err(|e| e.to_string())
}

#[test]
fn per_joint_keys_and_frames_are_checked_against_the_robot() {
    let cases = [
        (
            "kd = [40.0, 40.0, 40.0, 40.0, 100.0, 100.0, 100.0]",
            "kd = [40.0, 40.0, 40.0, 40.0, 100.0, 100.0]",
            "(`kd = [40.0, 40.0, 40.0, 40.0, 100.0, 100.0]`): `controller.kd`: expected 7 values, one per joint of robot `panda7`, got 6",
        ),
        (
            "q = [0.0, -0.639, 0.0, -2.634, 0.0, 1.995, 0.785]",
            "q = [0.0, -0.639, 0.0]",
            "`initial.q`: expected 7 values, one per joint of robot `panda7`, got 3",
        ),
        (
            "link = \"panda7_link5\"",
            "link = \"forearm\"",
            "`force[0].link` = \"forearm\": robot `panda7` has no frame of this name; its frames: panda7_link1, panda7_link2, panda7_link3, panda7_link4, panda7_link5, panda7_link6, panda7_link7",
        ),
        (
            "to = [0.340, 0.185, 0.197, -2.052, -0.051, 2.233, 1.342]",
            "to = [0.340, 0.185]",
            "`trajectory`: trajectory segment 2 (joint): `to`: has 2 values, the robot has 7 joints",
        ),
        (
            "q = [0.0, -0.639, 0.0, -2.634, 0.0, 1.995, 0.785]",
            "position = [0.4, 0.2, 0.7]\nbranch = { shoulder = \"front\", elbow = \"up\" }",
            "`initial.position`: an end-effector position needs the elbow arm's closed-form inverse kinematics, and robot `panda7` is not the elbow arm: give `initial.q`",
        ),
        (
            "mass_scale = 1.0",
            "mass_scale = 1.0\n[plant.friction]\nviscous = [0.1, 0.1]",
            "line 17, column 11 (`viscous = [0.1, 0.1]`): `plant.friction.viscous`: expected 7 values, one per joint of robot `panda7`, got 2",
        ),
        (
            "eta = 0.5",
            "eta = 0.5\nbound_samples = 0",
            "`observer.bound_samples` = 0: must be 1 to 10000000",
        ),
        (
            "robot = \"panda7\"",
            "robot = \"panda8\"",
            "`robot` = \"panda8\": neither a built-in robot (elbow3r, panda7, panda7_urdf, planar2r, puma560, scara) nor a robot description file (.toml or .urdf): no file panda8",
        ),
    ];
    for (from, to, needle) in cases {
        let error = edited(from, to).unwrap_err();
        assert!(error.starts_with("scenario `edited.toml`: "), "{error}");
        assert!(error.contains(needle), "`{error}` lacks `{needle}`");
        assert_eq!(error.lines().count(), 1, "{error}");
    }
}

#[test]
fn cartesian_segments_are_the_elbow_arms_only() {
    let cartesian =
        "[[trajectory.segment]]\nkind = \"line\"\nto = [0.7, 0.2, 0.7]\nduration = 1.0\n";
    let text = text("panda7-pick-ideal");
    let at = text.find("[[trajectory.segment]]").unwrap();
    let with_start = format!(
        "{}[trajectory]\nstart = [0.4, 0.2, 0.7]\n\n{cartesian}\n[[trajectory.segment]]\nkind = \"rest\"\nduration = 12.0\n{}",
        &text[..at],
        &text[text.find("# A person").unwrap()..]
    );
    let error = Scenario::parse(&with_start, "cartesian.toml")
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("`trajectory`: segment 1 (line): a Cartesian path needs the closed-form inverse kinematics of the elbow arm, and robot `panda7` is not the elbow arm: use joint-space segments (`rest`, `joint`, `via`) without `trajectory.start`"),
        "{error}"
    );
    // The elbow arm runs a joint-space path too, from `initial.position` on its branch.
    let ideal = text_of_ideal_with_joint_path();
    let scenario = Scenario::parse(&ideal, "elbow-joint.toml").unwrap();
    let rows = common::setup()
        .simulate(&scenario, detector::choice::EstimatorKind::Observer)
        .unwrap();
    let last = rows.last().unwrap();
    for (q, target) in last.q.iter().zip([0.5, 0.4, -1.2]) {
        assert!((q - target).abs() < 1e-3, "{:?}", last.q);
    }
}

/// `ideal` with a joint-space path instead of the paper's.
fn text_of_ideal_with_joint_path() -> String {
    let ideal = text("ideal");
    let head = &ideal[..ideal.find("# Desired end-effector path").unwrap()];
    format!(
        "{}[[trajectory.segment]]\nkind = \"joint\"\nto = [0.5, 0.4, -1.2]\nduration = 2.0\n\n\
         [[trajectory.segment]]\nkind = \"rest\"\nduration = 1.0\n",
        head.replacen("duration = 13.0", "duration = 3.0", 1)
    )
}

/// What a dispatched task sees: the joint count, the model and the bounds' method.
struct Describe;

impl ArmTask for Describe {
    type Output = (usize, String, String);

    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output {
        let method = serde_json::to_value(setup.bounds_method()).unwrap()["method"]
            .as_str()
            .unwrap()
            .to_owned();
        (N, setup.model_name(), method)
    }
}

fn request(robot: &detector::robot::Robot, model: Option<ModelChoice>) -> ArmRequest<'_> {
    ArmRequest {
        robot,
        model,
        bound_samples: Some(16),
        max_samples: 1000,
    }
}

/// A built-in name or an unchanged copy of its file runs the generated model, an edited copy
/// the generic one; `--model generated` on it, and a prismatic joint without limits, are errors
/// that say what to do.
#[test]
fn the_robot_key_picks_the_model_and_the_joint_count() {
    let dir = common::scratch("robots");
    let source = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../dynamics/robots/panda7.toml"
    );
    let original = std::fs::read_to_string(source).unwrap();
    std::fs::create_dir_all(dir.join("arms")).unwrap();
    std::fs::write(dir.join("arms/panda7.toml"), &original).unwrap();
    std::fs::write(
        dir.join("arms/heavy.toml"),
        original.replacen("mass = 4.970684", "mass = 5.5", 1),
    )
    .unwrap();
    let with_robot = |robot: &str| {
        let text = text("panda7-pick-ideal").replacen(
            "robot = \"panda7\"",
            &format!("robot = \"arms/{robot}\""),
            1,
        );
        let path = dir.join(format!("{robot}.toml"));
        std::fs::write(&path, text).unwrap();
        Scenario::load(path.to_str().unwrap()).unwrap()
    };
    let copy = with_robot("panda7.toml");
    assert_eq!(copy.robot.generated(), Some("panda7"));
    let run = |scenario: &Scenario, model| dispatch(request(&scenario.robot, model), Describe);
    assert_eq!(
        run(&copy, None).unwrap(),
        (7, "generated".to_owned(), "sampled".to_owned())
    );
    let heavy = with_robot("heavy.toml");
    assert_eq!(heavy.robot.generated(), None);
    assert_eq!(heavy.robot.name(), "heavy");
    assert_eq!(run(&heavy, None).unwrap().1, "newton-euler");
    let error = run(&heavy, Some(ModelChoice::Generated))
        .unwrap_err()
        .to_string();
    assert!(
        error.starts_with("--model generated: robot `heavy` (`robot` = \"arms/heavy.toml\") has no built-in generated model"),
        "{error}"
    );
    let elbow = Scenario::load("ideal").unwrap();
    assert_eq!(
        run(&elbow, Some(ModelChoice::NewtonEuler)).unwrap(),
        (3, "newton-euler".to_owned(), "grid".to_owned())
    );
    let scara = detector::robot::Robot::resolve("scara", None).unwrap();
    let error = dispatch(request(&scara, None), Describe)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("joint 3 (`joint3`) is prismatic and has no position limits: give its `limits = { lower, upper }` [m]"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// More joints than the lab's arrays are built for is refused when the scenario is read.
#[test]
fn more_than_seven_joints_are_refused() {
    let dir = common::scratch("eight");
    let joint = "[[joint]]\nkind = \"revolute\"\na = 0.1\nalpha = 0\nd = 0.0\n[joint.link]\nmass = 1.0\ncom = [0.05, 0.0, 0.0]\ncylinder = { length = 0.1, radius = 0.02, axis = \"x\" }\n";
    let robot = format!("gravity = [0.0, 0.0, -9.81]\n{}", joint.repeat(8));
    std::fs::write(dir.join("eight.toml"), robot).unwrap();
    let scenario =
        text("panda7-pick-ideal").replacen("robot = \"panda7\"", "robot = \"eight.toml\"", 1);
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    let error = Scenario::load(path.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        error.ends_with("`robot` = \"eight.toml\": robot `eight` has 8 joints; the lab runs arms of 1 to 7 joints"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
