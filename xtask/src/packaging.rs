//! The release libraries of every FMU of [`FMUS`] built for every platform of [`PLATFORMS`], and
//! each FMU packaged with its modelDescription.xml as `target/fmu/<modelIdentifier>.fmu` (FMI 2.0,
//! the platforms with an FMI 2.0 folder), and an FMU with an FMI 3.0 variant also as
//! `target/fmu/fmi3/<modelIdentifier>.fmu` (every platform, the same libraries).

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use zip::CompressionMethod;

use crate::documentation;
use crate::fmus::{Fmu, FMUS, VEHICLE};
use crate::platforms::{Platform, LINUX64, PLATFORMS};
use crate::prerequisites;
use crate::prerequisites::cross::{CrossBuild, Target};
use crate::workspace::{cargo, read, workspace_root, write_zip, Result};

/// One packaged FMU: the `.fmu`, its FMI 3.0 `.fmu` if it has one, and its Linux release library
/// (which the benchmarks load directly).
pub struct Packaged {
    pub fmu: &'static Fmu,
    pub path: PathBuf,
    pub fmi3: Option<PathBuf>,
    pub library: PathBuf,
}

/// The packaged FMUs of [`FMUS`], in its order, and the cross builds that built them (what the
/// test suites for those targets build with).
pub struct AllPackaged {
    packaged: Vec<Packaged>,
    cross_builds: Vec<CrossBuild>,
}

impl AllPackaged {
    pub fn iter(&self) -> impl Iterator<Item = &Packaged> {
        self.packaged.iter()
    }

    /// The packaged `fmu`, which [`build_all`] always packages.
    pub fn of(&self, fmu: &Fmu) -> &Packaged {
        self.packaged.iter().find(|p| p.fmu.package == fmu.package).expect("build_all packages every FMU of FMUS")
    }

    /// The cross build for `target`, which [`build_all`] makes for every platform of [`PLATFORMS`].
    pub fn cross_build(&self, target: &Target) -> &CrossBuild {
        let built = self.cross_builds.iter().find(|c| c.target.triple == target.triple);
        built.expect("build_all builds every platform of PLATFORMS")
    }
}

/// Builds every FMU and returns the path of the vehicle's `.fmu`.
pub fn build() -> Result<PathBuf> {
    build_all().map(|packaged| packaged.of(&VEHICLE).path.clone())
}

/// Builds every FMU of [`FMUS`] for every platform and packages each.
pub fn build_all() -> Result<AllPackaged> {
    let (fmus, cross_builds) = build_for(&PLATFORMS)?;
    let all = fmus.into_iter().map(|PackagedFor { fmu, fmi2, fmi3, mut libraries }| {
        let library = libraries.remove(LINUX64.fmi3_folder).expect("PLATFORMS holds LINUX64");
        let path = fmi2.expect("LINUX64 has an FMI 2.0 folder");
        Packaged { fmu, path, fmi3, library }
    });
    Ok(AllPackaged { packaged: all.collect(), cross_builds })
}

/// One FMU packaged for some platforms.
pub struct PackagedFor {
    pub fmu: &'static Fmu,
    /// The FMI 2.0 `.fmu`: none when no platform built has an FMI 2.0 folder.
    pub fmi2: Option<PathBuf>,
    pub fmi3: Option<PathBuf>,
    /// The release library of each platform, by its FMI 3.0 folder.
    pub libraries: BTreeMap<&'static str, PathBuf>,
}

impl PackagedFor {
    /// Every `.fmu` written.
    pub fn paths(&self) -> impl Iterator<Item = &PathBuf> {
        self.fmi2.iter().chain(&self.fmi3)
    }
}

/// Whether a package of `fmu` carries a binary for `platform`: every FMI 2.0 package has a folder
/// for it, or else an FMI 3.0 package does. An FMU of no package for it is not built for it.
fn carries(platform: &Platform, fmu: &Fmu) -> bool {
    platform.fmi2_folder.is_some() || fmu.fmi3.is_some()
}

