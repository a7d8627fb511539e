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

/// The interpreter of the ISO 2631 reference's environment, for the comfort tests.
const PHONOMETRY_VARIABLE: &str = "PHONOMETRY_PYTHON";

pub fn run() -> Result {
    // The leak tests' valgrind and the Python environments first (phonometry's may need a CPython
    // of its own): a machine without them stops before the builds, not after them.
    prerequisites::ensure_valgrind()?;
    let (python, phonometry) = (python_environment()?, phonometry_environment()?);
    let fmus = packaging::build_all()?;
    let systems = ssp::write_all(&fmus)?;
    let wine = prerequisites::windows::wine_environment()?;
    prerequisites::aarch64::ensure_qemu()?;
    let all = std::env::join_paths(fmus.iter().map(|p| &p.path)).map_err(|e| format!("an FMU's path: {e}"))?;
    let with_fmus = |command: &mut Command| {
        with_packaged(command, &fmus, &wine, &all);
        for (system, path) in &systems {
            command.env(system.test_variable, path);
        }
    };
    let packages = fmus.iter().flat_map(|p| [Some(&p.path), p.fmi3.as_ref()].into_iter().flatten());
    for path in packages.chain(systems.iter().map(|(_, path)| path)) {
        eprintln!("xtask: packaged {}", path.display());
    }
    let mut rust = cargo();
    with_fmus(rust.args(["test", "--workspace"]));
    execute(&mut rust, "the Rust tests")?;
    windows_suites(&fmus, &wine)?;
    let mut pytest = Command::new(&python);
    pytest.env(PHONOMETRY_VARIABLE, phonometry);
    with_fmus(pytest.args(["-m", "pytest", "-q"]).arg(workspace_root().join("tests/python")));
    execute(&mut pytest, "the Python tests")
}

/// The Rust suites that make sense on Windows, built for it and run under wine: the models, the
/// FMI layer, each FMU's own tests, and the integration tests on the packaged FMUs (their
/// `win64` DLLs, which the `fmi` crate picks on Windows). Not the leak tests (valgrind), nor this
/// machine's tools, nor the tests that drive wine from Linux.
fn windows_suites(fmus: &packaging::AllPackaged, wine: &[(&str, PathBuf)]) -> Result {
    let mut command = fmus.cross_build(&prerequisites::windows::TARGET).cargo("test");
    for package in ["exact-lti", "fmi-layer", "roads"].into_iter().chain(FMUS.iter().map(|f| f.package)) {
        command.args(["--package", package]);
    }
    command.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER", "wine");
    // Windows programs split path lists at ';'.
    let all = fmus.iter().map(|p| p.path.display().to_string()).collect::<Vec<_>>().join(";");
    with_packaged(&mut command, fmus, wine, all.as_ref());
    execute(&mut command, "the Rust tests on Windows (under wine)")
}

/// What every test run is told: the wine environment, each FMU's variables (FMI 2.0's, and FMI
/// 3.0's for an FMU that has it) and the list of them all, `all` (FMI 2.0's, separated as the
/// platform the tests run on separates paths).
fn with_packaged(command: &mut Command, fmus: &packaging::AllPackaged, wine: &[(&str, PathBuf)], all: &OsStr) {
    command.envs(wine.iter().map(|(name, value)| (name, value)));
    for packaged in fmus.iter() {
        command.env(packaged.fmu.test_variable, &packaged.path);
        if let (Some(fmi3), Some(path)) = (&packaged.fmu.fmi3, &packaged.fmi3) {
            command.env(fmi3.test_variable, path);
        }
    }
    command.env(ALL_FMUS_VARIABLE, all);
}

/// The virtual environment of the Python tests, with the pinned requirements.
pub fn python_environment() -> Result<PathBuf> {
    environment("tests/python/.venv", "tests/requirements.txt", prerequisites::python_with_venv)
}

/// The ISO 2631 reference's environment (PyPI `phonometry`, which needs a newer Python than the
/// tests' own), which tests/python/phonometry_reference.py runs in.
fn phonometry_environment() -> Result<PathBuf> {
    environment(
        "tests/python/.venv-phonometry",
        "tests/requirements-phonometry.txt",
        prerequisites::python_for_phonometry,
    )
}

/// The virtual environment `venv` with the pinned `requirements`, created from the interpreter
/// `base` finds, or refreshed when the requirements changed.
fn environment(venv: &str, requirements: &str, base: fn() -> Result<PathBuf>) -> Result<PathBuf> {
    let root = workspace_root();
    let venv = root.join(venv);
    let python = venv.join("bin/python");
    let requirements_file = root.join(requirements);
    let pinned = read(&requirements_file)?;
    let stamp = venv.join("requirements.installed");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|installed| installed == pinned) {
        return Ok(python);
    }
    let base = base()?;
    eprintln!("xtask: creating the Python environment {} with {}", venv.display(), base.display());
    execute(Command::new(&base).args(["-m", "venv", "--clear"]).arg(&venv), "python -m venv")?;
    execute(
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
            .arg(&requirements_file),
        &format!("pip install -r {requirements}"),
    )?;
    std::fs::write(&stamp, pinned).map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    Ok(python)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}
