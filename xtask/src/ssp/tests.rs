//! The SSD of both systems read back with an XML parser, the connection checks, and the packages.

use super::ssd::{system_structure, NAMESPACES};
use super::*;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::Write as _;

use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};
use zip::write::SimpleFileOptions;
use zip::ZipWriter;

fn variables(list: &[(&str, &str, &str)]) -> Vec<Variable> {
    list.iter()
        .map(|&(name, causality, kind)| Variable {
            name: name.to_string(),
            causality: causality.to_string(),
            kind: kind.to_string(),
        })
        .collect()
}

fn vehicle() -> Vec<Variable> {
    let mut list = vec![];
    for name in ["z0l", "z0r", "dz0l", "dz0r", "Fa_l", "Fa_r"] {
        list.push((name, "input", "Real"));
    }
    for name in ["zv", "zv_dot", "theta_v", "theta_v_dot", "za_ddot"] {
        list.push((name, "output", "Real"));
    }
    list.push(("c", "parameter", "Real"));
    variables(&list)
}

fn road() -> Vec<Variable> {
    variables(&[
        ("z0l", "output", "Real"),
        ("z0r", "output", "Real"),
        ("dz0l", "output", "Real"),
        ("dz0r", "output", "Real"),
        ("road", "parameter", "Integer"),
        ("V", "parameter", "Real"),
    ])
}

fn skyhook() -> Vec<Variable> {
    variables(&[
        ("zv_dot", "input", "Real"),
        ("theta_v_dot", "input", "Real"),
        ("Fa_l", "output", "Real"),
        ("Fa_r", "output", "Real"),
        ("c_sky", "parameter", "Real"),
    ])
}

/// Each component's stand-in variables, by its FMU.
fn described(system: &System) -> Vec<(&Component, Vec<Variable>)> {
    system
        .components
        .iter()
        .map(|c| {
            let variables = match c.fmu.model_identifier {
                "HalfVehicleRoll" => vehicle(),
                "RoadProfile" => road(),
                "Skyhook" => skyhook(),
                other => panic!("{other} has no stand-in variables here: add them for its systems' tests"),
            };
            (c, variables)
        })
        .collect()
}

fn ssd_of(system: &System, components: &[(&Component, Vec<Variable>)]) -> Result<String> {
    let borrowed: Vec<(&Component, &[Variable])> = components.iter().map(|(c, v)| (*c, v.as_slice())).collect();
    system_structure(system, &borrowed)
}

/// (name, kind, type element) per connector of a component.
type Connectors = Vec<(String, String, String)>;

/// What the SSD says, read back with an XML parser.
#[derive(Default)]
struct Parsed {
    root: BTreeMap<String, String>,
    /// component name -> (source, connectors)
    components: BTreeMap<String, (String, Connectors)>,
    connections: Vec<[String; 4]>,
    experiment: BTreeMap<String, String>,
    base_step_size: Option<String>,
    /// The element path of each element, outermost first, for the annotations' places.
    paths: Vec<(Vec<String>, BTreeMap<String, String>)>,
}

fn parse(ssd: &str) -> Parsed {
    let mut reader = Reader::from_str(ssd);
    let mut parsed = Parsed::default();
    let (mut component, mut connector): (Option<String>, Option<(String, String)>) = (None, None);
    let mut path: Vec<String> = Vec::new();
    loop {
        let event = reader.read_event().expect("the SSD is well-formed XML");
        let (element, empty) = match &event {
            Event::Start(element) => (element, false),
            Event::Empty(element) => (element, true),
            Event::End(end) => {
                assert_eq!(path.pop().as_deref(), Some(end.name().as_ref()));
                if end.name().as_ref() == "ssd:Component" {
                    component = None;
                }
                continue;
            }
            Event::Eof => {
                assert!(path.is_empty(), "unclosed {path:?}");
                return parsed;
            }
            _ => continue,
        };
        let name = element.name().as_ref().to_string();
        let attributes: BTreeMap<String, String> = element
            .attributes()
            .map(|a| {
                let a = a.expect("a well-formed attribute");
                let value = a.normalized_value(XmlVersion::Implicit1_0).expect("a well-formed value");
                (a.key.as_ref().to_string(), value.into_owned())
            })
            .collect();
        path.push(name.clone());
        parsed.paths.push((path.clone(), attributes.clone()));
        match name.as_str() {
            "ssd:SystemStructureDescription" => parsed.root = attributes,
            "ssd:Component" => {
                let name = attributes["name"].clone();
                parsed.components.insert(name.clone(), (attributes["source"].clone(), vec![]));
                component = Some(name);
            }
            "ssd:Connector" => connector = Some((attributes["name"].clone(), attributes["kind"].clone())),
            kind @ ("ssc:Real" | "ssc:Integer") => {
                let (name, causality) = connector.take().expect("a type inside a connector");
                let owner = component.as_ref().expect("a connector inside a component");
                parsed.components.get_mut(owner).unwrap().1.push((name, causality, kind.to_string()));
            }
            "ssd:Connection" => parsed.connections.push(
                ["startElement", "startConnector", "endElement", "endConnector"].map(|key| attributes[key].clone()),
            ),
            "ssd:DefaultExperiment" => parsed.experiment = attributes,
            "osp:FixedStepAlgorithm" => parsed.base_step_size = Some(attributes["baseStepSize"].clone()),
            _ => {}
        }
        if empty {
            path.pop();
        }
    }
}

