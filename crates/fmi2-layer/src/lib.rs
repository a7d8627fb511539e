//! The FMI 2.0 boundary that every FMU of this workspace shares, Co-Simulation and (for a model
//! that opts in) Model Exchange: the exported `fmi2*` functions, the state machines, the logger,
//! FMU states and their serialization. An FMU is a type implementing [`Model`] (safe Rust over its
//! generated variable table) plus one invocation,
//! `fmi2_layer::export_fmi2!(TheModel, log_categories = …, model_exchange = …)` (see the macro),
//! which defines the 44 C functions for it.
//!
//! - [`Model`] (model.rs): what an FMU implements; [`CallError`] (error.rs): how a call fails.
//! - [`export_fmi2!`] (export_macro.rs): the 44 C functions of one FMU library.
//! - [`exports`]: generic bodies of the exported functions, the only place with `unsafe` and C types.
//! - [`instance`]: one instance: the state machine's phase, the experiment, the time, the model.
//! - [`state_machine`]: the one table of which call is legal in which state, per interface.
//! - [`logger`]: messages to the importer, always behind a `"%s"` format.
//! - [`state_codec`]: serialized FMU states, versioned and checksummed, never a memory image.

#![deny(unsafe_op_in_unsafe_fn)]

mod error;
mod export_macro;
pub mod exports;
pub mod instance;
pub mod logger;
mod model;
pub mod state_codec;
pub mod state_machine;

pub use error::{CallError, CallResult};
pub use export_macro::declares_log_categories;
pub use instance::{Experiment, Instance, Simulation};
pub use model::{
    check_finite_seed, check_finite_setting, check_settable, first_output_derivative, no_variables_of_type,
    output_not_settable, resolve, Model, Notes,
};
pub use state_machine::{Interface, Phase};

/// For [`export_fmi2!`]: the shims' names are made from the calls'.
#[doc(hidden)]
pub use paste;
