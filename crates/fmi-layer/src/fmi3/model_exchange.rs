//! FMI 3.0's own Model Exchange functions (the event update, the integrator step, the counts) and
//! the clock inquiries, which an FMU without clocks answers with a message.

use fmi_sys::fmi3::*;

use crate::boundary::{check_array, slice, with_instance, write_out, CStatus, Component};
use crate::model::Model;
use crate::state_machine::CallTable;

/// The model updates its discrete state in one pass; no state jumps, no time events: an event
/// iteration ends at once.
pub unsafe fn update_discrete_states<M: Model, C: CallTable>(
    call: C,
    c: Component,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        let flags = [
            (discreteStatesNeedUpdate, "discreteStatesNeedUpdate"),
            (terminateSimulation, "terminateSimulation"),
            (nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged"),
            (valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged"),
            (nextEventTimeDefined, "nextEventTimeDefined"),
        ];
        // The master's out-arguments are checked before the model moves.
        for (pointer, what) in flags {
            check_array(pointer.cast_const(), 1, what)?;
        }
        check_array(nextEventTime.cast_const(), 1, "nextEventTime")?;
        instance.new_discrete_states()?;
        for (pointer, what) in flags {
            // SAFETY: the standard's contract: each points to one writable fmi3Boolean.
            unsafe { write_out(pointer, false, what)? };
        }
        // SAFETY: as above, one writable fmi3Float64.
        unsafe { write_out(nextEventTime, 0.0, "nextEventTime") }
    })
}

/// The model's part of an accepted integrator step ([`Model::completed_integrator_step`]); never an
/// event to enter.
pub unsafe fn completed_integrator_step<M: Model, C: CallTable>(
    call: C,
    c: Component,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance
            .trace(call.name(), move || format!("noSetFMUStatePriorToCurrentPoint={noSetFMUStatePriorToCurrentPoint}"));
        // The master's out-arguments are checked before the model moves.
        check_array(enterEventMode.cast_const(), 1, "enterEventMode")?;
        check_array(terminateSimulation.cast_const(), 1, "terminateSimulation")?;
        instance.completed_integrator_step()?;
        // SAFETY: the standard's contract: both point to the master's booleans.
        unsafe {
            write_out(enterEventMode, false, "enterEventMode")?;
            write_out(terminateSimulation, false, "terminateSimulation")
        }
    })
}

pub unsafe fn get_number_of_event_indicators<M: Model, C: CallTable>(call: C, c: Component, n: *mut usize) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        // SAFETY: the standard's contract: n points to one writable size_t.
        unsafe { write_out(n, M::EVENT_INDICATORS, "nEventIndicators") }
    })
}

pub unsafe fn get_number_of_continuous_states<M: Model, C: CallTable>(call: C, c: Component, n: *mut usize) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        // SAFETY: the standard's contract: n points to one writable size_t.
        unsafe { write_out(n, M::CONTINUOUS_STATES, "nContinuousStates") }
    })
}

/// The discrete states change only at events, in fmi3UpdateDiscreteStates: nothing to evaluate
/// apart from it (providesEvaluateDiscreteStates is false).
pub unsafe fn evaluate_discrete_states<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        crate::fail!("not provided (providesEvaluateDiscreteStates is false): use fmi3UpdateDiscreteStates")
    })
}

/// The clock functions of an FMU without clocks: any value reference is not a clock.
fn no_clocks<M: Model, C: CallTable>(call: C, c: Component, vr: *const fmi3ValueReference, nvr: usize) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: vr holds nvr elements.
        let references = unsafe { slice(vr, nvr, "valueReferences[]")? };
        instance.trace(call.name(), move || format!("valueReferences={references:?}"));
        crate::model::no_variables_of_type("Clock", references)
    })
}

/// The clock inquiries and settings, each with its own out- or in-arrays, all answered by
/// [`no_clocks`].
macro_rules! clock_functions {
    ($($name:ident($($arg:ident: $type:ty),*);)*) => {$(
        pub unsafe fn $name<M: Model, C: CallTable>(
            call: C,
            c: Component,
            vr: *const fmi3ValueReference,
            nvr: usize,
            $(_: $type),*
        ) -> CStatus {
            no_clocks::<M, C>(call, c, vr, nvr)
        }
    )*};
}

clock_functions! {
    get_interval_decimal(intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
    get_interval_fraction(counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
    get_shift_decimal(shifts: *mut fmi3Float64);
    get_shift_fraction(counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
    set_interval_decimal(intervals: *const fmi3Float64);
    set_interval_fraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    set_shift_decimal(shifts: *const fmi3Float64);
    set_shift_fraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
}
