//! Robot descriptions: a standard-DH chain with the inertial parameters of each link.
//!
//! This is the one place where a description file is parsed and validated; the build-time
//! generator and the runtime crate (`dynamics`) both go through [`RobotDescription::load`]
//! or [`RobotDescription::parse`]. The file format is documented, with a commented example,
//! in the workspace README ("Robot description format") and in `dynamics/robots/elbow3r.toml`.
//!
//! Conventions (DESIGN §2): standard DH, `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`; joint `i`
//! moves link `i`, whose inertial parameters are expressed in DH frame `i`. Joints are
//! numbered from 1 in every message, as in the DH table.

use std::fmt;
use std::path::Path;

use serde::Deserialize;

/// Relative tolerance of the symmetry and triangle-inequality checks on an inertia tensor.
const INERTIA_TOLERANCE: f64 = 1e-9;

/// A validated robot description.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    /// The robot's name: the description file's stem (`elbow3r` for `elbow3r.toml`).
    pub name: String,
    /// Gravitational acceleration in the base frame \[m/s²\], e.g. `(0, 0, −9.81)`.
    pub gravity: [f64; 3],
    /// The joints from base to tip; joint `i` (1-based in messages) moves link `i`.
    pub joints: Vec<Joint>,
}

/// Whether a joint's variable is the DH angle θ or the DH offset d.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// θ_i = q_i + offset \[rad\].
    Revolute,
    /// d_i = q_i + offset \[m\].
    Prismatic,
}

/// One joint of the chain: its standard DH parameters and the link it moves.
///
/// The DH parameter that carries the joint variable (`theta` for a revolute joint, `d` for a
/// prismatic one) holds the joint's constant offset: θ_i = q_i + `theta` or d_i = q_i + `d`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Link length a_i along x_i \[m\].
    pub a: f64,
    /// Link twist α_i about x_i.
    pub alpha: Angle,
    /// Link offset d_i along z_{i−1} \[m\] (for a prismatic joint: the offset added to q_i).
    pub d: f64,
    /// Joint angle θ_i about z_{i−1} (for a revolute joint: the offset added to q_i).
    pub theta: Angle,
    /// The inertial parameters of link i.
    pub link: Link,
}

/// The inertial parameters of one link, in DH frame i.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass in DH frame i \[m\].
    pub com: [f64; 3],
    /// Inertia about the centre of mass, axes of DH frame i.
    pub inertia: Inertia,
}

/// The inertia tensor of a link about its centre of mass, axes of DH frame i.
#[derive(Debug, Clone, PartialEq)]
pub enum Inertia {
    /// A full symmetric tensor \[kg·m²\].
    Tensor([[f64; 3]; 3]),
    /// A solid cylinder of the link's mass whose axis is along one axis of frame i: axial
    /// moment m r²/2, transverse moments m(3r² + L²)/12, no products of inertia.
    Cylinder {
        /// Length L \[m\].
        length: f64,
        /// Radius r \[m\].
        radius: f64,
        /// The axis of frame i the cylinder lies along.
        axis: Axis,
    },
}

/// A coordinate axis of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// An angle that remembers when it is an exact rational multiple of π, so that a symbolic
/// derivation can fold `cos(π/2)` to exactly 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Angle {
    /// Exactly `num/den · π`, in lowest terms with `den > 0`.
    PiFraction {
        /// Numerator.
        num: i64,
        /// Denominator, positive.
        den: i64,
    },
    /// A plain value in radians.
    Radians(f64),
}

impl Angle {
    /// Zero, exactly.
    pub const ZERO: Angle = Angle::PiFraction { num: 0, den: 1 };

    /// `num/den · π`, reduced to lowest terms. `den` must not be zero.
    pub fn pi_fraction(num: i64, den: i64) -> Angle {
        let g = gcd(num.unsigned_abs(), den.unsigned_abs()).max(1) as i64;
        let sign = if den < 0 { -1 } else { 1 };
        Angle::PiFraction {
            num: sign * num / g,
            den: sign * den / g,
        }
    }

    /// The angle in radians.
    pub fn radians(self) -> f64 {
        match self {
            Angle::PiFraction { num, den } => num as f64 * std::f64::consts::PI / den as f64,
            Angle::Radians(r) => r,
        }
    }

