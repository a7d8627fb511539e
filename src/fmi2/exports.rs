//! Every exported `fmi2*` function of FMI 2.0 Co-Simulation, and nothing else: each checks its
//! pointers, catches panics, and makes one call into [`Instance`]. The `const _` line after each
//! function checks its signature against the standard's header at compile time.
//!
//! The functions that take pointers are `unsafe`: their safety contract is the FMI 2.0 standard's
//! (a component from `fmi2Instantiate`, arrays as long as their announced lengths, NUL-terminated
//! strings). Within that contract nothing a caller passes can crash or unwind.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names
#![allow(clippy::missing_safety_doc)] // the contract is the standard's, stated above

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use super::instance::{CallError, CallResult, Instance, Simulation};
use super::logger::{read_c_string, Category, Logger, Status};
use super::state_codec;
use super::state_machine::Call;
use crate::variables::{GUID, MODEL_IDENTIFIER};

/// What `fmi2Instantiate` hands out: the instance behind a tag that marks it as live, so that a
/// freed or foreign pointer is refused instead of used in most cases. `repr(C)` puts the tag first,
/// so checking it reads only the first 8 bytes behind a pointer.
#[repr(C)]
struct Handle {
    tag: u64,
    instance: Instance,
}

const LIVE: u64 = 0x4856_5223_4c49_5645;

/// Runs `body` on the instance behind `c` within the state machine, folding its statuses.
fn with_instance(c: fmi2Component, call: Call, body: impl FnOnce(&mut Instance) -> CallResult) -> fmi2Status {
    let Some(handle) = handle(c) else {
        return fmi2Status_fmi2Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let instance = &mut handle.instance;
        let result = instance.begin(call).and_then(|()| body(instance));
        instance.finish(call, result)
    }));
    match outcome {
        Ok(status) => status.to_fmi(),
        Err(_) => {
            let result = Err(CallError("internal error (a panic was caught); please report it".into()));
            handle.instance.finish(call, result);
            fmi2Status_fmi2Error
        }
    }
}

fn handle<'a>(c: fmi2Component) -> Option<&'a mut Handle> {
    if c.is_null() {
        return None;
    }
    // SAFETY: a non-null fmi2Component is, by the FMI contract, a pointer this library returned
    // from fmi2Instantiate and has not freed. The tag, first in the repr(C) Handle, is read alone
    // before the whole is used, which refuses most violations of that contract.
    unsafe { (c.cast::<u64>().read() == LIVE).then(|| &mut *c.cast::<Handle>()) }
}

/// Runs `f`, or gives `fallback` if it panics: nothing unwinds into the host.
fn guard<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// The `n` elements at `ptr`.
///
/// # Safety
/// A non-null `ptr` points to `n` initialised, aligned elements valid for the duration of the call.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(CallError(format!("{what} is NULL but {n} elements were announced")));
    }
    // SAFETY: non-null, and valid for n elements per this function's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The `n` writable elements at `ptr`.
///
/// # Safety
/// A non-null `ptr` points to `n` aligned elements, writable and unaliased for the call.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(CallError(format!("{what} is NULL but {n} elements were announced")));
    }
    // SAFETY: non-null, and valid and exclusive for n elements per this function's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// Writes through an out-pointer.
///
/// # Safety
/// A non-null `ptr` is valid for a write of `T`.
unsafe fn write_out<T>(ptr: *mut T, value: T, what: &str) -> CallResult {
    if ptr.is_null() {
        return Err(CallError(format!("{what} is NULL")));
    }
    // SAFETY: non-null and writable per this function's contract.
    unsafe { ptr.write(value) };
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Inquiry and logging
// ---------------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}
const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}
const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, Call::SetDebugLogging, |instance| {
        // SAFETY: the standard's contract for `categories`: nCategories valid string pointers.
        let pointers = unsafe { slice(categories, nCategories, "categories[]") }?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            // SAFETY: each entry is null or a NUL-terminated string, valid for the call.
            names.push(unsafe { read_c_string(p) }.ok_or_else(|| CallError("a category is NULL".into()))?);
        }
        let names: Vec<&str> = names.iter().map(|n| n.as_ref()).collect();
        instance.set_debug_logging(loggingOn != 0, &names);
        Ok(())
    })
}
const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);

