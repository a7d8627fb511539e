//! Model Exchange in a model description: the `<ModelExchange>` element, the continuous states (the
//! variables a `derivative` attribute points at), ModelStructure/Derivatives, the number of event
//! indicators, and the tables the Rust side needs to serve them.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::{indices_where, Causality, Kind, ModelDescription};

/// The capability flags one library serves for both interfaces: where both elements give one,
/// they must agree.
const SHARED_FLAGS: [&str; 4] = [
    "canGetAndSetFMUstate",
    "canSerializeFMUstate",
    "providesDirectionalDerivative",
    "canNotUseMemoryManagementFunctions",
];

/// The state of each entry of ModelStructure/Derivatives, in its order (1-based indices): the
/// variable its derivative's `derivative` attribute names, or none where it names none.
fn states_in_order(md: &ModelDescription) -> Vec<Option<usize>> {
    md.derivatives.iter().map(|(i, _)| md.variables.get(i.wrapping_sub(1)).and_then(|v| v.derivative)).collect()
}

/// What outputs and derivatives may depend on: the inputs' and the continuous states' indices.
pub(crate) fn knowns(md: &ModelDescription) -> BTreeSet<usize> {
    let inputs = indices_where(md, |v| v.causality == Causality::Input);
    inputs.into_iter().chain(md.variables.iter().filter_map(|v| v.derivative)).collect()
}

/// Whether `dependencies` are ascending indices of `knowns`, as ModelStructure lists them.
pub(crate) fn are_known(dependencies: &[usize], knowns: &BTreeSet<usize>) -> bool {
    dependencies.windows(2).all(|w| w[0] < w[1]) && dependencies.iter().all(|d| knowns.contains(d))
}

/// `numberOfEventIndicators`, 0 when absent (which [`check`] allows only without Model Exchange).
pub(crate) fn number_of_event_indicators(md: &ModelDescription) -> Result<usize, String> {
    match md.root.get("numberOfEventIndicators") {
        None => Ok(0),
        Some(text) => {
            text.parse().map_err(|_| format!("numberOfEventIndicators {text:?} must be a non-negative integer"))
        }
    }
}

pub(crate) fn check(md: &ModelDescription, model_identifier: &str) -> Vec<String> {
    let mut errors = Vec::new();
    let with_derivative = indices_where(md, |v| v.derivative.is_some());
    let event_indicators = number_of_event_indicators(md);
    if let Err(error) = &event_indicators {
        errors.push(error.clone());
    }
    let Some(model_exchange) = &md.model_exchange else {
        if !with_derivative.is_empty() || !md.derivatives.is_empty() {
            errors.push("derivative attributes and ModelStructure/Derivatives need a <ModelExchange>".into());
        }
        // Only Model Exchange has event indicators: a Co-Simulation master never asks for them.
        if event_indicators.is_ok_and(|n| n > 0) {
            errors.push("numberOfEventIndicators must be 0 or absent without a <ModelExchange>".into());
        }
        return errors;
    };
    if model_exchange.get("modelIdentifier").map(String::as_str) != Some(model_identifier) {
        errors.push(format!("ModelExchange modelIdentifier must be {model_identifier}"));
    }
    // FMI 2.0 gives it no default, and a Model Exchange master sizes its arrays by it.
    if !md.root.contains_key("numberOfEventIndicators") {
        errors.push("a Model Exchange FMU must give numberOfEventIndicators (0 if it has none)".into());
    }
    for flag in SHARED_FLAGS {
        if let (Some(me), Some(cs)) = (model_exchange.get(flag), md.co_simulation.get(flag)) {
            if me != cs {
                errors.push(format!(
                    "ModelExchange {flag}=\"{me}\" differs from CoSimulation's \"{cs}\": one library serves both"
                ));
            }
        }
    }
    let listed: Vec<usize> = md.derivatives.iter().map(|(i, _)| *i).collect();
    let mut sorted = listed.clone();
    sorted.sort_unstable();
    if sorted != with_derivative {
        errors.push(format!(
            "ModelStructure/Derivatives must list each variable with a derivative attribute once {with_derivative:?}, found {listed:?}"
        ));
    }
    if listed.is_empty() {
        errors.push("a Model Exchange FMU needs continuous states: no variable has a derivative attribute".into());
    }
    for (index, variable) in md.variables.iter().enumerate().map(|(i, v)| (i + 1, v)) {
        let Some(state) = variable.derivative else { continue };
        let name = &variable.name;
        match md.variables.get(state.wrapping_sub(1)) {
            None => errors.push(format!("{name}: derivative=\"{state}\" is not the index of a variable")),
            Some(_) if state == index => errors.push(format!("{name}: a variable is not its own derivative")),
            Some(s)
                if s.kind != Kind::Real
                    || s.variability != "continuous"
                    || !matches!(s.causality, Causality::Output | Causality::Local) =>
            {
                errors.push(format!("{name}: the state {} must be a continuous Real output or local", s.name))
            }
            Some(_) => {}
        }
    }
    let knowns = knowns(md);
    for (i, dependencies) in &md.derivatives {
        match dependencies {
            None => errors.push(format!("Derivatives/Unknown {i}: give dependencies explicitly")),
            Some(deps) if !are_known(deps, &knowns) => {
                errors.push(format!(
                    "Derivatives/Unknown {i}: dependencies {deps:?} must be ascending indices of inputs or states {knowns:?}"
                ))
            }
            Some(_) => {}
        }
    }
    errors
}

