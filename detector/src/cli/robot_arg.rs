//! The `--robot NAME|FILE [--tip LINK]` of the commands that take a robot: a built-in robot by
//! name, or a description file by path.

use anyhow::{anyhow, bail};
use detector::replay::TorqueSide;
use detector::robot::Robot;
use dynamics::description::{RobotDescription, UrdfOptions};
use dynamics::robots;
use std::path::Path;

/// A built-in robot by name, or a description file by path (`RobotDescription::load`: the
/// format by the extension, at most 16 MiB, a regular file); `tip` ends the chain of a `.urdf` file.
pub fn load(robot: &str, tip: Option<&str>) -> anyhow::Result<RobotDescription> {
    let path = Path::new(robot);
    let extension = path.extension().and_then(|e| e.to_str());
    if let Some(description) = robots::builtin(robot) {
        if tip.is_some() {
            bail!("--tip: only for a .urdf file; `{robot}` is a built-in robot");
        }
        return Ok(description);
    }
    if !(matches!(extension, Some("toml" | "urdf")) || path.exists()) {
        let names: Vec<&str> = robots::names().collect();
        bail!(
            "--robot: unknown robot `{robot}`; built-in robots: {}; or give the path of a .toml or .urdf description file",
            names.join(", ")
        );
    }
    // A named pipe would block the read until something writes to it; a device may never end.
    if let Some(kind) = detector::input::not_regular(path) {
        bail!(
            "--robot: `{}` is {kind}, not a regular file: give a robot description file",
            path.display()
        );
    }
    let loaded = match (extension, tip) {
        (Some("urdf"), Some(tip)) => {
            let options = UrdfOptions {
                tip: Some(tip.to_owned()),
                ..UrdfOptions::default()
            };
            RobotDescription::load_urdf(path, &options)
        }
        (_, Some(_)) => bail!(
            "--tip: only for a .urdf file; a TOML wrapper names its tip with `tip = \"LINK\"`, and a DH table ends at its last joint"
        ),
        (_, None) => RobotDescription::load(path),
    };
    loaded.map_err(|e| anyhow!("--robot: {e}"))
}

/// `--robot NAME|FILE [--tip LINK]` of the commands that read a robot's log.
#[derive(Debug, clap::Args)]
pub struct LogRobot {
    /// A built-in robot or the path of a robot description file (.toml DH table or URDF
    /// wrapper, .urdf).
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: String,
    /// For a .urdf file: the link the chain ends at.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
}

impl LogRobot {
    /// The description ([`load`]).
    pub fn load(&self) -> anyhow::Result<RobotDescription> {
        load(&self.robot, self.tip.as_deref())
    }

    /// The robot as a log of `torque` needs it ([`LogRobot::of`]).
    pub fn robot(&self, torque: TorqueSide) -> anyhow::Result<Robot> {
        self.of(self.load()?, torque)
    }

    /// The robot of `description` as a log of `torque` needs it: the description whole, or for
    /// a joint-torque sensor's log the rigid bodies alone (no friction, no armature).
    pub fn of(&self, description: RobotDescription, torque: TorqueSide) -> anyhow::Result<Robot> {
        let description = match torque {
            TorqueSide::Motor => description,
            TorqueSide::Link => description.rigid(),
        };
        Robot::from_description(&self.robot, description).map_err(|e| anyhow!("--robot: {e}"))
    }
}
