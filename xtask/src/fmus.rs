//! Every FMU of the workspace, written down once: packaging, the SSP systems and the tests read it.

/// An FMU of the workspace: its package, its modelIdentifier, and the environment variable that
/// tells the tests where its packaged `.fmu` is.
pub struct Fmu {
    pub package: &'static str,
    pub model_identifier: &'static str,
    pub test_variable: &'static str,
}

pub const VEHICLE: Fmu =
    Fmu { package: "halfvehicleroll", model_identifier: "HalfVehicleRoll", test_variable: "HALFVEHICLEROLL_FMU" };
pub const ROAD: Fmu = Fmu { package: "roadprofile", model_identifier: "RoadProfile", test_variable: "ROADPROFILE_FMU" };

pub const SKYHOOK: Fmu = Fmu { package: "skyhook", model_identifier: "Skyhook", test_variable: "SKYHOOK_FMU" };

/// Every FMU of the workspace, in the order they are packaged: a new FMU is one more entry here.
pub const FMUS: [&Fmu; 3] = [&VEHICLE, &ROAD, &SKYHOOK];
