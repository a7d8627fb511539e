//! What the aarch64 Linux library needs on this x86_64 machine: Debian's cross gcc with the
//! target's C library (its sysroot `/usr/aarch64-linux-gnu`), the Rust standard library for
//! `aarch64-unknown-linux-gnu`, bindgen's clang arguments (all as [`super::cross`] checks a
//! target); and, for the tests, qemu's user-mode emulator with that sysroot.

use std::path::{Path, PathBuf};

use super::cross::{list, Sysroot, Target};
use super::ensure;
use super::search::{find_program, ThisMachine};
use crate::workspace::Result;

/// Where Debian's cross packages put the target's C library; qemu-aarch64 is pointed there with
/// `-L` (tests/aarch64.rs).
pub const SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// Debian's cross gcc; its libc6-dev-arm64-cross is only a Recommends, so it is named too. The
/// FMI headers include stdlib.h (FMI 2.0) and stdint.h (FMI 3.0), which clang must find for the
/// target: in the sysroot, given to bindgen with `--sysroot`.
pub static TARGET: Target = Target {
    triple: "aarch64-unknown-linux-gnu",
    products: "the aarch64 Linux libraries",
    gcc: "aarch64-linux-gnu-gcc",
    gcc_packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
    sysroot: Some(Sysroot { path: SYSROOT, headers: &["include/stdlib.h", "include/stdint.h"] }),
    config_rustflags: None,
    toolchain_variable: "HALFVEHICLEROLL_AARCH64_TOOLCHAIN",
};

/// The dynamic loader and C library that an aarch64 program of the tests loads, from the sysroot.
const RUNTIME: [&str; 2] = ["lib/ld-linux-aarch64.so.1", "lib/libc.so.6"];

/// qemu's user-mode emulator on PATH, which runs the tests' aarch64 programs (with `-L SYSROOT`),
/// and the sysroot's runtime they load.
pub fn ensure_qemu() -> Result {
    ensure(
        || find_program(&ThisMachine, "qemu-aarch64"),
        &["qemu-user"],
        "qemu-aarch64 (the tests run the aarch64 library under it)",
        "qemu-aarch64 is still not on PATH after installing qemu-user",
    )?;
    let runtime: Vec<PathBuf> = RUNTIME.iter().map(|f| Path::new(SYSROOT).join(f)).collect();
    ensure(
        || runtime.iter().all(|f| f.is_file()).then_some(()),
        &["libc6-arm64-cross"],
        "the aarch64 C library (the tests' aarch64 programs load it under qemu)",
        &format!("{} are still missing after installing libc6-arm64-cross", list(&runtime)),
    )
}