/// The Model Exchange tables of `variables.rs`; empty ones for a Co-Simulation-only FMU.
pub(crate) fn rust_source(md: &ModelDescription, out: &mut String) {
    let name = |index: usize| {
        let v = &md.variables[index - 1];
        format!("Variable::{0:?}({0:?}::{1})", v.causality, crate::variant(&v.name))
    };
    let states: Vec<usize> = states_in_order(md).into_iter().flatten().collect();
    let derivatives: Vec<usize> = md.derivatives.iter().map(|(i, _)| *i).collect();
    let nominals: Vec<String> =
        states.iter().map(|&s| format!("{:?}", md.effective(&md.variables[s - 1]).nominal.unwrap_or(1.0))).collect();
    let n = states.len();
    let list = |indices: &[usize]| indices.iter().map(|&i| name(i)).collect::<Vec<_>>().join(", ");
    let _ = writeln!(out, "\n/// Whether the FMU offers Model Exchange (a <ModelExchange> in modelDescription.xml).");
    let _ = writeln!(out, "pub const MODEL_EXCHANGE: bool = {};", md.model_exchange.is_some());
    let _ = writeln!(
        out,
        "/// numberOfEventIndicators (0 when absent): the length of fmi2GetEventIndicators' array, always 0\n\
         /// for a Co-Simulation-only FMU."
    );
    let indicators = number_of_event_indicators(md).expect("checked before generation");
    let _ = writeln!(out, "pub const NUMBER_OF_EVENT_INDICATORS: usize = {indicators};");
    let _ =
        writeln!(out, "/// The continuous states, in ModelStructure/Derivatives order: Model Exchange's state vector.");
    let _ = writeln!(out, "pub const CONTINUOUS_STATES: [Variable; {n}] = [{}];", list(&states));
    let _ = writeln!(out, "/// The derivative of each continuous state, in the same order.");
    let _ = writeln!(out, "pub const STATE_DERIVATIVES: [Variable; {n}] = [{}];", list(&derivatives));
    let _ =
        writeln!(out, "/// The nominal of each continuous state (its own `nominal` or its declared type's, else 1).");
    let _ = writeln!(out, "pub const STATE_NOMINALS: [f64; {n}] = [{}];", nominals.join(", "));
}

#[cfg(test)]
mod tests {
    use crate::rust_source::rust_source;
    use crate::tests::{errors, generates, refused, source};

