//! Reads an FMU's `modelDescription/modelDescription.xml`, checks it, and generates the Rust side of
//! it: the library every FMU of the workspace calls from its `build.rs` as [`generate`].
//!
//! Generated into `OUT_DIR`:
//! - `variables.rs`: one enum per causality (`Input`, `Output`, `Parameter`) whose variants are the
//!   FMU's variable names, their value references, start values and direct dependencies. The FMI
//!   layer matches on these enums without wildcards, so a variable that the code does not serve, or
//!   code that serves a variable the XML lacks, fails compilation.
//! - `modelDescription.xml`: the packaged copy, with `@GUID@` replaced by a hash of the source, so the
//!   GUID is reproducible and changes exactly when the interface does.
//!
//! Variables are Real inputs, Real (continuous) or Boolean (discrete) outputs, and Real, Integer or
//! Boolean parameters (an Integer needs `min` and `max`, which the generated `integer_range` carries
//! to the FMU's checks; a Boolean's start is 1.0 or 0.0 in the `start` table, and `is_boolean` tells
//! it apart). `kinds.rs` holds the Integer and Boolean rules.
//!
//! Any inconsistency in the XML (duplicate names or value references, undeclared units or display
//! units, factors or nominals that are not finite and positive, an incomplete or untrue
//! ModelStructure, attributes FMI 2.0 forbids) fails the build with a message. `units.rs` reads and
//! checks the units, `rust_source.rs` writes `variables.rs`.
//!
//! [`generate_fmi3`] does the same for the FMI 3.0 description of the same library
//! (`modelDescription/fmi3/`), which it checks against the FMI 2.0 one: see `fmi3.rs`.

mod fmi3;
mod kinds;
mod model_exchange;
mod rust_source;
mod units;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};
use sha2::{Digest, Sha256};

pub use fmi3::generate_fmi3;
use rust_source::rust_source;
use units::{SimpleType, Unit};

