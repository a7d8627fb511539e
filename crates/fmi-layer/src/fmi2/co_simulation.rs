//! FMI 2.0's own Co-Simulation functions (input and output derivatives, the step, the status
//! inquiries) and Model Exchange's event iteration and integrator step, whose arguments are FMI
//! 2.0's.

use fmi_sys::fmi2::*;

use crate::boundary::{check_array, slice, slice_mut, with_instance, write_out};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::logger::Status;
use crate::model::Model;
use crate::state_machine::CallTable;

pub unsafe fn set_real_input_derivatives<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: vr, order and value hold nvr elements each.
        let (references, orders, values) =
            unsafe { (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice(value, nvr, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}, order={orders:?}, value={values:?}"));
        instance.set_input_derivatives(references, orders, values)
    })
}

pub unsafe fn get_real_output_derivatives<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: vr, order and value hold nvr elements each.
        let (references, orders, values) =
            unsafe { (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice_mut(value, nvr, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}, order={orders:?}"));
        instance.get_output_derivatives(references, orders, values)
    })
}

pub unsafe fn do_step<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || {
            format!(
                "currentCommunicationPoint={currentCommunicationPoint}, communicationStepSize={communicationStepSize}"
            )
        });
        instance.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

pub unsafe fn cancel_step<M: Model, C: CallTable>(call: C, c: fmi2Component) -> fmi2Status {
    // The state table makes this an illegal call in every state: no step is ever pending.
    with_instance::<M, C>(c, call, |_| Ok(()))
}

/// A status query: traced, then answered by `answer`, which gives `None` for a status kind this FMU
/// has no value for. Steps never pend, so only fmi2LastSuccessfulTime (Real) and fmi2Terminated
/// (Boolean) are answered; the rest get fmi2Discard, as the standard asks, not an error.
fn status_query<M: Model, C: CallTable>(
    c: fmi2Component,
    call: C,
    kind: fmi2StatusKind,
    answer: impl FnOnce(&mut Instance<M>) -> Option<CallResult>,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("s={kind}"));
        answer(instance).unwrap_or_else(|| {
            let message =
                format!("{}: status kind {kind} has no value here: this FMU never returns fmi2Pending", call.name());
            instance.report(Status::Discard, &message);
            Ok(())
        })
    })
}

pub unsafe fn get_status<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    status_query::<M, C>(c, call, s, |_| None)
}

pub unsafe fn get_real_status<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    status_query::<M, C>(c, call, s, |instance| {
        // SAFETY: the standard's contract: `value` points to one writable fmi2Real.
        (s == fmi2StatusKind_fmi2LastSuccessfulTime).then(|| unsafe { write_out(value, instance.time(), "value") })
    })
}

pub unsafe fn get_integer_status<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    status_query::<M, C>(c, call, s, |_| None)
}

pub unsafe fn get_boolean_status<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // The FMU never asks the master to stop.
    status_query::<M, C>(c, call, s, |_| {
        // SAFETY: the standard's contract: `value` points to one writable fmi2Boolean.
        (s == fmi2StatusKind_fmi2Terminated).then(|| unsafe { write_out(value, 0, "value") })
    })
}

pub unsafe fn get_string_status<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    status_query::<M, C>(c, call, s, |_| None)
}

/// The model updates its discrete state in one pass; no state jumps, no time events: an event
/// iteration ends at once.
pub unsafe fn new_discrete_states<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        // The master's struct is checked before the model moves.
        check_array(fmi2eventInfo.cast_const(), 1, "fmi2eventInfo")?;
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

/// The model's part of an accepted integrator step ([`Model::completed_integrator_step`]); never an
/// event to enter.
pub unsafe fn completed_integrator_step<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance
            .trace(call.name(), move || format!("noSetFMUStatePriorToCurrentPoint={noSetFMUStatePriorToCurrentPoint}"));
        // The master's out-arguments are checked before the model moves.
        check_array(enterEventMode.cast_const(), 1, "enterEventMode")?;
        check_array(terminateSimulation.cast_const(), 1, "terminateSimulation")?;
        instance.completed_integrator_step()?;
        // SAFETY: the standard's contract: both point to the master's booleans.
        unsafe {
            write_out(enterEventMode, 0, "enterEventMode")?;
            write_out(terminateSimulation, 0, "terminateSimulation")
        }
    })
}
