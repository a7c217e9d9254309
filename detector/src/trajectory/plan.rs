//! A scenario's `[trajectory]`: a Cartesian path of the end effector (`start` and `rest`,
//! `line`, `arc` segments; the elbow arm, through its closed-form inverse kinematics) or a
//! joint-space path (no `start`: it begins at the initial configuration; `rest`, `joint`,
//! `via` segments; any arm).

use super::joint_space::{JointMove, JointSegment};
use super::segment::angle_radians;
use super::{Path, Segment, TrajectoryError};
use dynamics::description::fixed_array;
use serde::Deserialize;

/// The desired motion of a scenario, before it meets its arm.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawTrajectory")]
pub enum Trajectory {
    /// An end-effector path, mapped to the joint space by the elbow arm's inverse kinematics.
    Cartesian(Path),
    /// A joint-space path from the initial configuration.
    Joint(Vec<JointSegment>),
}

impl Trajectory {
    /// Total duration of the segments \[s\].
    pub fn duration(&self) -> f64 {
        self.segments().last().map_or(0.0, |(_, end, _)| *end)
    }

    /// Every segment's start and end \[s\] and phase label.
    pub fn segments(&self) -> Vec<(f64, f64, Option<&str>)> {
        match self {
            Trajectory::Cartesian(path) => path
                .segments()
                .map(|(start, end, segment)| (start, end, segment.phase.as_deref()))
                .collect(),
            Trajectory::Joint(segments) => {
                let mut t = 0.0;
                segments
                    .iter()
                    .map(|segment| {
                        let start = t;
                        t += segment.motion.duration();
                        (start, t, segment.phase.as_deref())
                    })
                    .collect()
            }
        }
    }

    /// The first Cartesian segment's number (from 1) and kind, `None` for a joint-space path
    /// (the `start` of a Cartesian path without segments counts as segment 0, `start`).
    pub fn first_cartesian(&self) -> Option<(usize, &'static str)> {
        match self {
            Trajectory::Joint(_) => None,
            Trajectory::Cartesian(path) => Some(
                path.segments()
                    .enumerate()
                    .find(|(_, (_, _, segment))| segment.motion.kind() != "rest")
                    .map_or((0, "start"), |(i, (_, _, segment))| {
                        (i + 1, segment.motion.kind())
                    }),
            ),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTrajectory {
    #[serde(default, deserialize_with = "fixed_array::deserialize_optional")]
    start: Option<[f64; 3]>,
    #[serde(default)]
    segment: Vec<RawSegment>,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum RawSegment {
    Rest {
        duration: f64,
        phase: Option<String>,
    },
    Line {
        #[serde(deserialize_with = "fixed_array::deserialize")]
        to: [f64; 3],
        duration: f64,
        phase: Option<String>,
    },
    Arc {
        #[serde(deserialize_with = "fixed_array::deserialize")]
        center: [f64; 3],
        #[serde(deserialize_with = "fixed_array::deserialize")]
        axis: [f64; 3],
        #[serde(deserialize_with = "angle_radians")]
        angle: f64,
        duration: f64,
        phase: Option<String>,
    },
    Joint {
        to: Vec<f64>,
        duration: f64,
        phase: Option<String>,
    },
    Via {
        points: Vec<Vec<f64>>,
        durations: Vec<f64>,
        phase: Option<String>,
    },
}

impl RawSegment {
    fn kind(&self) -> &'static str {
        match self {
            RawSegment::Rest { .. } => "rest",
            RawSegment::Line { .. } => "line",
            RawSegment::Arc { .. } => "arc",
            RawSegment::Joint { .. } => "joint",
            RawSegment::Via { .. } => "via",
        }
    }
}

impl TryFrom<RawTrajectory> for Trajectory {
    type Error = TrajectoryError;

    fn try_from(raw: RawTrajectory) -> Result<Trajectory, TrajectoryError> {
        let mixed = |index: usize, kind: &'static str, problem: &str| TrajectoryError::Segment {
            index: index + 1,
            kind,
            key: "kind",
            problem: problem.to_owned(),
        };
        let Some(start) = raw.start else {
            let segments = raw
                .segment
                .into_iter()
                .enumerate()
                .map(|(i, segment)| {
                    let kind = segment.kind();
                    let (motion, phase) = match segment {
                        RawSegment::Rest { duration, phase } => (JointMove::Rest { duration }, phase),
                        RawSegment::Joint {
                            to,
                            duration,
                            phase,
                        } => (JointMove::Joint { to, duration }, phase),
                        RawSegment::Via {
                            points,
                            durations,
                            phase,
                        } => (JointMove::Via { points, durations }, phase),
                        RawSegment::Line { .. } | RawSegment::Arc { .. } => {
                            return Err(mixed(
                                i,
                                kind,
                                "a Cartesian segment needs a Cartesian path: give `trajectory.start` (the end effector's start [m]) and only `rest`, `line` and `arc` segments",
                            ));
                        }
                    };
                    Ok(JointSegment { motion, phase })
                })
                .collect::<Result<Vec<_>, _>>()?;
            return Ok(Trajectory::Joint(segments));
        };
        let segments = raw
            .segment
            .into_iter()
            .enumerate()
            .map(|(i, segment)| {
                let kind = segment.kind();
                Ok(match segment {
                    RawSegment::Rest { duration, phase } => Segment {
                        phase,
                        ..Segment::rest(duration)
                    },
                    RawSegment::Line {
                        to,
                        duration,
                        phase,
                    } => Segment {
                        phase,
                        ..Segment::line(to, duration)
                    },
                    RawSegment::Arc {
                        center,
                        axis,
                        angle,
                        duration,
                        phase,
                    } => Segment {
                        phase,
                        ..Segment::arc(center, axis, angle, duration)
                    },
                    RawSegment::Joint { .. } | RawSegment::Via { .. } => {
                        return Err(mixed(
                            i,
                            kind,
                            "a joint-space segment needs a joint-space path: remove `trajectory.start` (it starts at the initial configuration) and use only `rest`, `joint` and `via` segments",
                        ));
                    }
                })
            })
            .collect::<Result<Vec<_>, TrajectoryError>>()?;
        Ok(Trajectory::Cartesian(Path::new(start, segments)?))
    }
}
