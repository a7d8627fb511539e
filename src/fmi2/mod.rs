//! The FMI 2.0 Co-Simulation boundary. `exports` is the only place with `unsafe` and C types; the
//! rest is safe Rust over the generated variable table and the model.

pub mod exports;
pub mod instance;
pub mod logger;
pub mod state_codec;
pub mod state_machine;
