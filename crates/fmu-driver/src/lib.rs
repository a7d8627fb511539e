//! What the tools around the packaged HalfVehicleRoll FMU share: loading it through its C
//! interface as any importer does ([`import`]), driving a road through an instance ([`drive`]),
//! setting and reading Real and Boolean variables alike ([`values`]), resolving `--set NAME=VALUE`
//! ([`settings`]) and writing results all or nothing ([`output`]).

pub mod cli;
pub mod drive;
pub mod import;
pub mod output;
pub mod settings;
pub mod testing;
pub mod values;

use std::path::PathBuf;

pub use import::{Fmu, Instance, Kind, Variable};

/// The variable that points the tests, Rust and Python, at the packaged FMU.
pub const FMU_VARIABLE: &str = "HALFVEHICLEROLL_FMU";

/// For the tools' tests: the FMU that `cargo xtask test` packaged (or `cargo xtask fmu`, into
/// target/fmu), or the one `HALFVEHICLEROLL_FMU` names. Panics with what to do if it is missing.
pub fn packaged_fmu() -> PathBuf {
    let path = std::env::var_os(FMU_VARIABLE)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").join(cli::DEFAULT_FMU));
    assert!(
        path.exists(),
        "{} is missing: package it with `cargo xtask fmu` (or point {FMU_VARIABLE} at an FMU)",
        path.display()
    );
    path
}
