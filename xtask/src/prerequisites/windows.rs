//! What the Windows DLLs need on this Linux machine: MinGW-w64's linker, the Rust standard library
//! for `x86_64-pc-windows-gnu`, libclang's own headers for bindgen; and, for the tests, wine with
//! a prefix of the project's own.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::search::{find_program, ThisMachine};
use super::{ensure, install_debian_packages, succeeds};
use crate::workspace::{execute, workspace_root, Result};

pub const TARGET: &str = "x86_64-pc-windows-gnu";

/// Which toolchain builds the DLLs.
pub enum Toolchain {
    /// The toolchain that runs xtask, with the target's standard library from rustup.
    Rustup,
    /// Debian's `rustc-web` and `cargo-web`, which compile the standard library from `rust-web-src`
    /// (`-Z build-std`, allowed by `RUSTC_BOOTSTRAP=1`): no download outside Debian's archive.
    Debian,
}

/// Setting this to `debian` takes Debian's toolchain even where rustup could add the target.
pub const TOOLCHAIN_VARIABLE: &str = "HALFVEHICLEROLL_WINDOWS_TOOLCHAIN";

/// Debian's rustc-web and cargo-web install these; build-std reads the library's sources below the
/// sysroot, `/usr/lib/rustlib/src/rust/library`.
const DEBIAN_CARGO: &str = "/usr/bin/cargo";
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_RUSTDOC: &str = "/usr/bin/rustdoc";
const DEBIAN_STD_SOURCES: &str = "/usr/lib/rustlib/src/rust/library/std/Cargo.toml";

/// Everything the cross build needs, installed where missing, and how to run it.
pub struct CrossBuild {
    pub toolchain: Toolchain,
    /// libclang's resource folder, for bindgen (see [`super::ensure_libclang`]).
    resource_dir: PathBuf,
}

impl CrossBuild {
    /// A cargo command that builds (or tests) for [`TARGET`]: `--target` is added here, the rest by the
    /// caller.
    pub fn cargo(&self, subcommand: &str) -> Command {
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
        command.arg(subcommand).args(["--target", TARGET]);
        if let Toolchain::Debian = self.toolchain {
            command.args(["-Z", "build-std=std,panic_unwind"]);
        }
        // libclang 14 looks for its own headers (mm_malloc.h, stddef.h) relative to where it was
        // loaded from, which fails for this target; name the folder outright.
        let resource_dir = format!("-resource-dir={}", self.resource_dir.display());
        command.env("BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu", resource_dir);
        command
    }
}

/// `resource_dir`: the folder of libclang's own headers ([`super::ensure_libclang`]), which bindgen
/// needs named for this target.
pub fn ensure_cross_build(resource_dir: &Path) -> Result<CrossBuild> {
    // Cargo lets these replace the target's rustflags of .cargo/config.toml, which keep the DLL
    // reproducible (no time stamp, no symbol table): refuse rather than package other bytes.
    for variable in ["RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS"] {
        if std::env::var_os(variable).is_some_and(|v| !v.is_empty()) {
            return Err(format!(
                "{variable} is set: it would replace .cargo/config.toml's flags for the Windows DLLs \
                 (-Wl,--no-insert-timestamp, -C strip=symbols) and the packages would not be reproducible; unset it"
            ));
        }
    }
    ensure(
        || find_program(&ThisMachine, "x86_64-w64-mingw32-gcc"),
        &["gcc-mingw-w64-x86-64"],
        "MinGW-w64's gcc (it links the Windows DLLs)",
        "x86_64-w64-mingw32-gcc is still not on PATH after installing gcc-mingw-w64-x86-64",
    )?;
    let toolchain = if std::env::var(TOOLCHAIN_VARIABLE).is_ok_and(|v| v == "debian") {
        ensure_debian_toolchain()?
    } else if has_target_std() {
        Toolchain::Rustup
    } else {
        add_target_with_rustup_or_debian()?
    };
    Ok(CrossBuild { toolchain, resource_dir: resource_dir.to_path_buf() })
}