/// Builds the FMUs of [`FMUS`] for `platforms` (one cargo run per platform, of the FMUs that a
/// package carries there) and packages each; with the cross builds that built them.
pub fn build_for(platforms: &[&Platform]) -> Result<(Vec<PackagedFor>, Vec<CrossBuild>)> {
    let clang_headers = prerequisites::ensure_libclang()?;
    let (mut built, mut cross_builds) = (Vec::new(), Vec::new());
    for &platform in platforms {
        let command = match platform.target {
            None => {
                let mut command = cargo();
                command.arg("build");
                command
            }
            Some(target) => {
                let cross_build = prerequisites::cross::ensure_cross_build(target, &clang_headers)?;
                let command = cross_build.cargo("build");
                cross_builds.push(cross_build);
                command
            }
        };
        let fmus: Vec<&Fmu> = FMUS.into_iter().filter(|fmu| carries(platform, fmu)).collect();
        built.push((platform, build_libraries(command, platform, &fmus)?));
    }
    let mut all = Vec::new();
    for fmu in FMUS {
        let mut libraries = Vec::new();
        let (mut model_description, mut fmi3_files) = (None, None);
        for (platform, per_package) in &mut built {
            let Some(artifacts) = per_package.remove(fmu.package) else { continue };
            // The same files stand for every binary: generated from one source, but check them.
            let xml = read(&artifacts.out_dir.join("modelDescription.xml"))?;
            same_for_every_platform(&mut model_description, xml, fmu, "modelDescription.xml")?;
            if let Some(fmi3) = &fmu.fmi3 {
                let files = fmi3_files_of(&artifacts.out_dir.join(fmi3.out_dir_folder), fmu)?;
                same_for_every_platform(&mut fmi3_files, files, fmu, "FMI 3.0 files")?;
            }
            libraries.push((*platform, read(&artifacts.library)?, artifacts.library));
        }
        let Some(model_description) = model_description else { continue };
        let fmi2_files = [("modelDescription.xml".to_string(), model_description)];
        let binaries = |folder: fn(&Platform) -> Option<&'static str>| -> Vec<(String, &[u8])> {
            let named = libraries.iter().filter_map(|(platform, bytes, _)| {
                let folder = folder(platform)?;
                Some((format!("binaries/{folder}/{}.{}", fmu.model_identifier, platform.extension), &bytes[..]))
            });
            named.collect()
        };
        let fmu_folder = workspace_root().join("target/fmu");
        let file_name = format!("{}.fmu", fmu.model_identifier);
        let fmi2_binaries = binaries(|platform| platform.fmi2_folder);
        let fmi2 = (!fmi2_binaries.is_empty()).then(|| fmu_folder.join(&file_name));
        if let Some(path) = &fmi2 {
            package(path, &fmi2_files, &fmi2_binaries, &documentation::entries(fmu, &fmi2_files)?)?;
        }
        let fmi3 = fmi3_files.map(|files| (fmu_folder.join("fmi3").join(&file_name), files));
        if let Some((path, files)) = &fmi3 {
            // Its page is FMI 3.0's, from its own modelDescription.xml and terminals.
            let documentation = documentation::entries(fmu, files)?;
            package(path, files, &binaries(|platform| Some(platform.fmi3_folder)), &documentation)?;
        }
        let libraries = libraries.into_iter().map(|(platform, _, path)| (platform.fmi3_folder, path)).collect();
        all.push(PackagedFor { fmu, fmi2, fmi3: fmi3.map(|(path, _)| path), libraries });
    }
    Ok((all, cross_builds))
}

/// Keeps `value` as what every platform's build must have written for `fmu`'s `what`.
fn same_for_every_platform<T: PartialEq>(first: &mut Option<T>, value: T, fmu: &Fmu, what: &str) -> Result {
    if first.as_ref().is_some_and(|first| *first != value) {
        return Err(format!("{}: the platforms' builds wrote different {what}", fmu.package));
    }
    *first = Some(value);
    Ok(())
}

