//! A build for a Rust target other than this machine's, as every cross-compiled platform needs it:
//! the target's gcc (the linker, and the C compiler the cc crate builds fmi-sys's logger.c with),
//! the target's standard library (from rustup, or compiled from Debian's sources), and bindgen's
//! clang arguments for the target. `windows` and `aarch64` describe their [`Target`]s.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::search::{find_program, ThisMachine};
use super::{ensure, install_debian_packages, succeeds};
use crate::workspace::{workspace_root, Result};

/// What a cross build needs to know of its target.
pub struct Target {
    /// The Rust target triple.
    pub triple: &'static str,
    /// What the build makes, for the messages ("the Windows DLLs").
    pub products: &'static str,
    /// The target's gcc, found on PATH, and the Debian packages that install it with the C library
    /// it links against.
    pub gcc: &'static str,
    pub gcc_packages: &'static [&'static str],
    /// The target's C library, where clang does not find it by itself: a Debian cross sysroot
    /// (`/usr/<triple>`), named to bindgen as `--sysroot`.
    pub sysroot: Option<Sysroot>,
    /// The flags of `.cargo/config.toml` for the target that keep its library reproducible, which
    /// `RUSTFLAGS` would replace (None: it has none).
    pub config_rustflags: Option<&'static str>,
    /// Setting this variable to `debian` takes Debian's toolchain even where rustup could add the
    /// target.
    pub toolchain_variable: &'static str,
}

/// A Debian cross sysroot and the files of it that the build reads.
pub struct Sysroot {
    pub path: &'static str,
    /// Relative to `path`: the C library's headers that bindgen reads through the FMI headers.
    pub headers: &'static [&'static str],
}

/// Which toolchain builds for the target.
pub enum Toolchain {
    /// The toolchain that runs xtask, with the target's standard library from rustup.
    Rustup,
    /// Debian's `rustc-web` and `cargo-web`, which compile the standard library from `rust-web-src`
    /// (`-Z build-std`, allowed by `RUSTC_BOOTSTRAP=1`): no download outside Debian's archive.
    Debian,
}

/// Debian's rustc-web and cargo-web install these; build-std reads the library's sources below the
/// sysroot, `/usr/lib/rustlib/src/rust/library`.
const DEBIAN_CARGO: &str = "/usr/bin/cargo";
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_RUSTDOC: &str = "/usr/bin/rustdoc";
const DEBIAN_STD_SOURCES: &str = "/usr/lib/rustlib/src/rust/library/std/Cargo.toml";

/// Everything a cross build for one target needs, installed where missing, and how to run it.
pub struct CrossBuild {
    pub target: &'static Target,
    pub toolchain: Toolchain,
    /// The target's gcc, as found on PATH: cargo links with it and cc compiles with it.
    gcc: PathBuf,
    /// libclang's resource folder, for bindgen (see [`super::ensure_libclang`]).
    resource_dir: PathBuf,
}

impl CrossBuild {
    /// A cargo command that builds (or tests) for the target: `--target` is added here, the rest by
    /// the caller.
    pub fn cargo(&self, subcommand: &str) -> Command {
        let triple = self.target.triple;
        let mut command = match self.toolchain {
            Toolchain::Rustup => crate::workspace::cargo(),
            Toolchain::Debian => {
                let mut command = Command::new(DEBIAN_CARGO);
                // Its own rustdoc too: the doctests link the standard library this rustc built.
                command.current_dir(workspace_root()).env("RUSTC", DEBIAN_RUSTC).env("RUSTDOC", DEBIAN_RUSTDOC);
                command.env("RUSTC_BOOTSTRAP", "1");
                command
            }
        };
        command.arg(subcommand).args(["--target", triple]);
        if let Toolchain::Debian = self.toolchain {
            command.args(["-Z", "build-std=std,panic_unwind"]);
        }
        // The gcc that was checked, named to cargo as the linker and to cc as the compiler (whose
        // defaults are the same names, looked up again on PATH).
        let underscored = triple.replace('-', "_");
        command.env(format!("CARGO_TARGET_{}_LINKER", underscored.to_uppercase()), &self.gcc);
        command.env(format!("CC_{underscored}"), &self.gcc);
        // libclang 14 looks for its own headers (mm_malloc.h, stddef.h) relative to where it was
        // loaded from, which fails for a foreign target; name the folder outright, and the
        // target's C library where clang would not look.
        let mut clang_args = format!("-resource-dir={}", self.resource_dir.display());
        if let Some(sysroot) = &self.target.sysroot {
            clang_args += &format!(" --target={triple} --sysroot={}", sysroot.path);
        }
        command.env(format!("BINDGEN_EXTRA_CLANG_ARGS_{underscored}"), clang_args);
        command
    }
}

