//! Builds the release library and packages it with its modelDescription.xml as an FMU.

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::Stdio;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::{cargo, prerequisites, workspace_root, Result};

const PACKAGE: &str = "halfvehicleroll";
const MODEL_IDENTIFIER: &str = "HalfVehicleRoll";

/// Builds and packages the FMU; returns the path of the `.fmu`.
pub fn build() -> Result<PathBuf> {
    build_with_library().map(|(fmu, _)| fmu)
}

/// Builds and packages the FMU; returns the paths of the `.fmu` and of the release library in it.
pub fn build_with_library() -> Result<(PathBuf, PathBuf)> {
    prerequisites::ensure_libclang()?;
    let built = build_library()?;
    let fmu = workspace_root().join("target/fmu").join(format!("{MODEL_IDENTIFIER}.fmu"));
    package(&built, &fmu)?;
    Ok((fmu, built.library))
}

/// What `cargo build` reports: the shared library and the build script's output folder, where
/// build.rs wrote the modelDescription.xml with its GUID.
struct Built {
    library: PathBuf,
    model_description: PathBuf,
}

fn build_library() -> Result<Built> {
    let mut child = cargo()
        .args(["build", "--release", "--lib", "--package", PACKAGE, "--message-format=json-render-diagnostics"])
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    let (mut library, mut out_dir) = (None, None);
    let stdout = child.stdout.take().ok_or("cargo build has no stdout")?;
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| format!("reading cargo's messages: {e}"))?;
        let Ok(message) = serde_json::from_str::<serde_json::Value>(&line) else { continue };
        let ours = message["package_id"].as_str().is_some_and(|id| id.contains(PACKAGE) && !id.contains("xtask"));
        match message["reason"].as_str() {
            Some("compiler-artifact") if ours && message["target"]["kind"].to_string().contains("cdylib") => {
                library = message["filenames"]
                    .as_array()
                    .and_then(|files| files.iter().filter_map(|f| f.as_str()).find(|f| f.ends_with(".so")))
                    .map(PathBuf::from);
            }
            Some("build-script-executed") if ours => out_dir = message["out_dir"].as_str().map(PathBuf::from),
            _ => {}
        }
    }
    let status = child.wait().map_err(|e| format!("waiting for cargo build: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --release failed ({status})"));
    }
    Ok(Built {
        library: library.ok_or("cargo build reported no shared library (.so) for the FMU")?,
        model_description: out_dir.ok_or("cargo build reported no build-script output")?.join("modelDescription.xml"),
    })
}

/// Writes the `.fmu` (a zip) reproducibly: fixed order, timestamps and permissions.
fn package(built: &Built, fmu: &Path) -> Result {
    let parent = fmu.parent().ok_or("the FMU path has no folder")?;
    std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    let entries = [
        ("modelDescription.xml".to_string(), &built.model_description),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &built.library),
    ];
    // Written next to the target and renamed, so that a reader never sees half an FMU.
    let partial = fmu.with_extension("fmu.partial");
    let file = File::create(&partial).map_err(|e| format!("cannot create {}: {e}", partial.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, source) in entries {
        let bytes = std::fs::read(source).map_err(|e| format!("cannot read {}: {e}", source.display()))?;
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing {}: {e}", partial.display()))?;
    std::fs::rename(&partial, fmu).map_err(|e| format!("cannot move the FMU into place: {e}"))
}