    /// `Some(k)` when the angle is exactly `k·π/2` (its sine and cosine are then 0 or ±1).
    pub fn quarter_turns(self) -> Option<i64> {
        match self {
            Angle::PiFraction { num, den } if den == 1 || den == 2 => Some(num * 2 / den),
            Angle::Radians(0.0) => Some(0),
            _ => None,
        }
    }

    /// `(sin, cos)`, exact (0 or ±1) for multiples of π/2.
    pub fn sin_cos(self) -> (f64, f64) {
        match self.quarter_turns() {
            Some(k) => match k.rem_euclid(4) {
                0 => (0.0, 1.0),
                1 => (1.0, 0.0),
                2 => (0.0, -1.0),
                _ => (-1.0, 0.0),
            },
            None => self.radians().sin_cos(),
        }
    }

    /// Parses `"pi/2"`, `"-pi"`, `"3*pi/4"`, `"3pi/4"`, `"90deg"`, `"-90 deg"`, `"45°"` or a
    /// plain number of radians such as `"0.3"`.
    pub fn parse(text: &str) -> Result<Angle, String> {
        let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        let bad = || {
            format!(
                "cannot read angle {text:?}: write radians (0.3), a multiple of pi (\"pi/2\", \"-3*pi/4\") or degrees (\"90deg\")"
            )
        };
        if let Some(deg) = compact
            .strip_suffix("deg")
            .or_else(|| compact.strip_suffix('°'))
        {
            let value: f64 = deg.parse().map_err(|_| bad())?;
            if !value.is_finite() {
                return Err(bad());
            }
            return Ok(if value.fract() == 0.0 && value.abs() < 1e15 {
                Angle::pi_fraction(value as i64, 180)
            } else {
                Angle::Radians(value.to_radians())
            });
        }
        if let Some(pos) = compact.find("pi") {
            let (head, tail) = (&compact[..pos], &compact[pos + 2..]);
            let head = head.strip_suffix('*').unwrap_or(head);
            let num: i64 = match head {
                "" | "+" => 1,
                "-" => -1,
                h => h.parse().map_err(|_| bad())?,
            };
            let den: i64 = match tail {
                "" => 1,
                t => t
                    .strip_prefix('/')
                    .and_then(|d| d.parse().ok())
                    .filter(|&d: &i64| d != 0)
                    .ok_or_else(bad)?,
            };
            return Ok(Angle::pi_fraction(num, den));
        }
        let value: f64 = compact.parse().map_err(|_| bad())?;
        if !value.is_finite() {
            return Err(bad());
        }
        Ok(if value == 0.0 {
            Angle::ZERO
        } else {
            Angle::Radians(value)
        })
    }
}

impl fmt::Display for Angle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Angle::PiFraction { num: 0, .. } => write!(f, "0"),
            Angle::PiFraction { num, den: 1 } => write!(f, "{num}*pi"),
            Angle::PiFraction { num, den } => write!(f, "{num}*pi/{den}"),
            Angle::Radians(r) => write!(f, "{r} rad"),
        }
    }
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Inertia {
    /// The tensor about the centre of mass \[kg·m²\] for a link of mass `mass` \[kg\].
    pub fn tensor(&self, mass: f64) -> [[f64; 3]; 3] {
        match *self {
            Inertia::Tensor(t) => t,
            Inertia::Cylinder {
                length,
                radius,
                axis,
            } => {
                let transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
                let mut t = [[0.0; 3]; 3];
                for (i, row) in t.iter_mut().enumerate() {
                    row[i] = transverse;
                }
                t[axis.index()][axis.index()] = mass * radius * radius / 2.0;
                t
            }
        }
    }
}

impl Link {
    /// The inertia tensor about the centre of mass, axes of DH frame i \[kg·m²\].
    pub fn inertia_tensor(&self) -> [[f64; 3]; 3] {
        self.inertia.tensor(self.mass)
    }
}

