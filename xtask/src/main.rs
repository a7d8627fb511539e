//! `cargo xtask COMMAND`: the project's commands around the packaged FMU.
//!
//! - `fmu`: build the release libraries for every platform of `platforms::PLATFORMS` (or those
//!   named by `--platform`) and package every FMU of `fmus::FMUS` as
//!   `target/fmu/<modelIdentifier>.fmu` (HalfVehicleRoll, RoadProfile, Skyhook), and the FMI 3.0
//!   variants as `target/fmu/fmi3/<modelIdentifier>.fmu` (HalfVehicleRoll).
//! - `ssp`: package the FMUs, then every SSP 1.0 system of `ssp::SYSTEMS` in `target/ssp/`.
//! - `test`: package the FMUs and systems, run the Rust tests (on Linux, then those that make sense
//!   on Windows under wine), then the Python (FMPy) tests on them.
//! - `bench`: the native and Python benchmarks, in one report (target/bench/report.md).
//! - `scenarios`: package the FMU, then run the study's roads through it (tools/scenarios).
//! - `sweep`, `optimize`: package the FMU, then explore suspension designs with it (tools/sweep).
//! - `spectral`: the linear model's statistics on an ISO 8608 random road, without simulation
//!   (crates/spectral).

mod bench;
mod bench_sweep;
mod documentation;
mod fmus;
mod packaging;
mod platforms;
mod prerequisites;
mod ssp;
mod test;
mod tools;
mod workspace;

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu(&args[1..]),
        Some("ssp") if args.len() == 1 => ssp::build().map(|paths| {
            for path in paths {
                println!("{}", path.display());
            }
        }),
        Some("test") if args.len() == 1 => test::run(),
        Some("bench") if args.len() == 1 => bench::run(),
        Some("scenarios") => tools::run(&tools::SCENARIOS, &args[1..]),
        Some("sweep") => tools::run(&tools::SWEEP, &args[1..]),
        Some("optimize") => tools::run(&tools::OPTIMIZE, &args[1..]),
        Some("spectral") => tools::run(&tools::SPECTRAL, &args[1..]),
        _ => Err(usage()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

/// `cargo xtask fmu [--platform FOLDER ...]`: every platform, or those named.
fn fmu(args: &[String]) -> workspace::Result {
    let mut folders = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match (arg.as_str(), rest.next()) {
            ("--platform", Some(folder)) => folders.push(folder.clone()),
            _ => return Err(usage()),
        }
    }
    let platforms = if folders.is_empty() { platforms::PLATFORMS.to_vec() } else { platforms::named(&folders)? };
    for packaged in packaging::build_for(&platforms)?.0 {
        for path in packaged.paths() {
            println!("{}", path.display());
        }
    }
    Ok(())
}

/// What the commands are, with the workspace's own lists of FMUs, platforms and systems.
fn usage() -> String {
    let names = |names: Vec<&str>| names.join(", ");
    let fmus = names(fmus::FMUS.iter().map(|f| f.model_identifier).collect());
    let fmi3 = names(fmus::FMUS.iter().filter(|f| f.fmi3.is_some()).map(|f| f.model_identifier).collect());
    let platforms = platforms::usage_names();
    let systems = names(ssp::SYSTEMS.iter().map(|s| s.name).collect());
    format!(
        "usage: cargo xtask fmu [--platform FOLDER ...] | ssp | test | bench | scenarios [ROAD ...] [OPTIONS] | sweep OPTIONS | optimize OPTIONS | spectral OPTIONS
  fmu        build the release libraries for every platform (by its FMI 2.0|3.0 folders: {platforms};
             Windows and aarch64 cross-compiled) and package target/fmu/<modelIdentifier>.fmu for each
             FMU: {fmus}, and target/fmu/fmi3/<modelIdentifier>.fmu for {fmi3}; --platform FOLDER
             builds and packages that platform alone
  ssp        package the FMUs, then the SSP 1.0 systems target/ssp/<name>.ssp:
             {systems}
  test       package the FMUs and the systems, then run every test: Rust (on Linux, then under wine on
             the Windows DLLs), then Python (FMPy) on them
  bench      the native and Python benchmarks, in one report (target/bench/report.md)
  scenarios  package the FMU, then run the study's roads through it: ROAD.csv, ROAD.png and
             report.md in target/scenarios (target/scenarios/NAME=VALUE,... with --set) or --out DIR;
             `cargo xtask scenarios --help` for more
  sweep      package the FMU, then a full-factorial design of experiments over FMU parameters, e.g.
             --road sinusoidal --vary k=40000:80000:9 --vary c=2000:10000:9: sweep.csv and sweep.png
             (the comfort/road-holding Pareto front) in target/sweep or --out DIR; --help for more
  optimize   package the FMU, then a bounded optimisation, e.g. --road sinusoidal --vary k=40000:80000
             --vary c=2000:10000 --objective \"f1+10*f3\" --constraint \"f3<=0.12\"; --help for more
  spectral   the linear model's r.m.s. responses and P(lift-off) on an ISO 8608 random road, exactly and
             without simulation, e.g. --iso-class C --V 20 [--rho R] [--set NAME=VALUE ...]; --help for more"
    )
}
