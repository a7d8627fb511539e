//! Every test: the Rust tests, then the Python tests on the FMU packaged by the same run.

use std::path::{Path, PathBuf};
use std::process::Command;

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
    let all = std::env::join_paths(fmus.iter().map(|p| &p.path)).map_err(|e| format!("an FMU's path: {e}"))?;
    let with_fmus = |command: &mut Command| {
        for packaged in fmus.iter() {
            command.env(packaged.fmu.test_variable, &packaged.path);
        }
        for (system, path) in &systems {
            command.env(system.test_variable, path);
        }
        command.env(ALL_FMUS_VARIABLE, &all);
    };
    for path in fmus.iter().map(|p| &p.path).chain(systems.iter().map(|(_, path)| path)) {
        eprintln!("xtask: packaged {}", path.display());
    }
    let mut rust = cargo();
    with_fmus(rust.args(["test", "--workspace"]));
    execute(&mut rust, "the Rust tests")?;
    let python = python_environment()?;
    let mut pytest = Command::new(&python);
    with_fmus(pytest.args(["-m", "pytest", "-q"]).arg(workspace_root().join("tests/python")));
    execute(&mut pytest, "the Python tests")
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
