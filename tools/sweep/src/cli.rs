//! The options both tools take, and the loop that reads a command line.

use std::path::PathBuf;

use fmu_driver::cli::{flag_and_value, parse_step, DEFAULT_FMU, STUDY_STEP};
use fmu_driver::settings::{parse_assignment, road_names, Assignment};
use roads::RoadName;

#[derive(Clone, Debug, PartialEq)]
pub struct Common {
    pub road: RoadName,
    pub fmu: PathBuf,
    /// Each `--vary` as given, in order.
    pub varies: Vec<String>,
    /// Each `--set NAME=VALUE` as given, in order; a later one wins over an earlier one.
    pub assignments: Vec<Assignment>,
    pub threads: usize,
    pub step: f64,
}

/// The options every tool has, in the help's words.
pub const COMMON_OPTIONS: &str =
    "  --road ROAD           sinusoidal, obstacle or double_bump: the study's road to run (required); or
                        iso:CLASS, an ISO 8608 random road judged by statistics, not run (--road iso:C --help)
  --set NAME=VALUE      an FMU parameter fixed for every run, or a road setting (e.g. V=10, duration=2);
                        may be repeated; `cargo xtask scenarios --help` lists the roads' settings
  --threads N           worker threads, one FMU instance each (default: the number of cores)
  --step SECONDS        the communication step (default: 0.001, the study's)
  --fmu PATH            the packaged FMU (default: target/fmu/HalfVehicleRoll.fmu)
  -h, --help            this text";

/// A whole-number option (`--seed`, `--particles`, `--iterations`) of at least `at_least`.
pub fn whole(flag: &str, text: &str, at_least: u64) -> Result<u64, String> {
    match text.trim().parse::<u64>() {
        Ok(n) if n >= at_least => Ok(n),
        _ => Err(format!("{flag} {text}: expected a whole number >= {at_least}")),
    }
}

/// Where a flag's value comes from: `value(what)` gives it (inline, `--flag=value`, or the next
/// word), or says that the flag needs `what`.
pub type FlagValue<'a> = dyn FnMut(&str) -> Result<String, String> + 'a;

/// The loop over a command line: each flag goes to `handle(flag, value)`, which returns whether it
/// knew it; an unknown one is refused. False: `-h` or `--help` was given, and `help` printed.
pub fn read_flags(
    args: impl IntoIterator<Item = String>,
    usage: &str,
    help: &str,
    mut handle: impl FnMut(&str, &mut FlagValue) -> Result<bool, String>,
) -> Result<bool, String> {
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let (flag, mut inline_value) = flag_and_value(&arg);
        let mut value = |what: &str| -> Result<String, String> {
            inline_value.take().or_else(|| args.next()).ok_or_else(|| format!("{flag} needs {what}\n\n{usage}"))
        };
        if flag == "-h" || flag == "--help" {
            fmu_driver::cli::print(help);
            return Ok(false);
        }
        if !handle(&flag, &mut value)? {
            return Err(format!("unknown option {arg}\n\n{usage}"));
        }
    }
    Ok(true)
}

/// `--threads`: a whole number from 1 to 1024.
pub fn parse_threads(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!("--threads {text}: expected a whole number from 1 to 1024")),
    }
}

/// Reads `args`: the common options here, the others through `specific(flag, value)`, which
/// returns whether it knew the flag (`value` gives the flag's value, inline or the next word).
/// None: help was asked for, and `usage` and `details` are printed.
pub fn parse(
    args: impl IntoIterator<Item = String>,
    usage: &str,
    details: &str,
    mut specific: impl FnMut(&str, &mut FlagValue) -> Result<bool, String>,
) -> Result<Option<Common>, String> {
    let mut road = None;
    let mut common = Common {
        road: RoadName::Sinusoidal,
        fmu: PathBuf::from(DEFAULT_FMU),
        varies: Vec::new(),
        assignments: Vec::new(),
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        step: STUDY_STEP,
    };
    let go_on = read_flags(args, usage, &format!("{usage}\n{details}"), |flag, value| {
        match flag {
            "--road" => {
                let name = value("a road")?;
                road = Some(
                    RoadName::parse(&name)
                        .ok_or_else(|| format!("--road {name}: unknown road; the roads are {}", road_names()))?,
                );
            }
            "--fmu" => common.fmu = PathBuf::from(value("the path of the .fmu")?),
            "--vary" => common.varies.push(value("NAME=...")?),
            "--set" => common.assignments.push(parse_assignment(&value("NAME=VALUE")?)?),
            "--threads" => common.threads = parse_threads(&value("a number of threads")?)?,
            "--step" => common.step = parse_step(&value("a step in seconds")?)?,
            _ => return specific(flag, value),
        }
        Ok(true)
    })?;
    if !go_on {
        return Ok(None);
    }
    common.road = road.ok_or_else(|| format!("which road? give --road ROAD ({})\n\n{usage}", road_names()))?;
    Ok(Some(common))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<String> {
        text.split_whitespace().map(String::from).collect()
    }

    fn parse_words(text: &str) -> Result<Option<Common>, String> {
        parse(words(text), "USAGE", "", |flag, value| match flag {
            "--extra" => value("x").map(|_| true),
            _ => Ok(false),
        })
    }

    #[test]
    fn options_in_either_form() {
        let common = parse_words("--road=obstacle --vary k=1:2:3 --set c=4000 --threads 3 --step=0.002 --extra 1")
            .unwrap()
            .unwrap();
        assert_eq!(common.road, RoadName::Obstacle);
        assert_eq!(common.varies, ["k=1:2:3"]);
        assert_eq!(common.assignments, [Assignment { name: "c".into(), value: "4000".into() }]);
        assert_eq!((common.threads, common.step), (3, 0.002));
        assert_eq!(parse_words("--vary k=1 --help"), Ok(None));
    }

    #[test]
    fn bad_options_are_refused() {
        let cases = [
            ("--vary k=1:2:3", "which road? give --road ROAD (sinusoidal, obstacle, double_bump)"),
            ("--road gravel", "--road gravel: unknown road; the roads are sinusoidal"),
            ("--road", "--road needs a road"),
            ("--road obstacle --threads 0", "--threads 0: expected a whole number from 1 to 1024"),
            ("--road obstacle --threads two", "--threads two: expected a whole number"),
            ("--road obstacle --step -1", "must be a number of seconds > 0"),
            ("--road obstacle --set c", "--set c: expected NAME=VALUE"),
            ("--road obstacle --bogus", "unknown option --bogus"),
            ("--road obstacle --extra", "--extra needs x"),
        ];
        for (text, message) in cases {
            let error = parse_words(text).expect_err(text);
            assert!(error.contains(message), "{text}: expected {message:?} in {error:?}");
        }
    }
}
