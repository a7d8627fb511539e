//! ModelVariables: every FMI 2.0 variable as it is there (a Real as a Float64, an Integer as an
//! Int32, `derivative` as the state's value reference, unit, display unit and nominal through its
//! declaredType, see `types.rs`), and the variables only FMI 3.0 has.

use std::collections::BTreeSet;

use super::types::{self, Types};
use super::{differences, Element};
use crate::is_identifier;

/// The attributes a variable only FMI 3.0 has may carry: it is computed by the FMU (no start), and
/// nothing else of it is checked. Its unit attributes come from its declaredType.
const ONLY_ATTRIBUTES: [&str; 7] =
    ["name", "valueReference", "description", "causality", "variability", "initial", "declaredType"];

/// A variable of the FMI 3.0 description, as the other checks need it.
#[derive(Debug)]
pub(crate) struct Variable<'a> {
    pub(crate) element: &'a Element,
    pub(crate) name: &'a str,
    pub(crate) value_reference: u32,
    /// FMI 3.0's default is local.
    pub(crate) causality: &'a str,
    /// Whether the FMI 2.0 file has it too.
    pub(crate) shared: bool,
    /// The `Dimension` sizes, empty for a scalar.
    pub(crate) dimensions: Vec<usize>,
}

impl Variable<'_> {
    /// Its `Fmi3Only` variant: its name, but `Time` for the independent variable.
    pub(crate) fn variant(&self) -> &str {
        if self.causality == "independent" {
            "Time"
        } else {
            self.name
        }
    }

    /// How many values it serializes to.
    pub(crate) fn len(&self) -> usize {
        self.dimensions.iter().product()
    }

    /// Whether the importer may set it in Intermediate Update Mode.
    pub(crate) fn intermediate_update(&self) -> bool {
        self.element.attribute("intermediateUpdate") == Some("true")
    }

    /// FMI 3.0's default for a Float64 is continuous.
    pub(crate) fn is_continuous_float(&self) -> bool {
        self.element.name == "Float64" && self.element.attribute("variability").is_none_or(|v| v == "continuous")
    }
}

#[derive(Debug)]
pub(crate) struct Variables<'a> {
    /// In ModelVariables order; without those whose name or value reference cannot be read.
    pub(crate) all: Vec<Variable<'a>>,
    /// The FMI 2.0 file's value reference of each index (index 1 first), none where unreadable.
    value_reference_of_index: Vec<Option<u32>>,
}

impl Variables<'_> {
    pub(crate) fn by_name(&self, name: &str) -> Option<&Variable<'_>> {
        self.all.iter().find(|v| v.name == name)
    }

    pub(crate) fn by_reference(&self, value_reference: u32) -> Option<&Variable<'_>> {
        self.all.iter().find(|v| v.value_reference == value_reference)
    }

    /// An FMI 2.0 index (ModelStructure's, or `derivative`'s) as the value reference it stands for.
    pub(crate) fn translate(&self, index: &str) -> Result<u32, String> {
        let found = index.parse::<usize>().ok().and_then(|i| self.value_reference_of_index.get(i.checked_sub(1)?));
        found.copied().flatten().ok_or_else(|| format!("index {index:?} of the FMI 2.0 file is no variable's"))
    }
}

fn value_reference(element: &Element, name: &str) -> Result<u32, String> {
    let text = element.attribute("valueReference").ok_or_else(|| format!("{name}: no valueReference"))?;
    text.parse().map_err(|_| format!("{name}: valueReference {text:?} is not an unsigned 32-bit integer"))
}

