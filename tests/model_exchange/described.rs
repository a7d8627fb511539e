//! What the packaged model description declares, read once: the value references, the nominals,
//! Model Exchange's state vector and the ModelStructure.

use std::collections::HashMap;
use std::sync::OnceLock;

use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;
use halfvehicleroll::variables::GUID;

use crate::common::{self, physics};

/// The packaged modelDescription.xml, as far as these tests need it.
pub struct Described {
    pub vrs: HashMap<String, u32>,
    /// The `nominal` attribute of each Real variable that has one.
    pub nominals: HashMap<String, f64>,
    /// Model Exchange's state vector: the variables ModelStructure/Derivatives lists the
    /// derivatives of (their `derivative` attributes), in that order.
    pub me_states: Vec<String>,
    /// ModelStructure/Outputs and ModelStructure/Derivatives: each unknown and its dependencies,
    /// by name (for a derivative, the name of the derivative).
    pub output_dependencies: Vec<(String, Vec<String>)>,
    pub derivative_dependencies: Vec<(String, Vec<String>)>,
    pub event_indicators: usize,
}

pub fn described() -> &'static Described {
    static DESCRIBED: OnceLock<Described> = OnceLock::new();
    DESCRIBED.get_or_init(|| {
        let import = common::import_packaged();
        let md = import.model_description();
        assert_eq!(md.guid, GUID, "the packaged FMU is the library linked here");
        let variables = &md.model_variables.variables;
        let name = |index: u32| variables[index as usize - 1].name.clone();
        let unknowns = |list: &[fmi::fmi2::schema::Fmi2VariableDependency]| -> Vec<(String, Vec<String>)> {
            list.iter().map(|u| (name(u.index), u.dependencies.iter().map(|d| name(*d)).collect())).collect()
        };
        let me_states = md
            .model_structure
            .derivatives
            .unknowns
            .iter()
            .map(|u| match &variables[u.index as usize - 1].elem {
                ScalarVariableElement::Real(real) => name(real.derivative.expect("a derivative names its state")),
                other => panic!("a derivative that is not Real: {other:?}"),
            })
            .collect();
        let xml = std::fs::read_to_string(import.archive_path().join("modelDescription.xml")).unwrap();
        Described {
            vrs: variables.iter().map(|v| (v.name.clone(), v.value_reference)).collect(),
            nominals: real_nominals(&xml),
            me_states,
            output_dependencies: unknowns(&md.model_structure.outputs.unknowns),
            derivative_dependencies: unknowns(&md.model_structure.derivatives.unknowns),
            event_indicators: md.number_of_event_indicators.unwrap_or(0) as usize,
        }
    })
}

/// The `nominal` of each `<ScalarVariable name="…">` whose `<Real …>` has one (the `fmi` crate's
/// schema does not read that attribute), by a plain scan of the XML.
fn real_nominals(xml: &str) -> HashMap<String, f64> {
    let attribute = |tag: &str, key: &str| -> Option<String> {
        let start = tag.find(&format!(" {key}=\"")).or_else(|| tag.find(&format!("\n{key}=\"")))? + key.len() + 3;
        Some(tag[start..start + tag[start..].find('"')?].to_string())
    };
    let mut nominals = HashMap::new();
    let blocks: Vec<&str> = xml.split("<ScalarVariable").skip(1).collect();
    assert!(blocks.len() > 40, "the vehicle's variables in the XML");
    for block in blocks {
        let block = &block[..block.find("</ScalarVariable>").expect("a closed ScalarVariable")];
        let name = attribute(block, "name").expect("a named variable");
        if let Some(real) = block.find("<Real").map(|at| &block[at..]) {
            let tag = &real[..real.find('>').unwrap()];
            if let Some(nominal) = attribute(tag, "nominal") {
                nominals.insert(name, nominal.parse().unwrap());
            }
        }
    }
    nominals
}

pub fn vr(name: &str) -> u32 {
    *described().vrs.get(name).unwrap_or_else(|| panic!("no variable {name}"))
}

pub fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

/// Whether a state of Model Exchange's vector is the vehicle's (else comfort's).
pub fn is_vehicle_state(name: &str) -> bool {
    physics::STATES.contains(&name)
}

/// x in docs/model.md's order to Model Exchange's state vector (the comfort states at rest, 0),
/// and back.
pub fn to_me(x: &[f64; 8]) -> Vec<f64> {
    let state = |s: &String| if is_vehicle_state(s) { x[physics::state_index(s)] } else { 0.0 };
    described().me_states.iter().map(state).collect()
}

pub fn from_me(values: &[f64]) -> [f64; 8] {
    let mut x = [f64::NAN; 8];
    for (state, value) in described().me_states.iter().zip(values) {
        if is_vehicle_state(state) {
            x[physics::state_index(state)] = *value;
        }
    }
    x
}
