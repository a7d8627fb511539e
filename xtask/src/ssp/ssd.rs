//! The text of `SystemStructure.ssd` for a [`System`], and the model variables it is checked
//! against.
//!
//! What the SSD holds, and why:
//! - every component with its connectors: the inputs that are connected and every Real output.
//!   Unconnected inputs (the vehicle's actuator forces when no controller drives them) are no
//!   connectors at all, so they keep their start values: FMPy 0.3.32 expects every input connector
//!   to have a connection. Every Real output is one, because FMPy's SSP simulation records
//!   connectors only.
//! - the connections, each checked first: a Real output of its start component to a Real input of
//!   its end component.
//! - on the system, the annotation OMSimulator needs to import it (type `org.openmodelica`,
//!   `oms:SimulationInformation` with a fixed-step master `oms-ma` and the step); without one its
//!   importer finds no system type and refuses the file. OMSimulator reads the first
//!   `ssc:Annotation` of the system's `ssd:Annotations`, with the prefix `oms:` spelled out.
//! - the default experiment, 0 to 5 s, with the OSP annotation from which libcosim takes its 1 ms
//!   fixed step (libcosimpy 0.0.6's `from_ssp_file` without a step size crashes on an SSD without
//!   it). FMPy 0.3.32 ignores the default experiment, so its callers pass the same times
//!   (tests/python/test_ssp.py checks that the SSD says 0 to 5 s at 1 ms).

use std::fmt::Write as _;

use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};

use super::{Component, System};
use crate::workspace::{escape, Result};

/// The default experiment, in seconds.
pub const START_TIME: f64 = 0.0;
pub const STOP_TIME: f64 = 5.0;
pub const STEP_SIZE: f64 = 1e-3;

