//! Generates the arm's closed-form dynamics from its URDF (through the wrapper `panda.toml`,
//! which adds the tip, the locked fingers, friction and armature) into `OUT_DIR/panda.rs`.

fn main() {
    let out_dir = std::env::var_os("OUT_DIR").expect("Cargo sets OUT_DIR");
    println!("cargo:rerun-if-changed=panda.toml");
    println!("cargo:rerun-if-changed=../../dynamics/robots/panda7.urdf");
    if let Err(error) = dynamics_gen::generate("panda.toml", &out_dir) {
        // Names the file, the element and the attribute, or the joint and the key.
        eprintln!("error: {error}");
        std::process::exit(1);
    }
}
