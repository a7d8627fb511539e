//! `cargo xtask ssp`: the SSP 1.0 packages of the workspace's systems ([`SYSTEMS`]), each
//! `target/ssp/<name>.ssp`: a zip of `SystemStructure.ssd` and its components' FMUs under
//! `resources/`.
//!
//! - `HalfVehicleOnRoad`: the road FMU drives the vehicle FMU (the road's `z0l`, `z0r`, `dz0l`,
//!   `dz0r` to the vehicle's inputs of the same names).
//! - `HalfVehicleOnRoadSkyhook`: the same, with the skyhook controller in a closed loop: the
//!   vehicle's `zv_dot` and `theta_v_dot` to the controller, its `Fa_l`, `Fa_r` back to the
//!   vehicle's actuators.
//!
//! [`write`] checks each connection against the model descriptions (a Real output to a Real input)
//! before it writes anything, and writes reproducibly: fixed entry order, timestamps and
//! permissions, through a `.partial` file renamed into place. `ssd.rs` says what the SSD holds and
//! why (the connectors FMPy needs, the annotations libcosim and OMSimulator read).

mod ssd;

use std::io::Read;
use std::path::{Path, PathBuf};

use zip::{CompressionMethod, ZipArchive};

use crate::fmus::{Fmu, ROAD, SKYHOOK, VEHICLE};
use crate::packaging::{self, AllPackaged};
use crate::workspace::{read, workspace_root, write_zip, Result};

pub use ssd::{parse_model_variables, Variable};

/// A system of the workspace's FMUs, and the variable that tells the tests where its package is.
pub struct System {
    pub name: &'static str,
    pub test_variable: &'static str,
    pub components: &'static [Component],
    pub connections: &'static [Connection],
}

/// A component: its name in the SSD and the FMU it instantiates (`resources/<modelIdentifier>.fmu`).
pub struct Component {
    pub name: &'static str,
    pub fmu: &'static Fmu,
}

/// An output of one component connected to an input of another: (component, variable) each.
#[derive(Clone, Copy)]
pub struct Connection {
    pub from: (&'static str, &'static str),
    pub to: (&'static str, &'static str),
}

const fn connect(from: (&'static str, &'static str), to: (&'static str, &'static str)) -> Connection {
    Connection { from, to }
}

const ROAD_TO_VEHICLE: [Connection; 4] = [
    connect(("road", "z0l"), ("vehicle", "z0l")),
    connect(("road", "z0r"), ("vehicle", "z0r")),
    connect(("road", "dz0l"), ("vehicle", "dz0l")),
    connect(("road", "dz0r"), ("vehicle", "dz0r")),
];

pub const ON_ROAD: System = System {
    name: "HalfVehicleOnRoad",
    test_variable: "HALFVEHICLEROLL_SSP",
    components: &[Component { name: "road", fmu: &ROAD }, Component { name: "vehicle", fmu: &VEHICLE }],
    connections: &ROAD_TO_VEHICLE,
};

pub const ON_ROAD_SKYHOOK: System = System {
    name: "HalfVehicleOnRoadSkyhook",
    test_variable: "HALFVEHICLEROLL_SKYHOOK_SSP",
    components: &[
        Component { name: "road", fmu: &ROAD },
        Component { name: "vehicle", fmu: &VEHICLE },
        Component { name: "skyhook", fmu: &SKYHOOK },
    ],
    connections: &[
        ROAD_TO_VEHICLE[0],
        ROAD_TO_VEHICLE[1],
        ROAD_TO_VEHICLE[2],
        ROAD_TO_VEHICLE[3],
        connect(("vehicle", "zv_dot"), ("skyhook", "zv_dot")),
        connect(("vehicle", "theta_v_dot"), ("skyhook", "theta_v_dot")),
        connect(("skyhook", "Fa_l"), ("vehicle", "Fa_l")),
        connect(("skyhook", "Fa_r"), ("vehicle", "Fa_r")),
    ],
};

/// Every system `cargo xtask ssp` writes: a new system is one more entry here.
pub const SYSTEMS: [&System; 2] = [&ON_ROAD, &ON_ROAD_SKYHOOK];

/// `cargo xtask ssp`: packages the FMUs, then every system; returns the packages' paths.
pub fn build() -> Result<Vec<PathBuf>> {
    Ok(write_all(&packaging::build_all()?)?.into_iter().map(|(_, path)| path).collect())
}

/// Writes `target/ssp/<name>.ssp` for every system from the packaged FMUs.
pub fn write_all(fmus: &AllPackaged) -> Result<Vec<(&'static System, PathBuf)>> {
    let mut written = Vec::new();
    for system in SYSTEMS {
        let sources: Vec<&Path> = system.components.iter().map(|c| fmus.of(c.fmu).path.as_path()).collect();
        let ssp = workspace_root().join("target/ssp").join(format!("{}.ssp", system.name));
        write(system, &sources, &ssp)?;
        written.push((system, ssp));
    }
    Ok(written)
}

/// Writes the SSP package `ssp` of `system`, whose components' FMUs are `fmus`, in their order.
pub fn write(system: &System, fmus: &[&Path], ssp: &Path) -> Result {
    if fmus.len() != system.components.len() {
        return Err(format!("{}: {} FMUs for {} components", system.name, fmus.len(), system.components.len()));
    }
    let mut archives = Vec::new();
    for (component, path) in system.components.iter().zip(fmus) {
        let bytes = read(path)?;
        let variables = model_variables(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        archives.push((component, bytes, variables));
    }
    let described: Vec<(&Component, &[Variable])> = archives.iter().map(|(c, _, v)| (*c, v.as_slice())).collect();
    let text = ssd::system_structure(system, &described)?;
    let sources: Vec<String> = system.components.iter().map(source).collect();
    let mut entries = vec![("SystemStructure.ssd", text.as_bytes(), CompressionMethod::Deflated)];
    for ((_, bytes, _), source) in archives.iter().zip(&sources) {
        // FMUs are zips already: stored as they are.
        entries.push((source.as_str(), bytes.as_slice(), CompressionMethod::Stored));
    }
    write_zip(ssp, &entries, "SSP")
}

/// Where a component's FMU lies in the package.
pub fn source(component: &Component) -> String {
    format!("resources/{}.fmu", component.fmu.model_identifier)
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

#[cfg(test)]
mod tests;
