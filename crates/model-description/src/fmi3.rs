//! The FMI 3.0 model description of the library that also serves the FMI 2.0 one:
//! `modelDescription/fmi3/modelDescription.xml`, written by hand, with `terminalsAndIcons.xml`
//! and the icon beside it. [`generate_fmi3`] refuses it wherever it could disagree with the FMI 2.0
//! file (one library answers both, with the FMI 2.0 file's tables), and writes into `OUT_DIR`:
//! - `fmi3/`: the FMI 3.0 FMU's files but its binaries, as packaging zips them:
//!   `modelDescription.xml` with `@GUID@` replaced by a hash of the source (as the FMI 2.0 GUID),
//!   and `terminalsAndIcons/` with `terminalsAndIcons.xml` and the icon files.
//! - `fmi3_variables.rs`: the instantiation token and the variables only FMI 3.0 has (`Fmi3Only`),
//!   with their value references and array dimensions, and the event indicators' order.
//!
//! What is compared, attribute by attribute: the root's descriptive attributes, the capability
//! flags FMI 3.0 shares with FMI 2.0 (spelt differently), UnitDefinitions (FMI 3.0 may add units
//! and display units), LogCategories, DefaultExperiment, every FMI 2.0 variable (a Real as a
//! Float64, `derivative` as the state's value reference, unit, display unit and nominal as they
//! hold through the declaredType), and ModelStructure (indices become value references). The
//! variables only FMI 3.0 has are the independent variable, calculated parameters and locals,
//! computed by the FMU (no start), scalars or arrays of fixed size. A Float64 takes its unit,
//! display unit and nominal from a Float64Type of TypeDefinitions, never writes them itself: the
//! Rust `fmi` crate refuses them there. `types.rs` checks the types, `variables.rs` the
//! variables, `structure.rs` ModelStructure, `terminals.rs` the terminals and icon,
//! `rust_source.rs` writes `fmi3_variables.rs`.

mod rust_source;
mod structure;
mod terminals;
mod tree;
mod types;
mod variables;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::{fail_in, guid_of, units, write, ModelDescription, GUID_PLACEHOLDER, SOURCE};
use tree::Element;

const FOLDER: &str = "modelDescription/fmi3";
const FMI3_SOURCE: &str = "modelDescription/fmi3/modelDescription.xml";
const TERMINALS: &str = "modelDescription/fmi3/terminalsAndIcons.xml";
/// The FMU icon's files, which FMI 3.0 names: the PNG, and an SVG optionally beside it.
const ICON_FILES: [&str; 2] = ["icon.png", "icon.svg"];

/// FMI 3.0's capability flags and the FMI 2.0 flags that say the same; absent is false in both.
/// ModelExchange lacks the Co-Simulation ones in both versions.
const SAME_FLAGS: [(&str, &str); 6] = [
    ("needsExecutionTool", "needsExecutionTool"),
    ("canBeInstantiatedOnlyOncePerProcess", "canBeInstantiatedOnlyOncePerProcess"),
    ("canGetAndSetFMUState", "canGetAndSetFMUstate"),
    ("canSerializeFMUState", "canSerializeFMUstate"),
    ("providesDirectionalDerivatives", "providesDirectionalDerivative"),
    ("canHandleVariableCommunicationStepSize", "canHandleVariableCommunicationStepSize"),
];

/// FMI 3.0 capabilities the library does not serve (no event mode in Co-Simulation, no early
/// return, no clocks): claiming one would be untrue.
const UNSERVED_FLAGS: [&str; 4] = [
    "hasEventMode",
    "mightReturnEarlyFromDoStep",
    "canReturnEarlyAfterIntermediateUpdate",
    "providesEvaluateDiscreteStates",
];

/// The root's attributes that describe the model, the same in both files.
const SAME_ROOT_ATTRIBUTES: [&str; 7] =
    ["modelName", "description", "author", "version", "copyright", "license", "variableNamingConvention"];

/// What `fmi3_variables.rs` is made of, from a checked description.
#[derive(Debug)]
pub(crate) struct Checked {
    /// The variables the FMI 2.0 file lacks, in ModelVariables order.
    only: Vec<Only>,
    /// ModelStructure/EventIndicator's value references, in its order.
    event_indicators: Vec<u32>,
    /// The inputs with intermediateUpdate="true", in ModelVariables order.
    intermediate_inputs: Vec<u32>,
}