/// The files of an FMI 3.0 package that its build script wrote to `folder`: (name in the FMU,
/// bytes), `modelDescription.xml` first, then the others by name.
fn fmi3_files_of(folder: &Path, fmu: &Fmu) -> Result<Vec<(String, Vec<u8>)>> {
    let mut files = Vec::new();
    let mut folders = vec![(folder.to_path_buf(), String::new())];
    while let Some((dir, prefix)) = folders.pop() {
        let entries = std::fs::read_dir(&dir)
            .map_err(|e| format!("{}'s build script wrote no FMI 3.0 files in {}: {e}", fmu.package, dir.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("reading {}: {e}", dir.display()))?;
            let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
            if entry.path().is_dir() {
                folders.push((entry.path(), format!("{name}/")));
            } else {
                files.push((name, read(&entry.path())?));
            }
        }
    }
    files.sort_by(|(a, _), (b, _)| (a != "modelDescription.xml", a).cmp(&(b != "modelDescription.xml", b)));
    if files.first().is_none_or(|(name, _)| name != "modelDescription.xml") {
        return Err(format!("{}'s build script wrote no modelDescription.xml in {}", fmu.package, folder.display()));
    }
    Ok(files)
}

/// What `cargo build` reports for one package: the shared library and the build script's output
/// folder, where build.rs wrote the modelDescription.xml with its GUID (and the FMI 3.0 files).
struct Built {
    library: PathBuf,
    out_dir: PathBuf,
}

/// Runs `command` (`cargo build` for `platform`) to build the release libraries of `fmus`.
fn build_libraries(mut command: Command, platform: &Platform, fmus: &[&Fmu]) -> Result<BTreeMap<&'static str, Built>> {
    command.args(["--release", "--lib", "--message-format=json-render-diagnostics"]);
    for fmu in fmus {
        command.args(["--package", fmu.package]);
    }
    let mut child = command.stdout(Stdio::piped()).spawn().map_err(|e| format!("cannot run cargo build: {e}"))?;
    let (mut libraries, mut out_dirs) = (BTreeMap::new(), BTreeMap::new());
    let suffix = format!(".{}", platform.extension);
    let stdout = child.stdout.take().ok_or("cargo build has no stdout")?;
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| format!("reading cargo's messages: {e}"))?;
        let Ok(message) = serde_json::from_str::<serde_json::Value>(&line) else { continue };
        let name = package_name(message["package_id"].as_str().unwrap_or(""));
        let Some(fmu) = fmus.iter().find(|fmu| name == Some(fmu.package)) else {
            continue;
        };
        match message["reason"].as_str() {
            Some("compiler-artifact") if message["target"]["kind"].to_string().contains("cdylib") => {
                let library = message["filenames"]
                    .as_array()
                    .and_then(|files| files.iter().filter_map(|f| f.as_str()).find(|f| f.ends_with(&suffix)));
                if let Some(library) = library {
                    libraries.insert(fmu.package, PathBuf::from(library));
                }
            }
            Some("build-script-executed") => {
                if let Some(out_dir) = message["out_dir"].as_str() {
                    out_dirs.insert(fmu.package, PathBuf::from(out_dir));
                }
            }
            _ => {}
        }
    }
    let status = child.wait().map_err(|e| format!("waiting for cargo build: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --release failed for {} ({status})", platform.fmi3_folder));
    }
    let mut built = BTreeMap::new();
    for fmu in fmus {
        let library = libraries.remove(fmu.package);
        let library =
            library.ok_or_else(|| format!("cargo build reported no shared library ({suffix}) for {}", fmu.package))?;
        let out_dir = out_dirs.remove(fmu.package);
        let out_dir =
            out_dir.ok_or_else(|| format!("cargo build reported no build-script output for {}", fmu.package))?;
        built.insert(fmu.package, Built { library, out_dir });
    }
    Ok(built)
}

/// The package a cargo package id names: "path+file:///…/dir#name@version", or
/// "path+file:///…/name#version" when the folder has the package's name (or "name version (…)"
/// from older cargo).
fn package_name(id: &str) -> Option<&str> {
    match id.split_once('#') {
        Some((_, fragment)) if fragment.contains('@') => fragment.split('@').next(),
        Some((url, _)) => url.rsplit('/').next(),
        None => id.split(' ').next(),
    }
}

