//! The FMI 3.0 boundary of HalfVehicleRoll: the same [`HalfVehicleFmu`](crate::fmu::HalfVehicleFmu)
//! the FMI 2.0 one drives, with the variables only FMI 3.0 has (`extra`), exported by the shared
//! layer's FMI 3.0 macro from the same library (`exports`).

pub mod exports;
pub(crate) mod extra;

/// One instance, as `fmi3Instantiate…` creates it.
pub type Instance = fmi_layer::Instance<crate::fmu::HalfVehicleFmu>;