pub(crate) fn check<'a>(fmi2: &Element, fmi3: &'a Element, types: &Types, errors: &mut Vec<String>) -> Variables<'a> {
    let fmi2_variables: Vec<&Element> = fmi2.grandchildren("ModelVariables").collect();
    let value_reference_of_index = fmi2_variables
        .iter()
        .map(|sv| value_reference(sv, sv.attribute("name").unwrap_or_default()).map_err(|e| errors.push(e)).ok())
        .collect();
    let mut variables = Variables { all: Vec::new(), value_reference_of_index };
    for element in fmi3.grandchildren("ModelVariables") {
        let Some(name) = element.attribute("name") else {
            errors.push(format!("a <{}> has no name", element.name));
            continue;
        };
        let value_reference = match value_reference(element, name) {
            Ok(vr) => vr,
            Err(e) => {
                errors.push(e);
                continue;
            }
        };
        errors.extend(types::written_on_variable(element, name));
        let ty = types.of(element, name).unwrap_or_else(|e| {
            errors.push(e);
            None
        });
        let twin = fmi2_variables.iter().find(|sv| sv.attribute("name") == Some(name));
        let dimensions = match twin {
            Some(sv) => {
                errors.extend(compare(fmi2, sv, element, ty, name, &variables));
                Vec::new()
            }
            None => only(element, name, errors),
        };
        let causality = element.attribute("causality").unwrap_or("local");
        variables.all.push(Variable { element, name, value_reference, causality, shared: twin.is_some(), dimensions });
    }

    let (mut names, mut references, mut variants) = (BTreeSet::new(), BTreeSet::new(), BTreeSet::new());
    for v in &variables.all {
        if !names.insert(v.name) {
            errors.push(format!("{}: name used twice", v.name));
        }
        // Unlike FMI 2.0's, FMI 3.0's value references are unique (there are no aliases by reference).
        if !references.insert(v.value_reference) {
            errors.push(format!("{}: valueReference {} used twice", v.name, v.value_reference));
        }
        if !v.shared && !variants.insert(v.variant()) {
            errors.push(format!("{}: its Fmi3Only variant is another variable's too", v.name));
        }
    }
    for sv in &fmi2_variables {
        let name = sv.attribute("name").unwrap_or_default();
        if variables.by_name(name).is_none() {
            errors.push(format!("{name}: a variable of the FMI 2.0 file is missing"));
        }
    }
    let independent = variables.all.iter().filter(|v| v.causality == "independent").count();
    if independent != 1 {
        errors.push(format!("FMI 3.0 needs exactly one independent variable (time), found {independent}"));
    }
    variables
}

/// A variable of the FMI 2.0 file (`sv`, its ScalarVariable) here: the FMI 3.0 element of its type
/// with the same attributes, a scalar. The unit attributes are compared as they hold for each, `ty`
/// being the Float64Type the element declares.
fn compare(
    fmi2: &Element,
    sv: &Element,
    element: &Element,
    ty: Option<&Element>,
    name: &str,
    variables: &Variables,
) -> Vec<String> {
    let Some(typed) = sv.children.first() else { return vec![format!("{name}: no type in the FMI 2.0 file")] };
    let kind = match typed.name.as_str() {
        "Real" => "Float64",
        "Integer" => "Int32",
        "Boolean" => "Boolean",
        other => return vec![format!("{name}: an FMI 2.0 <{other}> has no counterpart here")],
    };
    let mut errors = Vec::new();
    if element.name != kind {
        errors.push(format!("{name}: a <{}> here, the FMI 2.0 file's <{}> is a <{kind}>", element.name, typed.name));
    }
    let mut expected = sv.attributes.clone();
    for (key, value) in types::resolved(&typed.attributes, types::fmi2_type(fmi2, typed)) {
        let value = match key.as_str() {
            "derivative" => match variables.translate(&value) {
                Ok(vr) => vr.to_string(),
                Err(e) => return vec![format!("{name}: derivative: {e}")],
            },
            _ => value,
        };
        expected.insert(key, value);
    }
    // FMI 3.0's intermediate update has no FMI 2.0 counterpart: a continuous input may take it.
    let mut found = types::resolved(&element.attributes, ty);
    if let Some(value) = found.remove("intermediateUpdate") {
        let continuous_input = expected.get("causality").map(String::as_str) == Some("input")
            && expected.get("variability").map(String::as_str) == Some("continuous");
        if value != "true" || !continuous_input {
            errors.push(format!(
                "{name}: intermediateUpdate=\"{value}\": only \"true\", and only on a continuous input (the library sets inputs in intermediate update mode, nothing else)"
            ));
        }
    }
    let what = match element.attribute("declaredType") {
        Some(declared) => format!("{name} (declaredType {declared})"),
        None => name.to_owned(),
    };
    errors.extend(differences(&what, &expected, &found));
    if let Some(child) = element.children.first() {
        errors.push(format!("{name}: <{}> inside: a variable of the FMI 2.0 file is a plain scalar here", child.name));
    }
    errors
}