/// Writes the `.fmu` (a zip) reproducibly: fixed order (`files`, modelDescription.xml first, then
/// the binaries, then `documentation`), timestamps and permissions.
fn package(
    fmu: &Path,
    files: &[(String, Vec<u8>)],
    binaries: &[(String, &[u8])],
    documentation: &[(String, Vec<u8>)],
) -> Result {
    let (model_description, others) = files.split_first().ok_or("an FMU without modelDescription.xml")?;
    let owned = std::iter::once(model_description).map(|(name, bytes)| (name, &bytes[..]));
    let named = owned
        .chain(binaries.iter().map(|(name, bytes)| (name, *bytes)))
        .chain(others.iter().chain(documentation).map(|(name, bytes)| (name, &bytes[..])));
    let entries: Vec<_> = named.map(|(name, bytes)| (name.as_str(), bytes, CompressionMethod::Deflated)).collect();
    write_zip(fmu, &entries, "FMU")
}

#[cfg(test)]
mod tests {
    use super::{carries, fmi3_files_of, package_name};
    use crate::fmus::{FMUS, ROAD, SKYHOOK, VEHICLE};
    use crate::platforms::{AARCH64, LINUX64, WIN64};

    #[test]
    fn an_fmi3_folder_is_packaged_whole_with_its_model_description_first_and_the_rest_by_name() {
        let folder = std::env::temp_dir().join(format!("xtask-fmi3-files-{}", std::process::id()));
        std::fs::create_dir_all(folder.join("terminalsAndIcons")).unwrap();
        for (name, text) in [("terminalsAndIcons/icon.png", "png"), ("modelDescription.xml", "<md/>")] {
            std::fs::write(folder.join(name), text).unwrap();
        }
        std::fs::write(folder.join("terminalsAndIcons/terminalsAndIcons.xml"), "<t/>").unwrap();
        std::fs::write(folder.join("a.txt"), "a").unwrap();
        let files = fmi3_files_of(&folder, &VEHICLE).unwrap();
        let names: Vec<&str> = files.iter().map(|(name, _)| name.as_str()).collect();
        let expected =
            ["modelDescription.xml", "a.txt", "terminalsAndIcons/icon.png", "terminalsAndIcons/terminalsAndIcons.xml"];
        assert_eq!(names, expected);
        assert_eq!(files[0].1, b"<md/>");
        std::fs::remove_file(folder.join("modelDescription.xml")).unwrap();
        let error = fmi3_files_of(&folder, &VEHICLE).unwrap_err();
        assert!(error.contains("no modelDescription.xml"), "{error}");
        std::fs::remove_dir_all(&folder).unwrap();
        let error = fmi3_files_of(&folder, &VEHICLE).unwrap_err();
        assert!(error.contains("wrote no FMI 3.0 files"), "{error}");
    }

    #[test]
    fn only_an_fmu_with_an_fmi3_package_is_built_for_a_platform_that_fmi2_cannot_name() {
        assert!(carries(&AARCH64, &VEHICLE) && !carries(&AARCH64, &ROAD) && !carries(&AARCH64, &SKYHOOK));
        assert!([&LINUX64, &WIN64].iter().all(|platform| FMUS.iter().all(|fmu| carries(platform, fmu))));
    }

    #[test]
    fn package_ids_name_their_package_in_every_form_cargo_writes() {
        assert_eq!(package_name("path+file:///work/main/road-profile#roadprofile@0.1.0"), Some("roadprofile"));
        assert_eq!(package_name("path+file:///work/main/skyhook#0.1.0"), Some("skyhook"));
        assert_eq!(package_name("path+file:///work/main#halfvehicleroll@0.1.0"), Some("halfvehicleroll"));
        assert_eq!(package_name("roadprofile 0.1.0 (path+file:///work/main/road-profile)"), Some("roadprofile"));
    }
}
