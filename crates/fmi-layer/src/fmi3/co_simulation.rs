//! FMI 3.0's own Co-Simulation functions: the step (which never asks for event handling, never
//! returns early and never ends the simulation), output derivatives, and the calls of the modes
//! this layer never enters.

use fmi_sys::fmi3::*;

use crate::boundary::{
    check_array, slice, slice_mut, with_instance, with_instance_resumed, write_out, CStatus, Component,
};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::CallTable;

/// The step's out-arguments: no event handling, never the simulation's end, never early; the
/// last successful time is the step's end.
type StepOutputs = (*mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64);

/// The step. With an intermediate update registered, in three parts: the step's checks, then the
/// importer's callback at the step's end for the inputs there (with no borrow of the instance
/// alive: the importer calls fmi3SetFloat64 on it), then the step along the straight line from the
/// inputs at its start to those.
pub unsafe fn do_step<M: Model, C: CallTable>(
    call: C,
    c: Component,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> CStatus {
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    let outputs = (eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime);
    let mut update = None;
    let status = with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || format!("currentCommunicationPoint={t}, communicationStepSize={h}"));
        // The out-pointers are checked before the model moves.
        for (pointer, what) in [
            (eventHandlingNeeded, "eventHandlingNeeded"),
            (terminateSimulation, "terminateSimulation"),
            (earlyReturn, "earlyReturn"),
        ] {
            check_array(pointer.cast_const(), 1, what)?;
        }
        check_array(lastSuccessfulTime.cast_const(), 1, "lastSuccessfulTime")?;
        let end = instance.check_step(t, h)?;
        match instance.intermediate_update() {
            Some(registered) => {
                let callback = (registered.callback, registered.environment, end);
                instance.begin_intermediate_update();
                update = Some(callback);
                Ok(())
            }
            // SAFETY: the out-pointers were checked above; the caller keeps the standard's contract.
            None => unsafe { step(instance, (t, h), outputs) },
        }
    });
    let Some((callback, environment, end)) = update else { return status };
    let (mut early_return_requested, mut early_return_time) = (false, end);
    // SAFETY: the importer's callback, given to fmi3InstantiateCoSimulation for this instance, with
    // its documented arguments: the step's end, inputs may be set, nothing may be read, no early
    // return; the out-arguments are ours and live for the call.
    unsafe {
        callback(environment, end, true, false, false, false, &mut early_return_requested, &mut early_return_time)
    };
    let rest = with_instance_resumed::<M, C>(c, call, |instance| {
        instance.end_intermediate_update(h)?;
        // SAFETY: as above.
        unsafe { step(instance, (t, h), outputs) }?;
        instance.end_ramp();
        Ok(())
    });
    // FMI 2.0 and 3.0 order their statuses by severity alike.
    status.max(rest)
}

/// The step itself and its out-arguments.
///
/// # Safety
/// Each out-pointer is non-null and writable (checked before by the caller).
unsafe fn step<M: Model>(instance: &mut Instance<M>, (t, h): (f64, f64), outputs: StepOutputs) -> CallResult {
    let (eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime) = outputs;
    instance.do_step(t, h)?;
    // SAFETY: per this function's contract.
    unsafe {
        write_out(eventHandlingNeeded, false, "eventHandlingNeeded")?;
        write_out(terminateSimulation, false, "terminateSimulation")?;
        write_out(earlyReturn, false, "earlyReturn")?;
        write_out(lastSuccessfulTime, instance.time(), "lastSuccessfulTime")
    }
}

pub unsafe fn get_output_derivatives<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: vr and orders hold nvr elements, values n_values.
        let (references, orders, values) = unsafe {
            (
                slice(vr, nvr, "valueReferences[]")?,
                slice(orders, nvr, "orders[]")?,
                slice_mut(values, n_values, "values[]")?,
            )
        };
        instance.trace(call.name(), move || format!("valueReferences={references:?}, orders={orders:?}"));
        crate::model::check_scalars(references.len(), values.len())?;
        instance.get_output_derivatives(references, orders, values)
    })
}

/// Event Mode's way back to Step Mode; Co-Simulation here has no event mode, so the state table
/// refuses it.
pub unsafe fn enter_step_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |_| Ok(()))
}

/// Scheduled Execution's, which no FMU here offers: the state table refuses it.
pub unsafe fn activate_model_partition<M: Model, C: CallTable>(
    call: C,
    c: Component,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> CStatus {
    with_instance::<M, C>(c, call, |_| Ok(()))
}
