//! Generates one closed-form model per `robots/*.toml` with `dynamics-gen` (see
//! `src/generated.rs`). A malformed description stops the build with the generator's message,
//! which names the file and the key.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn main() -> ExitCode {
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let robots = Path::new("robots");
    println!("cargo:rerun-if-changed={}", robots.display());
    println!(
        "cargo:rerun-if-env-changed={}",
        dynamics_gen::GENERATED_DIR_ENV
    );
    println!("cargo:rerun-if-env-changed=SYMDYN_GEN_REPORT");
    match run(robots, &out_dir) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(robots: &Path, out_dir: &Path) -> Result<(), String> {
    let mut descriptions: Vec<PathBuf> = std::fs::read_dir(robots)
        .map_err(|e| format!("cannot list {}: {e}", robots.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .collect();
    descriptions.sort();
    let mut reports = Vec::new();
    for path in &descriptions {
        println!("cargo:rerun-if-changed={}", path.display());
        let report = dynamics_gen::generate(path, out_dir).map_err(|e| e.to_string())?;
        if std::env::var_os("SYMDYN_GEN_REPORT").is_some() {
            for line in report.to_string().lines() {
                println!("cargo:warning={line}");
            }
        }
        reports.push(report);
    }
    dynamics_gen::generate_registry(&reports, out_dir).map_err(|e| e.to_string())
}
