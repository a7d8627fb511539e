//! From the command line to what is run: every `--set` resolved to an FMU parameter or a road
//! setting and checked, before anything is simulated or written.

use fmi::fmi2::schema::Causality;
use roads::{Road, RoadName};

use crate::cli::{Assignment, Options};
use crate::fmu::{Fmu, Variable};

/// Where `fmu.NAME` points, should an FMU parameter and a road setting ever share a name.
const FMU_QUALIFIER: &str = "fmu";

/// More rows than this per road is a mistyped `--step`, not a study.
const MAX_COMMUNICATION_POINTS: f64 = 1e7;

/// How the road reaches the FMU over each step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputMode {
    /// The value at the step's start, held over the step (zero-order hold).
    Hold,
    /// The value and its slope at the step's start (`fmi2SetRealInputDerivatives`, order 1).
    Interpolate,
}

#[derive(Debug)]
pub struct Plan<'fmu> {
    pub roads: Vec<Road>,
    /// The FMU parameters given with `--set`, with their values; the others keep their start values.
    pub parameters: Vec<(&'fmu Variable, f64)>,
    pub step: f64,
    pub input_mode: InputMode,
}

pub fn plan<'fmu>(options: &Options, fmu: &'fmu Fmu) -> Result<Plan<'fmu>, String> {
    let mut roads: Vec<Road> = options.roads.iter().map(|&name| Road::study(name)).collect();
    let mut parameters: Vec<(&Variable, f64)> = Vec::new();
    for assignment in &options.assignments {
        match resolve(&assignment.name, &roads, fmu)? {
            Target::Parameter(variable) => {
                let value = parse_parameter(assignment)?;
                parameters.retain(|(earlier, _)| earlier.name != variable.name);
                parameters.push((variable, value));
            }
            Target::Roads(selected, setting) => {
                for road in roads.iter_mut().filter(|road| selected.contains(&road.name())) {
                    road.set(&setting, &assignment.value).map_err(|e| format!("--set {}: {e}", assignment.name))?;
                }
            }
        }
    }
    for road in &roads {
        let points = road.duration() / options.step;
        if points > MAX_COMMUNICATION_POINTS {
            return Err(format!(
                "--step {} gives {points:.0} communication points on the {} road, more than {MAX_COMMUNICATION_POINTS:.0}",
                options.step,
                road.name()
            ));
        }
    }
    let input_mode = if fmu.can_interpolate_inputs && !options.hold { InputMode::Interpolate } else { InputMode::Hold };
    Ok(Plan { roads, parameters, step: options.step, input_mode })
}

/// What a `--set` name names.
enum Target<'fmu> {
    Parameter(&'fmu Variable),
    /// A setting of these roads (one or more of those selected).
    Roads(Vec<RoadName>, String),
}

fn resolve<'fmu>(name: &str, roads: &[Road], fmu: &'fmu Fmu) -> Result<Target<'fmu>, String> {
    if let Some((qualifier, setting)) = name.split_once('.') {
        if qualifier == FMU_QUALIFIER {
            return fmu_parameter(name, setting, fmu).map(Target::Parameter);
        }
        let road = RoadName::parse(qualifier).ok_or_else(|| {
            format!("--set {name}: \"{qualifier}\" is neither a road ({}) nor \"{FMU_QUALIFIER}\"", road_names())
        })?;
        if !roads.iter().any(|r| r.name() == road) {
            return Err(format!("--set {name}: the {road} road is not among the roads run"));
        }
        // A setting the road does not have is refused by the road itself, with its list.
        return Ok(Target::Roads(vec![road], setting.to_string()));
    }
    let parameter = fmu_parameter(name, name, fmu).ok();
    let having: Vec<RoadName> = roads.iter().filter(|r| r.has_setting(name)).map(Road::name).collect();
    match (parameter, having.is_empty()) {
        (Some(_), false) => Err(format!(
            "--set {name}: both an FMU parameter and a setting of the {} road; write {FMU_QUALIFIER}.{name} or ROAD.{name}",
            having[0]
        )),
        (Some(variable), true) => Ok(Target::Parameter(variable)),
        (None, false) => Ok(Target::Roads(having, name.to_string())),
        (None, true) => Err(unknown_name(name, roads, fmu)),
    }
}

/// The FMU parameter `name`, which was given as `given` (qualified or not).
fn fmu_parameter<'a>(given: &str, name: &str, fmu: &'a Fmu) -> Result<&'a Variable, String> {
    match fmu.variable(name) {
        Some(variable) if variable.causality == Causality::Parameter => Ok(variable),
        Some(variable) => Err(not_a_parameter(given, variable)),
        None => {
            Err(format!("--set {given}: the FMU has no parameter {name}; its parameters are {}", parameter_names(fmu)))
        }
    }
}

fn unknown_name(name: &str, roads: &[Road], fmu: &Fmu) -> String {
    if let Some(variable) = fmu.variable(name) {
        return not_a_parameter(name, variable);
    }
    let mut message = format!("--set {name}: unknown name. FMU parameters: {}", parameter_names(fmu));
    for road in roads {
        let settings: Vec<&str> = road.settings().map(|s| s.name).collect();
        message += &format!("; {} road: {}", road.name(), settings.join(", "));
    }
    let elsewhere: Vec<&str> =
        RoadName::ALL.iter().filter(|&&r| Road::study(r).has_setting(name)).map(|r| r.as_str()).collect();
    if !elsewhere.is_empty() {
        message += &format!(" ({name} is a setting of the {} road, which is not run)", elsewhere.join(" and "));
    }
    message
}

fn not_a_parameter(given: &str, variable: &Variable) -> String {
    let name = &variable.name;
    format!("--set {given}: {name} is not a parameter of the FMU (its causality is {})", variable.causality)
}

fn parse_parameter(assignment: &Assignment) -> Result<f64, String> {
    match assignment.value.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(value) => Err(format!("--set {}={value}: not a finite number", assignment.name)),
        Err(_) => {
            Err(format!("--set {}={}: \"{}\" is not a number", assignment.name, assignment.value, assignment.value))
        }
    }
}

fn parameter_names(fmu: &Fmu) -> String {
    fmu.of_causality(Causality::Parameter).map(|v| v.name.as_str()).collect::<Vec<_>>().join(", ")
}

fn road_names() -> String {
    RoadName::ALL.iter().map(|r| r.as_str()).collect::<Vec<_>>().join(", ")
}
