//! The Windows DLLs of every packaged FMU, checked on this Linux machine: their PE tables (only
//! system DLLs imported, the FMI 2.0 functions exported undecorated, and the vehicle's FMI 3.0
//! functions too, no time stamp), and their numbers, run under wine by the C masters of
//! tests/windows/master.c (FMI 2.0) and tests/fmi3/master.c (FMI 3.0) against the same master
//! built for Linux on the `.so`: the same script gives the same output bytes, and a state
//! serialized by either binary resumes in the other.
//!
//! `cargo xtask test` sets WINEPREFIX to the project's prefix (target/wine, with the stand-in
//! bcryptprimitives.dll that Debian's wine 8.0 lacks).
#![cfg(target_os = "linux")]

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;

use common::every_fmu::{load, packaged_paths, FmuUnderTest};
use common::masters::{
    assert_same_bits, assert_states_resume_across, road_script, slow_sines, Master, Script, Version,
};
use common::packages::{assert_exports, extract, Fmi3Package, FMI2_FUNCTIONS, FMI3_FUNCTIONS};
use halfvehicleroll::variables::Input;
use object::read::pe::PeFile64;
use object::LittleEndian;
use roads::{Road, RoadName};

/// DLLs that every 64-bit Windows 10 and 11 has (api-ms-win-* are its API sets): what an FMU may
/// import. MinGW's runtime DLLs (libgcc_s_seh-1, libwinpthread-1, libstdc++-6) are not among them.
const SYSTEM_DLLS: [&str; 11] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "userenv.dll",
    "ws2_32.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "api-ms-win-core-winrt-error-l1-1-0.dll",
    "ole32.dll",
];

/// The FMU whose library is also its FMI 3.0 package's, and exports FMI 3.0's functions too.
const VEHICLE: &str = "HalfVehicleRoll";

/// One packaged FMU with its two binaries extracted.
struct Binaries {
    fmu: FmuUnderTest,
    linux: PathBuf,
    windows: PathBuf,
    dll_bytes: Vec<u8>,
}

fn binaries_of(path: &std::path::Path) -> Binaries {
    let fmu = load(path);
    let id = fmu.model_identifier.clone();
    let folder = common::masters::folder().join(&id);
    let (linux, _) = extract(path, &format!("binaries/linux64/{id}.so"), &folder);
    let (windows, dll_bytes) = extract(path, &format!("binaries/win64/{id}.dll"), &folder);
    Binaries { fmu, linux, windows, dll_bytes }
}

fn every_fmu_binaries() -> Vec<Binaries> {
    packaged_paths().iter().map(|p| binaries_of(p)).collect()
}

fn vehicle_binaries() -> Binaries {
    every_fmu_binaries().into_iter().find(|b| b.fmu.model_identifier == VEHICLE).unwrap()
}

/// The DLL `id.dll` (`bytes`): a PE32+ file without time stamp or COFF symbol table, importing only
/// DLLs that Windows has, exporting `functions` undecorated.
fn assert_pe_tables(id: &str, bytes: &[u8], functions: &[&str]) {
    let pe = PeFile64::parse(bytes).unwrap_or_else(|e| panic!("{id}.dll is not a PE32+ file: {e}"));
    let header = pe.nt_headers().file_header;
    assert_eq!(header.time_date_stamp.get(LittleEndian), 0, "{id}.dll has a link time stamp");
    // The COFF symbol table names rustc's random temporary folders: stripped, for reproducible bytes.
    let symbols = (header.pointer_to_symbol_table.get(LittleEndian), header.number_of_symbols.get(LittleEndian));
    assert_eq!(symbols, (0, 0), "{id}.dll has a COFF symbol table");
    let table = pe.import_table().unwrap().expect("an import table");
    let mut imported = BTreeSet::new();
    let mut descriptors = table.descriptors().unwrap();
    while let Some(descriptor) = descriptors.next().unwrap() {
        let name = table.name(descriptor.name.get(LittleEndian)).unwrap();
        imported.insert(String::from_utf8_lossy(name).to_lowercase());
    }
    let foreign: Vec<&String> = imported.iter().filter(|d| !SYSTEM_DLLS.contains(&d.as_str())).collect();
    assert!(foreign.is_empty(), "{id}.dll imports DLLs that Windows does not have: {foreign:?}");
    assert!(imported.contains("kernel32.dll"), "{id}.dll: imports {imported:?}");
    let exports = pe.export_table().unwrap().expect("an export table").exports().unwrap();
    let name = |e: &object::read::pe::Export| String::from_utf8_lossy(e.name.expect("exports by name")).into_owned();
    let exported: BTreeSet<String> = exports.iter().map(name).collect();
    assert_exports(&format!("{id}.dll"), &exported, functions);
}