/// Whether the toolchain that builds has the target's standard library (`libstd-*.rlib` in its
/// target library folder, where rustc looks for it): the `RUSTC` cargo is told to use, else the
/// `rustc` beside the cargo that runs xtask (rustup's proxy picks the same toolchain as cargo's).
fn has_target_std() -> bool {
    let rustc = std::env::var_os("RUSTC").map(PathBuf::from).unwrap_or_else(|| {
        let cargo = std::env::var_os("CARGO").map(PathBuf::from);
        cargo.and_then(|c| c.parent().map(|dir| dir.join("rustc"))).filter(|r| r.exists()).unwrap_or("rustc".into())
    });
    let output = Command::new(rustc).args(["--print", "target-libdir", "--target", TARGET]).output();
    let Some(dir) = output.ok().filter(|o| o.status.success()).and_then(|o| String::from_utf8(o.stdout).ok()) else {
        return false;
    };
    let entries = std::fs::read_dir(dir.trim()).into_iter().flatten().flatten();
    entries
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .any(|n| n.starts_with("libstd-") && n.ends_with(".rlib"))
}

fn add_target_with_rustup_or_debian() -> Result<Toolchain> {
    if find_program(&ThisMachine, "rustup").is_some() {
        eprintln!("xtask: the Rust standard library for {TARGET} is missing; running: rustup target add {TARGET}");
        if succeeds(Command::new("rustup").args(["target", "add", TARGET])) && has_target_std() {
            return Ok(Toolchain::Rustup);
        }
        eprintln!("xtask: rustup could not add {TARGET}; building its standard library with Debian's Rust instead");
    }
    ensure_debian_toolchain()
}

fn ensure_debian_toolchain() -> Result<Toolchain> {
    let present = || {
        let runs = |program: &str| succeeds(Command::new(program).arg("--version"));
        Path::new(DEBIAN_STD_SOURCES).is_file() && [DEBIAN_RUSTC, DEBIAN_RUSTDOC, DEBIAN_CARGO].into_iter().all(runs)
    };
    if !present() {
        install_debian_packages(
            &["rustc-web", "cargo-web", "rust-web-src"],
            "Debian's Rust with the standard library's sources (to build it for Windows)",
        )?;
    }
    present().then_some(Toolchain::Debian).ok_or_else(|| {
        format!("{DEBIAN_RUSTC}, {DEBIAN_RUSTDOC}, {DEBIAN_CARGO} or {DEBIAN_STD_SOURCES} is still missing after installing rustc-web, cargo-web and rust-web-src")
    })
}

/// Wine and a 64-bit prefix of the project's own (target/wine) with the stand-in
/// bcryptprimitives.dll that Debian's wine 8.0 lacks (tests/windows/bcryptprimitives.c): the
/// environment the tests run Windows programs in.
pub fn wine_environment() -> Result<Vec<(&'static str, PathBuf)>> {
    let wine = ensure(
        || {
            let works = |program: &PathBuf| succeeds(Command::new(program).arg("--version"));
            let server = find_program(&ThisMachine, "wineserver").filter(works);
            find_program(&ThisMachine, "wine").filter(works).filter(|_| server.is_some())
        },
        &["wine", "wine64"],
        "wine (the tests run the Windows DLLs under it)",
        "wine or wineserver is still not on PATH after installing wine and wine64",
    )?;
    let prefix = workspace_root().join("target/wine");
    let system32 = prefix.join("drive_c/windows/system32");
    // No Mono or Gecko installer dialogs, no debug chatter on every run.
    let environment = vec![
        ("WINEPREFIX", prefix.clone()),
        ("WINEDEBUG", "-all".into()),
        ("WINEDLLOVERRIDES", "mscoree,mshtml=".into()),
    ];
    let quiet = |command: &mut Command| {
        command.envs(environment.iter().cloned()).env("WINEARCH", "win64");
    };
    if !system32.join("kernel32.dll").is_file() {
        eprintln!("xtask: creating the wine prefix {}", prefix.display());
        let mut boot = Command::new(&wine);
        quiet(boot.args(["wineboot", "--init"]));
        execute(&mut boot, "wineboot --init")?;
        let mut wait = Command::new("wineserver");
        quiet(wait.arg("--wait"));
        execute(&mut wait, "wineserver --wait")?;
    }
    let source = workspace_root().join("tests/windows/bcryptprimitives.c");
    let stand_in = system32.join("bcryptprimitives.dll");
    let mut compile = Command::new("x86_64-w64-mingw32-gcc");
    compile.args(["-O2", "-Wall", "-shared", "-o"]).arg(&stand_in).arg(&source).arg("-ladvapi32");
    execute(&mut compile, "compiling the stand-in bcryptprimitives.dll")?;
    Ok(environment)
}
