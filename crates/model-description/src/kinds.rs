//! The kinds beside Real: Integer parameters (codes and counts, whose range the FMU's checks
//! enforce) and Boolean parameters and outputs (switches, and discrete states such as a contact
//! that opens at an event). Neither carries a unit, display unit or nominal: `units.rs` refuses
//! them with the other unit rules.

use crate::{Causality, Kind, Variable};

/// A Boolean start as the f64 `start` tables carry it. FMI 2.0 types it xs:boolean, whose
/// lexical forms include 1 and 0.
pub(crate) fn boolean(name: &str, text: &str) -> Result<f64, String> {
    match text {
        "true" | "1" => Ok(1.0),
        "false" | "0" => Ok(0.0),
        _ => Err(format!("{name}: start {text:?} is not a Boolean (true or false)")),
    }
}

/// The rules of the variable's kind; a Real's are those of its causality and units alone.
pub(crate) fn check(v: &Variable) -> Vec<String> {
    match v.kind {
        Kind::Real => Vec::new(),
        Kind::Integer => check_integer(v),
        Kind::Boolean => check_boolean(v),
    }
}

/// An Integer is a parameter with an integral start inside its `min`..`max`, all within `i32`.
fn check_integer(v: &Variable) -> Vec<String> {
    let n = &v.name;
    let mut errors = Vec::new();
    if v.causality != Causality::Parameter {
        errors.push(format!("{n}: only parameters may be Integer; inputs and outputs are Real"));
    }
    let integral =
        |x: Option<f64>| x.is_some_and(|x| x.fract() == 0.0 && x >= f64::from(i32::MIN) && x <= f64::from(i32::MAX));
    match (v.min, v.max, v.start) {
        (Some(min), Some(max), Some(start)) if [v.min, v.max, v.start].into_iter().all(integral) => {
            if !(min <= start && start <= max) {
                errors.push(format!("{n}: start {start} must lie in [min, max] = [{min}, {max}]"));
            }
        }
        _ => errors.push(format!("{n}: an Integer needs integral min, max and start values within 32 bits")),
    }
    errors
}

/// A Boolean is a parameter or an output (which the causality rules make discrete), never an
/// input: inputs are Real, as for Integers. FMI 2.0 gives its element a start and a declaredType
/// only.
fn check_boolean(v: &Variable) -> Vec<String> {
    let n = &v.name;
    let mut errors = Vec::new();
    if v.causality == Causality::Input {
        errors.push(format!("{n}: only parameters and outputs may be Boolean; inputs are Real"));
    }
    for (given, attribute) in
        [(v.min.is_some(), "min"), (v.max.is_some(), "max"), (v.derivative.is_some(), "derivative")]
    {
        if given {
            errors.push(format!("{n}: a Boolean has no {attribute} in FMI 2.0"));
        }
    }
    errors
}

#[cfg(test)]
mod tests {
    use crate::rust_source::rust_source;
    use crate::tests::{errors, generates, refused, source};

