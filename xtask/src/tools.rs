//! The tools that run the packaged FMU: `cargo xtask scenarios [ROAD ...] [OPTIONS]` (the study's
//! roads, tools/scenarios), `cargo xtask sweep ...` and `cargo xtask optimize ...` (design
//! exploration, tools/sweep).
//!
//! The tools load the FMU with the `fmi` crate, whose `fmi-sys` needs libclang to build; xtask
//! itself stays free of both and only builds and starts them.

use crate::packaging;
use crate::workspace::{cargo, execute, workspace_root, Result};

/// A tool: its package, its binary, and the output folder under target/ it writes by default
/// (None: it writes no files).
pub struct Tool {
    pub package: &'static str,
    pub binary: &'static str,
    pub out: Option<&'static str>,
}

pub const SCENARIOS: Tool = Tool { package: "scenarios", binary: "scenarios", out: Some("target/scenarios") };
pub const SWEEP: Tool = Tool { package: "sweep", binary: "sweep", out: Some("target/sweep") };
pub const OPTIMIZE: Tool = Tool { package: "sweep", binary: "optimize", out: None };

/// Packages the FMU, then runs the tool's release build on it with `args`.
pub fn run(tool: &Tool, args: &[String]) -> Result {
    let fmu = packaging::build()?;
    let here = std::env::current_dir().map_err(|e| format!("cannot read the current folder: {e}"))?;
    let mut command = cargo();
    // From the caller's folder, so that the paths it gives mean what it means by them.
    command.current_dir(&here).args(["run", "--release"]).arg("--manifest-path");
    command.arg(workspace_root().join("Cargo.toml")).args(["--package", tool.package, "--bin", tool.binary, "--"]);
    command.arg("--fmu").arg(&fmu);
    if let Some(out) = tool.out.filter(|_| !gives_out(args)) {
        command.arg("--out").arg(workspace_root().join(out));
    }
    execute(command.args(args), &format!("the {} tool", tool.binary))
}

/// Whether the arguments choose the output folder (`--out DIR` or `--out=DIR`).
fn gives_out(args: &[String]) -> bool {
    args.iter().any(|arg| arg == "--out" || arg.starts_with("--out="))
}
