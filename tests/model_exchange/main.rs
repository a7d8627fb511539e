//! The vehicle's Model Exchange, called in-process as a C master calls it, against references
//! written independently of the FMU's code: the equations of docs/model.md (tests/common/physics.rs)
//! for the derivatives, the Jacobians and the ModelStructure, the packaged modelDescription.xml for
//! the state order and the nominals, FMI 2.0.4 (sections 3.2.2 and 3.2.3) for what a master may
//! call and set where, and the Co-Simulation interface of the same FMU for the same numbers.
//!
//! - `described`: what the packaged model description declares (value references, nominals, the
//!   state vector, ModelStructure);
//! - `cases`: random parameter sets, states and inputs;
//! - `instance`: an instance of the linked library, and a master's Euler solver;
//! - the tests by subject: `derivatives`, `jacobians` (with the ModelStructure), `fmu_states` (saved
//!   states and reset), `refusals` (bad arguments, and what may be set where), `continuous_states`
//!   (states, nominals, events), `comfort` (the comfort states' Jacobian and ModelStructure).

// SAFETY (every unsafe block in this folder): a live component from fmi2Instantiate (or NULL where
// that is what is tested), arrays of the announced lengths or NULL, writable out-pointers or NULL,
// as the standard's contract lets a master pass them.

#[path = "../common/mod.rs"]
mod common;

mod cases;
mod described;
mod instance;

mod comfort;
mod continuous_states;
mod derivatives;
mod fmu_states;
mod jacobians;
mod refusals;

use fmi_sys::fmi2::{fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2OK};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
/// Model Exchange's number of continuous states: the vehicle's eight, then the comfort states.
pub const NX: usize = halfvehicleroll::variables::CONTINUOUS_STATES.len();
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// How far the FMU's numbers may be from the oracle's: 1e-15 of the size of the terms that make
/// them (the oracle sums the scalar equations' terms, the FMU multiplies M⁻¹ into its matrices; each
/// rounds on its own, a few units in the last place).
pub const RELATIVE: f64 = 1e-15;

pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// `actual` is `expected` to [`RELATIVE`] of `size` (exactly, where the size is 0).
pub fn close(actual: f64, expected: f64, size: f64) -> bool {
    (actual - expected).abs() <= RELATIVE * size
}

/// The FMU's derivatives (in docs/model.md's order, [`described::from_me`]) are the equations'
/// ẋ = A x + B u for `physics` at (x, u), each [`close`] to its terms' size; `context` names the
/// case in a failure.
pub fn assert_derivatives_are_the_equations(
    derivatives: &[f64; 8],
    physics: &common::physics::Physics,
    x: &[f64; 8],
    u: &[f64; 6],
    context: &str,
) {
    let expected = common::physics::derivatives(physics, x, u);
    for (i, ((value, size), fmu)) in expected.iter().zip(derivatives).enumerate() {
        let state = common::physics::STATES[i];
        assert!(close(*fmu, *value, *size), "{context}: d{state}/dt = {fmu}, the equations give {value}");
    }
}
