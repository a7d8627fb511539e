//! The tools that run the packaged FMU: `cargo xtask scenarios [ROAD ...] [OPTIONS]` (the study's
//! roads, tools/scenarios), `cargo xtask sweep ...` and `cargo xtask optimize ...` (design
//! exploration, tools/sweep), and `cargo xtask spectral ...` (random-road statistics,
//! crates/spectral).
//!
//! The tools load the FMU with the `fmi` crate, whose `fmi-sys` needs libclang to build; xtask
//! itself stays free of both and only builds and starts them.

use crate::workspace::{cargo, execute, workspace_root, Result};
use crate::{packaging, prerequisites};

/// A tool: its package, its binary, and the output folder under target/ it writes by default
/// (None: it writes no files).
pub struct Tool {
    pub package: &'static str,
    pub binary: &'static str,
    pub out: Option<&'static str>,
    /// A run with `--set` writes into a subfolder of `out` named after its settings, so that it
    /// keeps the study's own run (and any other) beside it rather than replacing it.
    pub out_by_settings: bool,
    /// Whether it runs on the packaged FMU (given with `--fmu`); else it only links the model.
    pub on_fmu: bool,
}

pub const SCENARIOS: Tool = Tool {
    package: "scenarios",
    binary: "scenarios",
    out: Some("target/scenarios"),
    out_by_settings: true,
    on_fmu: true,
};
pub const SWEEP: Tool =
    Tool { package: "sweep", binary: "sweep", out: Some("target/sweep"), out_by_settings: false, on_fmu: true };
pub const OPTIMIZE: Tool =
    Tool { package: "sweep", binary: "optimize", out: None, out_by_settings: false, on_fmu: true };
/// The random-road statistics (crates/spectral), computed from the model without the FMU: nothing
/// is packaged, but the model's crate still builds fmi-sys, whose bindgen needs libclang.
pub const SPECTRAL: Tool =
    Tool { package: "spectral", binary: "spectral", out: None, out_by_settings: false, on_fmu: false };

/// Packages the FMU (or, for a tool without it, makes sure libclang is there), then runs the
/// tool's release build with `args` (and the FMU).
pub fn run(tool: &Tool, args: &[String]) -> Result {
    let fmu = if tool.on_fmu {
        Some(packaging::build()?)
    } else {
        prerequisites::ensure_libclang()?;
        None
    };
    let here = std::env::current_dir().map_err(|e| format!("cannot read the current folder: {e}"))?;
    let mut command = cargo();
    // From the caller's folder, so that the paths it gives mean what it means by them.
    command.current_dir(&here).args(["run", "--release"]).arg("--manifest-path");
    command.arg(workspace_root().join("Cargo.toml")).args(["--package", tool.package, "--bin", tool.binary, "--"]);
    if let Some(fmu) = &fmu {
        command.arg("--fmu").arg(fmu);
    }
    if let Some(out) = tool.out.filter(|_| !gives_out(args)) {
        let mut folder = workspace_root().join(out);
        folder.extend(settings_folder(args).filter(|_| tool.out_by_settings));
        command.arg("--out").arg(folder);
    }
    execute(command.args(args), &format!("the {} tool", tool.binary))
}

/// Whether the arguments choose the output folder (`--out DIR` or `--out=DIR`).
fn gives_out(args: &[String]) -> bool {
    args.iter().any(|arg| arg == "--out" || arg.starts_with("--out="))
}

/// The `--set` values joined by commas (`tyre_lift_off=true,c=4000`), as a folder name: anything
/// but a letter, digit or one of `=.,_+-` becomes `_`. None without `--set`.
fn settings_folder(args: &[String]) -> Option<String> {
    let mut settings = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            "--set" => settings.extend(rest.next().cloned()),
            other => settings.extend(other.strip_prefix("--set=").map(String::from)),
        }
    }
    let safe = |c: char| if c.is_ascii_alphanumeric() || "=.,_+-".contains(c) { c } else { '_' };
    (!settings.is_empty()).then(|| settings.join(",").chars().map(safe).collect())
}

#[cfg(test)]
mod tests {
    use super::settings_folder;

    fn folder(words: &str) -> Option<String> {
        settings_folder(&words.split_whitespace().map(String::from).collect::<Vec<_>>())
    }

    #[test]
    fn a_run_with_settings_gets_a_folder_named_after_them() {
        assert_eq!(folder("obstacle --set tyre_lift_off=true"), Some("tyre_lift_off=true".into()));
        assert_eq!(folder("--set=c=4000 --hold --set obstacle.V=10"), Some("c=4000,obstacle.V=10".into()));
        assert_eq!(folder("--set a/b=../x"), Some("a_b=.._x".into()), "no folder separators");
        assert_eq!(folder("double_bump --settings --step 0.002"), None);
    }
}
