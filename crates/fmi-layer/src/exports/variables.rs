//! Getting and setting variables, the part both versions share: the master's arrays checked and
//! traced around one call into the instance; a type the FMU has no variables of refused.

use crate::boundary::{check_array, slice, slice_mut, with_instance, CStatus, Component, Plain};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::CallTable;

/// The typed getters: `get` reads the values of `nvr` variables into the master's array of
/// `n_values` (FMI 2.0's are scalars: `n_values` is `nvr`).
///
/// # Safety
/// The standard's contract: `vr` holds `nvr` elements, `value` `n_values`.
#[inline]
pub(crate) unsafe fn get_values<M: Model, C: CallTable, T: std::fmt::Debug + Plain>(
    c: Component,
    call: C,
    (vr, nvr, value, n_values): (*const u32, usize, *mut T, usize),
    get: impl FnOnce(&Instance<M>, &[u32], &mut [T]) -> CallResult,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: per this function's contract.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice_mut(value, n_values, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}"));
        get(instance, references, values)
    })
}

/// The typed setters: `set` applies all values of the master's array, or none.
///
/// # Safety
/// The standard's contract: `vr` holds `nvr` elements, `value` `n_values`.
#[inline]
pub(crate) unsafe fn set_values<M: Model, C: CallTable, T: std::fmt::Debug>(
    c: Component,
    call: C,
    (vr, nvr, value, n_values): (*const u32, usize, *const T, usize),
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> CallResult,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: per this function's contract.
        let (references, values) = unsafe { (slice(vr, nvr, "vr[]")?, slice(value, n_values, "value[]")?) };
        instance.trace(call.name(), move || format!("vr={references:?}, value={values:?}"));
        set(instance, references, values)
    })
}

/// The getters and setters of a type no FMU here has variables of (FMI 2.0's String; FMI 3.0's
/// Float32, the integers but Int32, String, Binary, Clock): any value reference is unknown; the
/// value array is still checked as the standard's contract requires, and a getter keeps FMI 3.0's
/// Step Mode rule like the others (`getter`).
pub(crate) fn no_variables<M: Model, C: CallTable, T>(
    c: Component,
    call: C,
    (type_name, getter): (&str, bool),
    (vr, nvr, value, n_values): (*const u32, usize, *const T, usize),
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: vr holds nvr elements.
        let references = unsafe { slice(vr, nvr, "vr[]")? };
        instance.trace(call.name(), || format!("vr={references:?}"));
        if getter {
            instance.check_get_after_set()?;
        }
        check_array(value, n_values, "value[]")?;
        crate::model::no_variables_of_type(type_name, references)
    })
}
