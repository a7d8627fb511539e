//! Builds the release libraries of the workspace's FMUs and packages each with its
//! modelDescription.xml as `target/fmu/<modelIdentifier>.fmu`.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::Stdio;

use zip::CompressionMethod;

use crate::{cargo, prerequisites, read, workspace_root, write_zip, Result};

/// An FMU of the workspace: its package and its modelIdentifier.
#[derive(Clone, Copy)]
struct Fmu {
    package: &'static str,
    model_identifier: &'static str,
}

const VEHICLE: Fmu = Fmu { package: "halfvehicleroll", model_identifier: "HalfVehicleRoll" };
const ROAD: Fmu = Fmu { package: "roadprofile", model_identifier: "RoadProfile" };

/// The packaged FMUs, with the vehicle's release library (which the benchmarks load directly).
pub struct Packaged {
    pub vehicle: PathBuf,
    pub vehicle_library: PathBuf,
    pub road: PathBuf,
}

/// Builds and packages both FMUs; returns the path of the vehicle's `.fmu`.
pub fn build() -> Result<PathBuf> {
    build_all().map(|packaged| packaged.vehicle)
}

/// Builds both FMUs in one cargo run and packages each.
pub fn build_all() -> Result<Packaged> {
    prerequisites::ensure_libclang()?;
    let mut built = build_libraries(&[VEHICLE, ROAD])?;
    let mut package_fmu = |fmu: Fmu| -> Result<(PathBuf, PathBuf)> {
        let artifacts =
            built.remove(fmu.package).ok_or_else(|| format!("cargo build did not build {}", fmu.package))?;
        let path = workspace_root().join("target/fmu").join(format!("{}.fmu", fmu.model_identifier));
        package(fmu, &artifacts, &path)?;
        Ok((path, artifacts.library))
    };
    let (vehicle, vehicle_library) = package_fmu(VEHICLE)?;
    let (road, _) = package_fmu(ROAD)?;
    Ok(Packaged { vehicle, vehicle_library, road })
}

/// What `cargo build` reports for one package: the shared library and the build script's output
/// folder, where build.rs wrote the modelDescription.xml with its GUID.
struct Built {
    library: PathBuf,
    model_description: PathBuf,
}

fn build_libraries(fmus: &[Fmu]) -> Result<BTreeMap<&'static str, Built>> {
    let mut command = cargo();
    command.args(["build", "--release", "--lib", "--message-format=json-render-diagnostics"]);
    for fmu in fmus {
        command.args(["--package", fmu.package]);
    }
    let mut child = command.stdout(Stdio::piped()).spawn().map_err(|e| format!("cannot run cargo build: {e}"))?;
    let (mut libraries, mut out_dirs) = (BTreeMap::new(), BTreeMap::new());
    let stdout = child.stdout.take().ok_or("cargo build has no stdout")?;
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| format!("reading cargo's messages: {e}"))?;
        let Ok(message) = serde_json::from_str::<serde_json::Value>(&line) else { continue };
        let id = message["package_id"].as_str().unwrap_or("");
        // Package ids are "path+file:///…#name@version" (or "name version (…)" from older cargo).
        let Some(fmu) = fmus
            .iter()
            .find(|fmu| id.contains(&format!("#{}@", fmu.package)) || id.starts_with(&format!("{} ", fmu.package)))
        else {
            continue;
        };
        match message["reason"].as_str() {
            Some("compiler-artifact") if message["target"]["kind"].to_string().contains("cdylib") => {
                let library = message["filenames"]
                    .as_array()
                    .and_then(|files| files.iter().filter_map(|f| f.as_str()).find(|f| f.ends_with(".so")));
                if let Some(library) = library {
                    libraries.insert(fmu.package, PathBuf::from(library));
                }
            }
            Some("build-script-executed") => {
                if let Some(out_dir) = message["out_dir"].as_str() {
                    out_dirs.insert(fmu.package, PathBuf::from(out_dir).join("modelDescription.xml"));
                }
            }
            _ => {}
        }
    }
    let status = child.wait().map_err(|e| format!("waiting for cargo build: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --release failed ({status})"));
    }
    let mut built = BTreeMap::new();
    for fmu in fmus {
        let library = libraries.remove(fmu.package);
        let library =
            library.ok_or_else(|| format!("cargo build reported no shared library (.so) for {}", fmu.package))?;
        let model_description = out_dirs.remove(fmu.package);
        let model_description = model_description
            .ok_or_else(|| format!("cargo build reported no build-script output for {}", fmu.package))?;
        built.insert(fmu.package, Built { library, model_description });
    }
    Ok(built)
}

/// Writes the `.fmu` (a zip) reproducibly: fixed order, timestamps and permissions.
fn package(which: Fmu, built: &Built, fmu: &Path) -> Result {
    let model_description = read(&built.model_description)?;
    let library = read(&built.library)?;
    let library_name = format!("binaries/linux64/{}.so", which.model_identifier);
    let entries = [
        ("modelDescription.xml", &model_description[..], CompressionMethod::Deflated),
        (library_name.as_str(), &library[..], CompressionMethod::Deflated),
    ];
    write_zip(fmu, &entries, "FMU")
}