const SOURCE: &str = "modelDescription/modelDescription.xml";
const GUID_PLACEHOLDER: &str = "@GUID@";

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Causality {
    Input,
    Output,
    Parameter,
    /// Model Exchange's continuous states that are no outputs, and their derivatives.
    Local,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

#[derive(Debug)]
struct Variable {
    name: String,
    value_reference: u32,
    causality: Causality,
    variability: String,
    initial: Option<String>,
    kind: Kind,
    /// A Boolean's is 1.0 (true) or 0.0 (false).
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
    /// Integers and Booleans carry no unit, display unit or nominal (FMI 2.0 gives them none).
    unit: Option<String>,
    display_unit: Option<String>,
    nominal: Option<f64>,
    /// A `TypeDefinitions/SimpleType` whose unit and display unit apply when the variable has none.
    declared_type: Option<String>,
    /// The 1-based index of the variable this one is the time derivative of (Model Exchange).
    derivative: Option<usize>,
    description: String,
}

#[derive(Debug, Default)]
struct ModelDescription {
    root: BTreeMap<String, String>,
    co_simulation: BTreeMap<String, String>,
    model_exchange: Option<BTreeMap<String, String>>,
    default_experiment: BTreeMap<String, String>,
    units: Vec<Unit>,
    types: Vec<SimpleType>,
    log_categories: Vec<String>,
    variables: Vec<Variable>,
    /// (index, dependencies) of each `Unknown` in `Outputs`.
    outputs: Vec<(usize, Option<Vec<usize>>)>,
    initial_unknowns: Vec<usize>,
    /// (index, dependencies) of each `Unknown` in `Derivatives`: Model Exchange's state order.
    derivatives: Vec<(usize, Option<Vec<usize>>)>,
}

/// What a build script calls: checks the package's `modelDescription/modelDescription.xml`, whose
/// CoSimulation `modelIdentifier` must be `model_identifier`, and writes `variables.rs` and the
/// packaged `modelDescription.xml` into `OUT_DIR`. Any inconsistency fails the build with a message.
pub fn generate(model_identifier: &str) {
    println!("cargo:rerun-if-changed={SOURCE}");
    println!("cargo:rerun-if-changed=build.rs");
    let source = std::fs::read_to_string(SOURCE).unwrap_or_else(|e| fail(&format!("cannot read {SOURCE}: {e}")));
    let description = parse(&source).unwrap_or_else(|e| fail(&e));
    if let Err(errors) = check(&description, model_identifier) {
        fail(&errors.join("\n  "));
    }
    let guid = guid_of(&source);
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    write(&out_dir.join("modelDescription.xml"), source.replace(GUID_PLACEHOLDER, &guid));
    write(&out_dir.join("variables.rs"), rust_source(&description, &guid, model_identifier));
}

fn fail(message: &str) -> ! {
    fail_in(SOURCE, message)
}

/// Fails the build script with what is wrong in `source`.
fn fail_in(source: &str, message: &str) -> ! {
    panic!("\n{source} is inconsistent:\n  {message}\n");
}

fn write(path: &Path, contents: impl AsRef<[u8]>) {
    std::fs::write(path, contents).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// A GUID in the usual 8-4-4-4-12 form made from the SHA-256 of the XML source.
fn guid_of(source: &str) -> String {
    let hash = Sha256::digest(source.as_bytes());
    let hex: String = hash.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

fn attributes(element: &BytesStart) -> Result<BTreeMap<String, String>, String> {
    let mut map = BTreeMap::new();
    for attribute in element.attributes() {
        let attribute = attribute.map_err(|e| format!("bad attribute: {e}"))?;
        let key = attribute.key.into_inner().to_owned();
        let value = attribute
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|e| format!("bad value of {key}: {e}"))?
            .into_owned();
        if map.insert(key.clone(), value).is_some() {
            return Err(format!("attribute {key} given twice"));
        }
    }
    Ok(map)
}

fn parse(source: &str) -> Result<ModelDescription, String> {
    let mut reader = Reader::from_str(source);
    let mut md = ModelDescription::default();
    let mut path: Vec<String> = Vec::new();
    let mut pending: Option<BTreeMap<String, String>> = None;
    loop {
        let event = reader.read_event().map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
        let (element, is_empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                if path.pop().as_deref() == Some("ScalarVariable") {
                    if let Some(attrs) = pending.take() {
                        return Err(format!(
                            "ScalarVariable {:?} has no <Real>, <Integer> or <Boolean>",
                            attrs.get("name")
                        ));
                    }
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = element.name().into_inner().to_owned();
        let attrs = attributes(element)?;
        let parent = path.last().map(String::as_str);
        // A Unit or SimpleType elsewhere (in an annotation) is none of ours.
        let within = |element: &str| path.iter().any(|p| p == element);
        match (parent, name.as_str()) {
            (None, "fmiModelDescription") => md.root = attrs,
            (Some("fmiModelDescription"), "CoSimulation") => md.co_simulation = attrs,
            (Some("fmiModelDescription"), "ModelExchange") => md.model_exchange = Some(attrs),
            (Some("fmiModelDescription"), "DefaultExperiment") => md.default_experiment = attrs,
            (Some("UnitDefinitions"), "Unit") => md.units.push(units::unit(&attrs)?),
            (Some("Unit"), "BaseUnit") if within("UnitDefinitions") => {
                units::base_unit(md.units.last_mut().expect("inside a Unit"), &attrs)?
            }
            (Some("Unit"), "DisplayUnit") if within("UnitDefinitions") => {
                units::display_unit(md.units.last_mut().expect("inside a Unit"), &attrs)?
            }
            (Some("TypeDefinitions"), "SimpleType") => md.types.push(units::simple_type(&attrs)?),
            (Some("SimpleType"), kind) if within("TypeDefinitions") => {
                units::simple_type_content(md.types.last_mut().expect("inside a SimpleType"), kind, &attrs)?
            }
            (Some("LogCategories"), "Category") => {
                md.log_categories.push(attrs.get("name").ok_or("a log Category has no name")?.clone())
            }
            (Some("ModelVariables"), "ScalarVariable") => pending = Some(attrs),
            (Some("ScalarVariable"), element @ ("Real" | "Integer" | "Boolean")) => {
                let sv = pending.take().ok_or_else(|| format!("<{element}> outside a ScalarVariable"))?;
                let kind = match element {
                    "Real" => Kind::Real,
                    "Integer" => Kind::Integer,
                    _ => Kind::Boolean,
                };
                md.variables.push(variable(sv, kind, attrs)?);
            }
            (Some("ScalarVariable"), other) => {
                return Err(format!("only Real, Integer and Boolean variables are supported, found <{other}>"))
            }
            (Some("Outputs"), "Unknown") => md.outputs.push((index(&attrs)?, dependencies(&attrs)?)),
            (Some("InitialUnknowns"), "Unknown") => md.initial_unknowns.push(index(&attrs)?),
            (Some("Derivatives"), "Unknown") => md.derivatives.push((index(&attrs)?, dependencies(&attrs)?)),
            _ => {}
        }
        if !is_empty {
            path.push(name);
        }
    }
    Ok(md)
}

fn variable(sv: BTreeMap<String, String>, kind: Kind, typed: BTreeMap<String, String>) -> Result<Variable, String> {
    let name = sv.get("name").ok_or("a ScalarVariable has no name")?.clone();
    let get = |key: &str| sv.get(key).cloned().ok_or_else(|| format!("{name}: no {key}"));
    let value_reference = get("valueReference")?
        .parse()
        .map_err(|e| format!("{name}: valueReference is not an unsigned integer: {e}"))?;
    let causality = match get("causality")?.as_str() {
        "input" => Causality::Input,
        "output" => Causality::Output,
        "parameter" => Causality::Parameter,
        "local" => Causality::Local,
        other => return Err(format!("{name}: causality {other} is not served by this FMU")),
    };
    let number = |key: &str| units::optional_number(&typed, key, &name);
    Ok(Variable {
        display_unit: typed.get("displayUnit").cloned(),
        nominal: number("nominal")?,
        declared_type: typed.get("declaredType").cloned(),
        derivative: match typed.get("derivative") {
            Some(s) => Some(s.parse().map_err(|e| format!("{name}: derivative {s:?} is not an index: {e}"))?),
            None => None,
        },
        value_reference,
        causality,
        variability: get("variability")?,
        initial: sv.get("initial").cloned(),
        kind,
        start: match (kind, typed.get("start")) {
            (Kind::Boolean, Some(text)) => Some(kinds::boolean(&name, text)?),
            _ => number("start")?,
        },
        min: number("min")?,
        max: number("max")?,
        unit: typed.get("unit").cloned(),
        description: get("description")?,
        name,
    })
}

fn index(attrs: &BTreeMap<String, String>) -> Result<usize, String> {
    let text = attrs.get("index").ok_or("an Unknown has no index")?;
    text.parse().map_err(|e| format!("Unknown index {text:?}: {e}"))
}

fn dependencies(attrs: &BTreeMap<String, String>) -> Result<Option<Vec<usize>>, String> {
    attrs
        .get("dependencies")
        .map(|list| list.split_whitespace().map(|i| i.parse().map_err(|e| format!("dependency {i:?}: {e}"))).collect())
        .transpose()
}

/// Every rule the FMI 2.0 standard and this FMU's code rely on; all violations are reported at once.
fn check(md: &ModelDescription, model_identifier: &str) -> Result<(), Vec<String>> {
    let mut errors = Vec::new();
    let mut expect = |ok: bool, message: String| {
        if !ok {
            errors.push(message);
        }
    };
    expect(md.root.get("fmiVersion").map(String::as_str) == Some("2.0"), "fmiVersion must be 2.0".into());
    expect(
        md.root.get("guid").map(String::as_str) == Some(GUID_PLACEHOLDER),
        format!("guid must be {GUID_PLACEHOLDER}: build.rs derives it from the content"),
    );
    expect(
        md.co_simulation.get("modelIdentifier").map(String::as_str) == Some(model_identifier),
        format!("CoSimulation modelIdentifier must be {model_identifier}"),
    );
    for key in ["startTime", "stopTime", "stepSize"] {
        expect(md.default_experiment.contains_key(key), format!("DefaultExperiment needs {key}"));
    }
    expect(!md.log_categories.is_empty(), "LogCategories must declare the logger's categories".into());

    let mut names = BTreeSet::new();
    let mut variants = BTreeSet::new();
    let mut value_references = BTreeSet::new();
    // What an output may depend on: the inputs and, for Model Exchange, the continuous states.
    let knowns = model_exchange::knowns(md);
    for (index, v) in md.variables.iter().enumerate().map(|(i, v)| (i + 1, v)) {
        let n = &v.name;
        let variant = variant(n);
        expect(
            is_identifier(&variant),
            format!("{n}: a name must be a Rust identifier, or one with [i] and der(...) (it becomes an enum variant)"),
        );
        expect(names.insert(n.clone()), format!("{n}: name used twice"));
        expect(variants.insert(variant.clone()), format!("{n}: its enum variant {variant} is another name's too"));
        expect(
            value_references.insert(v.value_reference),
            format!("{n}: valueReference {} used twice", v.value_reference),
        );
        kinds::check(v).into_iter().for_each(|error| expect(false, error));
        expect(!v.description.trim().is_empty(), format!("{n}: empty description"));
        match v.causality {
            Causality::Input => {
                expect(v.variability == "continuous", format!("{n}: inputs are continuous"));
                expect(v.start.is_some(), format!("{n}: an input needs a start value"));
                expect(v.initial.is_none(), format!("{n}: an input has no initial attribute"));
            }
            Causality::Output => {
                // FMI 2.0 lets only a Real be continuous, and the FMUs have no discrete Reals.
                match v.kind {
                    Kind::Boolean => expect(v.variability == "discrete", format!("{n}: a Boolean output is discrete")),
                    _ => expect(
                        v.variability == "continuous",
                        format!("{n}: a Real output is continuous (discrete outputs are Boolean)"),
                    ),
                }
                expect(v.start.is_none(), format!("{n}: a calculated output has no start value"));
                expect(v.initial.as_deref().is_none_or(|i| i == "calculated"), format!("{n}: outputs are calculated"));
            }
            Causality::Parameter => {
                expect(
                    matches!(v.variability.as_str(), "fixed" | "tunable"),
                    format!("{n}: a parameter is fixed or tunable"),
                );
                expect(v.initial.as_deref() == Some("exact"), format!("{n}: parameters are initial=\"exact\""));
                expect(v.start.is_some_and(f64::is_finite), format!("{n}: a parameter needs a finite start value"));
            }
            Causality::Local => {
                expect(
                    v.kind == Kind::Real && v.variability == "continuous",
                    format!("{n}: a local is a continuous Real (a continuous state or its derivative)"),
                );
                if knowns.contains(&index) {
                    expect(
                        v.initial.as_deref() == Some("exact") && v.start.is_some_and(f64::is_finite),
                        format!("{n}: a local continuous state is initial=\"exact\" with a finite start"),
                    );
                } else {
                    expect(
                        v.derivative.is_some(),
                        format!("{n}: a local is a continuous state or the derivative of one (derivative=)"),
                    );
                    expect(v.start.is_none(), format!("{n}: a calculated derivative has no start value"));
                    expect(
                        v.initial.as_deref().is_none_or(|i| i == "calculated"),
                        format!("{n}: a local derivative is calculated"),
                    );
                }
            }
        }
    }

    units::check(md).into_iter().for_each(|error| expect(false, error));

    // ModelStructure: Outputs lists every output once, in order; InitialUnknowns is exactly the set
    // FMI 2.0 requires here (the calculated outputs and the local states' derivatives, in index
    // order: there are no calculated parameters, and the local states are exact).
    let outputs: Vec<usize> = indices_where(md, |v| v.causality == Causality::Output);
    let initial_unknowns: Vec<usize> = indices_where(md, |v| {
        v.causality == Causality::Output || (v.causality == Causality::Local && v.derivative.is_some())
    });
    let listed: Vec<usize> = md.outputs.iter().map(|(i, _)| *i).collect();
    expect(
        listed == outputs,
        format!("ModelStructure/Outputs must list exactly the outputs {outputs:?} in order, found {listed:?}"),
    );
    for (i, deps) in &md.outputs {
        match deps {
            None => {
                errors.push(format!("Outputs/Unknown {i}: give dependencies explicitly (masters need them for loops)"))
            }
            Some(deps) if !model_exchange::are_known(deps, &knowns) => errors.push(format!(
                "Outputs/Unknown {i}: dependencies {deps:?} must be ascending indices of inputs or states {knowns:?}"
            )),
            Some(_) => {}
        }
    }
    errors.extend(model_exchange::check(md, model_identifier));
    if md.initial_unknowns != initial_unknowns {
        errors.push(format!(
            "InitialUnknowns must be exactly the calculated outputs and local derivatives {initial_unknowns:?} in order, found {:?}",
            md.initial_unknowns
        ));
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// A variable's enum variant: its name, with `[i]` as `_i` and `der(x)` as `der_x` (FMI's usual
/// names of array elements and derivatives), so `der(w[1])` is `der_w_1`.
fn variant(name: &str) -> String {
    name.replace(['(', '['], "_").replace([')', ']'], "")
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// 1-based ScalarVariable indices, as ModelStructure counts them.
fn indices_where(md: &ModelDescription, keep: impl Fn(&Variable) -> bool) -> Vec<usize> {
    md.variables.iter().enumerate().filter(|(_, v)| keep(v)).map(|(i, _)| i + 1).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small model description the checks accept: one input, one output, a Real and an Integer
    /// parameter. `edit` turns it into the variant under test.
    pub(crate) fn source(edit: impl Fn(String) -> String) -> String {
        edit(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="@GUID@">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="m"/></UnitDefinitions>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous" description="in"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" description="out"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="p" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="real"><Real unit="m" start="2"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="integer"><Integer start="2" min="1" max="4"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#
                .to_string(),
        )
    }

    pub(crate) fn errors(edit: impl Fn(String) -> String) -> Vec<String> {
        match parse(&source(edit)) {
            Ok(md) => check(&md, "M").err().unwrap_or_default(),
            Err(error) => vec![error],
        }
    }

    pub(crate) fn refused(edit: impl Fn(String) -> String, expected: &str) {
        let errors = errors(edit);
        assert!(errors.iter().any(|e| e.contains(expected)), "expected {expected:?} in {errors:?}");
    }

    /// The edited description passes and its generated code, returned, holds every `expected` line.
    pub(crate) fn generates(edit: impl Fn(String) -> String + Copy, expected: &[&str]) -> String {
        assert_eq!(errors(edit), Vec::<String>::new());
        let code = rust_source(&parse(&source(edit)).unwrap(), "{guid}", "M");
        for expected in expected {
            assert!(code.contains(expected), "{expected:?} not in the generated code:\n{code}");
        }
        code
    }

    #[test]
    fn a_consistent_description_passes_and_generates_its_enums() {
        assert_eq!(errors(|s| s), Vec::<String>::new());
        let code = rust_source(&parse(&source(|s| s)).unwrap(), "{guid}", "M");
        for expected in [
            "pub enum Input {",
            "Self::u => 1,",
            "Self::y => &[Input::u],",
            "Self::n => Some((1, 4)),",
            "Self::p => None,",
            "3..=4 => Some(Self::Parameter(Parameter::ALL[(vr - 3) as usize])),",
        ] {
            assert!(code.contains(expected), "{expected:?} not in the generated code:\n{code}");
        }
    }

    #[test]
    fn inconsistencies_fail_with_a_message() {
        refused(|s| s.replace(r#"valueReference="2""#, r#"valueReference="1""#), "valueReference 1 used twice");
        refused(|s| s.replace(r#"<Real unit="m"/>"#, r#"<Real unit="km"/>"#), "unit km is not in UnitDefinitions");
        refused(|s| s.replace(r#" max="4""#, ""), "an Integer needs integral min, max and start");
        refused(|s| s.replace(r#"<Integer start="2""#, r#"<Integer start="7""#), "start 7 must lie in [min, max]");
        refused(|s| s.replace(r#"<Integer start="2""#, r#"<Integer start="2.5""#), "integral");
        refused(
            |s| s.replace(r#"<Real unit="m" start="0"/>"#, r#"<Integer start="0" min="0" max="1"/>"#),
            "only parameters may be Integer",
        );
        refused(|s| s.replace(r#"dependencies="1""#, ""), "give dependencies explicitly");
        refused(|s| s.replace(r#"<Unknown index="2" dependencies="1"/>"#, ""), "must list exactly the outputs");
        refused(|s| s.replace(r#"modelIdentifier="M""#, r#"modelIdentifier="N""#), "modelIdentifier must be M");
        refused(
            |s| s.replace(r#"<Real unit="m" start="2"/>"#, r#"<String start="a"/>"#),
            "only Real, Integer and Boolean",
        );
    }

    #[test]
    fn the_guid_follows_the_content() {
        let guid = guid_of(&source(|s| s));
        assert_eq!(guid, guid_of(&source(|s| s)));
        assert_ne!(guid, guid_of(&source(|s| s.replace("description=\"in\"", "description=\"input\""))));
        assert_eq!(guid.len(), 38);
    }
}
