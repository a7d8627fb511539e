//! The FMI 2.0 boundary of HalfVehicleRoll: the shared layer in `crates/fmi-layer` (exports, state
//! machine, logger, FMU states) driving [`HalfVehicleFmu`](crate::fmu::HalfVehicleFmu), which maps
//! the generated variables onto the model. `exports` is the only place with C functions.

pub mod exports;

pub use fmi_layer::{state_codec, state_machine};

/// One instance, as `fmi2Instantiate` creates it.
pub type Instance = fmi_layer::Instance<crate::fmu::HalfVehicleFmu>;
