//! What the builds and tests need from the machine, installed where that is possible.

use std::path::Path;
use std::process::Command;

use crate::{execute, Result};

/// `fmi-sys` generates its FMI headers' bindings with bindgen, which loads libclang.
pub fn ensure_libclang() -> Result {
    ensure(
        libclang_present,
        "libclang-dev",
        "libclang (needed by bindgen in fmi-sys)",
        "libclang is still not found after installing libclang-dev; set LIBCLANG_PATH to its folder",
    )
}

/// Installs the Debian `package` when `present` says the machine lacks what it provides (`what`),
/// then checks again.
fn ensure(present: fn() -> bool, package: &str, what: &str, still_missing: &str) -> Result {
    if present() {
        return Ok(());
    }
    install_debian_packages(&[package], what)?;
    if present() {
        Ok(())
    } else {
        Err(still_missing.into())
    }
}

fn libclang_present() -> bool {
    if let Some(dir) = std::env::var_os("LIBCLANG_PATH") {
        return Path::new(&dir).exists();
    }
    let Ok(output) = Command::new("ldconfig").arg("-p").output() else {
        return false;
    };
    String::from_utf8_lossy(&output.stdout).lines().any(|l| l.trim_start().starts_with("libclang"))
        || glob_llvm_libclang()
}

/// Debian puts libclang under /usr/lib/llvm-N/lib, which bindgen also searches.
fn glob_llvm_libclang() -> bool {
    let Ok(entries) = std::fs::read_dir("/usr/lib") else {
        return false;
    };
    entries.flatten().filter(|e| e.file_name().to_string_lossy().starts_with("llvm-")).any(|e| {
        std::fs::read_dir(e.path().join("lib"))
            .map(|libs| libs.flatten().any(|l| l.file_name().to_string_lossy().starts_with("libclang")))
            .unwrap_or(false)
    })
}

/// The leak tests (tests/leaks.rs) run the packaged library under valgrind's memcheck.
pub fn ensure_valgrind() -> Result {
    ensure(
        valgrind_present,
        "valgrind",
        "valgrind (needed by the leak tests, tests/leaks.rs)",
        "valgrind is still not found after installing the valgrind package; put it on PATH",
    )
}

fn valgrind_present() -> bool {
    Command::new("valgrind").arg("--version").output().is_ok_and(|o| o.status.success())
}

/// The Python tests need a CPython 3 with the venv module.
pub fn ensure_python_venv() -> Result {
    let works =
        Command::new("python3").args(["-c", "import venv, ensurepip"]).output().is_ok_and(|o| o.status.success());
    if works {
        return Ok(());
    }
    install_debian_packages(&["python3", "python3-venv"], "Python 3 with venv (for the FMPy tests)")
}

/// Installs Debian packages with apt-get when running as root; otherwise says exactly what to run.
fn install_debian_packages(packages: &[&str], purpose: &str) -> Result {
    let command_line = format!("apt-get update && apt-get install -y {}", packages.join(" "));
    let is_root = Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.starts_with(b"0"));
    let has_apt = Command::new("apt-get").arg("--version").output().is_ok_and(|o| o.status.success());
    if !(is_root && has_apt) {
        return Err(format!("{purpose} is missing; install it with:\n  sudo {command_line}"));
    }
    eprintln!("xtask: {purpose} is missing; running: {command_line}");
    execute(Command::new("apt-get").arg("update").arg("-q"), "apt-get update")?;
    execute(
        Command::new("apt-get").args(["install", "-y", "-q"]).args(packages).env("DEBIAN_FRONTEND", "noninteractive"),
        "apt-get install",
    )
}
