//! ModelStructure: the FMI 2.0 file's lists with value references for indices (Outputs become
//! Output, Derivatives ContinuousStateDerivative, InitialUnknowns InitialUnknown), and what FMI
//! 3.0 adds: the calculated parameters as initial unknowns, and the event indicators by value
//! reference.

use std::collections::{BTreeMap, BTreeSet};

use super::variables::Variables;
use super::{differences, Element};

/// The elements of ModelStructure the library serves (no ClockedState: it has no clocks).
const ELEMENTS: [&str; 4] = ["Output", "ContinuousStateDerivative", "InitialUnknown", "EventIndicator"];

/// Returns the event indicators' value references, in order.
pub(crate) fn check(fmi2: &Element, fmi3: &Element, variables: &Variables, errors: &mut Vec<String>) -> Vec<u32> {
    let Some(structure) = fmi3.child("ModelStructure") else {
        errors.push("no ModelStructure".into());
        return Vec::new();
    };
    for child in structure.children.iter().filter(|c| !ELEMENTS.contains(&c.name.as_str())) {
        errors.push(format!("ModelStructure/{} is not supported (the library has no clocks)", child.name));
    }
    let list = |name: &'static str| -> Vec<&Element> { structure.children_named(name).collect() };
    let outputs = translated(fmi2, "Outputs", variables, errors);
    compare("Output", &outputs, &list("Output"), errors);
    let derivatives = translated(fmi2, "Derivatives", variables, errors);
    compare("ContinuousStateDerivative", &derivatives, &list("ContinuousStateDerivative"), errors);
    initial_unknowns(fmi2, &list("InitialUnknown"), variables, errors);
    event_indicators(fmi2, &list("EventIndicator"), &list("ContinuousStateDerivative"), variables, errors)
}

/// An unknown's attributes with its dependencies written one space apart, as they compare.
fn normalized(attributes: &BTreeMap<String, String>) -> BTreeMap<String, String> {
    let mut attributes = attributes.clone();
    if let Some(dependencies) = attributes.get_mut("dependencies") {
        *dependencies = dependencies.split_whitespace().collect::<Vec<_>>().join(" ");
    }
    attributes
}

/// The FMI 2.0 file's `ModelStructure/<list>` as FMI 3.0 writes it: `index` becomes
/// `valueReference`, and the dependencies value references.
fn translated(
    fmi2: &Element,
    list: &str,
    variables: &Variables,
    errors: &mut Vec<String>,
) -> Vec<BTreeMap<String, String>> {
    let mut unknowns = Vec::new();
    for unknown in fmi2.grandchildren("ModelStructure").filter(|l| l.name == list).flat_map(|l| &l.children) {
        let mut attributes = unknown.attributes.clone();
        let mut translate = |index: &str| {
            variables
                .translate(index)
                .map_err(|e| errors.push(format!("the FMI 2.0 file's {list}: {e}")))
                .unwrap_or(u32::MAX)
        };
        if let Some(index) = attributes.remove("index") {
            attributes.insert("valueReference".into(), translate(&index).to_string());
        }
        if let Some(dependencies) = attributes.get_mut("dependencies") {
            let references: Vec<String> = dependencies.split_whitespace().map(|i| translate(i).to_string()).collect();
            *dependencies = references.join(" ");
        }
        unknowns.push(attributes);
    }
    unknowns
}

fn references(unknowns: &[BTreeMap<String, String>]) -> Vec<&str> {
    unknowns.iter().map(|u| u.get("valueReference").map_or("none", String::as_str)).collect()
}

/// `found` is `expected`: the same value references in the same order, each with the same attributes.
fn compare(what: &str, expected: &[BTreeMap<String, String>], found: &[&Element], errors: &mut Vec<String>) {
    let found: Vec<BTreeMap<String, String>> = found.iter().map(|f| normalized(&f.attributes)).collect();
    if references(expected) != references(&found) {
        errors.push(format!(
            "ModelStructure/{what} must list the value references {:?} (the FMI 2.0 file's, in its order), found {:?}",
            references(expected),
            references(&found)
        ));
        return;
    }
    for (expected, found) in expected.iter().zip(&found) {
        errors.extend(differences(&format!("ModelStructure/{what} {}", expected["valueReference"]), expected, found));
    }
}

