//! What the runner's tests share: the packaged FMU, running the runner, reading what it wrote.

#![allow(dead_code)] // each test binary uses its own part of this module

use std::process::{Command, Output};

/// The FMU that `cargo xtask test` packaged (or `cargo xtask fmu`, into target/fmu).
pub use fmu_driver::packaged_fmu;
pub use fmu_driver::testing::Table;

/// Runs the scenarios binary on the packaged FMU with `args`.
pub fn scenarios(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scenarios"))
        .arg("--fmu")
        .arg(packaged_fmu())
        .args(args)
        .output()
        .expect("the scenarios binary starts")
}

/// Runs it and insists that it succeeds.
pub fn scenarios_ok(args: &[&str]) {
    let output = scenarios(args);
    assert!(output.status.success(), "scenarios {args:?} failed:\n{}", String::from_utf8_lossy(&output.stderr));
}