#[derive(Debug)]
struct Only {
    variant: String,
    name: String,
    value_reference: u32,
    /// Empty for a scalar.
    dimensions: Vec<usize>,
    description: String,
}

/// What a build script calls after [`crate::generate`]: checks the FMI 3.0 description against the
/// FMI 2.0 one and writes the FMI 3.0 FMU's files and `fmi3_variables.rs` into `OUT_DIR` (see the
/// module's documentation). Any disagreement fails the build with a message.
pub fn generate_fmi3(model_identifier: &str) {
    println!("cargo:rerun-if-changed={FOLDER}");
    let fail = |message: &str| -> ! { fail_in(&format!("{FOLDER}/ (checked against {SOURCE})"), message) };
    let read = |path: &str| std::fs::read_to_string(path).unwrap_or_else(|e| fail(&format!("cannot read {path}: {e}")));
    let (fmi2, fmi3) = (read(SOURCE), read(FMI3_SOURCE));
    let terminals = Path::new(TERMINALS).exists().then(|| read(TERMINALS));
    let icons: Vec<&str> = ICON_FILES.into_iter().filter(|icon| Path::new(FOLDER).join(icon).exists()).collect();
    let checked = check(&fmi2, &fmi3, terminals.as_deref(), &icons, model_identifier)
        .unwrap_or_else(|errors| fail(&errors.join("\n  ")));

    let token = guid_of(&fmi3);
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let fmu = out_dir.join("fmi3");
    // Written afresh, so that a file dropped from the source does not linger in the package.
    if fmu.exists() {
        std::fs::remove_dir_all(&fmu).unwrap_or_else(|e| panic!("cannot remove {}: {e}", fmu.display()));
    }
    let folder = fmu.join("terminalsAndIcons");
    let create = if terminals.is_some() { &folder } else { &fmu };
    std::fs::create_dir_all(create).unwrap_or_else(|e| panic!("cannot create {}: {e}", create.display()));
    write(&fmu.join("modelDescription.xml"), fmi3.replace(GUID_PLACEHOLDER, &token));
    if let Some(terminals) = &terminals {
        write(&folder.join("terminalsAndIcons.xml"), terminals);
        for icon in icons {
            let source = Path::new(FOLDER).join(icon);
            write(
                &folder.join(icon),
                std::fs::read(&source).unwrap_or_else(|e| fail(&format!("cannot read {icon}: {e}"))),
            );
        }
    }
    write(&out_dir.join("fmi3_variables.rs"), rust_source::rust_source(&checked, &token));
}

