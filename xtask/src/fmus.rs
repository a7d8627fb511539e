//! Every FMU of the workspace, written down once: packaging, the SSP systems and the tests read it.

/// An FMU of the workspace: its package, its modelIdentifier, and the environment variable that
/// tells the tests where its packaged `.fmu` is.
pub struct Fmu {
    pub package: &'static str,
    pub model_identifier: &'static str,
    pub test_variable: &'static str,
    /// The folder, from the workspace root, of the FMU's hand-written documentation page
    /// (`page.html` and what it links to), beside its modelDescription.xml: see `documentation`.
    pub documentation: &'static str,
    /// Its FMI 3.0 variant, packaged beside it as `target/fmu/fmi3/<modelIdentifier>.fmu` from
    /// the same library: None for an FMI 2.0 FMU only.
    pub fmi3: Option<Fmi3>,
}

/// An FMU's FMI 3.0 package.
pub struct Fmi3 {
    /// The folder, under the build script's OUT_DIR, that holds the package's own files:
    /// modelDescription.xml and what goes beside it (terminalsAndIcons/...), all packaged as they are.
    pub out_dir_folder: &'static str,
    /// The environment variable that tells the tests where the packaged FMI 3.0 `.fmu` is.
    pub test_variable: &'static str,
}

pub const VEHICLE: Fmu = Fmu {
    package: "halfvehicleroll",
    model_identifier: "HalfVehicleRoll",
    test_variable: "HALFVEHICLEROLL_FMU",
    documentation: "modelDescription/documentation",
    fmi3: Some(Fmi3 { out_dir_folder: "fmi3", test_variable: "HALFVEHICLEROLL_FMI3_FMU" }),
};
pub const ROAD: Fmu = Fmu {
    package: "roadprofile",
    model_identifier: "RoadProfile",
    test_variable: "ROADPROFILE_FMU",
    documentation: "road-profile/modelDescription/documentation",
    fmi3: None,
};

pub const SKYHOOK: Fmu = Fmu {
    package: "skyhook",
    model_identifier: "Skyhook",
    test_variable: "SKYHOOK_FMU",
    documentation: "skyhook/modelDescription/documentation",
    fmi3: None,
};

/// Every FMU of the workspace, in the order they are packaged: a new FMU is one more entry here.
pub const FMUS: [&Fmu; 3] = [&VEHICLE, &ROAD, &SKYHOOK];