/// Why a description was rejected. Every message names the file and, where it applies, the
/// joint (1-based, as in the DH table) and the key.
#[derive(Debug, thiserror::Error)]
pub enum DescriptionError {
    /// The file could not be read.
    #[error("{file}: cannot read the robot description: {source}")]
    Read {
        /// The description file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not have the expected keys.
    #[error("{file}: {message}")]
    Format {
        /// The description file.
        file: String,
        /// The parser's message, naming the key and its line.
        message: String,
    },
    /// A key of the robot as a whole has an invalid value.
    #[error("{file}: `{key}`: {problem}")]
    Robot {
        /// The description file.
        file: String,
        /// The offending key.
        key: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// A key of one joint has an invalid value.
    #[error("{file}: joint {joint}: `{key}`: {problem}")]
    Joint {
        /// The description file.
        file: String,
        /// The joint, numbered from 1.
        joint: usize,
        /// The offending key, e.g. `link.mass`.
        key: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// A joint's table has a key the format does not know (often a typo).
    #[error("{file}: joint {joint}: unknown key `{key}`; expected one of {expected}")]
    UnknownKey {
        /// The description file.
        file: String,
        /// The joint, numbered from 1.
        joint: usize,
        /// The unknown key with its table's prefix, e.g. `link.mas`.
        key: String,
        /// The keys that table accepts.
        expected: String,
    },
}

/// The top level of a description file. Each joint is kept as a table and read key by key
/// ([`read_joint`]), so that every problem with it names the joint and the key.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    gravity: [f64; 3],
    #[serde(default)]
    joint: Vec<toml::Table>,
}

/// The keys of a `[[joint]]` table.
const JOINT_KEYS: &[&str] = &["kind", "a", "alpha", "d", "theta", "offset", "link"];
/// The keys of a `[joint.link]` table.
const LINK_KEYS: &[&str] = &["mass", "com", "inertia", "cylinder"];
/// The keys of a `cylinder` table.
const CYLINDER_KEYS: &[&str] = &["length", "radius", "axis"];

impl RobotDescription {
    /// Reads and validates the description in `path`; the robot's name is the file stem.
    pub fn load(path: impl AsRef<Path>) -> Result<RobotDescription, DescriptionError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let source = std::fs::read_to_string(path).map_err(|source| DescriptionError::Read {
            file: file.clone(),
            source,
        })?;
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        RobotDescription::parse(name, &source, &file)
    }

    /// Parses and validates a description held in memory. `name` becomes the robot's name and
    /// `file` is what error messages call the source.
    pub fn parse(
        name: &str,
        source: &str,
        file: &str,
    ) -> Result<RobotDescription, DescriptionError> {
        let raw: RawRobot = toml::from_str(source).map_err(|e| DescriptionError::Format {
            file: file.to_owned(),
            message: one_line(source, &e),
        })?;
        let robot_err = |key, problem: String| DescriptionError::Robot {
            file: file.to_owned(),
            key,
            problem,
        };
        if name.is_empty()
            || !name.starts_with(|c: char| c.is_ascii_lowercase())
            || !name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        {
            return Err(robot_err(
                "name",
                format!(
                    "the robot name {name:?} (the file stem) must be lowercase letters, digits and '_', starting with a letter"
                ),
            ));
        }
        check_finite(&raw.gravity).map_err(|p| robot_err("gravity", p))?;
        if raw.joint.is_empty() {
            return Err(robot_err(
                "joint",
                "the description has no joints: add at least one [[joint]] table".to_owned(),
            ));
        }
        let joints = raw
            .joint
            .into_iter()
            .enumerate()
            .map(|(i, table)| {
                read_joint(table).map_err(|problem| match problem {
                    JointProblem::Value(key, problem) => DescriptionError::Joint {
                        file: file.to_owned(),
                        joint: i + 1,
                        key,
                        problem,
                    },
                    JointProblem::UnknownKey { key, expected } => DescriptionError::UnknownKey {
                        file: file.to_owned(),
                        joint: i + 1,
                        key,
                        expected: expected
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", "),
                    },
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(RobotDescription {
            name: name.to_owned(),
            gravity: raw.gravity,
            joints,
        })
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The Rust type name of this robot's generated model: the name in UpperCamelCase, with a
    /// letter after a digit also upper-cased (`elbow3r` → `Elbow3R`, `planar_2r` → `Planar2R`).
    pub fn type_name(&self) -> String {
        let mut out = String::with_capacity(self.name.len());
        let mut upper = true;
        for c in self.name.chars() {
            if c == '_' {
                upper = true;
                continue;
            }
            out.push(if upper { c.to_ascii_uppercase() } else { c });
            upper = c.is_ascii_digit();
        }
        out
    }

    /// A copy with every link's mass and inertia tensor multiplied by `scale`, the same
    /// geometry (the paper's "+5 % mass" plant is `with_mass_scale(1.05)`).
    pub fn with_mass_scale(&self, scale: f64) -> Result<RobotDescription, DescriptionError> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(DescriptionError::Robot {
                file: self.name.clone(),
                key: "mass-scale",
                problem: format!("must be a positive finite number, got {scale}"),
            });
        }
        let mut scaled = self.clone();
        for joint in &mut scaled.joints {
            joint.link.mass *= scale;
            if let Inertia::Tensor(t) = &mut joint.link.inertia {
                t.iter_mut().flatten().for_each(|x| *x *= scale);
            }
        }
        Ok(scaled)
    }
}

/// A problem with one key of a joint: the key (with its table's prefix, e.g. `link.mass`) and
/// what is wrong with its value.
type Invalid = (&'static str, String);

/// Why one joint's table was rejected; [`RobotDescription::parse`] adds the file and joint.
enum JointProblem {
    /// A key is missing or its value is invalid.
    Value(&'static str, String),
    /// A key the table does not accept.
    UnknownKey {
        key: String,
        expected: &'static [&'static str],
    },
}

impl From<Invalid> for JointProblem {
    fn from((key, problem): Invalid) -> JointProblem {
        JointProblem::Value(key, problem)
    }
}

/// A TOML error on one line: `line L, column C: message` (the parser's own text spans several
/// lines with a source excerpt).
fn one_line(source: &str, error: &toml::de::Error) -> String {
    let message = error.message().trim_end().replace('\n', "; ");
    match error.span() {
        Some(span) => {
            let before = &source[..span.start.min(source.len())];
            let line = before.matches('\n').count() + 1;
            let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
                .chars()
                .count()
                + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// Rejects a key of `table` that is not in `allowed`; `prefix` is the table's path (`link.`).
fn check_keys(
    table: &toml::Table,
    prefix: &str,
    allowed: &'static [&'static str],
) -> Result<(), JointProblem> {
    match table.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(key) => Err(JointProblem::UnknownKey {
            key: format!("{prefix}{key}"),
            expected: allowed,
        }),
        None => Ok(()),
    }
}

/// The value of `key` in `table`, if present; `key` is the dotted path used in messages
/// (`link.mass`) and is looked up by its last segment.
fn optional<T: serde::de::DeserializeOwned>(
    table: &mut toml::Table,
    key: &'static str,
) -> Result<Option<T>, Invalid> {
    let name = key.rsplit('.').next().unwrap_or(key);
    table
        .remove(name)
        .map(|value| {
            value
                .try_into()
                .map_err(|e: toml::de::Error| (key, e.message().trim_end().to_owned()))
        })
        .transpose()
}

/// The value of `key` in `table`, which must be present.
fn required<T: serde::de::DeserializeOwned>(
    table: &mut toml::Table,
    key: &'static str,
) -> Result<T, Invalid> {
    optional(table, key)?.ok_or((key, "missing key".to_owned()))
}

/// A finite length \[m\].
fn length(key: &'static str, value: f64) -> Result<f64, Invalid> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err((key, format!("must be finite, got {value}")))
    }
}

/// An angle written as a number of radians or as a string (`"pi/2"`, `"90deg"`).
fn angle(key: &'static str, value: toml::Value) -> Result<Angle, Invalid> {
    let radians = |x: f64| {
        if !x.is_finite() {
            Err((key, format!("must be finite, got {x}")))
        } else if x == 0.0 {
            Ok(Angle::ZERO)
        } else {
            Ok(Angle::Radians(x))
        }
    };
    match value {
        toml::Value::Float(x) => radians(x),
        toml::Value::Integer(i) => radians(i as f64),
        toml::Value::String(t) => Angle::parse(&t).map_err(|p| (key, p)),
        other => Err((
            key,
            format!(
                "expected an angle (a number of radians or a string such as \"pi/2\" or \"90deg\"), got {}",
                other.type_str()
            ),
        )),
    }
}

fn read_joint(mut table: toml::Table) -> Result<Joint, JointProblem> {
    check_keys(&table, "", JOINT_KEYS)?;
    let kind: JointKind = required(&mut table, "kind")?;
    let a = length("a", required(&mut table, "a")?)?;
    let alpha = angle("alpha", required(&mut table, "alpha")?)?;
    let offset: Option<toml::Value> = optional(&mut table, "offset")?;
    let (d, theta) = match kind {
        JointKind::Revolute => {
            if table.contains_key("theta") {
                return Err(JointProblem::Value(
                    "theta",
                    "a revolute joint's θ is its variable q: write its constant part as `offset`"
                        .to_owned(),
                ));
            }
            let d = length("d", required(&mut table, "d")?)?;
            let offset = offset.map_or(Ok(Angle::ZERO), |o| angle("offset", o))?;
            (d, offset)
        }
        JointKind::Prismatic => {
            if table.contains_key("d") {
                return Err(JointProblem::Value(
                    "d",
                    "a prismatic joint's d is its variable q: write its constant part as `offset`"
                        .to_owned(),
                ));
            }
            let theta = angle("theta", required(&mut table, "theta")?)?;
            let offset = match offset {
                None => 0.0,
                Some(toml::Value::Float(x)) => length("offset", x)?,
                Some(toml::Value::Integer(i)) => i as f64,
                Some(other) => {
                    return Err(JointProblem::Value(
                        "offset",
                        format!("a prismatic joint's offset is a length in metres, got {other}"),
                    ));
                }
            };
            (offset, theta)
        }
    };
    let link = read_link(required(&mut table, "link")?)?;
    Ok(Joint {
        kind,
        a,
        alpha,
        d,
        theta,
        link,
    })
}

fn read_link(mut table: toml::Table) -> Result<Link, JointProblem> {
    check_keys(&table, "link.", LINK_KEYS)?;
    let mass: f64 = required(&mut table, "link.mass")?;
    if !(mass.is_finite() && mass > 0.0) {
        return Err(JointProblem::Value(
            "link.mass",
            format!("must be positive and finite, got {mass}"),
        ));
    }
    let com: [f64; 3] = required(&mut table, "link.com")?;
    check_finite(&com).map_err(|p| ("link.com", p))?;
    let tensor: Option<[[f64; 3]; 3]> = optional(&mut table, "link.inertia")?;
    let cylinder: Option<toml::Table> = optional(&mut table, "link.cylinder")?;
    let inertia = match (tensor, cylinder) {
        (Some(_), Some(_)) => {
            return Err(JointProblem::Value(
                "link.inertia",
                "give either `inertia` or `cylinder`, not both".to_owned(),
            ));
        }
        (None, None) => {
            return Err(JointProblem::Value(
                "link.inertia",
                "missing: give `inertia` (3×3 tensor about the centre of mass) or `cylinder`"
                    .to_owned(),
            ));
        }
        (Some(t), None) => {
            validate_tensor(&t).map_err(|p| ("link.inertia", p))?;
            Inertia::Tensor(t)
        }
        (None, Some(mut c)) => {
            check_keys(&c, "link.cylinder.", CYLINDER_KEYS)?;
            let length: f64 = required(&mut c, "link.cylinder.length")?;
            let radius: f64 = required(&mut c, "link.cylinder.radius")?;
            let axis: Axis = required(&mut c, "link.cylinder.axis")?;
            for (key, value) in [
                ("link.cylinder.length", length),
                ("link.cylinder.radius", radius),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(JointProblem::Value(
                        key,
                        format!("must be positive and finite, got {value}"),
                    ));
                }
            }
            Inertia::Cylinder {
                length,
                radius,
                axis,
            }
        }
    };
    Ok(Link { mass, com, inertia })
}

fn check_finite(values: &[f64]) -> Result<(), String> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("component {i} must be finite, got {}", values[i])),
    }
}

