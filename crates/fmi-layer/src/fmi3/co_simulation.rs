//! FMI 3.0's own Co-Simulation functions: the step (which never asks for event handling, never
//! returns early and never ends the simulation), output derivatives, and the calls of the modes
//! this layer never enters.

use fmi_sys::fmi3::*;

use crate::boundary::{slice, slice_mut, with_instance, write_out, CStatus, Component};
use crate::model::Model;
use crate::state_machine::CallTable;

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
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || {
            format!(
                "currentCommunicationPoint={currentCommunicationPoint}, communicationStepSize={communicationStepSize}"
            )
        });
        // The out-pointers are checked before the model moves.
        for (pointer, what) in [
            (eventHandlingNeeded, "eventHandlingNeeded"),
            (terminateSimulation, "terminateSimulation"),
            (earlyReturn, "earlyReturn"),
        ] {
            crate::boundary::check_array(pointer.cast_const(), 1, what)?;
        }
        crate::boundary::check_array(lastSuccessfulTime.cast_const(), 1, "lastSuccessfulTime")?;
        instance.do_step(currentCommunicationPoint, communicationStepSize)?;
        // SAFETY: the standard's contract: each points to one writable value of its type.
        unsafe {
            write_out(eventHandlingNeeded, false, "eventHandlingNeeded")?;
            write_out(terminateSimulation, false, "terminateSimulation")?;
            write_out(earlyReturn, false, "earlyReturn")?;
            write_out(lastSuccessfulTime, instance.time(), "lastSuccessfulTime")
        }
    })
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