/// Checks (and installs) what building for `target` needs. `resource_dir`: the folder of libclang's
/// own headers ([`super::ensure_libclang`]), which bindgen needs named for a foreign target.
pub fn ensure_cross_build(target: &'static Target, resource_dir: &Path) -> Result<CrossBuild> {
    if let Some(flags) = target.config_rustflags {
        // Cargo lets these replace the target's rustflags of .cargo/config.toml, which keep the
        // library reproducible: refuse rather than package other bytes.
        for variable in ["RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS"] {
            if std::env::var_os(variable).is_some_and(|v| !v.is_empty()) {
                return Err(format!(
                    "{variable} is set: it would replace .cargo/config.toml's flags for {} ({flags}) and the \
                     packages would not be reproducible; unset it",
                    target.products
                ));
            }
        }
    }
    let gcc = ensure(
        || find_program(&ThisMachine, target.gcc),
        target.gcc_packages,
        &format!("{} (it links {})", target.gcc, target.products),
        &format!("{} is still not on PATH after installing {}", target.gcc, target.gcc_packages.join(" ")),
    )?;
    if let Some(sysroot) = &target.sysroot {
        let headers: Vec<PathBuf> = sysroot.headers.iter().map(|h| Path::new(sysroot.path).join(h)).collect();
        ensure(
            || headers.iter().all(|h| h.is_file()).then_some(()),
            target.gcc_packages,
            &format!("the C library headers of {} (bindgen reads {})", target.triple, sysroot.headers.join(", ")),
            &format!("{} are still missing after installing {}", list(&headers), target.gcc_packages.join(" ")),
        )?;
    }
    let toolchain = if std::env::var(target.toolchain_variable).is_ok_and(|v| v == "debian") {
        ensure_debian_toolchain(target)?
    } else if has_target_std(target.triple) {
        Toolchain::Rustup
    } else {
        add_target_with_rustup_or_debian(target)?
    };
    Ok(CrossBuild { target, toolchain, gcc, resource_dir: resource_dir.to_path_buf() })
}

/// The paths, for a message.
pub(super) fn list(paths: &[PathBuf]) -> String {
    paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
}

/// Whether the toolchain that builds has the standard library of `triple` (`libstd-*.rlib` in its
/// target library folder, where rustc looks for it): the `RUSTC` cargo is told to use, else the
/// `rustc` beside the cargo that runs xtask (rustup's proxy picks the same toolchain as cargo's).
fn has_target_std(triple: &str) -> bool {
    let rustc = std::env::var_os("RUSTC").map(PathBuf::from).unwrap_or_else(|| {
        let cargo = std::env::var_os("CARGO").map(PathBuf::from);
        cargo.and_then(|c| c.parent().map(|dir| dir.join("rustc"))).filter(|r| r.exists()).unwrap_or("rustc".into())
    });
    let output = Command::new(rustc).args(["--print", "target-libdir", "--target", triple]).output();
    let Some(dir) = output.ok().filter(|o| o.status.success()).and_then(|o| String::from_utf8(o.stdout).ok()) else {
        return false;
    };
    let entries = std::fs::read_dir(dir.trim()).into_iter().flatten().flatten();
    entries
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .any(|n| n.starts_with("libstd-") && n.ends_with(".rlib"))
}

fn add_target_with_rustup_or_debian(target: &Target) -> Result<Toolchain> {
    let triple = target.triple;
    if find_program(&ThisMachine, "rustup").is_some() {
        eprintln!("xtask: the Rust standard library for {triple} is missing; running: rustup target add {triple}");
        if succeeds(Command::new("rustup").args(["target", "add", triple])) && has_target_std(triple) {
            return Ok(Toolchain::Rustup);
        }
        eprintln!("xtask: rustup could not add {triple}; building its standard library with Debian's Rust instead");
    }
    ensure_debian_toolchain(target)
}

fn ensure_debian_toolchain(target: &Target) -> Result<Toolchain> {
    let present = || {
        let runs = |program: &str| succeeds(Command::new(program).arg("--version"));
        Path::new(DEBIAN_STD_SOURCES).is_file() && [DEBIAN_RUSTC, DEBIAN_RUSTDOC, DEBIAN_CARGO].into_iter().all(runs)
    };
    if !present() {
        install_debian_packages(
            &["rustc-web", "cargo-web", "rust-web-src"],
            &format!("Debian's Rust with the standard library's sources (to build it for {})", target.triple),
        )?;
    }
    present().then_some(Toolchain::Debian).ok_or_else(|| {
        format!("{DEBIAN_RUSTC}, {DEBIAN_RUSTDOC}, {DEBIAN_CARGO} or {DEBIAN_STD_SOURCES} is still missing after installing rustc-web, cargo-web and rust-web-src")
    })
}