/// Symmetric, positive definite, and principal moments satisfying the triangle inequality.
fn validate_tensor(t: &[[f64; 3]; 3]) -> Result<(), String> {
    check_finite(t.as_flattened())?;
    let scale = t.as_flattened().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if (t[i][j] - t[j][i]).abs() > INERTIA_TOLERANCE * scale {
            return Err(format!(
                "not symmetric: [{i}][{j}] = {} but [{j}][{i}] = {}",
                t[i][j], t[j][i]
            ));
        }
    }
    let moments = symmetric_eigenvalues(t);
    if moments[0] <= 0.0 {
        return Err(format!(
            "not positive definite: principal moments {moments:?}"
        ));
    }
    if moments[0] + moments[1] < moments[2] * (1.0 - INERTIA_TOLERANCE) {
        return Err(format!(
            "principal moments {moments:?} violate the triangle inequality (I₁ + I₂ ≥ I₃): no rigid body has this inertia"
        ));
    }
    Ok(())
}

/// Eigenvalues of a symmetric 3×3 matrix in ascending order (trigonometric closed form).
fn symmetric_eigenvalues(t: &[[f64; 3]; 3]) -> [f64; 3] {
    let off = t[0][1].powi(2) + t[0][2].powi(2) + t[1][2].powi(2);
    let mut e = if off == 0.0 {
        [t[0][0], t[1][1], t[2][2]]
    } else {
        let mean = (t[0][0] + t[1][1] + t[2][2]) / 3.0;
        let p = (((t[0][0] - mean).powi(2)
            + (t[1][1] - mean).powi(2)
            + (t[2][2] - mean).powi(2)
            + 2.0 * off)
            / 6.0)
            .sqrt();
        let b = |i: usize, j: usize| (t[i][j] - if i == j { mean } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let largest = mean + 2.0 * p * phi.cos();
        let smallest = mean + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
        [smallest, 3.0 * mean - largest - smallest, largest]
    };
    e.sort_by(f64::total_cmp);
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_parse_exactly() {
        assert_eq!(Angle::parse("pi/2"), Ok(Angle::pi_fraction(1, 2)));
        assert_eq!(Angle::parse("-pi/2"), Ok(Angle::pi_fraction(-1, 2)));
        assert_eq!(Angle::parse("3*pi/4"), Ok(Angle::pi_fraction(3, 4)));
        assert_eq!(Angle::parse("2pi/4"), Ok(Angle::pi_fraction(1, 2)));
        assert_eq!(Angle::parse("90deg"), Ok(Angle::pi_fraction(1, 2)));
        assert_eq!(Angle::parse("-180 deg"), Ok(Angle::pi_fraction(-1, 1)));
        assert_eq!(Angle::parse("0.25"), Ok(Angle::Radians(0.25)));
        assert!(Angle::parse("pi/0").is_err());
        assert!(Angle::parse("nan").is_err());
        assert!(Angle::parse("quarter").is_err());
        assert_eq!(Angle::pi_fraction(1, 2).sin_cos(), (1.0, 0.0));
        assert_eq!(Angle::pi_fraction(-1, 2).sin_cos(), (-1.0, 0.0));
        assert_eq!(Angle::pi_fraction(3, 1).quarter_turns(), Some(6));
        assert_eq!(Angle::pi_fraction(1, 4).quarter_turns(), None);
    }

    #[test]
    fn eigenvalues_of_a_rotated_tensor() {
        // diag(1, 2, 3) rotated by 30° about z.
        let (s, c) = (0.5_f64, 3f64.sqrt() / 2.0);
        let t = [
            [c * c + 2.0 * s * s, (1.0 - 2.0) * s * c, 0.0],
            [(1.0 - 2.0) * s * c, s * s + 2.0 * c * c, 0.0],
            [0.0, 0.0, 3.0],
        ];
        let e = symmetric_eigenvalues(&t);
        for (got, want) in e.iter().zip([1.0, 2.0, 3.0]) {
            approx::assert_relative_eq!(*got, want, epsilon = 1e-12);
        }
    }

    #[test]
    fn type_names() {
        let named = |name: &str| RobotDescription {
            name: name.to_owned(),
            gravity: [0.0; 3],
            joints: vec![],
        };
        assert_eq!(named("elbow3r").type_name(), "Elbow3R");
        assert_eq!(named("planar_2r").type_name(), "Planar2R");
    }
}
