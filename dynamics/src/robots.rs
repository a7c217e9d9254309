//! The built-in robot descriptions: every `dynamics/robots/*.toml`, compiled into the crate.

use crate::description::RobotDescription;

/// Name and TOML source of every built-in description, `robots/NAME.toml`.
pub const BUILTIN: &[(&str, &str)] = &[
    ("elbow3r", include_str!("../robots/elbow3r.toml")),
    ("planar2r", include_str!("../robots/planar2r.toml")),
    ("scara", include_str!("../robots/scara.toml")),
];

/// The names of the built-in descriptions.
pub fn names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|&(name, _)| name)
}

/// The built-in description called `name` (`elbow3r` is the paper's Table 1 arm), or `None`.
///
/// The built-in sources are parsed by this crate's tests, so parsing one cannot fail here.
pub fn builtin(name: &str) -> Option<RobotDescription> {
    let &(name, source) = BUILTIN.iter().find(|&&(n, _)| n == name)?;
    let file = format!("dynamics/robots/{name}.toml");
    RobotDescription::parse(name, source, &file).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_description_in_robots_is_built_in_and_valid() {
        let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/robots");
        let mut files: Vec<String> = std::fs::read_dir(folder)
            .expect("robots folder")
            .filter_map(|entry| {
                let path = entry.expect("entry").path();
                (path.extension()? == "toml")
                    .then(|| path.file_stem()?.to_str().map(String::from))?
            })
            .collect();
        files.sort();
        let mut built_in: Vec<&str> = names().collect();
        built_in.sort();
        assert_eq!(files, built_in);
        for name in names() {
            let on_disk = RobotDescription::load(format!("{folder}/{name}.toml")).expect("valid");
            assert_eq!(builtin(name), Some(on_disk));
        }
        assert_eq!(builtin("no-such-robot"), None);
    }
}
