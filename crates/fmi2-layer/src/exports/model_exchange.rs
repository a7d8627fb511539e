//! The bodies of the Model Exchange functions: the master's solver sets the time and the
//! continuous states and asks for their derivatives and event indicators; at an event the model
//! updates its discrete state in one pass. Each checks its pointers and makes one
//! call into [`Instance`], like the other bodies of [`crate::exports`].

use fmi_sys::fmi2::*;

use super::{slice, slice_mut, with_instance, write_out};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::Call;

pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterEventMode, |instance| {
        instance.trace(Call::EnterEventMode.name(), String::new);
        instance.enter_event_mode();
        Ok(())
    })
}

/// The model updates its discrete state in one pass; no state jumps, no time events: an event
/// iteration ends at once.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    with_instance::<M>(c, Call::NewDiscreteStates, |instance| {
        instance.trace(Call::NewDiscreteStates.name(), String::new);
        // The master's struct is checked before the model moves.
        super::check_array(fmi2eventInfo.cast_const(), 1, "fmi2eventInfo")?;
        instance.new_discrete_states()?;
        let nothing = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        // SAFETY: the standard's contract: fmi2eventInfo points to the master's struct.
        unsafe { write_out(fmi2eventInfo, nothing, "fmi2eventInfo") }
    })
}

pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterContinuousTimeMode, |instance| {
        instance.trace(Call::EnterContinuousTimeMode.name(), String::new);
        instance.enter_continuous_time_mode();
        Ok(())
    })
}

/// Nothing to do after an accepted integrator step, and never an event to enter.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, Call::CompletedIntegratorStep, |instance| {
        instance.trace(Call::CompletedIntegratorStep.name(), move || {
            format!("noSetFMUStatePriorToCurrentPoint={noSetFMUStatePriorToCurrentPoint}")
        });
        // SAFETY: the standard's contract: both point to the master's booleans.
        unsafe {
            write_out(enterEventMode, 0, "enterEventMode")?;
            write_out(terminateSimulation, 0, "terminateSimulation")
        }
    })
}

pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with_instance::<M>(c, Call::SetTime, |instance| {
        instance.trace(Call::SetTime.name(), move || format!("time={time}"));
        instance.set_time(time)
    })
}

pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    with_instance::<M>(c, Call::SetContinuousStates, |instance| {
        // SAFETY: the standard's contract: x holds nx elements.
        let states = unsafe { slice(x, nx, "x[]")? };
        instance.trace(Call::SetContinuousStates.name(), move || format!("x={states:?}"));
        instance.set_continuous_states(states)
    })
}

/// The getters of an array of `n` values (the states' derivatives, the event indicators, the
/// states, their nominals): the master's array, zeroed, then filled by `fill`.
///
/// # Safety
/// The standard's contract: `values` holds `n` elements.
unsafe fn get_array<M: Model>(
    c: fmi2Component,
    call: Call,
    values: *mut fmi2Real,
    n: usize,
    what: &'static str,
    fill: impl FnOnce(&Instance<M>, &mut [f64]) -> CallResult,
) -> fmi2Status {
    with_instance::<M>(c, call, |instance| {
        // SAFETY: this function's contract.
        let values = unsafe { slice_mut(values, n, what)? };
        instance.trace(call.name(), move || format!("n={n}"));
        fill(instance, values)
    })
}

pub unsafe fn get_derivatives<M: Model>(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the standard's contract: derivatives holds nx elements.
    unsafe { get_array(c, Call::GetDerivatives, derivatives, nx, "derivatives[]", Instance::<M>::derivatives) }
}

pub unsafe fn get_event_indicators<M: Model>(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    // SAFETY: the standard's contract: eventIndicators holds ni elements.
    unsafe {
        get_array(
            c,
            Call::GetEventIndicators,
            eventIndicators,
            ni,
            "eventIndicators[]",
            Instance::<M>::event_indicators,
        )
    }
}

pub unsafe fn get_continuous_states<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the standard's contract: x holds nx elements.
    unsafe { get_array(c, Call::GetContinuousStates, x, nx, "x[]", Instance::<M>::continuous_states) }
}

pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the standard's contract: x_nominal holds nx elements.
    unsafe {
        get_array(
            c,
            Call::GetNominalsOfContinuousStates,
            x_nominal,
            nx,
            "x_nominal[]",
            Instance::<M>::nominals_of_continuous_states,
        )
    }
}
