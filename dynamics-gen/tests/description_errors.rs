//! Every bad description is rejected with a message naming the file, the joint and the key.

use dynamics_gen::{Angle, Inertia, JointKind, RobotDescription};

/// A valid two-joint description; each case below edits one line of it.
const VALID: &str = r#"
gravity = [0, 0, -9.81]

[[joint]]
kind = "revolute"
a = 0
alpha = "pi/2"
d = 0.5
[joint.link]
mass = 15.0
com = [0.0, -0.25, 0.0]
cylinder = { length = 0.5, radius = 0.2, axis = "y" }

[[joint]]
kind = "prismatic"
a = 0.5
alpha = 0.0
theta = "-90deg"
offset = 0.1
[joint.link]
mass = 10.0
com = [-0.25, 0.0, 0.0]
inertia = [[0.2, 0.0, 0.0], [0.0, 0.3, 0.0], [0.0, 0.0, 0.4]]
"#;

const FILE: &str = "robots/arm.toml";

/// The error message of `VALID` with `from` replaced by `to` (exactly once).
fn error_of(from: &str, to: &str) -> String {
    assert_eq!(VALID.matches(from).count(), 1, "{from:?} must occur once");
    let source = VALID.replacen(from, to, 1);
    match RobotDescription::parse("arm", &source, FILE) {
        Ok(_) => panic!("accepted a description with {to:?}"),
        Err(error) => error.to_string(),
    }
}

/// `error_of(from, to)` is exactly `expected`.
macro_rules! rejects {
    ($($name:ident: $from:expr => $to:expr, $expected:expr;)*) => {
        $(
            #[test]
            fn $name() {
                assert_eq!(error_of($from, $to), $expected);
            }
        )*
    };
}

#[test]
fn the_valid_description_parses_as_written() {
    let robot = RobotDescription::parse("arm", VALID, FILE).expect("valid");
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.gravity, [0.0, 0.0, -9.81]);
    let (first, second) = (&robot.joints[0], &robot.joints[1]);
    assert_eq!(first.kind, JointKind::Revolute);
    assert_eq!(first.alpha, Angle::pi_fraction(1, 2));
    assert_eq!(first.link.inertia_tensor()[1][1], 15.0 * 0.2 * 0.2 / 2.0);
    assert_eq!(second.kind, JointKind::Prismatic);
    assert_eq!(second.theta, Angle::pi_fraction(-1, 2));
    assert_eq!(second.d, 0.1);
    assert!(matches!(second.link.inertia, Inertia::Tensor(_)));
}

rejects! {
    missing_mass: "mass = 15.0\n" => "",
        "robots/arm.toml: joint 1: `link.mass`: missing key";
    missing_d_of_revolute_joint: "d = 0.5\n" => "",
        "robots/arm.toml: joint 1: `d`: missing key";
    missing_cylinder_axis: ", axis = \"y\"" => "",
        "robots/arm.toml: joint 1: `link.cylinder.axis`: missing key";
    missing_inertia: "inertia = [[0.2, 0.0, 0.0], [0.0, 0.3, 0.0], [0.0, 0.0, 0.4]]" => "",
        "robots/arm.toml: joint 2: `link.inertia`: missing: give `inertia` (3×3 tensor about the centre of mass) or `cylinder`";
    missing_gravity: "gravity = [0, 0, -9.81]" => "",
        "robots/arm.toml: line 1, column 1: missing field `gravity`";
    unknown_joint_key: "offset = 0.1\n" => "offset = 0.1\nofset = 0.2\n",
        "robots/arm.toml: joint 2: unknown key `ofset`; expected one of `kind`, `a`, `alpha`, `d`, `theta`, `offset`, `link`";
    unknown_link_key: "mass = 10.0\n" => "mass = 10.0\ncolour = \"red\"\n",
        "robots/arm.toml: joint 2: unknown key `link.colour`; expected one of `mass`, `com`, `inertia`, `cylinder`";
    unknown_top_level_key: "gravity = [0, 0, -9.81]" => "gravity = [0, 0, -9.81]\nname = \"x\"",
        "robots/arm.toml: line 3, column 1: unknown field `name`, expected `gravity` or `joint`";
    zero_mass: "mass = 10.0" => "mass = 0.0",
        "robots/arm.toml: joint 2: `link.mass`: must be positive and finite, got 0";
    negative_mass: "mass = 15.0" => "mass = -1.5",
        "robots/arm.toml: joint 1: `link.mass`: must be positive and finite, got -1.5";
    non_symmetric_inertia: "[[0.2, 0.0, 0.0], [0.0, 0.3, 0.0]" => "[[0.2, 0.01, 0.0], [0.0, 0.3, 0.0]",
        "robots/arm.toml: joint 2: `link.inertia`: not symmetric: [0][1] = 0.01 but [1][0] = 0";
    non_positive_definite_inertia: "[[0.2, 0.0, 0.0]" => "[[-0.2, 0.0, 0.0]",
        "robots/arm.toml: joint 2: `link.inertia`: not positive definite: principal moments [-0.2, 0.3, 0.4]";
    inertia_violating_the_triangle_inequality: "[0.0, 0.0, 0.4]]" => "[0.0, 0.0, 0.6]]",
        "robots/arm.toml: joint 2: `link.inertia`: principal moments [0.2, 0.3, 0.6] violate the triangle inequality (I₁ + I₂ ≥ I₃): no rigid body has this inertia";
    nan_mass: "mass = 15.0" => "mass = nan",
        "robots/arm.toml: joint 1: `link.mass`: must be positive and finite, got NaN";
    nan_com: "com = [0.0, -0.25, 0.0]" => "com = [0.0, nan, 0.0]",
        "robots/arm.toml: joint 1: `link.com`: component 1 must be finite, got NaN";
    nan_inertia: "[0.0, 0.0, 0.4]]" => "[0.0, 0.0, nan]]",
        "robots/arm.toml: joint 2: `link.inertia`: component 8 must be finite, got NaN";
    nan_twist: "alpha = 0.0" => "alpha = nan",
        "robots/arm.toml: joint 2: `alpha`: must be finite, got NaN";
    infinite_length: "a = 0.5" => "a = inf",
        "robots/arm.toml: joint 2: `a`: must be finite, got inf";
    nan_gravity: "gravity = [0, 0, -9.81]" => "gravity = [0, nan, -9.81]",
        "robots/arm.toml: `gravity`: component 1 must be finite, got NaN";
    nan_cylinder_radius: "radius = 0.2" => "radius = nan",
        "robots/arm.toml: joint 1: `link.cylinder.radius`: must be positive and finite, got NaN";
    unreadable_angle: "alpha = \"pi/2\"" => "alpha = \"quarter\"",
        "robots/arm.toml: joint 1: `alpha`: cannot read angle \"quarter\": write radians (0.3), a multiple of pi (\"pi/2\", \"-3*pi/4\") or degrees (\"90deg\")";
    wrong_type: "a = 0.5" => "a = \"long\"",
        "robots/arm.toml: joint 2: `a`: invalid type: string \"long\", expected f64";
    unknown_joint_kind: "kind = \"prismatic\"" => "kind = \"spherical\"",
        "robots/arm.toml: joint 2: `kind`: unknown variant `spherical`, expected `revolute` or `prismatic`";
    theta_on_a_revolute_joint: "d = 0.5\n" => "d = 0.5\ntheta = 0.1\n",
        "robots/arm.toml: joint 1: `theta`: a revolute joint's θ is its variable q: write its constant part as `offset`";
    both_inertia_and_cylinder: "inertia = [[" => "cylinder = { length = 0.5, radius = 0.1, axis = \"x\" }\ninertia = [[",
        "robots/arm.toml: joint 2: `link.inertia`: give either `inertia` or `cylinder`, not both";
}

