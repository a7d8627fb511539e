//! FMI 2.0: its table of calls, its own bodies (where its arguments differ from FMI 3.0's) and
//! [`crate::export_fmi2!`], which exports them with the shared ones under the standard's names.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names
#![allow(clippy::missing_safety_doc)] // the contract is the standard's (see `crate::boundary`)
#![allow(clippy::too_many_arguments)] // the standard's arguments, and the call

mod calls;
mod co_simulation;
pub(crate) mod export_macro;
mod life_cycle;
mod variables;

use std::ffi::CStr;

pub use calls::Call;

/// The standard's types, for the exported signatures.
pub use fmi_sys::fmi2 as types;

/// Every body the export macro names: FMI 2.0's own and the shared ones.
#[doc(hidden)]
pub mod bodies {
    pub use super::co_simulation::*;
    pub use super::life_cycle::*;
    pub use super::variables::*;
    pub use crate::exports::*;
}

/// What `fmi2GetTypesPlatform` returns.
pub const TYPES_PLATFORM: &CStr = c"default";
/// What `fmi2GetVersion` returns.
pub const VERSION: &CStr = c"2.0";
