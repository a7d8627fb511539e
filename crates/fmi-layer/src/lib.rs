//! The FMI boundary that every FMU of this workspace shares, FMI 2.0 and FMI 3.0, Co-Simulation
//! and (for a model that opts in) Model Exchange: the exported functions, the state machines, the
//! logger, FMU states and their serialization. An FMU is a type implementing [`Model`] (safe Rust
//! over its generated variable table) plus one invocation per version,
//! `fmi_layer::export_fmi2!(TheModel, log_categories = …, model_exchange = …)` (the 44 `fmi2*`
//! functions) and, for a model that offers FMI 3.0, `fmi_layer::export_fmi3!(…)` (the 83 `fmi3*`
//! functions).
//!
//! - [`Model`] (model.rs): what an FMU implements; [`CallError`] (error.rs): how a call fails.
//! - [`fmi2`], [`fmi3`]: each version's table of calls, its own bodies and its export macro.
//! - [`exports`]: the bodies both versions share; [`boundary`]: what every body shares (handles,
//!   panics caught, the master's arrays checked); with the bodies, the only places with `unsafe`
//!   and C types.
//! - [`instance`]: one instance: the state machine's phase, the experiment, the time, the model.
//! - [`state_machine`]: the phases, and what a version's table of calls tells.
//! - [`logger`]: messages to the importer, always behind a `"%s"` format.
//! - [`state_codec`]: serialized FMU states, versioned and checksummed, never a memory image.

#![deny(unsafe_op_in_unsafe_fn)]

pub mod boundary;
mod error;
mod export_shims;
pub mod exports;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod logger;
mod model;
pub mod state_codec;
pub mod state_machine;

pub use error::{CallError, CallResult};
pub use fmi2::export_macro::declares_log_categories;
pub use instance::{Experiment, Instance, Simulation};
pub use model::{
    check_finite_seed, check_finite_setting, check_scalars, check_settable, first_output_derivative,
    no_variables_of_type, output_not_settable, resolve, Model, Notes,
};
pub use state_machine::{Interface, Phase};

/// For [`export_fmi2!`]: the shims' names are made from the calls'.
#[doc(hidden)]
pub use paste;
