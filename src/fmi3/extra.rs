//! The variables only the FMI 3.0 description has, read for `fmi3GetFloat64`: the independent
//! variable, the study's linear mode as calculated array parameters (A, B, C, D, y0 of the current
//! parameters, and the natural frequencies and damping ratios of its four modes), and the event
//! indicators as local variables. None of them can be set.

use fmi_layer::{fail, CallError, CallResult};

use crate::fmi3_variables::{Fmi3Only, EVENT_INDICATOR_REFERENCES};
use crate::model::{Parameters, StateSpace, SystemArray, SWITCHING_FUNCTIONS};

/// What a value of an FMI 3.0-only variable is computed from.
pub(crate) struct Sources<'a> {
    pub time: f64,
    pub parameters: &'a Parameters,
    pub event_indicators: &'a dyn Fn(&mut [f64; SWITCHING_FUNCTIONS]) -> CallResult,
}

/// Writes `variable`'s values (`variable.len()` of them, row-major) into `out`.
pub(crate) fn read(variable: Fmi3Only, sources: &Sources, out: &mut [f64]) -> CallResult {
    let array = match variable {
        Fmi3Only::Time => {
            out[0] = sources.time;
            return Ok(());
        }
        Fmi3Only::A => SystemArray::A,
        Fmi3Only::B => SystemArray::B,
        Fmi3Only::C => SystemArray::C,
        Fmi3Only::D => SystemArray::D,
        Fmi3Only::y0 => SystemArray::Y0,
        Fmi3Only::omega_n | Fmi3Only::zeta => {
            let modes = StateSpace::new(sources.parameters)
                .natural_modes()
                .map_err(|e| CallError(format!("{}: {e}", variable.name())))?;
            out.copy_from_slice(if variable == Fmi3Only::omega_n { &modes.omega_n } else { &modes.zeta });
            return Ok(());
        }
        Fmi3Only::event_F_lin_l
        | Fmi3Only::event_F_lin_r
        | Fmi3Only::event_delta_t_l
        | Fmi3Only::event_delta_t_r
        | Fmi3Only::event_sigma_j_l
        | Fmi3Only::event_sigma_j_r
        | Fmi3Only::event_sigma_r_l
        | Fmi3Only::event_sigma_r_r => {
            let vr = variable.value_reference();
            let Some(i) = EVENT_INDICATOR_REFERENCES.iter().position(|&r| r == vr) else {
                fail!("{} is not among ModelStructure's event indicators", variable.name());
            };
            let mut indicators = [0.0; SWITCHING_FUNCTIONS];
            (sources.event_indicators)(&mut indicators)?;
            out[0] = indicators[i];
            return Ok(());
        }
    };
    StateSpace::new(sources.parameters).write_row_major(array, out);
    Ok(())
}

/// Why `variable` cannot be set.
pub(crate) fn not_settable(variable: Fmi3Only) -> CallError {
    let name = variable.name();
    CallError(match variable {
        Fmi3Only::Time => format!("{name} is the independent variable: it cannot be set (Model Exchange: fmi3SetTime)"),
        Fmi3Only::A | Fmi3Only::B | Fmi3Only::C | Fmi3Only::D | Fmi3Only::y0 | Fmi3Only::omega_n | Fmi3Only::zeta => {
            format!("{name} is a calculated parameter: set the parameters it is calculated from")
        }
        _ => format!("{name} is a local variable (an event indicator): it cannot be set"),
    })
}