    /// The test description with two Boolean parameters (`on`, `off`) and a Boolean output
    /// (`lifted`, index 7) that depends on the input.
    fn with_booleans(s: String) -> String {
        s.replace(
            "</ModelVariables>",
            r#"<ScalarVariable name="on" valueReference="5" causality="parameter" variability="tunable" initial="exact" description="switch"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="off" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="switch"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="lifted" valueReference="7" causality="output" variability="discrete" description="lift-off"><Boolean/></ScalarVariable>
  </ModelVariables>"#,
        )
        .replace(r#"<Unknown index="2" dependencies="1"/>"#, r#"<Unknown index="2" dependencies="1"/><Unknown index="7" dependencies="1"/>"#)
        .replace(r#"<InitialUnknowns><Unknown index="2"/>"#, r#"<InitialUnknowns><Unknown index="2"/><Unknown index="7"/>"#)
    }

    const LIFTED: &str = r#"variability="discrete" description="lift-off"><Boolean/>"#;
    const ON: &str = r#"<Boolean start="true"/>"#;

    /// `edit` applied to the description with Booleans.
    fn refused_with_booleans(edit: impl Fn(String) -> String, expected: &str) {
        refused(|s| edit(with_booleans(s)), expected);
    }

    #[test]
    fn boolean_parameters_and_outputs_pass_and_generate_their_tables() {
        let code = generates(
            with_booleans,
            &[
                "Self::on => 1.0_f64,",
                "Self::off => 0.0_f64,",
                "Self::on => true,",
                "Self::p => false,",
                "pub const fn is_boolean(self) -> bool {",
                "Self::lifted => true,",
                "Self::y => false,",
                "Self::lifted => &[Input::u],",
                "Self::on => \"\",",
                "Self::on => None,",
                "3..=6 => Some(Self::Parameter(Parameter::ALL[(vr - 3) as usize])),",
                "7..=7 => Some(Self::Output(Output::ALL[(vr - 7) as usize + 1])),",
            ],
        );
        assert!(!code.contains("Self::u => false"), "an Input has no is_boolean:\n{code}");
        // xs:boolean's other forms, and a Boolean type.
        let typed = |s: String| {
            with_booleans(s)
                .replace(
                    "</UnitDefinitions>",
                    r#"</UnitDefinitions><TypeDefinitions><SimpleType name="Flag"><Boolean/></SimpleType></TypeDefinitions>"#,
                )
                .replace(ON, r#"<Boolean declaredType="Flag" start="1"/>"#)
                .replace(r#"<Boolean start="false"/>"#, r#"<Boolean start="0"/>"#)
        };
        assert_eq!(errors(typed), Vec::<String>::new());
        let code = rust_source(&crate::parse(&source(typed)).unwrap(), "{guid}", "M");
        assert!(code.contains("Self::on => 1.0_f64,") && code.contains("Self::off => 0.0_f64,"), "{code}");
    }

    #[test]
    fn booleans_are_parameters_or_discrete_outputs() {
        refused_with_booleans(
            |s| s.replace(r#"<Real unit="m" start="0"/>"#, r#"<Boolean start="false"/>"#),
            "u: only parameters and outputs may be Boolean; inputs are Real",
        );
        let continuous = r#"variability="continuous" description="lift-off"><Boolean/>"#;
        refused_with_booleans(|s| s.replace(LIFTED, continuous), "lifted: a Boolean output is discrete");
        refused_with_booleans(
            |s| {
                s.replace(
                    r#"causality="output" variability="continuous""#,
                    r#"causality="output" variability="discrete""#,
                )
            },
            "y: a Real output is continuous (discrete outputs are Boolean)",
        );
        let started = r#"variability="discrete" description="lift-off"><Boolean start="false"/>"#;
        refused_with_booleans(|s| s.replace(LIFTED, started), "lifted: a calculated output has no start value");
        refused_with_booleans(|s| s.replace(ON, "<Boolean/>"), "on: a parameter needs a finite start value");
        refused_with_booleans(|s| s.replace(ON, r#"<Boolean start="yes"/>"#), r#"on: start "yes" is not a Boolean"#);
        refused_with_booleans(
            |s| s.replace(r#"variability="tunable""#, r#"variability="discrete""#),
            "on: a parameter is fixed or tunable",
        );
        refused_with_booleans(
            |s| s.replace(r#"variability="tunable" initial="exact""#, r#"variability="tunable""#),
            r#"on: parameters are initial="exact""#,
        );
    }

    #[test]
    fn a_boolean_has_no_unit_range_or_derivative() {
        for attribute in
            [r#"unit="m""#, r#"displayUnit="m""#, r#"nominal="1""#, r#"min="0""#, r#"max="1""#, r#"derivative="2""#]
        {
            let key = attribute.split('=').next().unwrap();
            let with = format!(r#"<Boolean start="true" {attribute}/>"#);
            refused_with_booleans(|s| s.replace(ON, &with), &format!("on: a Boolean has no {key} in FMI 2.0"));
        }
        let typed = |unit: &'static str| {
            move |s: String| {
                s.replace(
                    "</UnitDefinitions>",
                    &format!(r#"</UnitDefinitions><TypeDefinitions><SimpleType name="Flag"><Boolean {unit}/></SimpleType></TypeDefinitions>"#),
                )
            }
        };
        refused_with_booleans(typed(r#"unit="m""#), "SimpleType Flag: only a Real type has a unit");
        refused_with_booleans(typed(r#"nominal="2""#), "SimpleType Flag: only a Real type has a nominal");
    }

    #[test]
    fn a_boolean_output_keeps_the_model_structure_rules() {
        let outputs = r#"<Unknown index="7" dependencies="1"/>"#;
        refused_with_booleans(|s| s.replace(outputs, ""), "must list exactly the outputs [2, 7] in order");
        refused_with_booleans(
            |s| s.replace(outputs, r#"<Unknown index="7"/>"#),
            "Outputs/Unknown 7: give dependencies",
        );
        refused_with_booleans(
            |s| s.replace(outputs, r#"<Unknown index="7" dependencies="5"/>"#),
            "Outputs/Unknown 7: dependencies [5] must be ascending indices of inputs or states",
        );
        refused_with_booleans(
            |s| s.replace(r#"<Unknown index="7"/>"#, ""),
            "InitialUnknowns must be exactly the calculated outputs and local derivatives [2, 7]",
        );
    }
}
