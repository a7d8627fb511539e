//! The FMI 2.0 Co-Simulation boundary of Skyhook: the shared layer in `crates/fmi-layer` driving
//! [`fmu::SkyhookFmu`], which maps the generated variables onto the law (`mapping.rs`). `exports`
//! is the only place with C functions.

pub mod exports;
pub mod fmu;
mod mapping;
