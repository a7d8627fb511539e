//! `cargo xtask ssp`: the SSP 1.0 package `target/ssp/HalfVehicleOnRoad.ssp`, in which the road FMU
//! (`RoadProfile.fmu`) drives the vehicle FMU (`HalfVehicleRoll.fmu`).
//!
//! The package is a zip of `SystemStructure.ssd` and the two FMUs under `resources/`. The system
//! `HalfVehicleOnRoad` has the components `road` and `vehicle`, and connects the road's outputs
//! `z0l`, `z0r`, `dz0l`, `dz0r` to the vehicle's inputs of the same names (`CONNECTIONS`). The
//! vehicle's other inputs (the actuator forces `Fa_l`, `Fa_r`) are not connectors at all, so they
//! keep their start values (0): FMPy 0.3.32 expects every input connector to have a connection.
//! Every Real output of the vehicle is a connector, because FMPy's SSP simulation records connectors
//! only. The default experiment runs 0 to 5 s; its OSP annotation gives libcosim the 1 ms
//! fixed-step algorithm (unless its caller gives a step size, libcosim takes it from there only:
//! libcosimpy 0.0.6's `from_ssp_file` without a step size crashes on an SSD without the annotation).
//! FMPy 0.3.32 ignores the default experiment, so its caller passes the same times
//! (tests/python/test_ssp.py checks that the SSD says 0 to 5 s at 1 ms).
//!
//! [`write`] checks each connection against the two model descriptions (a Real output of the road,
//! a Real input of the vehicle) before it writes anything, and writes reproducibly: fixed entry
//! order, timestamps and permissions, through a `.partial` file renamed into place.

use std::fmt::Write as _;
use std::io::Read;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};
use zip::{CompressionMethod, ZipArchive};

use crate::workspace::{read, workspace_root, write_zip, Result};
use crate::{fmus, packaging};

/// The system's name, also the package's file stem.
const SYSTEM: &str = "HalfVehicleOnRoad";

/// A component of the system: its name in the SSD and its FMU's path in the package.
struct Component {
    name: &'static str,
    source: &'static str,
}

const ROAD: Component = Component { name: "road", source: "resources/RoadProfile.fmu" };
const VEHICLE: Component = Component { name: "vehicle", source: "resources/HalfVehicleRoll.fmu" };

/// (output of the road, input of the vehicle) per connection.
const CONNECTIONS: [(&str, &str); 4] = [("z0l", "z0l"), ("z0r", "z0r"), ("dz0l", "dz0l"), ("dz0r", "dz0r")];

/// The default experiment, in seconds.
const START_TIME: f64 = 0.0;
const STOP_TIME: f64 = 5.0;
const STEP_SIZE: f64 = 1e-3;

