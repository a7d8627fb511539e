//! `cargo xtask COMMAND`: the project's commands around the packaged FMU.
//!
//! - `fmu`: build the release libraries and package `target/fmu/HalfVehicleRoll.fmu` and
//!   `target/fmu/RoadProfile.fmu`.
//! - `ssp`: package both FMUs, then the SSP 1.0 system `target/ssp/HalfVehicleOnRoad.ssp`.
//! - `test`: package the FMU, run the Rust tests, then the Python (FMPy) tests on that FMU.
//! - `bench`: the native and Python benchmarks, in one report (target/bench/report.md).
//! - `scenarios`: package the FMU, then run the study's roads through it (tools/scenarios).
//! - `sweep`, `optimize`: package the FMU, then explore suspension designs with it (tools/sweep).

mod bench;
mod bench_sweep;
mod fmu;
mod prerequisites;
mod ssp;
mod test;
mod tools;

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// A failure that ends the command with a message.
pub type Result<T = ()> = std::result::Result<T, String>;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") if args.len() == 1 => {
            fmu::build_all().map(|fmus| println!("{}\n{}", fmus.vehicle.display(), fmus.road.display()))
        }
        Some("ssp") if args.len() == 1 => ssp::build().map(|path| println!("{}", path.display())),
        Some("test") if args.len() == 1 => test::run(),
        Some("bench") if args.len() == 1 => bench::run(),
        Some("scenarios") => tools::run(&tools::SCENARIOS, &args[1..]),
        Some("sweep") => tools::run(&tools::SWEEP, &args[1..]),
        Some("optimize") => tools::run(&tools::OPTIMIZE, &args[1..]),
        _ => Err(USAGE.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

const USAGE: &str =
    "usage: cargo xtask fmu | ssp | test | bench | scenarios [ROAD ...] [OPTIONS] | sweep OPTIONS | optimize OPTIONS
  fmu        build the release libraries and package target/fmu/HalfVehicleRoll.fmu and RoadProfile.fmu
  ssp        package both FMUs, then target/ssp/HalfVehicleOnRoad.ssp: an SSP 1.0 system in which
             RoadProfile.fmu drives HalfVehicleRoll.fmu
  test       package the FMUs and the SSP, then run every test: Rust, then Python (FMPy) on that FMU
  bench      the native and Python benchmarks, in one report (target/bench/report.md)
  scenarios  package the FMU, then run the study's roads through it: ROAD.csv, ROAD.png and
             report.md in target/scenarios or --out DIR; `cargo xtask scenarios --help` for more
  sweep      package the FMU, then a full-factorial design of experiments over FMU parameters, e.g.
             --road sinusoidal --vary k=40000:80000:9 --vary c=2000:10000:9: sweep.csv and sweep.png
             (the comfort/road-holding Pareto front) in target/sweep or --out DIR; --help for more
  optimize   package the FMU, then a bounded optimisation, e.g. --road sinusoidal --vary k=40000:80000
             --vary c=2000:10000 --objective \"f1+10*f3\" --constraint \"f3<=0.12\"; --help for more";

/// The workspace root (this crate lives in `xtask/`).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask is inside the workspace").to_path_buf()
}

/// The `cargo` that runs this command, so nested builds use the same toolchain.
pub fn cargo() -> Command {
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command.current_dir(workspace_root());
    command
}

/// Runs `command` with inherited output; fails with `what` if it does not succeed.
pub fn execute(command: &mut Command, what: &str) -> Result {
    let status = command.status().map_err(|e| format!("{what}: cannot start {:?}: {e}", command.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// The bytes of the file at `path`.
pub fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The JSON document in the file at `path`.
pub fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes the zip `path` (the `what`, "FMU" or "SSP", whose lowercase name is the extension) from
/// (name, bytes, compression) entries, in that order, with fixed timestamps and permissions, so
/// that the same entries give the same bytes; next to the target and renamed, so that a reader
/// never sees half of it.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8], CompressionMethod)], what: &str) -> Result {
    let parent = path.parent().ok_or_else(|| format!("the {what} path has no folder"))?;
    std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    let partial = path.with_extension(format!("{}.partial", what.to_lowercase()));
    let file = File::create(&partial).map_err(|e| format!("cannot create {}: {e}", partial.display()))?;
    let mut zip = ZipWriter::new(file);
    for &(name, bytes, compression) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(compression)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name, options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing {}: {e}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| format!("cannot move the {what} into place: {e}"))
}