    /// The test description with Model Exchange: `y` a state, `dy` (its derivative) a new output.
    fn with_model_exchange(s: String) -> String {
        s.replace(r#"guid="@GUID@">"#, r#"guid="@GUID@" numberOfEventIndicators="0">"#)
            .replace(r#"<CoSimulation modelIdentifier="M"/>"#, r#"<ModelExchange modelIdentifier="M"/><CoSimulation modelIdentifier="M"/>"#)
            .replace(
                "</ModelVariables>",
                r#"<ScalarVariable name="dy" valueReference="5" causality="output" variability="continuous" description="rate"><Real unit="m" derivative="2"/></ScalarVariable></ModelVariables>"#,
            )
            .replace(
                r#"<Outputs><Unknown index="2" dependencies="1"/></Outputs>"#,
                r#"<Outputs><Unknown index="2" dependencies="2"/><Unknown index="5" dependencies="1 2"/></Outputs><Derivatives><Unknown index="5" dependencies="1 2"/></Derivatives>"#,
            )
            .replace(r#"<InitialUnknowns><Unknown index="2"/></InitialUnknowns>"#, r#"<InitialUnknowns><Unknown index="2"/><Unknown index="5"/></InitialUnknowns>"#)
    }

    #[test]
    fn a_model_exchange_description_passes_and_generates_its_state_tables() {
        generates(
            with_model_exchange,
            &[
                "pub const MODEL_EXCHANGE: bool = true;",
                "pub const NUMBER_OF_EVENT_INDICATORS: usize = 0;",
                "pub const CONTINUOUS_STATES: [Variable; 1] = [Variable::Output(Output::y)];",
                "pub const STATE_DERIVATIVES: [Variable; 1] = [Variable::Output(Output::dy)];",
                "pub const STATE_NOMINALS: [f64; 1] = [1.0];",
                "Self::dy => &[Input::u],",
            ],
        );
        let code = rust_source(&crate::parse(&source(|s| s)).unwrap(), "{guid}", "M");
        assert!(code.contains("pub const MODEL_EXCHANGE: bool = false;") && code.contains("[Variable; 0] = [];"));
        assert!(code.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 0;"), "absent: {code}");
        // A state's nominal from its declared type, as its unit would be.
        let typed = |s: String| {
            with_model_exchange(s)
                .replace(
                    "</UnitDefinitions>",
                    r#"</UnitDefinitions><TypeDefinitions><SimpleType name="Travel"><Real unit="m" nominal="0.25"/></SimpleType></TypeDefinitions>"#,
                )
                .replace(r#"description="out"><Real unit="m"/>"#, r#"description="out"><Real declaredType="Travel"/>"#)
        };
        assert_eq!(errors(typed), Vec::<String>::new());
        let code = rust_source(&crate::parse(&source(typed)).unwrap(), "{guid}", "M");
        assert!(code.contains("pub const STATE_NOMINALS: [f64; 1] = [0.25];"), "{code}");
    }

    /// With Model Exchange and a local state `w[1]` (index 6) whose derivative `der(w[1])` (index 7)
    /// depends on it and on the input.
    fn with_local_state(s: String) -> String {
        with_model_exchange(s)
            .replace(
                "</ModelVariables>",
                r#"<ScalarVariable name="w[1]" valueReference="6" causality="local" variability="continuous" initial="exact" description="filter"><Real unit="m" start="0"/></ScalarVariable><ScalarVariable name="der(w[1])" valueReference="7" causality="local" variability="continuous" description="its rate"><Real unit="m" derivative="6"/></ScalarVariable></ModelVariables>"#,
            )
            .replace("</Derivatives>", r#"<Unknown index="7" dependencies="1 6"/></Derivatives>"#)
            .replace("</InitialUnknowns>", r#"<Unknown index="7"/></InitialUnknowns>"#)
    }

    #[test]
    fn local_continuous_states_pass_and_generate_a_local_enum() {
        generates(
            with_local_state,
            &[
                "pub enum Local {",
                "    w_1,",
                "    der_w_1,",
                "Self::der_w_1 => \"der(w[1])\",",
                "    Local(Local),",
                "pub const CONTINUOUS_STATES: [Variable; 2] = [Variable::Output(Output::y), Variable::Local(Local::w_1)];",
                "pub const STATE_DERIVATIVES: [Variable; 2] = [Variable::Output(Output::dy), Variable::Local(Local::der_w_1)];",
            ],
        );
        // Without locals, no Local enum: the other FMUs' exhaustive matches stay as they are.
        let code = rust_source(&crate::parse(&source(with_model_exchange)).unwrap(), "{guid}", "M");
        assert!(!code.contains("Local"), "{code}");
    }

    #[test]
    fn a_local_is_a_state_with_an_exact_start_or_a_calculated_derivative() {
        let local = |edit: fn(String) -> String| move |s: String| edit(with_local_state(s));
        const STATE: &str = r#"initial="exact" description="filter"><Real unit="m" start="0"/>"#;
        refused(
            local(|s| s.replace(STATE, r#"description="filter"><Real unit="m"/>"#)),
            "w[1]: a local continuous state is initial=\"exact\" with a finite start",
        );
        refused(
            local(|s| s.replace(r#"<Real unit="m" derivative="6"/>"#, r#"<Real unit="m"/>"#)),
            "der(w[1]): a local is a continuous state or the derivative of one",
        );
        refused(
            local(|s| s.replace(r#"<Real unit="m" derivative="6"/>"#, r#"<Real unit="m" derivative="6" start="1"/>"#)),
            "der(w[1]): a calculated derivative has no start value",
        );
        refused(
            local(|s| s.replace(r#"<Unknown index="7"/></InitialUnknowns>"#, "</InitialUnknowns>")),
            "InitialUnknowns must be exactly the calculated outputs and local derivatives [2, 5, 7]",
        );
        refused(
            local(|s| s.replace(r#"dependencies="1 6"/></Derivatives>"#, r#"dependencies="1 7"/></Derivatives>"#)),
            "Derivatives/Unknown 7: dependencies [1, 7] must be ascending indices of inputs or states",
        );
        refused(
            local(|s| {
                s.replace(r#"name="der(w[1])""#, r#"name="der_w_1""#).replace(r#"name="w[1]""#, r#"name="der(w[1])""#)
            }),
            "its enum variant der_w_1 is another name's too",
        );
    }

    #[test]
    fn model_exchange_inconsistencies_fail_with_a_message() {
        let me = |edit: fn(String) -> String| move |s: String| edit(with_model_exchange(s));
        refused(
            me(|s| s.replace("<Derivatives><Unknown index=\"5\" dependencies=\"1 2\"/></Derivatives>", "")),
            "must list each variable with a derivative attribute once",
        );
        refused(me(|s| s.replace(r#"derivative="2""#, r#"derivative="9""#)), "is not the index of a variable");
        refused(me(|s| s.replace(r#"derivative="2""#, r#"derivative="5""#)), "not its own derivative");
        refused(
            me(|s| s.replace(r#"derivative="2""#, r#"derivative="3""#)),
            "must be a continuous Real output or local",
        );
        refused(
            me(|s| {
                s.replace(
                    r#"<Derivatives><Unknown index="5" dependencies="1 2"/>"#,
                    r#"<Derivatives><Unknown index="5" dependencies="3"/>"#,
                )
            }),
            "ascending indices of inputs or states",
        );
        refused(
            me(|s| s.replace(r#"<ModelExchange modelIdentifier="M"/>"#, r#"<ModelExchange modelIdentifier="N"/>"#)),
            "ModelExchange modelIdentifier must be M",
        );
        refused(
            me(|s| {
                s.replace(r#"<ModelExchange modelIdentifier="M"/><CoSimulation modelIdentifier="M"/>"#, r#"<ModelExchange modelIdentifier="M" canGetAndSetFMUstate="true"/><CoSimulation modelIdentifier="M" canGetAndSetFMUstate="false"/>"#)
            }),
            "one library serves both",
        );
        refused(me(|s| s.replace(r#"<ModelExchange modelIdentifier="M"/>"#, "")), "need a <ModelExchange>");
    }

    #[test]
    fn model_exchange_takes_any_number_of_event_indicators_co_simulation_none() {
        let count = |n: &'static str| {
            move |s: String| {
                with_model_exchange(s)
                    .replace(r#"numberOfEventIndicators="0""#, &format!(r#"numberOfEventIndicators="{n}""#))
            }
        };
        assert_eq!(errors(count("2")), Vec::<String>::new());
        let code = rust_source(&crate::parse(&source(count("2"))).unwrap(), "{guid}", "M");
        assert!(code.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 2;"), "{code}");
        for junk in ["-1", "two", "1.5", ""] {
            refused(count(junk), &format!("numberOfEventIndicators {junk:?} must be a non-negative integer"));
        }
        refused(
            |s| with_model_exchange(s).replace(r#" numberOfEventIndicators="0""#, ""),
            "a Model Exchange FMU must give numberOfEventIndicators (0 if it has none)",
        );
        // Co-Simulation only: absent (the test description) or 0, nothing else.
        let co_simulation = |n: &'static str| {
            move |s: String| s.replace(r#"guid="@GUID@">"#, &format!(r#"guid="@GUID@" numberOfEventIndicators="{n}">"#))
        };
        assert_eq!(errors(co_simulation("0")), Vec::<String>::new());
        refused(co_simulation("1"), "numberOfEventIndicators must be 0 or absent without a <ModelExchange>");
        refused(co_simulation("-1"), r#"numberOfEventIndicators "-1" must be a non-negative integer"#);
    }
}
