//! Every test: the Rust tests, the Rust suites that make sense on Windows built for it and run
//! under wine, then the Python tests, all on the FMUs packaged by the same run.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::fmus::FMUS;
use crate::workspace::{cargo, execute, workspace_root, Result};
use crate::{packaging, prerequisites, ssp};

/// The variable that lists every packaged FMU for the tests that run on each of them (separated
/// as PATH is); each FMU's own variable is in `fmus::FMUS`, each system's in `ssp::SYSTEMS`.
const ALL_FMUS_VARIABLE: &str = "HALFVEHICLEROLL_ALL_FMUS";

pub fn run() -> Result {
    // The leak tests' valgrind first: a machine without it stops before the builds, not after them.
    prerequisites::ensure_valgrind()?;
    let fmus = packaging::build_all()?;
    let systems = ssp::write_all(&fmus)?;
    let wine = prerequisites::windows::wine_environment()?;
    let all = std::env::join_paths(fmus.iter().map(|p| &p.path)).map_err(|e| format!("an FMU's path: {e}"))?;
    let with_fmus = |command: &mut Command| {
        with_packaged(command, &fmus, &wine, &all);
        for (system, path) in &systems {
            command.env(system.test_variable, path);
        }
    };
    for path in fmus.iter().map(|p| &p.path).chain(systems.iter().map(|(_, path)| path)) {
        eprintln!("xtask: packaged {}", path.display());
    }
    let mut rust = cargo();
    with_fmus(rust.args(["test", "--workspace"]));
    execute(&mut rust, "the Rust tests")?;
    windows_suites(&fmus, &wine)?;
    let python = python_environment()?;
    let mut pytest = Command::new(&python);
    with_fmus(pytest.args(["-m", "pytest", "-q"]).arg(workspace_root().join("tests/python")));
    execute(&mut pytest, "the Python tests")
}

/// The Rust suites that make sense on Windows, built for it and run under wine: the models, the
/// FMI layer, each FMU's own tests, and the integration tests on the packaged FMUs (their
/// `win64` DLLs, which the `fmi` crate picks on Windows). Not the leak tests (valgrind), nor this
/// machine's tools, nor the tests that drive wine from Linux.
fn windows_suites(fmus: &packaging::AllPackaged, wine: &[(&str, PathBuf)]) -> Result {
    let mut command = fmus.cross_build.cargo("test");
    for package in ["exact-lti", "fmi-layer", "roads"].into_iter().chain(FMUS.iter().map(|f| f.package)) {
        command.args(["--package", package]);
    }
    command.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER", "wine");
    // Windows programs split path lists at ';'.
    let all = fmus.iter().map(|p| p.path.display().to_string()).collect::<Vec<_>>().join(";");
    with_packaged(&mut command, fmus, wine, all.as_ref());
    execute(&mut command, "the Rust tests on Windows (under wine)")
}

/// What every test run is told: the wine environment, each FMU's variable and the list of them
/// all, `all` (separated as the platform the tests run on separates paths).
fn with_packaged(command: &mut Command, fmus: &packaging::AllPackaged, wine: &[(&str, PathBuf)], all: &OsStr) {
    command.envs(wine.iter().map(|(name, value)| (name, value)));
    for packaged in fmus.iter() {
        command.env(packaged.fmu.test_variable, &packaged.path);
    }
    command.env(ALL_FMUS_VARIABLE, all);
}

/// The virtual environment with the pinned requirements, created or refreshed when they changed.
pub fn python_environment() -> Result<PathBuf> {
    let root = workspace_root();
    let venv = root.join("tests/python/.venv");
    let python = venv.join("bin/python");
    let requirements_file = root.join("tests/requirements.txt");
    let requirements = read(&requirements_file)?;
    let stamp = venv.join("requirements.installed");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|installed| installed == requirements) {
        return Ok(python);
    }
    let base = prerequisites::python_with_venv()?;
    eprintln!("xtask: creating the Python environment {} with {}", venv.display(), base.display());
    execute(Command::new(&base).args(["-m", "venv", "--clear"]).arg(&venv), "python3 -m venv")?;
    execute(
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
            .arg(&requirements_file),
        "pip install -r tests/requirements.txt",
    )?;
    std::fs::write(&stamp, requirements).map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    Ok(python)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}