/// A variable only FMI 3.0 has: the independent variable, a calculated parameter or a local, a
/// Float64 computed by the FMU. Returns its dimensions.
fn only(element: &Element, name: &str, errors: &mut Vec<String>) -> Vec<usize> {
    let attribute = |key: &str| element.attribute(key);
    if element.name != "Float64" {
        errors.push(format!("{name}: a variable only FMI 3.0 has is a Float64, not a <{}>", element.name));
    }
    // The unit attributes are refused on their own, with the reason.
    let unsupported = element.attributes.keys().filter(|k| !ONLY_ATTRIBUTES.contains(&k.as_str()));
    for key in unsupported.filter(|k| !types::UNIT_ATTRIBUTES.contains(&k.as_str())) {
        errors.push(format!(
            "{name}: {key} is not supported on a variable the FMI 2.0 file lacks (it is computed by the FMU: no start; \
             allowed: {})",
            ONLY_ATTRIBUTES.join(", ")
        ));
    }
    if attribute("description").is_none_or(|d| d.trim().is_empty()) {
        errors.push(format!("{name}: empty description"));
    }
    let causality = attribute("causality").unwrap_or("local");
    let variability = attribute("variability");
    let computed = attribute("initial").is_none_or(|i| i == "calculated");
    match causality {
        "independent" => {
            if variability.is_some_and(|v| v != "continuous") || attribute("initial").is_some() {
                errors.push(format!("{name}: the independent variable is continuous, without initial"));
            }
        }
        "calculatedParameter" => {
            if !matches!(variability, Some("fixed" | "tunable")) || !computed {
                errors.push(format!("{name}: a calculated parameter is fixed or tunable, and initial=\"calculated\""));
            }
        }
        "local" => {
            if variability == Some("constant") || !computed {
                errors.push(format!("{name}: a local is computed by the FMU: not constant, initial=\"calculated\""));
            }
        }
        other => errors.push(format!(
            "{name}: causality {other}: the inputs, outputs and parameters are the FMI 2.0 file's; FMI 3.0 adds \
             only the independent variable, calculated parameters and locals"
        )),
    }
    if causality != "independent" && !is_identifier(name) {
        errors.push(format!("{name}: a name must be a Rust identifier (it becomes an Fmi3Only variant)"));
    }

    let mut dimensions = Vec::new();
    for child in &element.children {
        match dimension(child) {
            Ok(size) => dimensions.push(size),
            Err(e) => errors.push(format!("{name}: {e}")),
        }
    }
    if causality == "independent" && !element.children.is_empty() {
        errors.push(format!("{name}: the independent variable is a scalar"));
    }
    dimensions
}

/// A `<Dimension>` of fixed size: a positive integer `start` (no structural parameter).
fn dimension(element: &Element) -> Result<usize, String> {
    if element.name != "Dimension" {
        return Err(format!("<{}> inside: only <Dimension> is supported", element.name));
    }
    if element.attributes.keys().any(|key| key != "start") {
        return Err("a Dimension has a fixed size, its start, and nothing else (no structural parameter)".into());
    }
    let text = element.attribute("start").ok_or("a Dimension needs a start (its size)")?;
    match text.parse::<usize>() {
        Ok(size) if size > 0 => Ok(size),
        _ => Err(format!("Dimension start {text:?} must be a positive integer")),
    }
}

#[cfg(test)]
mod tests {
    use crate::fmi3::tests::{refused, sources};

    const K: &str = r#"<Dimension start="2"/>"#;

