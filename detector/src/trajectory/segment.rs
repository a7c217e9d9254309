//! Cartesian path segments and how a scenario file writes them.

use dynamics::description::Angle;
use serde::Deserialize;

/// One piece of motion of the end effector, in the base frame. Each starts where the
/// previous one ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Stand still for `duration` \[s\].
    Rest {
        /// Duration \[s\], positive.
        duration: f64,
    },
    /// A straight line to `to` \[m\] at constant speed, in `duration` \[s\].
    Line {
        /// End point \[m\], base frame.
        to: [f64; 3],
        /// Duration \[s\], positive.
        duration: f64,
    },
    /// A rotation of the end effector about the line through `center` \[m\] along `axis` by
    /// `angle` \[rad\] (right-handed about `axis`), at constant angular rate, in `duration` \[s\].
    Arc {
        /// A point on the rotation axis \[m\], base frame.
        center: [f64; 3],
        /// Direction of the rotation axis (any non-zero length), base frame.
        axis: [f64; 3],
        /// Rotation angle \[rad\], right-handed about `axis`; 2π is a full circle.
        angle: f64,
        /// Duration \[s\], positive.
        duration: f64,
    },
}

impl Motion {
    /// Duration \[s\].
    pub fn duration(&self) -> f64 {
        match *self {
            Motion::Rest { duration }
            | Motion::Line { duration, .. }
            | Motion::Arc { duration, .. } => duration,
        }
    }

    /// `"rest"`, `"line"` or `"arc"`: the `kind` key of a scenario file.
    pub fn kind(&self) -> &'static str {
        match self {
            Motion::Rest { .. } => "rest",
            Motion::Line { .. } => "line",
            Motion::Arc { .. } => "arc",
        }
    }
}

/// A path segment: a motion and, for reports, the label of the experiment phase it belongs
/// to (the paper's A–G).
///
/// In a scenario file each segment is one table, tagged by `kind`:
///
/// ```toml
/// [[trajectory.segment]]
/// kind = "arc"              # or "rest" { duration } or "line" { to, duration }
/// center = [0.4, 0.2, 0.7]  # m
/// axis = [1.0, 0.0, 0.0]
/// angle = "2*pi"            # rad: a number, a multiple of pi or degrees ("360deg")
/// duration = 2.0            # s
/// phase = "B"               # optional
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The motion.
    pub motion: Motion,
    /// The phase label, e.g. `"B"`.
    pub phase: Option<String>,
}

impl Segment {
    /// Rest for `duration` \[s\].
    pub fn rest(duration: f64) -> Segment {
        Motion::Rest { duration }.into()
    }

    /// A straight line to `to` \[m\] in `duration` \[s\].
    pub fn line(to: [f64; 3], duration: f64) -> Segment {
        Motion::Line { to, duration }.into()
    }

    /// A rotation about the axis through `center` \[m\] along `axis` by `angle` \[rad\] in
    /// `duration` \[s\].
    pub fn arc(center: [f64; 3], axis: [f64; 3], angle: f64, duration: f64) -> Segment {
        Motion::Arc {
            center,
            axis,
            angle,
            duration,
        }
        .into()
    }

    /// The same segment labelled with phase `label`.
    pub fn phase(self, label: &str) -> Segment {
        Segment {
            phase: Some(label.to_owned()),
            ..self
        }
    }
}

impl From<Motion> for Segment {
    fn from(motion: Motion) -> Segment {
        Segment {
            motion,
            phase: None,
        }
    }
}

/// An angle as a number of radians or a string such as `"2*pi"` or `"180deg"`.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawAngle {
    Number(f64),
    Text(String),
}

pub(super) fn angle_radians<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<f64, D::Error> {
    match RawAngle::deserialize(deserializer)? {
        RawAngle::Number(x) => Ok(x),
        RawAngle::Text(text) => Angle::parse(&text)
            .map(Angle::radians)
            .map_err(serde::de::Error::custom),
    }
}
