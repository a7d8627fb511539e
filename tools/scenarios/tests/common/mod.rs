//! What the runner's tests share: the packaged FMU, running the runner, reading what it wrote.

#![allow(dead_code)] // each test binary uses its own part of this module

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The FMU that `cargo xtask test` packaged (or `cargo xtask fmu`, into target/fmu).
pub fn packaged_fmu() -> PathBuf {
    let path = std::env::var_os("HALFVEHICLEROLL_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu/HalfVehicleRoll.fmu"));
    assert!(
        path.exists(),
        "{} is missing: package it with `cargo xtask fmu` (or point HALFVEHICLEROLL_FMU at an FMU)",
        path.display()
    );
    path
}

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

/// A CSV as written: its header and its rows of numbers.
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let columns: Vec<String> = lines.next().expect("a header").split(',').map(String::from).collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|line| line.split(',').map(|v| v.parse().unwrap_or_else(|_| panic!("{v:?} in {line}"))).collect())
            .collect();
        assert!(rows.iter().all(|row: &Vec<f64>| row.len() == columns.len()), "{}: ragged rows", path.display());
        Self { columns, rows }
    }

    pub fn column(&self, name: &str) -> Vec<f64> {
        let index = self.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|row| row[index]).collect()
    }
}
