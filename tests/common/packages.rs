//! The packaged `.fmu` files as the cross-platform tests open them: an entry extracted, and the
//! FMI 3.0 FMU (HALFVEHICLEROLL_FMI3_FMU) with its instantiationToken and its binaries.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The 44 functions of FMI 2.0 (the standard's fmi2Functions.h: 25 common, 10 for Model Exchange,
/// 9 for Co-Simulation): every FMU of the layer exports them all, and refuses to instantiate for an
/// interface it does not offer.
pub const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The 75 functions of FMI 3.0 (the standard's fmi3Functions.h): the vehicle's library exports
/// them beside FMI 2.0's, and refuses what its model description does not offer.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// That `library` exports `functions` and fmi-sys's logger trampoline `callback_log` (an importer's
/// helper, never called by the FMU: Rust exports every `#[no_mangle]` function of a cdylib's
/// dependencies), and nothing else.
pub fn assert_exports(library: &str, exported: &BTreeSet<String>, functions: &[&str]) {
    let expected: BTreeSet<String> = functions.iter().chain(&["callback_log"]).map(|s| s.to_string()).collect();
    let missing: Vec<&String> = expected.difference(exported).collect();
    let extra: Vec<&String> = exported.difference(&expected).collect();
    assert!(missing.is_empty() && extra.is_empty(), "{library} lacks {missing:?} and exports {extra:?} besides");
}

/// The entry `entry` of the `.fmu` at `fmu`, extracted as `into/<its file name>`: its path and
/// bytes.
pub fn extract(fmu: &Path, entry: &str, into: &Path) -> (PathBuf, Vec<u8>) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut bytes = Vec::new();
    let mut file = archive.by_name(entry).unwrap_or_else(|e| panic!("{}: no {entry}: {e}", fmu.display()));
    file.read_to_end(&mut bytes).unwrap();
    std::fs::create_dir_all(into).unwrap();
    let target = into.join(Path::new(entry).file_name().unwrap());
    // Written beside and renamed: another test's master may be running the library at `target`,
    // and truncating a mapped file kills it (SIGBUS); a rename leaves it its own copy.
    let partial = into.join(super::unique_name(".partial", '-'));
    std::fs::write(&partial, &bytes).unwrap();
    std::fs::rename(&partial, &target).unwrap();
    (target, bytes)
}

/// The vehicle's FMI 3.0 FMU that `cargo xtask test` just packaged (or `target/fmu/fmi3` after
/// `cargo xtask fmu`).
pub fn packaged_fmi3_fmu() -> PathBuf {
    let path = std::env::var_os("HALFVEHICLEROLL_FMI3_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fmu/fmi3/HalfVehicleRoll.fmu"));
    assert!(path.exists(), "{} is missing: run `cargo xtask test` (or `cargo xtask fmu` first)", path.display());
    path
}

/// The packaged FMI 3.0 FMU of the vehicle.
pub struct Fmi3Package {
    pub path: PathBuf,
    /// `instantiationToken` of its modelDescription.xml.
    pub token: String,
}

impl Fmi3Package {
    pub fn open() -> Self {
        let path = packaged_fmi3_fmu();
        let (_, xml) = extract(&path, "modelDescription.xml", &Self::folder("description"));
        let xml = String::from_utf8(xml).expect("modelDescription.xml is UTF-8");
        let token = root_attribute(&xml, "instantiationToken")
            .unwrap_or_else(|| panic!("{}: no instantiationToken on fmiModelDescription", path.display()));
        Self { path, token }
    }

    /// Its library for the FMI 3.0 platform tuple `platform` (`binaries/<platform>/HalfVehicleRoll.<extension>`),
    /// extracted: its path and bytes.
    pub fn binary(&self, platform: &str, extension: &str) -> (PathBuf, Vec<u8>) {
        extract(&self.path, &format!("binaries/{platform}/HalfVehicleRoll.{extension}"), &Self::folder(platform))
    }

    fn folder(name: &str) -> PathBuf {
        super::masters::folder().join("fmi3").join(name)
    }
}

/// The attribute `name` of the root element `fmiModelDescription` of `xml`, in either quotes (the
/// tokens are plain text: an entity in one is refused).
fn root_attribute(xml: &str, name: &str) -> Option<String> {
    let start = xml.find("<fmiModelDescription")?;
    let tag = &xml[start..start + xml[start..].find('>')?];
    let pattern = format!("{name}=");
    let at = tag.match_indices(&pattern).map(|(i, _)| i).find(|&i| tag[..i].ends_with(char::is_whitespace))?;
    let rest = &tag[at + pattern.len()..];
    let quote = rest.chars().next().filter(|q| *q == '"' || *q == '\'')?;
    let value = &rest[1..1 + rest[1..].find(quote)?];
    assert!(!value.contains('&'), "an entity in {name}={value:?}");
    Some(value.to_string())
}
