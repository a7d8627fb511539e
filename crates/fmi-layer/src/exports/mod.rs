//! The bodies of the exported functions that FMI 2.0 and FMI 3.0 share, generic over the
//! [`Model`](crate::Model) and over the version's table of calls: each checks its pointers,
//! catches panics (through [`crate::boundary`]) and makes one call into
//! [`Instance`](crate::Instance). The version-specific bodies are in `fmi2` and `fmi3`; the
//! export macros name a body from either.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names
#![allow(clippy::missing_safety_doc)] // the contract is the standard's (see `crate::boundary`)

mod fmu_states;
mod life_cycle;
mod model_exchange;
pub(crate) mod variables;

pub use fmu_states::*;
pub use life_cycle::*;
pub use model_exchange::*;
