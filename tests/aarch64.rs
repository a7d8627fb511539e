//! The vehicle's FMI 3.0 package on every platform it carries, checked on this x86_64 Linux
//! machine: what the package holds (its modelDescription.xml, one library per platform tuple and
//! nothing for FMI 2.0's folders), the aarch64 library (an AArch64 ELF exporting the FMI 2.0 and
//! FMI 3.0 functions), and its numbers: the C master of tests/fmi3/master.c, built with gcc for
//! x86_64-linux and with aarch64-linux-gnu-gcc for aarch64-linux (run under
//! `qemu-aarch64 -L /usr/aarch64-linux-gnu`), gives the same output bits on both on the study's
//! roads, and a state serialized on either architecture resumes on the other.
//!
//! `cargo xtask test` installs the cross gcc and qemu-user, and sets HALFVEHICLEROLL_FMI3_FMU.
#![cfg(target_os = "linux")]

mod common;

use std::collections::BTreeSet;
use std::process::Command;

use common::masters::{
    assert_same_bits, assert_states_resume_across, road_script, slow_sines, Master, Script, Version,
};
use common::packages::{assert_exports, extract, Fmi3Package, FMI2_FUNCTIONS, FMI3_FUNCTIONS};
use halfvehicleroll::variables::Input;
use roads::{Road, RoadName};

/// FMI 3.0's platform tuples of the binaries the package carries, with their extensions.
const PLATFORMS: [(&str, &str); 3] = [("x86_64-linux", "so"), ("x86_64-windows", "dll"), ("aarch64-linux", "so")];

/// The vehicle's inputs, (name, value reference): FMI 3.0 keeps FMI 2.0's.
fn inputs() -> Vec<(&'static str, u32)> {
    Input::ALL.iter().map(|i| (i.name(), i.value_reference())).collect()
}

/// The package, and its x86_64 and aarch64 Linux libraries through the FMI 3.0 master.
fn linux_masters() -> (Fmi3Package, Master, Master) {
    let package = Fmi3Package::open();
    let (x86_64, _) = package.binary("x86_64-linux", "so");
    let (aarch64, _) = package.binary("aarch64-linux", "so");
    (package, Master::linux(Version::Fmi3, &x86_64), Master::aarch64(Version::Fmi3, &aarch64))
}

#[test]
fn the_package_holds_one_library_per_platform_tuple_the_fmi2_packages_own_and_no_fmi2_folder() {
    let package = Fmi3Package::open();
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&package.path).unwrap()).unwrap();
    // In the archive's order.
    let names: Vec<String> =
        (0..archive.len()).map(|i| archive.by_index_raw(i).unwrap().name().unwrap().into_owned()).collect();
    assert_eq!(names.first().map(String::as_str), Some("modelDescription.xml"), "modelDescription.xml first");
    let binaries: BTreeSet<&str> = names.iter().map(String::as_str).filter(|n| n.starts_with("binaries/")).collect();
    let expected: BTreeSet<String> =
        PLATFORMS.iter().map(|(tuple, extension)| format!("binaries/{tuple}/HalfVehicleRoll.{extension}")).collect();
    assert_eq!(binaries, expected.iter().map(String::as_str).collect(), "the package's binaries");
    assert!(names.iter().any(|n| n == "documentation/index.html"), "FMI 3.0's documentation entry point: {names:?}");
    // One cdylib serves both versions: the FMI 2.0 package's x86_64 Linux library, byte for byte.
    let (_, so) = package.binary("x86_64-linux", "so");
    let fmi2 = common::packaged_fmu();
    let (_, fmi2_so) = extract(&fmi2, "binaries/linux64/HalfVehicleRoll.so", &common::masters::folder().join("fmi2"));
    assert!(so == fmi2_so, "the FMI 3.0 package's x86_64-linux library is not {}'s linux64 one", fmi2.display());
}

#[test]
fn the_aarch64_library_is_an_aarch64_elf_that_exports_the_fmi2_and_fmi3_functions() {
    let package = Fmi3Package::open();
    let (library, bytes) = package.binary("aarch64-linux", "so");
    // ELF (EI_CLASS 2: 64-bit, EI_DATA 1: little-endian), e_type ET_DYN (3), e_machine EM_AARCH64 (183).
    assert_eq!(&bytes[..6], b"\x7fELF\x02\x01", "not a 64-bit little-endian ELF");
    assert_eq!(u16::from_le_bytes([bytes[16], bytes[17]]), 3, "not a shared object");
    assert_eq!(u16::from_le_bytes([bytes[18], bytes[19]]), 183, "not an AArch64 ELF");
    let output = Command::new("aarch64-linux-gnu-nm")
        .args(["--dynamic", "--defined-only", "--format=posix"])
        .arg(&library)
        .output()
        .expect("cannot run aarch64-linux-gnu-nm (binutils of the cross gcc that cargo xtask test installs)");
    assert!(output.status.success(), "nm failed: {}", String::from_utf8_lossy(&output.stderr));
    let text = String::from_utf8(output.stdout).unwrap();
    // Functions (T) only: the data symbols a cdylib's dynamic table may hold are no API.
    let functions = text.lines().filter_map(|l| l.split_once(' ')).filter(|(_, rest)| rest.starts_with("T "));
    let exported: BTreeSet<String> = functions.map(|(name, _)| name.to_string()).collect();
    let fmi: Vec<&str> = FMI2_FUNCTIONS.iter().chain(&FMI3_FUNCTIONS).copied().collect();
    assert_exports("the aarch64 library", &exported, &fmi);
}

#[test]
fn the_fmi3_interface_gives_the_fmi2_interfaces_bits_on_x86_64_linux() {
    // The reference the other platforms are held to: the same library through FMI 2.0's master.
    let (package, fmi3, _) = linux_masters();
    let (library, _) = package.binary("x86_64-linux", "so");
    let fmi2 = Master::linux(Version::Fmi2, &library);
    let guid = halfvehicleroll::variables::GUID;
    let road = Road::study(RoadName::DoubleBump);
    let outputs = common::output_vrs();
    let fmi2_lines = fmi2.run(&road_script(guid, &inputs(), &outputs, &road), "fmi2_double_bump");
    let fmi3_lines = fmi3.run(&road_script(&package.token, &inputs(), &outputs, &road), "fmi3_double_bump");
    assert!(fmi2_lines == fmi3_lines, "FMI 3.0's outputs differ from FMI 2.0's on the double bump");
}

#[test]
fn the_aarch64_library_gives_the_x86_64_bits_on_the_study_roads() {
    let (package, x86_64, aarch64) = linux_masters();
    for road_name in RoadName::ALL {
        let script = road_script(&package.token, &inputs(), &common::output_vrs(), &Road::study(road_name));
        assert_same_bits(&x86_64, &aarch64, &script, &format!("vehicle_{}", road_name.as_str()));
    }
}

#[test]
fn a_state_serialized_on_either_architecture_resumes_on_the_other_with_the_same_bits() {
    let (package, x86_64, aarch64) = linux_masters();
    let vrs: Vec<u32> = inputs().iter().map(|(_, vr)| *vr).collect();
    let start = || Script::new(&package.token, &[], &vrs, &common::output_vrs());
    assert_states_resume_across(&x86_64, &aarch64, start, slow_sines(vrs.len()), (700, 800), "vehicle");
}