pub const NAMESPACES: [(&str, &str); 4] = [
    ("ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
    ("ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
    // libcosim's SSD parser matches the prefixes `ssd:`, `ssc:` and `osp:` literally, OMSimulator's
    // `oms:` (its own schema's address).
    ("osp", "http://opensimulationplatform.com/SSP/OSPAnnotations"),
    ("oms", "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"),
];

/// A scalar variable of a model description, as far as the SSD needs it.
#[derive(Debug)]
pub struct Variable {
    pub name: String,
    pub causality: String,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub kind: String,
}

impl Variable {
    fn is(&self, causality: &str, kind: &str) -> bool {
        self.causality == causality && self.kind == kind
    }
}

pub fn parse_model_variables(xml: &str) -> Result<Vec<Variable>> {
    let mut reader = Reader::from_str(xml);
    let (mut variables, mut pending, mut co_simulation) = (Vec::new(), None, false);
    loop {
        let event = reader.read_event().map_err(|e| e.to_string())?;
        let element = match &event {
            Event::Start(element) | Event::Empty(element) => element,
            Event::Eof => break,
            _ => continue,
        };
        let attribute = |key: &str| -> Result<Option<String>> {
            let found = element.try_get_attribute(key).map_err(|e| e.to_string())?;
            found
                .map(|a| a.normalized_value(XmlVersion::Implicit1_0).map(|v| v.into_owned()))
                .transpose()
                .map_err(|e| e.to_string())
        };
        match element.name().as_ref() {
            "fmiModelDescription" => {
                let version = attribute("fmiVersion")?;
                if version.as_deref() != Some("2.0") {
                    return Err(format!("fmiVersion is {version:?}, not 2.0"));
                }
            }
            "CoSimulation" => co_simulation = true,
            "ScalarVariable" => {
                let name = attribute("name")?.ok_or("a ScalarVariable has no name")?;
                pending = Some((name, attribute("causality")?.unwrap_or_else(|| "local".to_string())));
            }
            kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                if let Some((name, causality)) = pending.take() {
                    variables.push(Variable { name, causality, kind: kind.to_string() });
                }
            }
            _ => {}
        }
    }
    if !co_simulation {
        return Err("the FMU does not support Co-Simulation".to_string());
    }
    Ok(variables)
}

/// The text of SystemStructure.ssd for `system`, whose components' model variables are
/// `components` (in the system's order), once every connection is checked against them.
pub fn system_structure(system: &System, components: &[(&Component, &[Variable])]) -> Result<String> {
    let variables_of = |name: &str| {
        components.iter().find(|(c, _)| c.name == name).map(|(_, v)| *v).ok_or_else(|| format!("no component `{name}`"))
    };
    for connection in system.connections {
        for ((component, name), causality) in [(connection.from, "output"), (connection.to, "input")] {
            let fmu = format!("the {component} FMU");
            match variables_of(component)?.iter().find(|v| v.name == name) {
                Some(v) if v.is(causality, "Real") => {}
                Some(v) => {
                    return Err(format!("{fmu}'s `{name}` is a {} {}, not a Real {causality}", v.kind, v.causality))
                }
                None => return Err(format!("{fmu} has no variable `{name}` (a Real {causality} for the SSP)")),
            }
        }
    }
    let connected = |component: &str, name: &str| system.connections.iter().any(|c| c.to == (component, name));

    let mut ssd = String::new();
    let _ = writeln!(ssd, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    // XML comments cannot hold "--": the names here are identifiers.
    let _ = writeln!(ssd, "<!-- Written by `cargo xtask ssp`: the system {}.", system.name);
    for (component, variables) in components {
        let unconnected: Vec<&str> = variables
            .iter()
            .filter(|v| v.causality == "input" && !connected(component.name, &v.name))
            .map(|v| v.name.as_str())
            .collect();
        if !unconnected.is_empty() {
            let _ = writeln!(
                ssd,
                "     The {}'s inputs {} are not connected and keep their start values.",
                component.name,
                unconnected.join(", ")
            );
        }
    }
    let _ = writeln!(ssd, "-->");
    let _ = write!(ssd, "<ssd:SystemStructureDescription");
    for (prefix, uri) in NAMESPACES {
        let _ = write!(ssd, r#" xmlns:{prefix}="{uri}""#);
    }
    let name = escape(system.name);
    let _ = writeln!(ssd, r#" version="1.0" name="{name}">"#);
    let _ = writeln!(ssd, r#"  <ssd:System name="{name}">"#);
    let _ = writeln!(ssd, "    <ssd:Elements>");
    for (component, variables) in components {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="{}">"#,
            escape(component.name),
            escape(&super::source(component))
        );
        let _ = writeln!(ssd, "        <ssd:Connectors>");
        let inputs = variables.iter().filter(|v| v.is("input", "Real") && connected(component.name, &v.name));
        let outputs = variables.iter().filter(|v| v.is("output", "Real"));
        for v in inputs.chain(outputs) {
            let _ = writeln!(
                ssd,
                r#"          <ssd:Connector name="{}" kind="{}"><ssc:Real/></ssd:Connector>"#,
                escape(&v.name),
                v.causality
            );
        }
        let _ = writeln!(ssd, "        </ssd:Connectors>");
        let _ = writeln!(ssd, "      </ssd:Component>");
    }
    let _ = writeln!(ssd, "    </ssd:Elements>");
    let _ = writeln!(ssd, "    <ssd:Connections>");
    for c in system.connections {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
            escape(c.from.0),
            escape(c.from.1),
            escape(c.to.0),
            escape(c.to.1)
        );
    }
    let _ = writeln!(ssd, "    </ssd:Connections>");
    let _ = writeln!(ssd, "    <ssd:Annotations>");
    let _ = writeln!(ssd, r#"      <ssc:Annotation type="org.openmodelica">"#);
    let _ = writeln!(ssd, "        <oms:Annotations>");
    let _ = writeln!(ssd, "          <oms:SimulationInformation>");
    let _ = writeln!(
        ssd,
        r#"            <oms:FixedStepMaster description="oms-ma" stepSize="{STEP_SIZE}" absoluteTolerance="1e-6" relativeTolerance="1e-6"/>"#
    );
    let _ = writeln!(ssd, "          </oms:SimulationInformation>");
    let _ = writeln!(ssd, "        </oms:Annotations>");
    let _ = writeln!(ssd, "      </ssc:Annotation>");
    let _ = writeln!(ssd, "    </ssd:Annotations>");
    let _ = writeln!(ssd, "  </ssd:System>");
    let _ = writeln!(ssd, r#"  <ssd:DefaultExperiment startTime="{START_TIME}" stopTime="{STOP_TIME}">"#);
    let _ = writeln!(ssd, "    <ssd:Annotations>");
    let _ = writeln!(ssd, r#"      <ssc:Annotation type="com.opensimulationplatform">"#);
    let _ =
        writeln!(ssd, r#"        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{STEP_SIZE}"/></osp:Algorithm>"#);
    let _ = writeln!(ssd, "      </ssc:Annotation>");
    let _ = writeln!(ssd, "    </ssd:Annotations>");
    let _ = writeln!(ssd, "  </ssd:DefaultExperiment>");
    let _ = writeln!(ssd, "</ssd:SystemStructureDescription>");
    Ok(ssd)
}
