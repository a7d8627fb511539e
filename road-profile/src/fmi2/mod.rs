//! The FMI 2.0 Co-Simulation boundary of RoadProfile: the shared layer in `crates/fmi-layer`
//! driving [`fmu::RoadProfileFmu`], which maps the generated variables onto the road. `exports` is
//! the only place with C functions.

pub mod exports;
pub mod fmu;
mod mapping;