fn connectors<'a>(parsed: &'a Parsed, component: &str, kind: &str) -> Vec<&'a str> {
    parsed.components[component].1.iter().filter(|(_, k, _)| k == kind).map(|(n, _, _)| n.as_str()).collect()
}

#[test]
fn the_road_system_connects_every_road_output_to_a_declared_vehicle_input() {
    let ssd = ssd_of(&ON_ROAD, &described(&ON_ROAD)).unwrap();
    let parsed = parse(&ssd);
    assert_eq!(parsed.root["name"], "HalfVehicleOnRoad");
    assert_eq!(parsed.root["version"], "1.0");
    for (prefix, uri) in NAMESPACES {
        assert_eq!(parsed.root[&format!("xmlns:{prefix}")], uri);
    }
    assert_eq!(parsed.components.keys().collect::<Vec<_>>(), ["road", "vehicle"]);
    assert_eq!(parsed.components["road"].0, "resources/RoadProfile.fmu");
    assert_eq!(parsed.components["vehicle"].0, "resources/HalfVehicleRoll.fmu");
    for [from, from_connector, to, to_connector] in &parsed.connections {
        assert!(connectors(&parsed, from, "output").contains(&from_connector.as_str()), "{from}.{from_connector}");
        assert!(connectors(&parsed, to, "input").contains(&to_connector.as_str()), "{to}.{to_connector}");
    }
    let expected: Vec<[String; 4]> =
        ["z0l", "z0r", "dz0l", "dz0r"].map(|n| ["road", n, "vehicle", n].map(String::from)).to_vec();
    assert_eq!(parsed.connections, expected);
    // Every input connector has its connection (FMPy needs that); the actuators are no connectors.
    assert_eq!(connectors(&parsed, "vehicle", "input"), ["z0l", "z0r", "dz0l", "dz0r"]);
    assert!(!ssd.contains(r#"name="Fa_l""#) && !ssd.contains(r#"name="c""#));
    assert!(ssd.contains("The vehicle's inputs Fa_l, Fa_r are not connected"), "{ssd}");
    // Every Real output is a connector, so FMPy records it.
    assert_eq!(connectors(&parsed, "vehicle", "output"), ["zv", "zv_dot", "theta_v", "theta_v_dot", "za_ddot"]);
    assert_eq!(parsed.experiment["startTime"], "0");
    assert_eq!(parsed.experiment["stopTime"], "5");
    assert_eq!(parsed.base_step_size.as_deref(), Some("0.001"));
}

#[test]
fn the_skyhook_system_closes_the_loop_through_the_controller() {
    let ssd = ssd_of(&ON_ROAD_SKYHOOK, &described(&ON_ROAD_SKYHOOK)).unwrap();
    let parsed = parse(&ssd);
    assert_eq!(parsed.root["name"], "HalfVehicleOnRoadSkyhook");
    assert_eq!(parsed.components.keys().collect::<Vec<_>>(), ["road", "skyhook", "vehicle"]);
    assert_eq!(parsed.components["skyhook"].0, "resources/Skyhook.fmu");
    let ends = |from: &str, to: &str| -> Vec<(String, String)> {
        parsed
            .connections
            .iter()
            .filter(|[a, _, b, _]| a == from && b == to)
            .map(|[_, x, _, y]| (x.clone(), y.clone()))
            .collect()
    };
    let same = |names: &[&str]| names.iter().map(|n| (n.to_string(), n.to_string())).collect::<Vec<_>>();
    assert_eq!(ends("road", "vehicle"), same(&["z0l", "z0r", "dz0l", "dz0r"]));
    assert_eq!(ends("vehicle", "skyhook"), same(&["zv_dot", "theta_v_dot"]));
    assert_eq!(ends("skyhook", "vehicle"), same(&["Fa_l", "Fa_r"]));
    assert_eq!(connectors(&parsed, "vehicle", "input"), ["z0l", "z0r", "dz0l", "dz0r", "Fa_l", "Fa_r"]);
    assert_eq!(connectors(&parsed, "skyhook", "input"), ["zv_dot", "theta_v_dot"]);
    assert!(!ssd.contains("not connected"), "every input is connected:\n{ssd}");
}

/// OMSimulator imports a system only with its annotation: the first `ssc:Annotation` of the
/// system's `ssd:Annotations`, of type org.openmodelica, holding `oms:Annotations` /
/// `oms:SimulationInformation` / `oms:FixedStepMaster` with the solver `oms-ma` and the step.
#[test]
fn both_systems_carry_omsimulators_annotation_with_the_fixed_step() {
    for system in SYSTEMS {
        let parsed = parse(&ssd_of(system, &described(system)).unwrap());
        let under = |path: &[&str]| -> Vec<&BTreeMap<String, String>> {
            parsed
                .paths
                .iter()
                .filter(|(p, _)| p.iter().map(String::as_str).eq(path.iter().copied()))
                .map(|(_, a)| a)
                .collect()
        };
        let system_annotations = ["ssd:SystemStructureDescription", "ssd:System", "ssd:Annotations", "ssc:Annotation"];
        let annotations = under(&system_annotations);
        assert_eq!(annotations.len(), 1, "{}", system.name);
        assert_eq!(annotations[0]["type"], "org.openmodelica");
        let master =
            [&system_annotations[..], &["oms:Annotations", "oms:SimulationInformation", "oms:FixedStepMaster"]]
                .concat();
        let masters = under(&master);
        assert_eq!(masters.len(), 1, "{}", system.name);
        assert_eq!(masters[0]["description"], "oms-ma");
        assert_eq!(masters[0]["stepSize"].parse::<f64>(), Ok(1e-3));
        // Every prefix used is declared, so namespace-aware readers (FMPy's, libcosim's) accept it.
        for (path, _) in &parsed.paths {
            let element = path.last().unwrap();
            let prefix = element.split_once(':').map(|(p, _)| p).expect("every element is prefixed");
            assert!(NAMESPACES.iter().any(|(p, _)| *p == prefix), "{element}");
        }
    }
}

#[test]
fn a_connection_must_join_a_real_output_to_a_real_input() {
    let mut components = described(&ON_ROAD);
    components[0].1.retain(|v| v.name != "dz0r");
    let error = ssd_of(&ON_ROAD, &components).unwrap_err();
    assert!(error.contains("road") && error.contains("`dz0r`"), "{error}");

    let mut components = described(&ON_ROAD);
    components[0].1[0].kind = "Integer".to_string();
    let error = ssd_of(&ON_ROAD, &components).unwrap_err();
    assert!(error.contains("`z0l` is a Integer output"), "{error}");

    let mut components = described(&ON_ROAD_SKYHOOK);
    components[2].1[2].causality = "input".to_string(); // the controller's Fa_l
    let error = ssd_of(&ON_ROAD_SKYHOOK, &components).unwrap_err();
    assert!(error.contains("skyhook") && error.contains("`Fa_l`") && error.contains("Real output"), "{error}");
}

#[test]
fn model_variables_are_read_with_their_causality_and_type() {
    let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <!-- 1 <ScalarVariable name="commented out"/> -->
    <ScalarVariable name="x" valueReference="1" causality="output" description="x &gt; 0, a > b"><Real/></ScalarVariable>
    <ScalarVariable name="road" valueReference="101" causality="parameter"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="2"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;
    let found: Vec<_> =
        parse_model_variables(xml).unwrap().into_iter().map(|v| (v.name, v.causality, v.kind)).collect();
    let expected = [("x", "output", "Real"), ("road", "parameter", "Integer"), ("s", "local", "Real")]
        .map(|(n, c, k)| (n.to_string(), c.to_string(), k.to_string()));
    assert_eq!(found, expected);

    let model_exchange_only = xml.replace(r#"<CoSimulation modelIdentifier="m"/>"#, "");
    assert!(parse_model_variables(&model_exchange_only).unwrap_err().contains("Co-Simulation"));
    assert!(parse_model_variables(&xml.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#)).is_err());
}

/// A folder of its own for a test, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let path = std::env::temp_dir().join(format!("xtask-ssp-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A stand-in FMU: a zip with a modelDescription.xml that declares `variables`.
fn fake_fmu(path: &Path, variables: &[Variable]) {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n\
         <CoSimulation modelIdentifier=\"m\"/>\n<ModelVariables>\n",
    );
    for (i, v) in variables.iter().enumerate() {
        let _ = writeln!(
            xml,
            r#"<ScalarVariable name="{}" valueReference="{i}" causality="{}"><{}/></ScalarVariable>"#,
            v.name, v.causality, v.kind
        );
    }
    xml.push_str("</ModelVariables>\n</fmiModelDescription>\n");
    let mut zip = ZipWriter::new(File::create(path).unwrap());
    zip.start_file("modelDescription.xml", SimpleFileOptions::default()).unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.finish().unwrap();
}

/// The stand-in FMUs of `system`'s components, written into `dir`.
fn fake_fmus(system: &System, dir: &Path) -> Vec<PathBuf> {
    described(system)
        .into_iter()
        .map(|(component, variables)| {
            let path = dir.join(format!("{}.fmu", component.name));
            fake_fmu(&path, &variables);
            path
        })
        .collect()
}

#[test]
fn the_package_holds_the_ssd_and_every_fmu_and_is_reproducible() {
    let dir = TempDir::new("package");
    let fmus = fake_fmus(&ON_ROAD_SKYHOOK, &dir.0);
    let sources: Vec<&Path> = fmus.iter().map(PathBuf::as_path).collect();
    let (first, second) = (dir.0.join("a/first.ssp"), dir.0.join("second.ssp"));
    write(&ON_ROAD_SKYHOOK, &sources, &first).unwrap();
    write(&ON_ROAD_SKYHOOK, &sources, &second).unwrap();
    let bytes = std::fs::read(&first).unwrap();
    assert_eq!(bytes, std::fs::read(&second).unwrap(), "the same inputs give the same bytes");
    assert!(!first.with_extension("ssp.partial").exists());

    let mut archive = ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    assert_eq!(archive.len(), 4);
    let mut expected = vec![(
        "SystemStructure.ssd".to_string(),
        ssd_of(&ON_ROAD_SKYHOOK, &described(&ON_ROAD_SKYHOOK)).unwrap().into_bytes(),
    )];
    for (component, path) in ON_ROAD_SKYHOOK.components.iter().zip(&fmus) {
        expected.push((source(component), std::fs::read(path).unwrap()));
    }
    for (index, (name, content)) in expected.iter().enumerate() {
        let mut entry = archive.by_index(index).unwrap();
        assert_eq!(entry.name().unwrap(), name.as_str());
        assert_eq!(entry.unix_mode(), Some(0o100644), "{name}");
        let mut read = vec![];
        entry.read_to_end(&mut read).unwrap();
        assert_eq!(&read, content, "{name}");
    }
}

#[test]
fn a_missing_fmu_or_a_bad_interface_writes_nothing() {
    let dir = TempDir::new("refuse");
    let fmus = fake_fmus(&ON_ROAD, &dir.0);
    let ssp = dir.0.join("x.ssp");
    let missing = dir.0.join("missing.fmu");
    let error = write(&ON_ROAD, &[&missing, &fmus[1]], &ssp).unwrap_err();
    assert!(error.contains("missing.fmu"), "{error}");
    // The vehicle in the road's place: its z0l is an input, not an output.
    let error = write(&ON_ROAD, &[&fmus[1], &fmus[1]], &ssp).unwrap_err();
    assert!(error.contains("`z0l`"), "{error}");
    assert!(!ssp.exists() && !ssp.with_extension("ssp.partial").exists());
}