// ---------------------------------------------------------------------------------------------
// Life cycle
// ---------------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(std::ptr::null_mut(), || {
        // SAFETY: `functions` is null or points to the master's callback struct for this call.
        let (callback, environment) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: the strings are null or NUL-terminated, valid for the call.
        let (name, guid) = unsafe { (read_c_string(instanceName), read_c_string(fmuGUID)) };
        let logger = Logger::new(callback, environment, name.as_deref().unwrap_or(""), loggingOn != 0);
        let refuse = |message: String| {
            logger.log(Status::Error, Category::StatusError, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return refuse("instanceName is NULL".into());
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return refuse(format!("{MODEL_IDENTIFIER} is a Co-Simulation FMU only; fmuType {fmuType} refused"));
        }
        match guid.as_deref() {
            Some(g) if g == GUID => {}
            None => return refuse("fmuGUID is NULL".into()),
            Some(other) => {
                return refuse(format!(
                    "GUID \"{other}\" does not match this binary's {GUID}: the modelDescription.xml and the library are from different builds"
                ))
            }
        }
        match Instance::new(logger) {
            Ok(instance) => Box::into_raw(Box::new(Handle { tag: LIVE, instance })).cast(),
            Err(CallError(message)) => {
                eprintln!("{MODEL_IDENTIFIER}: fmi2Instantiate: {message}");
                std::ptr::null_mut()
            }
        }
    })
}
const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    guard((), || {
        if let Some(handle) = handle(c) {
            handle.tag = 0;
            // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed exactly once: the
            // tag was live and is now cleared.
            drop(unsafe { Box::from_raw(c.cast::<Handle>()) });
        }
    })
}
const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::SetupExperiment, |instance| {
        instance.trace(|| {
            format!("fmi2SetupExperiment(toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime})")
        });
        instance.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
    })
}
const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::EnterInitializationMode, |instance| {
        instance.enter_initialization_mode();
        Ok(())
    })
}
const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::ExitInitializationMode, |instance| {
        instance.exit_initialization_mode();
        Ok(())
    })
}
const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Terminate, |instance| {
        instance.terminate();
        Ok(())
    })
}
const _: fmi2TerminateTYPE = Some(fmi2Terminate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Reset, Instance::reset)
}
const _: fmi2ResetTYPE = Some(fmi2Reset);

// ---------------------------------------------------------------------------------------------
// Variables
// ---------------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::GetReal, |instance| {
        // SAFETY: the standard's contract: vr and value hold nvr elements each.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) };
        instance.get_real(references, values)
    })
}
const _: fmi2GetRealTYPE = Some(fmi2GetReal);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::SetReal, |instance| {
        // SAFETY: the standard's contract: vr and value hold nvr elements each.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?) };
        instance.trace(|| format!("fmi2SetReal(vr={references:?}, value={values:?})"));
        instance.set_real(references, values)
    })
}
const _: fmi2SetRealTYPE = Some(fmi2SetReal);

/// The Integer, Boolean and String getters and setters: the FMU has no such variables, so any value
/// reference is unknown; the value array is still checked as the standard's contract requires.
fn no_variables<T>(
    c: fmi2Component,
    call: Call,
    type_name: &str,
    vr: *const u32,
    nvr: usize,
    value: *const T,
) -> fmi2Status {
    with_instance(c, call, |instance| {
        // SAFETY: the standard's contract: vr and value hold nvr elements each.
        let references = unsafe { slice(vr, nvr, "vr[]")? };
        // SAFETY: as above; only checked for null, never read.
        unsafe { slice(value, nvr, "value[]")? };
        instance.no_variables_of_type(type_name, references)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    no_variables(c, Call::GetInteger, "Integer", vr, nvr, value.cast_const())
}
const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    no_variables(c, Call::GetBoolean, "Boolean", vr, nvr, value.cast_const())
}
const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    no_variables(c, Call::GetString, "String", vr, nvr, value.cast_const())
}
const _: fmi2GetStringTYPE = Some(fmi2GetString);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    no_variables(c, Call::SetInteger, "Integer", vr, nvr, value)
}
const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    no_variables(c, Call::SetBoolean, "Boolean", vr, nvr, value)
}
const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    no_variables(c, Call::SetString, "String", vr, nvr, value)
}
const _: fmi2SetStringTYPE = Some(fmi2SetString);

// ---------------------------------------------------------------------------------------------
// FMU state and its serialisation, directional derivatives
// ---------------------------------------------------------------------------------------------

