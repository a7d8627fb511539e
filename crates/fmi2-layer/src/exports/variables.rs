//! Getting and setting variables: Real, Integer and Boolean through the model, String refused.

use fmi_sys::fmi2::*;

use super::{check_array, slice, slice_mut, with_instance, Plain};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::Call;

/// The typed getters: `get` reads `nvr` values into the master's array.
///
/// # Safety
/// The standard's contract: `vr` and `value` hold `nvr` elements each.
#[inline]
unsafe fn get_values<M: Model, T: std::fmt::Debug + Plain>(
    c: fmi2Component,
    call: Call,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *mut T),
    get: impl FnOnce(&Instance<M>, &[u32], &mut [T]) -> CallResult,
) -> fmi2Status {
    with_instance::<M>(c, call, |instance| {
        // SAFETY: per this function's contract.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}"));
        get(instance, references, values)
    })
}

/// The typed setters: `set` applies all `nvr` values of the master's array, or none.
///
/// # Safety
/// The standard's contract: `vr` and `value` hold `nvr` elements each.
#[inline]
unsafe fn set_values<M: Model, T: std::fmt::Debug>(
    c: fmi2Component,
    call: Call,
    (vr, nvr, value): (*const fmi2ValueReference, usize, *const T),
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> CallResult,
) -> fmi2Status {
    with_instance::<M>(c, call, |instance| {
        // SAFETY: per this function's contract.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}, value={values:?}"));
        set(instance, references, values)
    })
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, Call::GetReal, (vr, nvr, value), Instance::<M>::get_real) }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, Call::SetReal, (vr, nvr, value), Instance::<M>::set_real) }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, Call::GetInteger, (vr, nvr, value), Instance::<M>::get_integer) }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, Call::SetInteger, (vr, nvr, value), Instance::<M>::set_integer) }
}

/// The String getters and setters: no FMU here has such variables, so any value reference is
/// unknown; the value array is still checked as the standard's contract requires.
fn no_strings<M: Model, T>(c: fmi2Component, call: Call, vr: *const u32, nvr: usize, value: *const T) -> fmi2Status {
    with_instance::<M>(c, call, |instance| {
        // SAFETY: the standard's contract: vr and value hold nvr elements each.
        let references = unsafe { slice(vr, nvr, "vr[]")? };
        instance.trace(call.name(), || format!("vr={references:?}"));
        check_array(value, nvr, "value[]")?;
        crate::model::no_variables_of_type("String", references)
    })
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, Call::GetBoolean, (vr, nvr, value), Instance::<M>::get_boolean) }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    no_strings::<M, _>(c, Call::GetString, vr, nvr, value.cast_const())
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, Call::SetBoolean, (vr, nvr, value), Instance::<M>::set_boolean) }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    no_strings::<M, _>(c, Call::SetString, vr, nvr, value)
}
