//! What the page shows of a packaged modelDescription.xml, FMI 2.0 or FMI 3.0, read with
//! quick-xml: every attribute as it is written (so a new flag or a display unit appears on the page
//! without a line here). The two versions differ in spelling, not in what the page shows, so both
//! are read into the same structure: FMI 2.0 splits a variable over `ScalarVariable` and its type
//! element, FMI 3.0 writes it as one element named by its type; FMI 2.0 names variables in
//! ModelStructure by index, FMI 3.0 by value reference.

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

use super::terminals::Terminal;
use crate::workspace::Result;

/// An element's attributes, in the XML's order, with their entities resolved.
pub type Attributes = Vec<(String, String)>;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub fn name(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }

    /// The variability of a variable of type `kind` that writes none: FMI 2.0's default, FMI
    /// 3.0's for a floating-point type, else discrete.
    pub fn default_variability(self, kind: &str) -> &'static str {
        match self {
            Version::Fmi3 if !kind.starts_with("Float") => "discrete",
            _ => "continuous",
        }
    }
}

#[derive(Debug)]
pub struct ModelDescription {
    pub version: Version,
    /// Of `fmiModelDescription`.
    pub attributes: Attributes,
    /// Of `CoSimulation` and `ModelExchange`: the capability flags and the modelIdentifier.
    pub co_simulation: Option<Attributes>,
    pub model_exchange: Option<Attributes>,
    pub default_experiment: Option<Attributes>,
    pub units: Vec<Unit>,
    pub types: Vec<SimpleType>,
    /// (name, description) of each log category.
    pub log_categories: Vec<(String, String)>,
    pub variables: Vec<Variable>,
    /// From the package's `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0), if it has one.
    pub terminals: Vec<Terminal>,
    /// The package's icon, as a path in the FMU, if it has one.
    pub icon: Option<String>,
}

#[derive(Debug)]
pub struct Unit {
    pub name: String,
    /// Of its `BaseUnit`, if any: exponents, factor, offset.
    pub base: Attributes,
    /// Of each `DisplayUnit`: name, factor, offset.
    pub display: Vec<Attributes>,
}

/// A type of `TypeDefinitions` (FMI 2.0's `SimpleType`, FMI 3.0's `Float64Type`, …), whose unit a
/// variable may take through `declaredType`.
#[derive(Debug)]
pub struct SimpleType {
    pub name: String,
    /// Of the type element: unit, displayUnit, nominal, min, max, …
    pub attributes: Attributes,
}

#[derive(Debug)]
pub struct Variable {
    /// Of the variable and its type element together (FMI 2.0's `ScalarVariable` then its `Real`,
    /// …; FMI 3.0's one element): name, valueReference, causality, unit, start, declaredType, …
    pub attributes: Attributes,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration` (FMI 2.0); `Float64`, `Int32`, …
    /// (FMI 3.0).
    pub kind: String,
    /// FMI 3.0's `Dimension`s of an array, outermost first; empty for a scalar.
    pub dimensions: Vec<Dimension>,
    /// From ModelStructure's outputs: `None` if the variable is not listed there, `Some(None)` if
    /// it is listed without `dependencies` (it depends on every known), else the 1-based indices.
    pub dependencies: Option<Option<Vec<usize>>>,
}

#[derive(Debug, PartialEq)]
pub enum Dimension {
    /// A fixed size, as written (`start`).
    Size(String),
    /// The size a structural parameter gives: its 1-based index.
    Of(usize),
}

/// FMI 3.0's variable elements, one per type.
const FMI3_KINDS: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

pub fn attribute<'a>(attributes: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

impl Variable {
    /// Its dimensions and dependencies come later in the file.
    fn new(attributes: Attributes, kind: &str) -> Self {
        Variable { attributes, kind: kind.to_string(), dimensions: Vec::new(), dependencies: None }
    }

    pub fn name(&self) -> &str {
        attribute(&self.attributes, "name").unwrap_or("")
    }

    pub fn get(&self, key: &str) -> Option<&str> {
        attribute(&self.attributes, key)
    }
}

impl ModelDescription {
    /// An attribute of the variable, or of its `declaredType` when it has none: what the variable
    /// writes overrides its type.
    pub fn type_attribute<'a>(&'a self, variable: &'a Variable, key: &str) -> Option<&'a str> {
        variable.get(key).or_else(|| {
            let declared = variable.get("declaredType")?;
            let simple = self.types.iter().find(|t| t.name == declared)?;
            attribute(&simple.attributes, key)
        })
    }

    pub fn unit<'a>(&'a self, variable: &'a Variable) -> Option<&'a str> {
        self.type_attribute(variable, "unit")
    }

    pub fn display_unit<'a>(&'a self, variable: &'a Variable) -> Option<&'a str> {
        self.type_attribute(variable, "displayUnit")
    }

    /// The 1-based index of the variable named `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name() == name).map(|i| i + 1)
    }

    /// The 1-based index of the variable with the value reference `text` (FMI 3.0's references
    /// are unique).
    fn index_of_reference(&self, text: &str) -> Result<usize> {
        let position = self.variables.iter().position(|v| v.get("valueReference") == Some(text));
        position
            .map(|i| i + 1)
            .ok_or_else(|| format!("modelDescription.xml: no variable has the value reference {text:?}"))
    }

    /// The 1-based index of the variable ModelStructure names by `text`: FMI 2.0's index, or FMI
    /// 3.0's value reference.
    fn structure_index(&self, text: &str) -> Result<usize> {
        match self.version {
            Version::Fmi2 => match text.parse::<usize>() {
                Ok(i) if (1..=self.variables.len()).contains(&i) => Ok(i),
                _ => Err(format!(
                    "modelDescription.xml: ModelStructure names the variable index {text:?} of {}",
                    self.variables.len()
                )),
            },
            Version::Fmi3 => self.index_of_reference(text),
        }
    }
}