/// The functions the library of the FMU `id` exports: FMI 2.0's, and the vehicle's FMI 3.0's.
fn functions_of(id: &str) -> Vec<&'static str> {
    let fmi3: &[&str] = if id == VEHICLE { &FMI3_FUNCTIONS } else { &[] };
    FMI2_FUNCTIONS.iter().chain(fmi3).copied().collect()
}

#[test]
fn every_dll_imports_only_system_dlls_exports_the_fmi_functions_undecorated_and_has_no_time_stamp() {
    for Binaries { fmu, dll_bytes, .. } in every_fmu_binaries() {
        assert_pe_tables(&fmu.model_identifier, &dll_bytes, &functions_of(&fmu.model_identifier));
    }
}

/// The Linux master of `version` on the library `linux` and the Windows one on the DLL `windows`.
fn masters(version: Version, linux: &std::path::Path, windows: &std::path::Path) -> (Master, Master) {
    (Master::linux(version, linux), Master::windows(version, windows))
}

#[test]
fn the_vehicle_gives_the_same_bits_on_linux_and_windows_on_the_study_roads() {
    let vehicle = vehicle_binaries();
    let (linux, windows) = masters(Version::Fmi2, &vehicle.linux, &vehicle.windows);
    let inputs: Vec<(&str, u32)> = vehicle.fmu.inputs.iter().map(|v| (v.name.as_str(), v.vr)).collect();
    for road_name in RoadName::ALL {
        let script = road_script(
            vehicle.fmu.guid.to_str().unwrap(),
            &inputs,
            &vehicle.fmu.output_vrs(),
            &Road::study(road_name),
        );
        assert_same_bits(&linux, &windows, &script, &format!("vehicle_{}", road_name.as_str()));
    }
}

#[test]
fn the_road_gives_the_same_bits_on_linux_and_windows_for_every_road() {
    let road = every_fmu_binaries().into_iter().find(|b| b.fmu.model_identifier == "RoadProfile").unwrap();
    let (linux, windows) = masters(Version::Fmi2, &road.linux, &road.windows);
    // The parameter `road`: 1 sinusoidal, 2 obstacle, 3 double bump, 4 an ISO 8608 random road.
    let road_vr = 101;
    for kind in 1..=4 {
        let token = road.fmu.guid.to_str().unwrap();
        let script = Script::new(token, &[(road_vr, kind)], &[], &road.fmu.output_vrs()).steps(0, 5000, |_| vec![]);
        assert_same_bits(&linux, &windows, &script, &format!("road_{kind}"));
    }
}

#[test]
fn a_state_serialized_by_either_binary_resumes_in_the_other_with_the_same_bits() {
    for binaries in every_fmu_binaries().into_iter().filter(|b| b.fmu.serializes) {
        let fmu = &binaries.fmu;
        let (linux, windows) = masters(Version::Fmi2, &binaries.linux, &binaries.windows);
        let start = || Script::new(fmu.guid.to_str().unwrap(), &[], &fmu.input_vrs(), &fmu.output_vrs());
        let inputs = slow_sines(fmu.inputs.len());
        assert_states_resume_across(&linux, &windows, start, inputs, (700, 800), &fmu.model_identifier);
    }
}

#[test]
fn the_fmi3_packages_dll_is_the_fmi2_packages_and_gives_the_linux_bits_through_the_fmi3_master() {
    let package = Fmi3Package::open();
    let (dll, dll_bytes) = package.binary("x86_64-windows", "dll");
    let (so, _) = package.binary("x86_64-linux", "so");
    // One cdylib serves both versions: the FMI 2.0 package's DLL, byte for byte.
    assert!(dll_bytes == vehicle_binaries().dll_bytes, "the FMI 3.0 package's DLL is not the FMI 2.0 package's");
    assert_pe_tables(VEHICLE, &dll_bytes, &functions_of(VEHICLE));
    let (linux, windows) = masters(Version::Fmi3, &so, &dll);
    let inputs: Vec<(&str, u32)> = Input::ALL.iter().map(|i| (i.name(), i.value_reference())).collect();
    for road_name in RoadName::ALL {
        let script = road_script(&package.token, &inputs, &common::output_vrs(), &Road::study(road_name));
        assert_same_bits(&linux, &windows, &script, &format!("fmi3_vehicle_{}", road_name.as_str()));
    }
}
