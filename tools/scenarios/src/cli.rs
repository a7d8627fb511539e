//! The command line: which roads, where to, with which settings.

use std::path::PathBuf;

use fmu_driver::cli::{flag_and_value, parse_step, DEFAULT_FMU, STUDY_STEP};
use fmu_driver::settings::parse_assignment;
pub use fmu_driver::settings::Assignment;
use roads::{Road, RoadName};

#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The roads to run, each once, in the order of [`RoadName::ALL`].
    pub roads: Vec<RoadName>,
    pub fmu: PathBuf,
    pub out: PathBuf,
    /// Each `--set NAME=VALUE` as given, in order; a later one wins over an earlier one.
    pub assignments: Vec<Assignment>,
    pub step: f64,
    /// Hold each input constant over a step even where the FMU could interpolate it.
    pub hold: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Run(Options),
    Help,
}

pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Command, String> {
    let mut roads = Vec::new();
    let mut options = Options {
        roads: Vec::new(),
        fmu: PathBuf::from(DEFAULT_FMU),
        out: PathBuf::from("target/scenarios"),
        assignments: Vec::new(),
        step: STUDY_STEP,
        hold: false,
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let (flag, inline_value) = flag_and_value(&arg);
        let mut value = |what: &str| {
            inline_value.clone().or_else(|| args.next()).ok_or_else(|| format!("{flag} needs {what}\n\n{USAGE}"))
        };
        match flag.as_str() {
            "-h" | "--help" => return Ok(Command::Help),
            "--hold" if inline_value.is_none() => options.hold = true,
            "--fmu" => options.fmu = PathBuf::from(value("the path of the .fmu")?),
            "--out" => options.out = PathBuf::from(value("a folder")?),
            "--step" => options.step = parse_step(&value("a step in seconds")?)?,
            "--set" => options.assignments.push(parse_assignment(&value("NAME=VALUE")?)?),
            "all" => roads.extend(RoadName::ALL),
            name if !name.starts_with('-') => roads.push(RoadName::parse(name).ok_or_else(|| unknown_road(name))?),
            _ => return Err(format!("unknown option {arg}\n\n{USAGE}")),
        }
    }
    if roads.is_empty() {
        roads.extend(RoadName::ALL);
    }
    roads.sort();
    roads.dedup();
    options.roads = roads;
    Ok(Command::Run(options))
}

fn unknown_road(name: &str) -> String {
    let known: Vec<&str> = RoadName::ALL.iter().map(|road| road.as_str()).collect();
    format!("unknown road \"{name}\"; the roads are {} (or all)", known.join(", "))
}

/// The help text, with every road's settings and the study's values.
pub fn help() -> String {
    let mut text = format!("{USAGE}\n\nRoads and their settings (the study's values):\n");
    for name in RoadName::ALL {
        let road = Road::study(name);
        text += &format!("  {name}: {}\n", name.description());
        for setting in road.settings() {
            let value = format!("{} {}", setting.value, setting.unit);
            text += &format!("      {:<9} {value:<10} {}\n", setting.name, setting.description);
        }
    }
    text + HELP_DETAILS
}

const USAGE: &str =
    "usage: scenarios [ROAD ...] [--fmu PATH] [--out DIR] [--set NAME=VALUE ...] [--step SECONDS] [--hold]
  ROAD                  sinusoidal, obstacle, double_bump or all (default: all)
  --fmu PATH            the packaged FMU (default: target/fmu/HalfVehicleRoll.fmu)
  --out DIR             where to write ROAD.csv, ROAD.png and report.md (default: target/scenarios)
  --set NAME=VALUE      an FMU parameter or a road setting, see below; may be repeated
  --step SECONDS        the communication step (default: 0.001, the study's)
  --hold                hold each input constant over a step even if the FMU can interpolate inputs
  -h, --help            this text";

const HELP_DETAILS: &str = "
Names in --set:
  NAME            an FMU parameter, by its modelDescription.xml name (m_v, I_vx, m_a, I_ax, k, c,
                  k_t, c_t, d, b, zv_start, ...): set on the FMU for every road, e.g. --set c=4000;
                  or a road setting: set on every selected road that has it, e.g. --set V=10
  ROAD.NAME       that road's setting only, e.g. --set obstacle.V=10 (the road must be selected)
  fmu.NAME        the FMU parameter, should a road setting ever have the same name
  A name that is both an FMU parameter and a road setting must be qualified. Values are numbers,
  and true, false, 1 or 0 for a Boolean parameter (--set tyre_lift_off=true); the roads refuse a
  speed or length <= 0, a start time < 0 and anything not finite, the FMU refuses what its model
  cannot take (e.g. a mass <= 0). Nothing is written unless every setting is accepted and every run
  succeeds.

Each run starts at t = 0 from static equilibrium. ROAD.csv has the columns time, z0l, z0r, dz0l,
dz0r, then every output of the FMU by its modelDescription.xml name, in that file's order (a Boolean
as 1 or 0); row t holds the inputs set for t and the outputs read right after, each number in the
shortest form that reads back to the same double (e.g. 1.5e-3). Where the FMU declares
canInterpolateInputs, each step starts with the road's slope (fmi2SetRealInputDerivatives, order 1),
so the FMU follows the road over the step rather than holding it; --hold turns that off. report.md
gives the study's maxima against ADAMS/CAR, and each wheel's smallest tyre load and loss of contact.
";

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_words(words: &str) -> Result<Command, String> {
        parse(words.split_whitespace().map(String::from))
    }

    #[test]
    fn options_in_either_form_and_roads_once_each_in_order() {
        let Ok(Command::Run(options)) =
            parse_words("obstacle --set=V=3 sinusoidal --step 0.002 --out=o --hold obstacle")
        else {
            panic!("parses")
        };
        assert_eq!(options.roads, [RoadName::Sinusoidal, RoadName::Obstacle]);
        assert_eq!(options.assignments, [Assignment { name: "V".into(), value: "3".into() }]);
        assert_eq!((options.step, options.out, options.hold), (0.002, PathBuf::from("o"), true));
        let Ok(Command::Run(defaults)) = parse_words("") else { panic!("parses") };
        assert_eq!(defaults.roads, RoadName::ALL);
        assert_eq!((defaults.step, defaults.hold), (1e-3, false));
        assert_eq!(parse_words("all --help"), Ok(Command::Help));
    }

    #[test]
    fn a_flag_without_its_value_is_refused() {
        assert!(parse_words("--out").unwrap_err().starts_with("--out needs a folder"));
        assert!(parse_words("--step -1").unwrap_err().contains("must be a number of seconds > 0"));
        assert!(parse_words("--set =3").unwrap_err().contains("expected NAME=VALUE"));
    }
}