const NAMESPACES: [(&str, &str); 3] = [
    ("ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
    ("ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
    // libcosim's SSD parser matches the prefixes `ssd:`, `ssc:` and `osp:` literally.
    ("osp", "http://opensimulationplatform.com/SSP/OSPAnnotations"),
];

/// `cargo xtask ssp`: packages both FMUs, then the system; returns the package's path.
pub fn build() -> Result<PathBuf> {
    write_default(&packaging::build_all()?)
}

/// Writes `target/ssp/HalfVehicleOnRoad.ssp` from the packaged FMUs; returns its path.
pub fn write_default(fmus: &packaging::AllPackaged) -> Result<PathBuf> {
    let ssp = workspace_root().join("target/ssp").join(format!("{SYSTEM}.ssp"));
    write(&fmus.of(&fmus::VEHICLE).path, &fmus.of(&fmus::ROAD).path, &ssp)?;
    Ok(ssp)
}

/// Writes the SSP package `ssp` from the vehicle and road FMUs.
pub fn write(vehicle_fmu: &Path, road_fmu: &Path, ssp: &Path) -> Result {
    let vehicle_bytes = read(vehicle_fmu)?;
    let road_bytes = read(road_fmu)?;
    let vehicle = model_variables(&vehicle_bytes).map_err(|e| format!("{}: {e}", vehicle_fmu.display()))?;
    let road = model_variables(&road_bytes).map_err(|e| format!("{}: {e}", road_fmu.display()))?;
    let ssd = system_structure(&vehicle, &road)?;
    let entries = [
        ("SystemStructure.ssd", ssd.as_bytes(), CompressionMethod::Deflated),
        // FMUs are zips already: stored as they are.
        (VEHICLE.source, &vehicle_bytes, CompressionMethod::Stored),
        (ROAD.source, &road_bytes, CompressionMethod::Stored),
    ];
    write_zip(ssp, &entries, "SSP")
}

/// A scalar variable of a model description, as far as the SSD needs it.
#[derive(Debug)]
struct Variable {
    name: String,
    causality: String,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    kind: String,
}

impl Variable {
    fn is(&self, causality: &str, kind: &str) -> bool {
        self.causality == causality && self.kind == kind
    }
}

/// The scalar variables of the FMU (zip bytes) `fmu`, in modelDescription.xml order.
fn model_variables(fmu: &[u8]) -> Result<Vec<Variable>> {
    let mut archive = ZipArchive::new(std::io::Cursor::new(fmu)).map_err(|e| format!("not an FMU (zip): {e}"))?;
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .map_err(|e| format!("modelDescription.xml: {e}"))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("modelDescription.xml: {e}"))?;
    parse_model_variables(&xml).map_err(|e| format!("modelDescription.xml: {e}"))
}

fn parse_model_variables(xml: &str) -> Result<Vec<Variable>> {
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

/// The text of SystemStructure.ssd, once every connection is checked against the model variables.
fn system_structure(vehicle: &[Variable], road: &[Variable]) -> Result<String> {
    let find = |variables: &[Variable], fmu: &str, name: &str, causality: &str| -> Result {
        match variables.iter().find(|v| v.name == name) {
            Some(v) if v.is(causality, "Real") => Ok(()),
            Some(v) => Err(format!("{fmu}'s `{name}` is a {} {}, not a Real {causality}", v.kind, v.causality)),
            None => Err(format!("{fmu} has no variable `{name}` (a Real {causality} for the SSP)")),
        }
    };
    for (from, to) in CONNECTIONS {
        find(road, "the road FMU", from, "output")?;
        find(vehicle, "the vehicle FMU", to, "input")?;
    }
    let road_connectors: Vec<(&str, &str)> = CONNECTIONS.iter().map(|&(from, _)| (from, "output")).collect();
    let vehicle_connectors: Vec<(&str, &str)> = CONNECTIONS
        .iter()
        .map(|&(_, to)| (to, "input"))
        .chain(vehicle.iter().filter(|v| v.is("output", "Real")).map(|v| (v.name.as_str(), "output")))
        .collect();
    let unconnected: Vec<&str> = vehicle
        .iter()
        .filter(|v| v.causality == "input" && !CONNECTIONS.iter().any(|&(_, to)| to == v.name))
        .map(|v| v.name.as_str())
        .collect();

    let mut ssd = String::new();
    let _ = writeln!(ssd, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(ssd, "<!-- Written by `cargo xtask ssp`: the road FMU's outputs drive the vehicle FMU's inputs.");
    if !unconnected.is_empty() {
        let _ = writeln!(
            ssd,
            "     The vehicle's inputs {} are not connected and keep their start values.",
            unconnected.join(", ")
        );
    }
    let _ = writeln!(ssd, "-->");
    let _ = write!(ssd, "<ssd:SystemStructureDescription");
    for (prefix, uri) in NAMESPACES {
        let _ = write!(ssd, r#" xmlns:{prefix}="{uri}""#);
    }
    let _ = writeln!(ssd, r#" version="1.0" name="{SYSTEM}">"#);
    let _ = writeln!(ssd, r#"  <ssd:System name="{SYSTEM}">"#);
    let _ = writeln!(ssd, "    <ssd:Elements>");
    for (component, connectors) in [(&ROAD, road_connectors), (&VEHICLE, vehicle_connectors)] {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="{}">"#,
            component.name, component.source
        );
        let _ = writeln!(ssd, "        <ssd:Connectors>");
        for (name, kind) in connectors {
            let _ = writeln!(
                ssd,
                r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:Real/></ssd:Connector>"#,
                escape(name)
            );
        }
        let _ = writeln!(ssd, "        </ssd:Connectors>");
        let _ = writeln!(ssd, "      </ssd:Component>");
    }
    let _ = writeln!(ssd, "    </ssd:Elements>");
    let _ = writeln!(ssd, "    <ssd:Connections>");
    for (from, to) in CONNECTIONS {
        let _ = writeln!(
            ssd,
            r#"      <ssd:Connection startElement="{}" startConnector="{from}" endElement="{}" endConnector="{to}"/>"#,
            ROAD.name, VEHICLE.name
        );
    }
    let _ = writeln!(ssd, "    </ssd:Connections>");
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

/// `text` as XML attribute content.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::collections::BTreeMap;
    use std::fs::File;
    use std::io::Write;
    use std::path::PathBuf;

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
        for name in ["zv", "zv_dot", "theta_v", "za_ddot"] {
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

    /// (name, kind, type element) per connector of a component.
    type Connectors = Vec<(String, String, String)>;

    /// What the SSD says, read back with an XML parser.
    #[derive(Default)]
    struct Parsed {
        root: BTreeMap<String, String>,
        /// component name -> (source, connectors)
        components: BTreeMap<String, (String, Connectors)>,
        connections: Vec<BTreeMap<String, String>>,
        experiment: BTreeMap<String, String>,
        base_step_size: Option<String>,
    }

    fn parse(ssd: &str) -> Parsed {
        let mut reader = Reader::from_str(ssd);
        let mut parsed = Parsed::default();
        let (mut component, mut connector): (Option<String>, Option<(String, String)>) = (None, None);
        loop {
            let event = reader.read_event().expect("the SSD is well-formed XML");
            let element = match &event {
                Event::Start(element) | Event::Empty(element) => element,
                Event::End(end) if end.name().as_ref() == "ssd:Component" => {
                    component = None;
                    continue;
                }
                Event::Eof => return parsed,
                _ => continue,
            };
            let attributes: BTreeMap<String, String> = element
                .attributes()
                .map(|a| {
                    let a = a.expect("a well-formed attribute");
                    let value = a.normalized_value(XmlVersion::Implicit1_0).expect("a well-formed value");
                    (a.key.as_ref().to_string(), value.into_owned())
                })
                .collect();
            match element.name().as_ref() {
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
                "ssd:Connection" => parsed.connections.push(attributes),
                "ssd:DefaultExperiment" => parsed.experiment = attributes,
                "osp:FixedStepAlgorithm" => parsed.base_step_size = Some(attributes["baseStepSize"].clone()),
                _ => {}
            }
        }
    }

    #[test]
    fn the_ssd_connects_every_road_output_to_a_declared_vehicle_input() {
        let ssd = system_structure(&vehicle(), &road()).unwrap();
        let parsed = parse(&ssd);
        assert_eq!(parsed.root["name"], SYSTEM);
        assert_eq!(parsed.root["version"], "1.0");
        for (prefix, uri) in NAMESPACES {
            assert_eq!(parsed.root[&format!("xmlns:{prefix}")], uri);
        }
        assert_eq!(parsed.components.keys().collect::<Vec<_>>(), ["road", "vehicle"]);
        assert_eq!(parsed.components["road"].0, "resources/RoadProfile.fmu");
        assert_eq!(parsed.components["vehicle"].0, "resources/HalfVehicleRoll.fmu");

        let declared = |element: &str, connector: &str, kind: &str| {
            parsed.components[element].1.iter().any(|(n, k, t)| n == connector && k == kind && t == "ssc:Real")
        };
        let ends: Vec<_> = parsed
            .connections
            .iter()
            .map(|c| {
                assert!(declared(&c["startElement"], &c["startConnector"], "output"), "{c:?}");
                assert!(declared(&c["endElement"], &c["endConnector"], "input"), "{c:?}");
                (
                    c["startElement"].as_str(),
                    c["startConnector"].as_str(),
                    c["endElement"].as_str(),
                    c["endConnector"].as_str(),
                )
            })
            .collect();
        let expected: Vec<_> = ["z0l", "z0r", "dz0l", "dz0r"].map(|n| ("road", n, "vehicle", n)).to_vec();
        assert_eq!(ends, expected);

        // Every input connector has its connection (FMPy needs that); the actuators are no connectors.
        let inputs: Vec<_> = parsed.components["vehicle"].1.iter().filter(|(_, k, _)| k == "input").collect();
        assert_eq!(inputs.len(), 4);
        assert!(!ssd.contains(r#"name="Fa_l""#) && !ssd.contains(r#"name="c""#));
        // Every vehicle output is a connector, so FMPy records it.
        let outputs: Vec<_> = parsed.components["vehicle"]
            .1
            .iter()
            .filter(|(_, k, _)| k == "output")
            .map(|(n, _, _)| n.as_str())
            .collect();
        assert_eq!(outputs, ["zv", "zv_dot", "theta_v", "za_ddot"]);

        assert_eq!(parsed.experiment["startTime"], "0");
        assert_eq!(parsed.experiment["stopTime"], "5");
        assert_eq!(parsed.base_step_size.as_deref(), Some("0.001"));
    }

    #[test]
    fn a_connection_must_join_a_real_road_output_to_a_real_vehicle_input() {
        let no_rate: Vec<_> = road().into_iter().filter(|v| v.name != "dz0r").collect();
        let error = system_structure(&vehicle(), &no_rate).unwrap_err();
        assert!(error.contains("road") && error.contains("`dz0r`"), "{error}");

        let mut integer_road = road();
        integer_road[0].kind = "Integer".to_string();
        let error = system_structure(&vehicle(), &integer_road).unwrap_err();
        assert!(error.contains("`z0l` is a Integer output"), "{error}");

        let mut vehicle_with_output = vehicle();
        vehicle_with_output[1].causality = "output".to_string();
        let error = system_structure(&vehicle_with_output, &road()).unwrap_err();
        assert!(error.contains("vehicle") && error.contains("`z0r`") && error.contains("Real input"), "{error}");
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
            parse_model_variables(xml).unwrap().into_iter().map(|v| (v.name, v.causality, v.kind)).collect::<Vec<_>>();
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

    #[test]
    fn the_package_holds_the_ssd_and_both_fmus_and_is_reproducible() {
        let dir = TempDir::new("package");
        let (vehicle_fmu, road_fmu) = (dir.0.join("vehicle.fmu"), dir.0.join("road.fmu"));
        fake_fmu(&vehicle_fmu, &vehicle());
        fake_fmu(&road_fmu, &road());
        let (first, second) = (dir.0.join("a/first.ssp"), dir.0.join("second.ssp"));
        write(&vehicle_fmu, &road_fmu, &first).unwrap();
        write(&vehicle_fmu, &road_fmu, &second).unwrap();
        let bytes = std::fs::read(&first).unwrap();
        assert_eq!(bytes, std::fs::read(&second).unwrap(), "the same inputs give the same bytes");
        assert!(!first.with_extension("ssp.partial").exists());

        let mut archive = ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
        assert_eq!(archive.len(), 3);
        let expected = [
            ("SystemStructure.ssd", system_structure(&vehicle(), &road()).unwrap().into_bytes()),
            ("resources/HalfVehicleRoll.fmu", std::fs::read(&vehicle_fmu).unwrap()),
            ("resources/RoadProfile.fmu", std::fs::read(&road_fmu).unwrap()),
        ];
        for (index, (name, content)) in expected.iter().enumerate() {
            let mut entry = archive.by_index(index).unwrap();
            assert_eq!(entry.name().unwrap(), *name);
            assert_eq!(entry.unix_mode(), Some(0o100644), "{name}");
            let mut read = vec![];
            entry.read_to_end(&mut read).unwrap();
            assert_eq!(&read, content, "{name}");
        }
    }

    #[test]
    fn a_missing_fmu_or_a_bad_interface_writes_nothing() {
        let dir = TempDir::new("refuse");
        let (vehicle_fmu, road_fmu, ssp) = (dir.0.join("vehicle.fmu"), dir.0.join("road.fmu"), dir.0.join("x.ssp"));
        fake_fmu(&vehicle_fmu, &vehicle());
        let error = write(&vehicle_fmu, &road_fmu, &ssp).unwrap_err();
        assert!(error.contains("road.fmu"), "{error}");
        // The vehicle in the road's place: its z0l is an input, not an output.
        let error = write(&vehicle_fmu, &vehicle_fmu, &ssp).unwrap_err();
        assert!(error.contains("`z0l`"), "{error}");
        assert!(!ssp.exists() && !ssp.with_extension("ssp.partial").exists());
    }
}
