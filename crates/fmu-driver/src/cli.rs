//! What the tools' command lines share.

use std::io::Write;
use std::process::ExitCode;

use roads::Road;

/// The study's communication step, and the FMU's DefaultExperiment stepSize: the tools' `--step`.
pub const STUDY_STEP: f64 = 1e-3;

/// Where `cargo xtask fmu` packages the FMU (from the workspace root): the tools' `--fmu`.
pub const DEFAULT_FMU: &str = "target/fmu/HalfVehicleRoll.fmu";

/// More communication points than this per run of a road is a mistyped `--step`, not a study.
pub const MAX_COMMUNICATION_POINTS: f64 = 1e7;

/// `--flag VALUE` and `--flag=VALUE` alike: the flag, and its value if given inline.
pub fn flag_and_value(arg: &str) -> (String, Option<String>) {
    match arg.split_once('=') {
        Some((flag, value)) if arg.starts_with("--") => (flag.to_string(), Some(value.to_string())),
        _ => (arg.to_string(), None),
    }
}

/// The value of `--step`: a finite number of seconds > 0.
pub fn parse_step(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(step) if step.is_finite() && step > 0.0 => Ok(step),
        _ => Err(format!("--step {text}: the communication step must be a number of seconds > 0")),
    }
}

/// Refuses a `--step` that would give `road` more than [`MAX_COMMUNICATION_POINTS`].
pub fn check_communication_points(road: &Road, step: f64) -> Result<(), String> {
    let points = road.duration() / step;
    if points > MAX_COMMUNICATION_POINTS {
        return Err(format!(
            "--step {step} gives {points:.0} communication points on the {} road, more than \
             {MAX_COMMUNICATION_POINTS:.0}",
            road.name()
        ));
    }
    Ok(())
}

/// A tool's `main`: runs `run` on the command line's arguments; a failure is printed as
/// `TOOL: message` and ends the process with a non-zero status.
pub fn main(tool: &str, run: impl FnOnce(std::iter::Skip<std::env::Args>) -> Result<(), String>) -> ExitCode {
    match run(std::env::args().skip(1)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{tool}: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Prints `text` to standard output; a reader that has gone (`| head`) ends nothing but the print.
pub fn print(text: &str) {
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

#[cfg(test)]
mod tests {
    use super::flag_and_value;

    #[test]
    fn a_flag_with_or_without_its_value() {
        assert_eq!(flag_and_value("--out=o=p"), ("--out".into(), Some("o=p".into())));
        assert_eq!(flag_and_value("--out"), ("--out".into(), None));
        assert_eq!(flag_and_value("k=1"), ("k=1".into(), None), "a word that is not a flag stays whole");
    }
}
