//! FMI 2.0's getters and setters (Real, Integer and Boolean through the model, String refused)
//! and its directional derivative.

use fmi_sys::fmi2::*;

use crate::boundary::{slice, slice_mut, with_instance};
use crate::exports::variables::{get_values, no_variables, set_values};
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::CallTable;

pub unsafe fn get_real<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, call, (vr, nvr, value, nvr), Instance::<M>::get_real) }
}

pub unsafe fn set_real<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, call, (vr, nvr, value, nvr), Instance::<M>::set_real) }
}

pub unsafe fn get_integer<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, call, (vr, nvr, value, nvr), Instance::<M>::get_integer) }
}

pub unsafe fn set_integer<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, call, (vr, nvr, value, nvr), Instance::<M>::set_integer) }
}

pub unsafe fn get_boolean<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, call, (vr, nvr, value, nvr), Instance::<M>::get_boolean) }
}

pub unsafe fn get_string<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    no_variables::<M, C, _>(c, call, ("String", true), (vr, nvr, value.cast_const(), nvr))
}

pub unsafe fn set_boolean<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, call, (vr, nvr, value, nvr), Instance::<M>::set_boolean) }
}

pub unsafe fn set_string<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    no_variables::<M, C, _>(c, call, ("String", false), (vr, nvr, value, nvr))
}

pub unsafe fn get_directional_derivative<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: the unknown arrays hold nUnknown elements, the known ones nKnown.
        let (unknowns, knowns, seed, result) = unsafe {
            (
                slice(vUnknown_ref, nUnknown, "vUnknown_ref[]")?,
                slice(vKnown_ref, nKnown, "vKnown_ref[]")?,
                slice(dvKnown, nKnown, "dvKnown[]")?,
                slice_mut(dvUnknown, nUnknown, "dvUnknown[]")?,
            )
        };
        instance
            .trace(call.name(), move || format!("vUnknown_ref={unknowns:?}, vKnown_ref={knowns:?}, dvKnown={seed:?}"));
        instance.get_directional_derivative(unknowns, knowns, seed, result)
    })
}