/// The FMI 2.0 file's, then the calculated parameters only FMI 3.0 has (FMI 3.0 lists every
/// calculated parameter; the FMI 2.0 file has none), which may give their dependencies on what is
/// known in Initialization Mode.
fn initial_unknowns(fmi2: &Element, found: &[&Element], variables: &Variables, errors: &mut Vec<String>) {
    let shared = translated(fmi2, "InitialUnknowns", variables, errors);
    let calculated = variables.all.iter().filter(|v| !v.shared && v.causality == "calculatedParameter");
    let expected: Vec<String> = references(&shared)
        .into_iter()
        .map(String::from)
        .chain(calculated.map(|v| v.value_reference.to_string()))
        .collect();
    let listed: Vec<&str> = found.iter().map(|f| f.attribute("valueReference").unwrap_or("none")).collect();
    if listed != expected {
        errors.push(format!(
            "ModelStructure/InitialUnknown must list the value references {expected:?} (the FMI 2.0 file's \
             InitialUnknowns, then the calculated parameters), found {listed:?}"
        ));
        return;
    }
    let (shared_found, calculated_found) = found.split_at(shared.len());
    compare("InitialUnknown", &shared, shared_found, errors);
    let knowns: BTreeSet<u32> = variables
        .all
        .iter()
        .filter(|v| {
            matches!(v.causality, "input" | "parameter" | "independent")
                || v.element.attribute("initial") == Some("exact")
        })
        .map(|v| v.value_reference)
        .collect();
    for unknown in calculated_found {
        dependencies_within(unknown, "InitialUnknown", &knowns, "inputs, exact initial values or time", errors);
    }
}

/// An unknown FMI 3.0 adds: a value reference and dependencies, all of them in `knowns`.
fn dependencies_within(unknown: &Element, what: &str, knowns: &BTreeSet<u32>, which: &str, errors: &mut Vec<String>) {
    let vr = unknown.attribute("valueReference").unwrap_or("none");
    for key in unknown.attributes.keys().filter(|k| *k != "valueReference" && *k != "dependencies") {
        errors.push(format!("ModelStructure/{what} {vr}: {key} is not supported"));
    }
    for dependency in unknown.attribute("dependencies").unwrap_or_default().split_whitespace() {
        if !dependency.parse().is_ok_and(|d: u32| knowns.contains(&d)) {
            errors.push(format!(
                "ModelStructure/{what} {vr}: dependency {dependency} is not the value reference of {which}"
            ));
        }
    }
}

/// Each a continuous Float64, each once, as many values in all as the FMI 2.0 file's
/// numberOfEventIndicators.
fn event_indicators(
    fmi2: &Element,
    found: &[&Element],
    state_derivatives: &[&Element],
    variables: &Variables,
    errors: &mut Vec<String>,
) -> Vec<u32> {
    let reference = |e: &Element| e.attribute("valueReference").and_then(|vr| vr.parse::<u32>().ok());
    // What an event indicator may depend on: inputs, parameters, time and the continuous states.
    let states = state_derivatives
        .iter()
        .filter_map(|d| variables.by_reference(reference(d)?)?.element.attribute("derivative")?.parse::<u32>().ok());
    let knowns: BTreeSet<u32> = variables
        .all
        .iter()
        .filter(|v| matches!(v.causality, "input" | "parameter" | "independent"))
        .map(|v| v.value_reference)
        .chain(states)
        .collect();
    let (mut listed, mut values) = (Vec::new(), 0);
    for unknown in found {
        let Some(vr) = reference(unknown) else {
            errors.push(format!(
                "ModelStructure/EventIndicator {:?}: not a value reference",
                unknown.attribute("valueReference")
            ));
            continue;
        };
        match variables.by_reference(vr) {
            None => errors.push(format!("ModelStructure/EventIndicator {vr}: no variable has this value reference")),
            Some(v) if !v.is_continuous_float() => {
                errors.push(format!("ModelStructure/EventIndicator {vr}: {} is not a continuous Float64", v.name))
            }
            Some(v) => values += v.len(),
        }
        if listed.contains(&vr) {
            errors.push(format!("ModelStructure/EventIndicator {vr}: listed twice"));
        }
        listed.push(vr);
        dependencies_within(unknown, "EventIndicator", &knowns, "inputs, parameters, time or states", errors);
    }
    let text = fmi2.attribute("numberOfEventIndicators").unwrap_or("0");
    match text.parse::<usize>() {
        Ok(number) if number != values => errors.push(format!(
            "ModelStructure/EventIndicator gives {values} event indicators, the FMI 2.0 file's numberOfEventIndicators {number}"
        )),
        Ok(_) => {}
        Err(_) => errors.push(format!("the FMI 2.0 file's numberOfEventIndicators {text:?} is not a count")),
    }
    listed
}

#[cfg(test)]
mod tests {
    use crate::fmi3::tests::{refused, sources};

    const EVENT: &str = r#"<EventIndicator valueReference="21"/>"#;

