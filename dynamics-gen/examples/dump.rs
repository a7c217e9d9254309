//! Debug dump.
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let robot = dynamics_gen::RobotDescription::load(&path).unwrap();
    let g = dynamics_gen::generate_source(&robot, "robots/x.toml").unwrap();
    println!("{}", g.source);
}