/// Every element of `xml` (the file `file`) in document order: `visit(ancestors, name, attributes)`,
/// `ancestors` the elements it is in, outermost first, each with its attributes.
pub fn walk(
    xml: &str,
    file: &str,
    mut visit: impl FnMut(&[(String, Attributes)], &str, Attributes) -> Result,
) -> Result {
    let mut reader = Reader::from_str(xml);
    let mut ancestors: Vec<(String, Attributes)> = Vec::new();
    loop {
        let event = reader.read_event().map_err(|e| format!("{file}: {e}"))?;
        let (element, empty) = match &event {
            Event::Start(element) => (element, false),
            Event::Empty(element) => (element, true),
            Event::End(_) => {
                ancestors.pop();
                continue;
            }
            Event::Eof => return Ok(()),
            _ => continue,
        };
        let name = element.name().as_ref().to_string();
        let attributes = attributes_of(element).map_err(|e| format!("{file}: {e}"))?;
        let kept = (!empty).then(|| attributes.clone());
        visit(&ancestors, &name, attributes)?;
        if let Some(attributes) = kept {
            ancestors.push((name, attributes));
        }
    }
}

pub fn parse(xml: &str) -> Result<ModelDescription> {
    let mut version = None;
    let mut md = ModelDescription {
        version: Version::Fmi2, // the root's, set below
        attributes: Vec::new(),
        co_simulation: None,
        model_exchange: None,
        default_experiment: None,
        units: Vec::new(),
        types: Vec::new(),
        log_categories: Vec::new(),
        variables: Vec::new(),
        terminals: Vec::new(),
        icon: None,
    };
    // Named by index or value reference, resolved once every variable is read: (the variable's
    // index, its Dimension) and (the output, its dependencies).
    let (mut dimensions, mut outputs) = (Vec::new(), Vec::new());
    walk(xml, "modelDescription.xml", |ancestors, name, attributes| {
        let parent = ancestors.last().map(|(n, _)| n.as_str());
        let grandparent = ancestors.len().checked_sub(2).map(|i| ancestors[i].0.as_str());
        let required =
            |key: &str| attribute(&attributes, key).map(str::to_string).ok_or_else(|| format!("a {name} has no {key}"));
        let dependencies = || {
            attribute(&attributes, "dependencies")
                .map(|list| list.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        };
        match (parent, name, version) {
            (None, "fmiModelDescription", _) => {
                version = Some(match attribute(&attributes, "fmiVersion") {
                    Some("2.0") => Version::Fmi2,
                    Some("3.0") => Version::Fmi3,
                    _ => return Err("modelDescription.xml: fmiVersion is neither 2.0 nor 3.0".to_string()),
                });
                md.attributes = attributes;
            }
            (Some("fmiModelDescription"), "CoSimulation", _) => md.co_simulation = Some(attributes),
            (Some("fmiModelDescription"), "ModelExchange", _) => md.model_exchange = Some(attributes),
            (Some("fmiModelDescription"), "DefaultExperiment", _) => md.default_experiment = Some(attributes),
            (Some("UnitDefinitions"), "Unit", _) => {
                md.units.push(Unit { name: required("name")?, base: Vec::new(), display: Vec::new() })
            }
            (Some("Unit"), "BaseUnit", _) => md.units.last_mut().ok_or("a BaseUnit outside a Unit")?.base = attributes,
            (Some("Unit"), "DisplayUnit", _) => {
                md.units.last_mut().ok_or("a DisplayUnit outside a Unit")?.display.push(attributes)
            }
            (Some("TypeDefinitions"), "SimpleType", Some(Version::Fmi2)) => {
                md.types.push(SimpleType { name: required("name")?, attributes: Vec::new() })
            }
            (Some("SimpleType"), _, Some(Version::Fmi2)) => {
                md.types.last_mut().ok_or("a type outside a SimpleType")?.attributes = attributes
            }
            (Some("TypeDefinitions"), _, Some(Version::Fmi3)) => {
                md.types.push(SimpleType { name: required("name")?, attributes })
            }
            (Some("LogCategories"), "Category", _) => {
                md.log_categories.push((required("name")?, attribute(&attributes, "description").unwrap_or("").into()))
            }
            (Some("ModelVariables"), "ScalarVariable", Some(Version::Fmi2)) => {
                required("name")?;
                md.variables.push(Variable::new(attributes, ""))
            }
            (Some("ScalarVariable"), kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration"), _) => {
                let variable = md.variables.last_mut().ok_or("a type outside a ScalarVariable")?;
                variable.kind = kind.to_string();
                variable.attributes.extend(attributes);
            }
            (Some("ModelVariables"), kind, Some(Version::Fmi3)) => {
                if !FMI3_KINDS.contains(&kind) {
                    return Err(format!("modelDescription.xml: ModelVariables has a {kind}, no FMI 3.0 variable"));
                }
                required("name")?;
                md.variables.push(Variable::new(attributes, kind))
            }
            (Some(_), "Dimension", Some(Version::Fmi3)) if grandparent == Some("ModelVariables") => {
                dimensions.push((md.variables.len() - 1, attributes))
            }
            (Some("Outputs"), "Unknown", Some(Version::Fmi2)) => outputs.push((required("index")?, dependencies())),
            (Some("ModelStructure"), "Output", Some(Version::Fmi3)) => {
                outputs.push((required("valueReference")?, dependencies()))
            }
            _ => {}
        }
        Ok(())
    })?;
    md.version = version.ok_or("modelDescription.xml has no fmiModelDescription")?;
    if let Some(variable) = md.variables.iter().find(|v| v.kind.is_empty()) {
        return Err(format!("modelDescription.xml: the variable {} has no type", variable.name()));
    }
    for (variable, attributes) in dimensions {
        let dimension = match (attribute(&attributes, "start"), attribute(&attributes, "valueReference")) {
            (Some(start), None) => Dimension::Size(start.to_string()),
            (None, Some(reference)) => Dimension::Of(md.index_of_reference(reference)?),
            _ => {
                let name = md.variables[variable].name();
                return Err(format!(
                    "modelDescription.xml: a Dimension of {name} needs one of start and valueReference, not both"
                ));
            }
        };
        md.variables[variable].dimensions.push(dimension);
    }
    for (output, dependencies) in outputs {
        let index = md.structure_index(&output)?;
        let dependencies = match dependencies {
            None => None,
            Some(list) => Some(list.iter().map(|d| md.structure_index(d)).collect::<Result<Vec<_>>>()?),
        };
        md.variables[index - 1].dependencies = Some(dependencies);
    }
    Ok(md)
}

/// An XML element's attributes, entities resolved.
pub fn attributes_of(element: &BytesStart) -> Result<Attributes> {
    element
        .attributes()
        .map(|attribute| {
            let attribute = attribute.map_err(|e| e.to_string())?;
            let value = attribute.normalized_value(XmlVersion::Implicit1_0).map_err(|e| e.to_string())?;
            Ok((attribute.key.as_ref().to_string(), value.into_owned()))
        })
        .collect()
}
