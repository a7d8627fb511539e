//! The variables only the FMI 3.0 description has, read for `fmi3GetFloat64`: the independent
//! variable, the study's linear mode as calculated array parameters (A, B, C, D, y0 of the current
//! parameters, and the natural frequencies and damping ratios of its four modes), and the event
//! indicators as local variables. None of them can be set.

use std::cell::OnceCell;

use fmi_layer::{fail, CallError, CallResult};

use crate::fmi3_variables::{Fmi3Only, EVENT_INDICATOR_REFERENCES};
use crate::model::{ModalError, NaturalModes, Parameters, StateSpace, SystemArray, SWITCHING_FUNCTIONS};

/// What the values of FMI 3.0-only variables are computed from, for one `fmi3GetFloat64`: the
/// linear system, its modes and the event indicators are each worked out once, at the first
/// variable that needs them.
pub(crate) struct Sources<'a> {
    time: f64,
    parameters: &'a Parameters,
    event_indicators: &'a dyn Fn(&mut [f64; SWITCHING_FUNCTIONS]) -> CallResult,
    system: OnceCell<StateSpace>,
    modes: OnceCell<Result<NaturalModes, ModalError>>,
    indicators: OnceCell<[f64; SWITCHING_FUNCTIONS]>,
}

impl<'a> Sources<'a> {
    pub(crate) fn new(
        time: f64,
        parameters: &'a Parameters,
        event_indicators: &'a dyn Fn(&mut [f64; SWITCHING_FUNCTIONS]) -> CallResult,
    ) -> Self {
        let (system, modes, indicators) = (OnceCell::new(), OnceCell::new(), OnceCell::new());
        Self { time, parameters, event_indicators, system, modes, indicators }
    }

    /// The study's linear mode of the current parameters (not the current mode, with lift-off).
    fn system(&self) -> &StateSpace {
        self.system.get_or_init(|| StateSpace::new(self.parameters))
    }

    fn indicators(&self) -> CallResult<&[f64; SWITCHING_FUNCTIONS]> {
        if let Some(indicators) = self.indicators.get() {
            return Ok(indicators);
        }
        let mut indicators = [0.0; SWITCHING_FUNCTIONS];
        (self.event_indicators)(&mut indicators)?;
        Ok(self.indicators.get_or_init(|| indicators))
    }

    /// Writes `variable`'s values (`variable.len()` of them, row-major) into `out`.
    pub(crate) fn read(&self, variable: Fmi3Only, out: &mut [f64]) -> CallResult {
        let array = match variable {
            Fmi3Only::Time => {
                out[0] = self.time;
                return Ok(());
            }
            Fmi3Only::A => SystemArray::A,
            Fmi3Only::B => SystemArray::B,
            Fmi3Only::C => SystemArray::C,
            Fmi3Only::D => SystemArray::D,
            Fmi3Only::y0 => SystemArray::Y0,
            Fmi3Only::omega_n | Fmi3Only::zeta => {
                let modes = self.modes.get_or_init(|| self.system().natural_modes());
                let modes = modes.as_ref().map_err(|e| CallError(format!("{}: {e}", variable.name())))?;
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
                out[0] = self.indicators()?[i];
                return Ok(());
            }
        };
        self.system().write_row_major(array, out);
        Ok(())
    }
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