    #[test]
    fn every_fmi2_variable_is_here_as_it_is_there() {
        refused(
            sources().fmi3(r#"<Float64 name="p" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="real" declaredType="Length" start="2"/>"#, ""),
            "p: a variable of the FMI 2.0 file is missing",
        );
        for (from, to, expected) in [
            (
                r#""u" valueReference="11""#,
                r#""u" valueReference="16""#,
                r#"u (declaredType Length): valueReference is "16"; by the FMI 2.0 file it is "11""#,
            ),
            (
                r#"description="in" declaredType="Length" start="0""#,
                r#"description="in" declaredType="Length" start="0.5""#,
                r#"u (declaredType Length): start is "0.5"; by the FMI 2.0 file it is "0""#,
            ),
            (
                r#"description="out" declaredType="Length_mm""#,
                r#"description="out" declaredType="Length""#,
                r#"y (declaredType Length): displayUnit is absent; by the FMI 2.0 file it is "mm""#,
            ),
            (
                r#"description="out""#,
                r#"description="output""#,
                r#"y (declaredType Length_mm): description is "output"; by the FMI 2.0 file it is "out""#,
            ),
            (
                r#"initial="exact" description="real""#,
                r#"description="real""#,
                r#"p (declaredType Length): initial is absent; by the FMI 2.0 file it is "exact""#,
            ),
            (
                r#""p" valueReference="14" causality="parameter" variability="fixed""#,
                r#""p" valueReference="14" causality="parameter" variability="tunable""#,
                r#"p (declaredType Length): variability is "tunable"; by the FMI 2.0 file it is "fixed""#,
            ),
            (
                r#"<Boolean name="on""#,
                r#"<Float64 name="on""#,
                "on: a <Float64> here, the FMI 2.0 file's <Boolean> is a <Boolean>",
            ),
            // FMI 3.0's derivative is the state's value reference, not its index.
            (
                r#"derivative="12""#,
                r#"derivative="2""#,
                r#"dy (declaredType Length): derivative is "2"; by the FMI 2.0 file it is "12""#,
            ),
        ] {
            refused(sources().fmi3(from, to), expected);
        }
        refused(
            sources().fmi3(
                r#"declaredType="Length" start="2"/>"#,
                r#"declaredType="Length" start="2"><Dimension start="1"/></Float64>"#,
            ),
            "p: <Dimension> inside: a variable of the FMI 2.0 file is a plain scalar here",
        );
        refused(
            sources().fmi3(r#"name="event_y" valueReference="21""#, r#"name="event_y" valueReference="14""#),
            "valueReference 14 used twice",
        );
        refused(sources().fmi3(r#"name="K""#, r#"name="event_y""#), "event_y: name used twice");
    }

    #[test]
    fn one_difference_is_one_message_and_kinds_translate() {
        let start = sources().fmi3(r#"declaredType="Length" start="0""#, r#"declaredType="Length" start="1""#);
        assert_eq!(
            start.check().unwrap_err(),
            [r#"u (declaredType Length): start is "1"; by the FMI 2.0 file it is "0""#]
        );
        // An FMI 2.0 Integer is an Int32.
        let integer = |kind: &str| {
            sources()
                .fmi2(r#"<Boolean start="true"/>"#, r#"<Integer start="2" min="1" max="4"/>"#)
                .fmi3(r#"<Boolean name="on""#, &format!(r#"<{kind} name="on""#))
                .fmi3(r#"description="switch" start="true"/>"#, r#"description="switch" start="2" min="1" max="4"/>"#)
        };
        assert!(integer("Int32").check().is_ok());
        refused(integer("Int64"), "on: a <Int64> here, the FMI 2.0 file's <Integer> is a <Int32>");
    }

    #[test]
    fn dimensions_are_positive_integers() {
        for (size, expected) in [
            ("0", r#"K: Dimension start "0" must be a positive integer"#),
            ("-2", r#"K: Dimension start "-2" must be a positive integer"#),
            ("2.5", r#"K: Dimension start "2.5" must be a positive integer"#),
            ("two", r#"K: Dimension start "two" must be a positive integer"#),
        ] {
            refused(sources().fmi3(K, &format!(r#"<Dimension start="{size}"/>"#)), expected);
        }
        refused(sources().fmi3(K, "<Dimension/>"), "K: a Dimension needs a start");
        refused(sources().fmi3(K, r#"<Dimension valueReference="14"/>"#), "K: a Dimension has a fixed size");
        refused(sources().fmi3(K, r#"<Start value="1"/>"#), "K: <Start> inside: only <Dimension> is supported");
        refused(
            sources().fmi3(r#"description="time"/>"#, r#"description="time"><Dimension start="2"/></Float64>"#),
            "time: the independent variable is a scalar",
        );
    }

    #[test]
    fn variables_only_fmi3_has_are_computed_by_the_fmu() {
        let event = r#"<Float64 name="event_y" valueReference="21" causality="local""#;
        refused(
            sources().fmi3(event, r#"<Float64 name="event_y" valueReference="21" causality="input""#),
            "event_y: causality input: the inputs",
        );
        refused(
            sources().fmi3(r#"declaredType="Length_cm"/>"#, r#"declaredType="Length_cm" start="1"/>"#),
            "event_y: start is not supported",
        );
        refused(
            sources().fmi3(r#"<Float64 name="event_y""#, r#"<Int32 name="event_y""#),
            "event_y: a variable only FMI 3.0 has is a Float64",
        );
        refused(sources().fmi3(r#"description="gains""#, r#"description=" ""#), "K: empty description");
        refused(sources().fmi3(r#"name="K""#, r#"name="K-1""#), "K-1: a name must be a Rust identifier");
        refused(
            sources().fmi3(
                r#"causality="calculatedParameter" variability="fixed""#,
                r#"causality="calculatedParameter" variability="continuous""#,
            ),
            "K: a calculated parameter is fixed or tunable",
        );
        refused(
            sources().fmi3(r#"variability="fixed" initial="calculated""#, r#"variability="fixed" initial="approx""#),
            "K: a calculated parameter",
        );
        refused(
            sources()
                .fmi3(r#"causality="local" variability="continuous""#, r#"causality="local" variability="constant""#),
            "event_y: a local is computed",
        );
        refused(
            sources().fmi3(
                r#"causality="independent" variability="continuous""#,
                r#"causality="independent" variability="continuous" initial="exact""#,
            ),
            "time: the independent variable is continuous, without initial",
        );
        refused(
            sources().fmi3(r#"causality="independent""#, r#"causality="local""#),
            "exactly one independent variable (time), found 0",
        );
        refused(
            sources().fmi3(
                r#"name="K" valueReference="31" causality="calculatedParameter""#,
                r#"name="Time" valueReference="31" causality="calculatedParameter""#,
            ),
            "Time: its Fmi3Only variant is another variable's too",
        );
    }
}