    #[test]
    fn outputs_and_derivatives_are_the_fmi2_files() {
        refused(
            sources().fmi3(r#"<Output valueReference="12" dependencies="12"/>"#, ""),
            r#"ModelStructure/Output must list the value references ["12", "13"] (the FMI 2.0 file's, in its order), found ["13"]"#,
        );
        // An index where a value reference belongs.
        refused(
            sources().fmi3(
                r#"<Output valueReference="13" dependencies="11  12"/>"#,
                r#"<Output valueReference="13" dependencies="1 2"/>"#,
            ),
            r#"ModelStructure/Output 13: dependencies is "1 2"; by the FMI 2.0 file it is "11 12""#,
        );
        refused(
            sources().fmi3(r#"<Output valueReference="12" dependencies="12"/>"#, r#"<Output valueReference="12"/>"#),
            r#"ModelStructure/Output 12: dependencies is absent; by the FMI 2.0 file it is "12""#,
        );
        refused(
            sources().fmi3(
                r#"<ContinuousStateDerivative valueReference="13" dependencies="11 12"/>"#,
                r#"<ContinuousStateDerivative valueReference="13" dependencies="11 12" dependenciesKind="dependent constant"/>"#,
            ),
            r#"ModelStructure/ContinuousStateDerivative 13: dependenciesKind is "dependent constant"; by the FMI 2.0 file it is absent"#,
        );
        refused(
            sources().fmi3(r#"<ContinuousStateDerivative valueReference="13" dependencies="11 12"/>"#, ""),
            r#"ModelStructure/ContinuousStateDerivative must list the value references ["13"]"#,
        );
        refused(
            sources().fmi3(EVENT, r#"<ClockedState valueReference="21"/>"#),
            "ModelStructure/ClockedState is not supported",
        );
    }

    #[test]
    fn initial_unknowns_add_the_calculated_parameters() {
        refused(
            sources().fmi3(r#"<InitialUnknown valueReference="31" dependencies="14"/>"#, ""),
            r#"must list the value references ["12", "13", "31"] (the FMI 2.0 file's InitialUnknowns, then the calculated parameters), found ["12", "13"]"#,
        );
        refused(
            sources().fmi3(
                r#"<InitialUnknown valueReference="12"/>"#,
                r#"<InitialUnknown valueReference="12" dependencies="11"/>"#,
            ),
            r#"ModelStructure/InitialUnknown 12: dependencies is "11"; by the FMI 2.0 file it is absent"#,
        );
        // An output is no known in Initialization Mode; time is.
        refused(
            sources().fmi3(r#"dependencies="14"/>"#, r#"dependencies="14 12"/>"#),
            "ModelStructure/InitialUnknown 31: dependency 12 is not the value reference of inputs, exact initial values or time",
        );
        assert!(sources().fmi3(r#"dependencies="14"/>"#, r#"dependencies="0 11 14 15"/>"#).check().is_ok());
    }

    #[test]
    fn event_indicators_are_continuous_floats_as_many_as_fmi2_has() {
        refused(
            sources().fmi3(EVENT, ""),
            "ModelStructure/EventIndicator gives 0 event indicators, the FMI 2.0 file's numberOfEventIndicators 1",
        );
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="21"/><EventIndicator valueReference="21"/>"#),
            "ModelStructure/EventIndicator 21: listed twice",
        );
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="22"/>"#),
            "EventIndicator 22: no variable has this value reference",
        );
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="15"/>"#),
            "EventIndicator 15: on is not a continuous Float64",
        );
        // An array counts its values.
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="31"/>"#),
            "EventIndicator 31: K is not a continuous Float64",
        );
        let array = sources().fmi2(r#"numberOfEventIndicators="1""#, r#"numberOfEventIndicators="3""#).fmi3(
            r#"description="crossing" declaredType="Length_cm"/>"#,
            r#"description="crossing" declaredType="Length_cm"><Dimension start="3"/></Float64>"#,
        );
        assert_eq!(array.check().unwrap().event_indicators, [21]);
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="21" dependencies="11 12 14 0"/><EventIndicator valueReference="13" dependencies="13"/>"#)
                .fmi2(r#"numberOfEventIndicators="1""#, r#"numberOfEventIndicators="2""#),
            "ModelStructure/EventIndicator 13: dependency 13 is not the value reference of inputs, parameters, time or states",
        );
        refused(
            sources().fmi3(EVENT, r#"<EventIndicator valueReference="21" dependenciesKind="dependent"/>"#),
            "ModelStructure/EventIndicator 21: dependenciesKind is not supported",
        );
    }
}