/// Every rule, all violations at once. `icons` are the icon files beside the sources.
fn check(
    fmi2: &str,
    fmi3: &str,
    terminals: Option<&str>,
    icons: &[&str],
    model_identifier: &str,
) -> Result<Checked, Vec<String>> {
    let fmi2 = Element::parse(fmi2).map_err(|e| vec![format!("{SOURCE}: {e}")])?;
    let fmi3 = Element::parse(fmi3).map_err(|e| vec![e])?;
    let terminals = terminals.map(Element::parse).transpose().map_err(|e| vec![format!("{TERMINALS}: {e}")])?;
    let mut errors = Vec::new();
    root(&fmi2, &fmi3, &mut errors);
    interfaces(&fmi2, &fmi3, model_identifier, &mut errors);
    let units = definitions(&fmi2, &fmi3, &mut errors);
    let types = types::check(&fmi3, &units, &mut errors);
    let variables = variables::check(&fmi2, &fmi3, &types, &mut errors);
    errors.extend(types.unused(fmi3.grandchildren("ModelVariables").filter_map(|v| v.attribute("declaredType"))));
    let event_indicators = structure::check(&fmi2, &fmi3, &variables, &mut errors);
    terminals::check(terminals.as_ref(), &fmi3, icons, &variables, &mut errors);
    let intermediate_inputs: Vec<u32> =
        variables.all.iter().filter(|v| v.intermediate_update()).map(|v| v.value_reference).collect();
    let provides = fmi3.child("CoSimulation").map(|cs| flag(cs, "providesIntermediateUpdate"));
    match provides {
        Some(Ok(provides)) if provides == intermediate_inputs.is_empty() => errors.push(format!(
            "CoSimulation providesIntermediateUpdate is {provides}, but {} inputs have intermediateUpdate=\"true\": the one needs the others",
            intermediate_inputs.len()
        )),
        Some(Err(e)) => errors.push(e),
        _ => {}
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let only = variables
        .all
        .iter()
        .filter(|v| !v.shared)
        .map(|v| Only {
            variant: v.variant().into(),
            name: v.name.into(),
            value_reference: v.value_reference,
            dimensions: v.dimensions.clone(),
            description: v.element.attribute("description").unwrap_or_default().into(),
        })
        .collect();
    Ok(Checked { only, event_indicators, intermediate_inputs })
}

/// One message per attribute in which `found` (here) differs from `expected` (the FMI 2.0 file's,
/// translated to FMI 3.0).
fn differences(what: &str, expected: &BTreeMap<String, String>, found: &BTreeMap<String, String>) -> Vec<String> {
    let show = |value: Option<&String>| value.map_or("absent".into(), |v| format!("{v:?}"));
    let keys: BTreeSet<&String> = expected.keys().chain(found.keys()).collect();
    keys.into_iter()
        .filter(|key| expected.get(*key) != found.get(*key))
        .map(|key| {
            format!("{what}: {key} is {}; by the FMI 2.0 file it is {}", show(found.get(key)), show(expected.get(key)))
        })
        .collect()
}

fn root(fmi2: &Element, fmi3: &Element, errors: &mut Vec<String>) {
    if fmi3.name != "fmiModelDescription" {
        errors.push(format!("the root element is <{}>, not <fmiModelDescription>", fmi3.name));
    }
    if fmi3.attribute("fmiVersion") != Some("3.0") {
        errors.push("fmiVersion must be 3.0".into());
    }
    if fmi3.attribute("instantiationToken") != Some(GUID_PLACEHOLDER) {
        errors.push(format!("instantiationToken must be {GUID_PLACEHOLDER}: build.rs derives it from the content"));
    }
    let same = |e: &Element| -> BTreeMap<String, String> {
        e.attributes
            .iter()
            .filter(|(k, _)| SAME_ROOT_ATTRIBUTES.contains(&k.as_str()))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    };
    errors.extend(differences("fmiModelDescription", &same(fmi2), &same(fmi3)));
}

/// An xs:boolean attribute, false when absent.
fn flag(element: &Element, key: &str) -> Result<bool, String> {
    match element.attribute(key) {
        None | Some("false" | "0") => Ok(false),
        Some("true" | "1") => Ok(true),
        Some(other) => Err(format!("<{}> {key}={other:?} is not a boolean", element.name)),
    }
}

/// ModelExchange and CoSimulation: present in both files or in neither, with the same capabilities.
fn interfaces(fmi2: &Element, fmi3: &Element, model_identifier: &str, errors: &mut Vec<String>) {
    if fmi3.child("ScheduledExecution").is_some() {
        errors.push("<ScheduledExecution> is not served by the library".into());
    }
    for interface in ["ModelExchange", "CoSimulation"] {
        let (two, three) = match (fmi2.child(interface), fmi3.child(interface)) {
            (None, None) => continue,
            (Some(two), Some(three)) => (two, three),
            (two, _) => {
                let (has, lacks) =
                    if two.is_some() { ("the FMI 2.0 file", "this one") } else { ("this file", "the FMI 2.0 one") };
                errors.push(format!("<{interface}> is in {has}, not in {lacks}: one library serves both"));
                continue;
            }
        };
        if three.attribute("modelIdentifier") != Some(model_identifier) {
            errors.push(format!("{interface} modelIdentifier must be {model_identifier}"));
        }
        for (key3, key2) in SAME_FLAGS {
            agree(interface, (key3, flag(three, key3)), (key2, flag(two, key2)), errors);
        }
        let order = |e: &Element| {
            let text = e.attribute("maxOutputDerivativeOrder").unwrap_or("0");
            text.parse::<u32>().map_err(|_| format!("maxOutputDerivativeOrder {text:?} is not a count"))
        };
        let key = "maxOutputDerivativeOrder";
        agree(interface, (key, order(three)), (key, order(two)), errors);
        if interface == "ModelExchange" {
            let (key3, key2) = ("needsCompletedIntegratorStep", "completedIntegratorStepNotNeeded");
            let needed2 = flag(two, key2).map(|not_needed| !not_needed);
            agree(interface, (key3, flag(three, key3)), (key2, needed2), errors);
        }
        for key in UNSERVED_FLAGS {
            match flag(three, key) {
                Ok(false) => {}
                Ok(true) => errors.push(format!("{interface} {key} must be false: the library does not serve it")),
                Err(e) => errors.push(e),
            }
        }
    }
}

/// This file's `key3` says what the FMI 2.0 file's `key2` says (both values as FMI 3.0 means them).
fn agree<T: PartialEq + std::fmt::Display>(
    interface: &str,
    (key3, three): (&str, Result<T, String>),
    (key2, two): (&str, Result<T, String>),
    errors: &mut Vec<String>,
) {
    match (three, two) {
        (Ok(three), Ok(two)) if three != two => errors.push(format!(
            "{interface} {key3} is {three} here, but the FMI 2.0 file's {key2} says {two}: one library serves both"
        )),
        (Err(e), _) | (_, Err(e)) => errors.push(e),
        _ => {}
    }
}

/// UnitDefinitions, LogCategories and DefaultExperiment are the FMI 2.0 file's (FMI 3.0 may add
/// units and display units); returns the units, checked as the FMI 2.0 ones are.
fn definitions(fmi2: &Element, fmi3: &Element, errors: &mut Vec<String>) -> ModelDescription {
    let units3: Vec<&Element> = fmi3.grandchildren("UnitDefinitions").collect();
    for unit2 in fmi2.grandchildren("UnitDefinitions") {
        let name = unit2.attribute("name").unwrap_or_default();
        let Some(unit3) = units3.iter().find(|u| u.attribute("name") == Some(name)) else {
            errors.push(format!("unit {name} of the FMI 2.0 file is not in UnitDefinitions"));
            continue;
        };
        match (unit2.child("BaseUnit"), unit3.child("BaseUnit")) {
            (Some(two), Some(three)) => {
                errors.extend(differences(&format!("unit {name}: BaseUnit"), &two.attributes, &three.attributes))
            }
            (None, None) => {}
            _ => errors.push(format!("unit {name}: a BaseUnit in one file, none in the other")),
        }
        for display2 in unit2.children_named("DisplayUnit") {
            let display = display2.attribute("name").unwrap_or_default();
            let display3 = unit3.children_named("DisplayUnit").find(|d| d.attribute("name") == Some(display));
            match display3 {
                None => errors.push(format!("unit {name}: DisplayUnit {display} of the FMI 2.0 file is missing")),
                Some(three) => errors.extend(differences(
                    &format!("unit {name}: DisplayUnit {display}"),
                    &display2.attributes,
                    &three.attributes,
                )),
            }
        }
    }
    let categories = |e: &Element| -> Vec<BTreeMap<String, String>> {
        e.grandchildren("LogCategories").map(|c| c.attributes.clone()).collect()
    };
    let (categories2, categories3) = (categories(fmi2), categories(fmi3));
    if categories2.len() != categories3.len() {
        errors.push(format!(
            "LogCategories has {} categories here, {} in the FMI 2.0 file: the logger serves both",
            categories3.len(),
            categories2.len()
        ));
    }
    for (i, (two, three)) in categories2.iter().zip(&categories3).enumerate() {
        errors.extend(differences(&format!("LogCategories/Category {}", i + 1), two, three));
    }
    let experiment = |e: &Element| e.child("DefaultExperiment").map(|d| d.attributes.clone()).unwrap_or_default();
    errors.extend(differences("DefaultExperiment", &experiment(fmi2), &experiment(fmi3)));

    // The FMI 2.0 rules on units hold here too: the FMI 2.0 file's parts of the units read alike.
    let mut md = ModelDescription::default();
    for unit3 in units3 {
        let parsed = units::unit(&unit3.attributes).and_then(|mut unit| {
            for part in &unit3.children {
                match part.name.as_str() {
                    "BaseUnit" => units::base_unit(&mut unit, &part.attributes)?,
                    "DisplayUnit" => units::display_unit(&mut unit, &part.attributes)?,
                    _ => {}
                }
            }
            Ok(unit)
        });
        match parsed {
            Ok(unit) => md.units.push(unit),
            Err(e) => errors.push(e),
        }
    }
    errors.extend(units::check(&md));
    md
}

#[cfg(test)]
mod tests {
    use super::check;

    /// A small FMI 2.0 description with both interfaces: an input `u`, an output `y` that is a
    /// state, its derivative `dy`, a Real and a Boolean parameter, one event indicator. Value
    /// references differ from indices, so that a missed translation shows.
    const FMI2: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="@GUID@" numberOfEventIndicators="1" author="me">
  <ModelExchange modelIdentifier="M" completedIntegratorStepNotNeeded="true" canGetAndSetFMUstate="true"/>
  <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true" maxOutputDerivativeOrder="1"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
  </UnitDefinitions>
  <LogCategories><Category name="logStatusError" description="errors"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="11" causality="input" variability="continuous" description="in"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="12" causality="output" variability="continuous" description="out"><Real unit="m" displayUnit="mm"/></ScalarVariable>
    <ScalarVariable name="dy" valueReference="13" causality="output" variability="continuous" description="rate"><Real unit="m" derivative="2"/></ScalarVariable>
    <ScalarVariable name="p" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="real"><Real unit="m" start="2"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="switch"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="2"/><Unknown index="3" dependencies="1 2"/></Outputs>
    <Derivatives><Unknown index="3" dependencies="1 2"/></Derivatives>
    <InitialUnknowns><Unknown index="2"/><Unknown index="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    /// Its FMI 3.0 twin, with time, a local event indicator and a calculated 2x3 array.
    const FMI3: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="@GUID@" author="me">
  <ModelExchange modelIdentifier="M" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" providesAdjointDerivatives="true"/>
  <CoSimulation modelIdentifier="M" canGetAndSetFMUState="true" maxOutputDerivativeOrder="1" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/><DisplayUnit name="cm" factor="100"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Length" unit="m"/>
    <Float64Type name="Length_mm" unit="m" displayUnit="mm"/>
    <Float64Type name="Length_cm" unit="m" displayUnit="cm"/>
    <Float64Type name="Ratio" unit="1"/>
  </TypeDefinitions>
  <LogCategories><Category name="logStatusError" description="errors"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="u" valueReference="11" causality="input" variability="continuous" description="in" declaredType="Length" start="0"/>
    <Float64 name="y" valueReference="12" causality="output" variability="continuous" description="out" declaredType="Length_mm"/>
    <Float64 name="dy" valueReference="13" causality="output" variability="continuous" description="rate" declaredType="Length" derivative="12"/>
    <Float64 name="p" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="real" declaredType="Length" start="2"/>
    <Boolean name="on" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="switch" start="true"/>
    <Float64 name="event_y" valueReference="21" causality="local" variability="continuous" description="crossing" declaredType="Length_cm"/>
    <Float64 name="K" valueReference="31" causality="calculatedParameter" variability="fixed" initial="calculated" description="gains" declaredType="Ratio">
      <Dimension start="2"/>
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="12" dependencies="12"/>
    <Output valueReference="13" dependencies="11  12"/>
    <ContinuousStateDerivative valueReference="13" dependencies="11 12"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="31" dependencies="14"/>
    <EventIndicator valueReference="21"/>
  </ModelStructure>
</fmiModelDescription>"#;

    const TERMINALS: &str = r#"<fmiTerminalsAndIcons fmiVersion="3.0">
  <GraphicalRepresentation><Icon x1="-100" y1="-100" x2="100" y2="100"/></GraphicalRepresentation>
  <Terminals>
    <Terminal name="port" matchingRule="plug">
      <TerminalMemberVariable variableName="u" memberName="u" variableKind="signal"/>
      <TerminalMemberVariable variableName="y" memberName="y" variableKind="signal"/>
    </Terminal>
  </Terminals>
</fmiTerminalsAndIcons>"#;

    /// The test sources, edited by the builder methods; each edit must find what it replaces.
    pub(super) struct Sources {
        fmi2: String,
        fmi3: String,
        terminals: Option<String>,
        icons: Vec<&'static str>,
    }

    fn replaced(text: &str, from: &str, to: &str) -> String {
        assert!(text.contains(from), "{from:?} is not in the test source");
        text.replace(from, to)
    }

    impl Sources {
        pub(super) fn fmi2(mut self, from: &str, to: &str) -> Self {
            self.fmi2 = replaced(&self.fmi2, from, to);
            self
        }
        pub(super) fn fmi3(mut self, from: &str, to: &str) -> Self {
            self.fmi3 = replaced(&self.fmi3, from, to);
            self
        }
        pub(super) fn terminals(mut self, from: &str, to: &str) -> Self {
            self.terminals = self.terminals.map(|t| replaced(&t, from, to));
            self
        }
        pub(super) fn without_terminals(mut self) -> Self {
            self.terminals = None;
            self
        }
        pub(super) fn icons(mut self, icons: &[&'static str]) -> Self {
            self.icons = icons.to_vec();
            self
        }
        pub(super) fn check(&self) -> Result<super::Checked, Vec<String>> {
            check(&self.fmi2, &self.fmi3, self.terminals.as_deref(), &self.icons, "M")
        }
    }

    pub(super) fn sources() -> Sources {
        Sources { fmi2: FMI2.into(), fmi3: FMI3.into(), terminals: Some(TERMINALS.into()), icons: vec!["icon.png"] }
    }

    pub(super) fn refused(sources: Sources, expected: &str) {
        let errors = sources.check().err().unwrap_or_default();
        assert!(errors.iter().any(|e| e.contains(expected)), "expected {expected:?} in {errors:#?}");
    }

    #[test]
    fn the_test_sources_are_consistent() {
        // The FMI 2.0 one by the FMI 2.0 rules, then both together.
        assert_eq!(crate::check(&crate::parse(FMI2).unwrap(), "M"), Ok(()));
        let checked = sources().check().unwrap();
        assert_eq!(checked.event_indicators, [21]);
        let only: Vec<_> =
            checked.only.iter().map(|o| (o.variant.as_str(), o.value_reference, &o.dimensions[..])).collect();
        assert_eq!(only, [("Time", 0, &[][..]), ("event_y", 21, &[]), ("K", 31, &[2, 3])]);
    }

    #[test]
    fn the_root_must_agree() {
        refused(sources().fmi3(r#"fmiVersion="3.0""#, r#"fmiVersion="2.0""#), "fmiVersion must be 3.0");
        refused(
            sources().fmi3(r#"instantiationToken="@GUID@""#, r#"instantiationToken="{1}""#),
            "instantiationToken must be @GUID@",
        );
        refused(
            sources().fmi3(r#"modelName="M" instantiationToken"#, r#"modelName="N" instantiationToken"#),
            r#"fmiModelDescription: modelName is "N"; by the FMI 2.0 file it is "M""#,
        );
        refused(
            sources().fmi3(r#" author="me""#, ""),
            r#"fmiModelDescription: author is absent; by the FMI 2.0 file it is "me""#,
        );
    }

    #[test]
    fn the_capabilities_must_agree() {
        refused(
            sources().fmi3(r#"<ModelExchange modelIdentifier="M" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" providesAdjointDerivatives="true"/>"#, ""),
            "<ModelExchange> is in the FMI 2.0 file, not in this one",
        );
        refused(
            sources().fmi2(r#"<ModelExchange modelIdentifier="M" completedIntegratorStepNotNeeded="true" canGetAndSetFMUstate="true"/>"#, ""),
            "<ModelExchange> is in this file, not in the FMI 2.0 one",
        );
        refused(
            sources().fmi3(
                r#"<CoSimulation modelIdentifier="M" canGetAndSetFMUState="true""#,
                r#"<CoSimulation modelIdentifier="M""#,
            ),
            "CoSimulation canGetAndSetFMUState is false here, but the FMI 2.0 file's canGetAndSetFMUstate says true",
        );
        refused(
            sources().fmi3(r#"maxOutputDerivativeOrder="1""#, r#"maxOutputDerivativeOrder="2""#),
            "CoSimulation maxOutputDerivativeOrder is 2 here, but the FMI 2.0 file's maxOutputDerivativeOrder says 1",
        );
        refused(
            sources().fmi3(r#"needsCompletedIntegratorStep="false""#, r#"needsCompletedIntegratorStep="true""#),
            "ModelExchange needsCompletedIntegratorStep is true here, but the FMI 2.0 file's completedIntegratorStepNotNeeded says false",
        );
        refused(
            sources().fmi3(
                r#"<CoSimulation modelIdentifier="M""#,
                r#"<CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true""#,
            ),
            "CoSimulation canHandleVariableCommunicationStepSize is true here",
        );
        refused(
            sources().fmi3(r#"hasEventMode="false""#, r#"hasEventMode="true""#),
            "CoSimulation hasEventMode must be false",
        );
        refused(
            sources().fmi3(r#"hasEventMode="false""#, r#"hasEventMode="yes""#),
            r#"<CoSimulation> hasEventMode="yes" is not a boolean"#,
        );
        refused(
            sources().fmi3("<UnitDefinitions>", r#"<ScheduledExecution modelIdentifier="M"/><UnitDefinitions>"#),
            "<ScheduledExecution> is not served",
        );
        refused(
            sources().fmi3(r#"<ModelExchange modelIdentifier="M""#, r#"<ModelExchange modelIdentifier="N""#),
            "ModelExchange modelIdentifier must be M",
        );
    }

    #[test]
    fn units_categories_and_the_default_experiment_must_agree() {
        refused(
            sources().fmi3(r#"<DisplayUnit name="mm" factor="1000"/>"#, ""),
            "unit m: DisplayUnit mm of the FMI 2.0 file is missing",
        );
        refused(
            sources().fmi3(r#"<DisplayUnit name="mm" factor="1000"/>"#, r#"<DisplayUnit name="mm" factor="100"/>"#),
            r#"unit m: DisplayUnit mm: factor is "100"; by the FMI 2.0 file it is "1000""#,
        );
        refused(
            sources().fmi3(r#"<Unit name="m"><BaseUnit m="1"/>"#, r#"<Unit name="m"><BaseUnit m="1" s="-1"/>"#),
            r#"unit m: BaseUnit: s is "-1"; by the FMI 2.0 file it is absent"#,
        );
        refused(
            sources().fmi3(r#"<Unit name="1"><BaseUnit/></Unit>"#, ""),
            "unit 1 of the FMI 2.0 file is not in UnitDefinitions",
        );
        refused(
            sources().fmi3(r#"<Unit name="1"><BaseUnit/></Unit>"#, r#"<Unit name="1"/>"#),
            "unit 1: a BaseUnit in one file, none in the other",
        );
        // A unit of FMI 3.0's own keeps the FMI 2.0 rules.
        refused(
            sources().fmi3(r#"<DisplayUnit name="cm" factor="100"/>"#, r#"<DisplayUnit name="cm" factor="-100"/>"#),
            "unit m: DisplayUnit cm factor -100 must be finite and positive",
        );
        refused(
            sources().fmi3(r#"description="errors"/></LogCategories>"#, r#"description="failures"/></LogCategories>"#),
            r#"LogCategories/Category 1: description is "failures"; by the FMI 2.0 file it is "errors""#,
        );
        refused(
            sources().fmi3("</LogCategories>", r#"<Category name="logEvents"/></LogCategories>"#),
            "LogCategories has 2 categories here, 1 in the FMI 2.0 file",
        );
        refused(
            sources().fmi3(r#"stopTime="1""#, r#"stopTime="2""#),
            r#"DefaultExperiment: stopTime is "2"; by the FMI 2.0 file it is "1""#,
        );
    }

    #[test]
    fn broken_xml_fails_with_its_position() {
        refused(sources().fmi3("</ModelVariables>", ""), "XML error");
        refused(sources().terminals("</Terminals>", ""), "terminalsAndIcons.xml: XML error");
    }
}
