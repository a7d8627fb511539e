//! `NAME=VALUE` settings from a command line: each resolved to an FMU parameter or to a setting
//! of the roads being run, with a message that says what is wrong and what is known otherwise.

use fmi::fmi2::schema::Causality;
use roads::{Road, RoadName};

use crate::import::{Fmu, Kind, Variable};

/// Where `fmu.NAME` points, should an FMU parameter and a road setting ever share a name.
pub const FMU_QUALIFIER: &str = "fmu";

/// One `--set NAME=VALUE` as given.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    pub name: String,
    pub value: String,
}

pub fn parse_assignment(text: &str) -> Result<Assignment, String> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok(Assignment { name: name.trim().to_string(), value: value.trim().to_string() })
        }
        _ => Err(format!("--set {text}: expected NAME=VALUE, e.g. --set c=4000 or --set obstacle.V=10")),
    }
}

/// What a `--set` name names.
pub enum Target<'fmu> {
    Parameter(&'fmu Variable),
    /// A setting of these roads (one or more of those run).
    Roads(Vec<RoadName>, String),
}

/// What `--set NAME` sets, given the roads that are run: `fmu.NAME` is the FMU parameter,
/// `ROAD.NAME` that road's setting, and a bare NAME whichever of the two exists, refused if both do.
pub fn resolve<'fmu>(name: &str, roads: &[Road], fmu: &'fmu Fmu) -> Result<Target<'fmu>, String> {
    if let Some((qualifier, setting)) = name.split_once('.') {
        if qualifier == FMU_QUALIFIER {
            return fmu_parameter("--set", name, setting, fmu).map(Target::Parameter);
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
    let parameter = fmu_parameter("--set", name, name, fmu).ok();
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

/// The FMU parameter `name`, which was given to `flag` as `given` (qualified or not).
pub fn fmu_parameter<'a>(flag: &str, given: &str, name: &str, fmu: &'a Fmu) -> Result<&'a Variable, String> {
    match fmu.variable(name) {
        Some(variable) if variable.causality == Causality::Parameter => Ok(variable),
        Some(variable) => Err(not_a_parameter(flag, given, variable)),
        None => {
            Err(format!("{flag} {given}: the FMU has no parameter {name}; its parameters are {}", parameter_names(fmu)))
        }
    }
}

fn unknown_name(name: &str, roads: &[Road], fmu: &Fmu) -> String {
    if let Some(variable) = fmu.variable(name) {
        return not_a_parameter("--set", name, variable);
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

fn not_a_parameter(flag: &str, given: &str, variable: &Variable) -> String {
    let name = &variable.name;
    format!("{flag} {given}: {name} is not a parameter of the FMU (its causality is {})", variable.causality)
}

/// The value of `--set` for the FMU parameter `variable`: a finite number for a Real (the FMU judges
/// the rest), true, false, 1 or 0 for a Boolean (1 or 0 as [`crate::Kind::Boolean`] carries it).
pub fn parse_parameter(assignment: &Assignment, variable: &Variable) -> Result<f64, String> {
    let (name, text) = (&assignment.name, &assignment.value);
    if variable.kind == Kind::Boolean {
        return match text.as_str() {
            "true" | "1" => Ok(1.0),
            "false" | "0" => Ok(0.0),
            _ => {
                Err(format!("--set {name}={text}: {} is a Boolean parameter: give true, false, 1 or 0", variable.name))
            }
        };
    }
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(value) => Err(format!("--set {name}={value}: not a finite number")),
        Err(_) => Err(format!("--set {name}={text}: \"{text}\" is not a number")),
    }
}

/// The message for an FMU that refuses the `parameters` given with `--set`, for the reason `error`.
pub fn refused_parameters(parameters: &[(&Variable, f64)], error: impl std::fmt::Display) -> String {
    let given: Vec<String> = parameters.iter().map(|(v, x)| format!("{} = {}", v.name, v.show(*x))).collect();
    format!("the FMU refuses the parameters given with --set ({}): {error}", given.join(", "))
}

pub fn parameter_names(fmu: &Fmu) -> String {
    fmu.of_causality(Causality::Parameter).map(|v| v.name.as_str()).collect::<Vec<_>>().join(", ")
}

pub fn road_names() -> String {
    RoadName::ALL.iter().map(|r| r.as_str()).collect::<Vec<_>>().join(", ")
}

/// Applies `--set`s to the roads run and collects the FMU parameters they set, a later one
/// replacing an earlier one of the same parameter.
pub fn apply<'fmu>(
    assignments: &[Assignment],
    roads: &mut [Road],
    fmu: &'fmu Fmu,
) -> Result<Vec<(&'fmu Variable, f64)>, String> {
    let mut parameters: Vec<(&Variable, f64)> = Vec::new();
    for assignment in assignments {
        match resolve(&assignment.name, roads, fmu)? {
            Target::Parameter(variable) => {
                let value = parse_parameter(assignment, variable)?;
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
    Ok(parameters)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_assignment_is_name_equals_value() {
        assert_eq!(parse_assignment(" c = 4000 "), Ok(Assignment { name: "c".into(), value: "4000".into() }));
        assert_eq!(parse_assignment("V=").map(|a| a.value), Ok(String::new()));
        assert!(parse_assignment("=3").unwrap_err().contains("expected NAME=VALUE"));
        assert!(parse_assignment("c").unwrap_err().contains("expected NAME=VALUE"));
    }

    fn parameter(name: &str, kind: Kind) -> Variable {
        let (unit, description) = (String::new(), String::new());
        Variable {
            name: name.into(),
            value_reference: 1,
            causality: Causality::Parameter,
            kind,
            unit,
            description,
            start: None,
        }
    }

    #[test]
    fn a_real_parameter_value_is_a_finite_number() {
        let c = parameter("c", Kind::Real);
        let value = |text: &str| parse_parameter(&Assignment { name: "c".into(), value: text.into() }, &c);
        assert_eq!(value("4e3"), Ok(4000.0));
        assert_eq!(value("1"), Ok(1.0));
        assert_eq!(value("inf"), Err("--set c=inf: not a finite number".into()));
        assert_eq!(value("abc"), Err("--set c=abc: \"abc\" is not a number".into()));
        assert_eq!(value("true"), Err("--set c=true: \"true\" is not a number".into()));
    }

    #[test]
    fn a_boolean_parameter_value_is_true_false_1_or_0() {
        let flag = parameter("tyre_lift_off", Kind::Boolean);
        let value =
            |name: &str, text: &str| parse_parameter(&Assignment { name: name.into(), value: text.into() }, &flag);
        for (text, expected) in [("true", 1.0), ("1", 1.0), ("false", 0.0), ("0", 0.0)] {
            assert_eq!(value("tyre_lift_off", text), Ok(expected), "{text}");
        }
        let refused = "--set fmu.tyre_lift_off=yes: tyre_lift_off is a Boolean parameter: give true, false, 1 or 0";
        assert_eq!(value("fmu.tyre_lift_off", "yes"), Err(refused.into()));
        for text in ["True", "2", "0.5", ""] {
            assert!(value("tyre_lift_off", text).is_err(), "{text:?} is refused");
        }
        assert_eq!(
            (flag.show(1.0), flag.show(0.0), parameter("c", Kind::Real).show(1.0)),
            ("true".into(), "false".into(), "1".into())
        );
    }
}
