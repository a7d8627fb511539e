//! The FMI 2.0 Co-Simulation boundary of HalfVehicleRoll: the shared layer in `crates/fmi2-layer`
//! (exports, state machine, logger, FMU states) driving [`fmu::HalfVehicleFmu`], which maps the
//! generated variables onto the model. `exports` is the only place with C functions.

pub mod exports;
pub mod fmu;
mod mapping;

pub use fmi2_layer::{state_codec, state_machine};

/// One instance, as `fmi2Instantiate` creates it.
pub type Instance = fmi2_layer::Instance<fmu::HalfVehicleFmu>;
