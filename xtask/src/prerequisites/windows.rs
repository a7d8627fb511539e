//! What the Windows DLLs need on this Linux machine: MinGW-w64's linker, the Rust standard library
//! for `x86_64-pc-windows-gnu`, libclang's own headers for bindgen (all as [`super::cross`] checks
//! a target); and, for the tests, wine with a prefix of the project's own.

use std::path::PathBuf;
use std::process::Command;

use super::cross::Target;
use super::search::{find_program, ThisMachine};
use super::{ensure, succeeds};
use crate::workspace::{execute, workspace_root, Result};

/// MinGW-w64's gcc, named as the linker in .cargo/config.toml too, with the flags there that keep
/// the DLL reproducible; clang finds MinGW's headers for this target by itself.
pub static TARGET: Target = Target {
    triple: "x86_64-pc-windows-gnu",
    products: "the Windows DLLs",
    gcc: "x86_64-w64-mingw32-gcc",
    gcc_packages: &["gcc-mingw-w64-x86-64"],
    sysroot: None,
    config_rustflags: Some("-Wl,--no-insert-timestamp, -C strip=symbols"),
    toolchain_variable: "HALFVEHICLEROLL_WINDOWS_TOOLCHAIN",
};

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