#[test]
fn no_joints() {
    let message = RobotDescription::parse("arm", "gravity = [0, 0, -9.81]\n", FILE)
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "robots/arm.toml: `joint`: the description has no joints: add at least one [[joint]] table"
    );
}

#[test]
fn load_names_the_file_and_takes_the_robot_name_from_its_stem() {
    let folder = std::env::temp_dir().join(format!("symdyn-description-{}", std::process::id()));
    std::fs::create_dir_all(&folder).expect("temporary folder");
    let good = folder.join("my_arm.toml");
    std::fs::write(&good, VALID).expect("write");
    assert_eq!(RobotDescription::load(&good).expect("valid").name, "my_arm");
    let bad = folder.join("bad_arm.toml");
    std::fs::write(&bad, VALID.replacen("mass = 15.0", "mass = -2.0", 1)).expect("write");
    let message = RobotDescription::load(&bad).unwrap_err().to_string();
    assert_eq!(
        message,
        format!(
            "{}: joint 1: `link.mass`: must be positive and finite, got -2",
            bad.display()
        )
    );
    let missing = folder.join("missing.toml");
    let message = RobotDescription::load(&missing).unwrap_err().to_string();
    assert!(
        message.starts_with(&format!("{}: cannot read", missing.display())),
        "{message}"
    );
    std::fs::remove_dir_all(&folder).expect("clean up");
}

#[test]
fn every_message_is_one_line() {
    let cases = [
        ("gravity = [0, 0, -9.81]", "gravity = [0, 0"),
        ("mass = 15.0", "mass = \"heavy\""),
        ("d = 0.5\n", "d = = 0.5\n"),
    ];
    for (from, to) in cases {
        let message = error_of(from, to);
        assert!(!message.contains('\n'), "multi-line message: {message:?}");
        assert!(message.starts_with("robots/arm.toml: "), "{message}");
    }
}

#[test]
fn mass_scale_scales_every_mass_and_inertia() {
    let robot = RobotDescription::parse("arm", VALID, FILE).expect("valid");
    let heavier = robot.with_mass_scale(1.05).expect("valid scale");
    for (a, b) in robot.joints.iter().zip(&heavier.joints) {
        assert_eq!(b.link.mass, 1.05 * a.link.mass);
        let (ta, tb) = (a.link.inertia_tensor(), b.link.inertia_tensor());
        for (ra, rb) in ta.iter().zip(tb) {
            for (x, y) in ra.iter().zip(rb) {
                approx::assert_relative_eq!(y, 1.05 * x, max_relative = 1e-15);
            }
        }
        assert_eq!(
            (a.a, a.d, a.alpha, a.link.com),
            (b.a, b.d, b.alpha, b.link.com)
        );
    }
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(robot.with_mass_scale(bad).is_err(), "accepted {bad}");
    }
}
