//! Every platform the FMUs carry a binary for, written down once: packaging builds each, the tests
//! run each (the Windows one under wine, the aarch64 one under qemu).

use crate::prerequisites::cross::Target;
use crate::prerequisites::{aarch64, windows};

/// A platform: its folders under `binaries/` in FMI 2.0 and FMI 3.0, the cross target that builds
/// it (none for the machine's own, built as a plain `cargo build` into target/release) and the
/// library's extension.
pub struct Platform {
    /// None where FMI 2.0 has no name for the platform: only FMI 3.0 packages carry its binary.
    pub fmi2_folder: Option<&'static str>,
    /// FMI 3.0's platform tuple.
    pub fmi3_folder: &'static str,
    pub target: Option<&'static Target>,
    pub extension: &'static str,
}

pub const LINUX64: Platform =
    Platform { fmi2_folder: Some("linux64"), fmi3_folder: "x86_64-linux", target: None, extension: "so" };
pub const WIN64: Platform = Platform {
    fmi2_folder: Some("win64"),
    fmi3_folder: "x86_64-windows",
    target: Some(&windows::TARGET),
    extension: "dll",
};
pub const AARCH64: Platform =
    Platform { fmi2_folder: None, fmi3_folder: "aarch64-linux", target: Some(&aarch64::TARGET), extension: "so" };

/// Every platform, in the order they are built: `cargo xtask fmu --platform FOLDER` picks some.
pub const PLATFORMS: [&Platform; 3] = [&LINUX64, &WIN64, &AARCH64];

impl Platform {
    /// Its folder names, FMI 2.0's first: what `--platform` accepts.
    pub fn names(&self) -> impl Iterator<Item = &'static str> {
        self.fmi2_folder.into_iter().chain([self.fmi3_folder])
    }
}

/// The platforms named by either of their folders, in [`PLATFORMS`] order.
pub fn named(folders: &[String]) -> Result<Vec<&'static Platform>, String> {
    for folder in folders {
        if !PLATFORMS.iter().any(|p| p.names().any(|name| name == folder)) {
            return Err(format!("there is no platform {folder:?}; the platforms are {}", usage_names()));
        }
    }
    Ok(PLATFORMS.into_iter().filter(|p| folders.iter().any(|f| p.names().any(|name| name == f))).collect())
}

/// Every platform by its folders, for messages: "linux64|x86_64-linux, ...".
pub fn usage_names() -> String {
    PLATFORMS.iter().map(|p| p.names().collect::<Vec<_>>().join("|")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::named;

    #[test]
    fn platforms_are_picked_by_either_folder_in_their_order_and_an_unknown_one_is_refused() {
        let folders = |names: &[&str]| names.iter().map(|n| n.to_string()).collect::<Vec<_>>();
        let tuples = |names: &[&str]| named(&folders(names)).unwrap().iter().map(|p| p.fmi3_folder).collect::<Vec<_>>();
        assert_eq!(tuples(&["aarch64-linux", "win64", "linux64"]), ["x86_64-linux", "x86_64-windows", "aarch64-linux"]);
        assert_eq!(tuples(&["x86_64-windows", "linux64", "x86_64-linux"]), ["x86_64-linux", "x86_64-windows"]);
        let error = named(&folders(&["darwin64"])).err().unwrap();
        assert!(error.contains("darwin64"), "{error}");
        assert!(error.contains("linux64|x86_64-linux, win64|x86_64-windows, aarch64-linux"), "{error}");
    }
}
