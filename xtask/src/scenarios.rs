//! The study's three roads through the packaged FMU: `cargo xtask scenarios [ROAD ...] [OPTIONS]`.
//!
//! The runner (tools/scenarios) loads the FMU with the `fmi` crate, whose `fmi-sys` needs libclang
//! to build; xtask itself stays free of both and only builds and starts it.

use crate::{cargo, execute, fmu, workspace_root, Result};

pub fn run(args: &[String]) -> Result {
    let fmu = fmu::build()?;
    let here = std::env::current_dir().map_err(|e| format!("cannot read the current folder: {e}"))?;
    let mut command = cargo();
    // From the caller's folder, so that the paths it gives mean what it means by them.
    command.current_dir(&here).args(["run", "--release"]).arg("--manifest-path");
    command.arg(workspace_root().join("Cargo.toml")).args(["--package", "scenarios", "--"]).arg("--fmu").arg(&fmu);
    if !gives_out(args) {
        command.arg("--out").arg(workspace_root().join("target/scenarios"));
    }
    execute(command.args(args), "the scenarios runner")
}

/// Whether the arguments choose the output folder (`--out DIR` or `--out=DIR`).
fn gives_out(args: &[String]) -> bool {
    args.iter().any(|arg| arg == "--out" || arg.starts_with("--out="))
}