/// Keeps `simulation` as an FMU state of the instance behind `*FMUstate`: in place when that already
/// is one of its states, else as a new one whose handle is written back.
///
/// # Safety
/// `FMUstate` is null or valid for reading and writing one pointer.
unsafe fn keep_state(instance: &mut Instance, FMUstate: *mut fmi2FMUstate, simulation: Simulation) -> CallResult {
    // SAFETY: per this function's contract.
    let slot = unsafe { FMUstate.as_mut() }.ok_or_else(|| CallError("FMUstate is NULL".into()))?;
    *slot = instance.keep_state(*slot, simulation)?;
    Ok(())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, Call::GetFMUstate, |instance| {
        let simulation = instance.simulation().clone();
        // SAFETY: the standard's contract: FMUstate points to one fmi2FMUstate.
        unsafe { keep_state(instance, FMUstate, simulation) }
    })
}
const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance(c, Call::SetFMUstate, |instance| instance.restore_state(FMUstate))
}
const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, Call::FreeFMUstate, |instance| {
        // SAFETY: the standard's contract: FMUstate points to one fmi2FMUstate.
        let Some(slot) = (unsafe { FMUstate.as_mut() }) else { return Ok(()) };
        if !slot.is_null() {
            instance.free_state(*slot)?;
            *slot = std::ptr::null_mut();
        }
        Ok(())
    })
}
const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance(c, Call::SerializedFMUstateSize, |instance| {
        instance.saved_state(FMUstate)?;
        // SAFETY: the standard's contract: size points to one writable size_t.
        unsafe { write_out(size, state_codec::SERIALIZED_LENGTH, "size") }
    })
}
const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, Call::SerializeFMUstate, |instance| {
        let bytes = state_codec::encode(instance.saved_state(FMUstate)?);
        if size < bytes.len() {
            return Err(CallError(format!(
                "size = {size}, but the state needs {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        // SAFETY: the standard's contract: serializedState holds `size` writable bytes.
        let buffer = unsafe { slice_mut(serializedState.cast::<u8>(), bytes.len(), "serializedState") }?;
        buffer.copy_from_slice(&bytes);
        Ok(())
    })
}
const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, Call::DeSerializeFMUstate, |instance| {
        // SAFETY: the standard's contract: serializedState holds `size` readable bytes.
        let bytes = unsafe { slice(serializedState.cast::<u8>(), size, "serializedState") }?;
        let simulation = state_codec::decode(bytes).map_err(CallError)?;
        // SAFETY: the standard's contract: FMUstate points to one fmi2FMUstate.
        unsafe { keep_state(instance, FMUstate, simulation) }
    })
}
const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::GetDirectionalDerivative, |instance| {
        // SAFETY: the standard's contract: the unknown arrays hold nUnknown elements, the known ones nKnown.
        let (unknowns, knowns, seed, result) = unsafe {
            (
                slice(vUnknown_ref, nUnknown, "vUnknown_ref[]")?,
                slice(vKnown_ref, nKnown, "vKnown_ref[]")?,
                slice(dvKnown, nKnown, "dvKnown[]")?,
                slice_mut(dvUnknown, nUnknown, "dvUnknown[]")?,
            )
        };
        instance.get_directional_derivative(unknowns, knowns, seed, result)
    })
}
const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

// ---------------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::SetRealInputDerivatives, |instance| {
        // SAFETY: the standard's contract: vr, order and value hold nvr elements each.
        let (references, orders, values) =
            unsafe { (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice(value, nvr, "value[]")?) };
        instance
            .trace(|| format!("fmi2SetRealInputDerivatives(vr={references:?}, order={orders:?}, value={values:?})"));
        instance.set_input_derivatives(references, orders, values)
    })
}
const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::GetRealOutputDerivatives, |instance| {
        // SAFETY: the standard's contract: vr, order and value hold nvr elements each.
        let (references, orders, values) =
            unsafe { (slice(vr, nvr, "vr[]")?, slice(order, nvr, "order[]")?, slice_mut(value, nvr, "value[]")?) };
        instance.get_output_derivatives(references, orders, values)
    })
}
const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Call::DoStep, |instance| {
        instance.trace(|| format!("fmi2DoStep(currentCommunicationPoint={currentCommunicationPoint}, communicationStepSize={communicationStepSize})"));
        instance.do_step(currentCommunicationPoint, communicationStepSize)
    })
}
const _: fmi2DoStepTYPE = Some(fmi2DoStep);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // The state table makes this an illegal call in every state: no step is ever pending.
    with_instance(c, Call::CancelStep, |_| Ok(()))
}
const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);

/// A status kind this FMU has no value for: steps never pend, so only fmi2LastSuccessfulTime (Real)
/// and fmi2Terminated (Boolean) are answered. fmi2Discard, as the standard asks, not an error.
fn no_status(instance: &mut Instance, function: &str, kind: fmi2StatusKind) -> CallResult {
    instance.report(
        Status::Discard,
        &format!("{function}: status kind {kind} has no value here: this FMU never returns fmi2Pending"),
    );
    Ok(())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    with_instance(c, Call::GetStatus, |instance| no_status(instance, "fmi2GetStatus", s))
}
const _: fmi2GetStatusTYPE = Some(fmi2GetStatus);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    with_instance(c, Call::GetRealStatus, |instance| match s {
        // SAFETY: the standard's contract: `value` points to one writable fmi2Real.
        fmi2StatusKind_fmi2LastSuccessfulTime => unsafe { write_out(value, instance.time(), "value") },
        _ => no_status(instance, "fmi2GetRealStatus", s),
    })
}
const _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, Call::GetIntegerStatus, |instance| no_status(instance, "fmi2GetIntegerStatus", s))
}
const _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Call::GetBooleanStatus, |instance| match s {
        // The FMU never asks the master to stop.
        // SAFETY: the standard's contract: `value` points to one writable fmi2Boolean.
        fmi2StatusKind_fmi2Terminated => unsafe { write_out(value, 0, "value") },
        _ => no_status(instance, "fmi2GetBooleanStatus", s),
    })
}
const _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, Call::GetStringStatus, |instance| no_status(instance, "fmi2GetStringStatus", s))
}
const _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
