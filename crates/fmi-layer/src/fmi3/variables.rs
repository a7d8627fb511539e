//! FMI 3.0's getters and setters (Float64, Int32 and Boolean through the model; the other types,
//! which no FMU here has, refused), the variable dependencies, and the directional and adjoint
//! derivatives.

use fmi_sys::fmi3::*;

use crate::boundary::{slice, slice_mut, with_instance, CStatus, Component};
use crate::exports::variables::{get_values, no_variables, set_values};
use crate::instance::Instance;
use crate::model::{check_finite_seed, Model};
use crate::state_machine::CallTable;

pub unsafe fn get_float64<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, call, (vr, nvr, values, n_values), Instance::<M>::get_float64) }
}

pub unsafe fn set_float64<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, call, (vr, nvr, values, n_values), Instance::<M>::set_float64) }
}

/// FMI 3.0's Int32 is FMI 2.0's Integer.
pub unsafe fn get_int32<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe {
        get_values(c, call, (vr, nvr, values, n_values), |instance: &Instance<M>, references, values| {
            instance.check_get_after_set()?;
            crate::model::check_scalars(references.len(), values.len())?;
            instance.get_integer(references, values)
        })
    }
}

pub unsafe fn set_int32<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe {
        set_values(c, call, (vr, nvr, values, n_values), |instance: &mut Instance<M>, references, values| {
            instance.note_set(references)?;
            crate::model::check_scalars(references.len(), values.len())?;
            instance.set_integer(references, values)
        })
    }
}

pub unsafe fn get_boolean<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { get_values(c, call, (vr, nvr, values, n_values), Instance::<M>::get_bools) }
}

pub unsafe fn set_boolean<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> CStatus {
    // SAFETY: the caller keeps the standard's contract.
    unsafe { set_values(c, call, (vr, nvr, values, n_values), Instance::<M>::set_bools) }
}

/// The getters and setters of the types no FMU here has variables of, each named after its type.
macro_rules! no_variables_of {
    ($($get:ident, $set:ident: $type:ty, $name:literal;)*) => {$(
        pub unsafe fn $get<M: Model, C: CallTable>(
            call: C,
            c: Component,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *mut $type,
            n_values: usize,
        ) -> CStatus {
            no_variables::<M, C, _>(c, call, ($name, true), (vr, nvr, values.cast_const(), n_values))
        }

        pub unsafe fn $set<M: Model, C: CallTable>(
            call: C,
            c: Component,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *const $type,
            n_values: usize,
        ) -> CStatus {
            no_variables::<M, C, _>(c, call, ($name, false), (vr, nvr, values, n_values))
        }
    )*};
}

no_variables_of! {
    get_float32, set_float32: fmi3Float32, "Float32";
    get_int8, set_int8: fmi3Int8, "Int8";
    get_uint8, set_uint8: fmi3UInt8, "UInt8";
    get_int16, set_int16: fmi3Int16, "Int16";
    get_uint16, set_uint16: fmi3UInt16, "UInt16";
    get_uint32, set_uint32: fmi3UInt32, "UInt32";
    get_int64, set_int64: fmi3Int64, "Int64";
    get_uint64, set_uint64: fmi3UInt64, "UInt64";
    get_string, set_string: fmi3String, "String";
}

pub unsafe fn get_binary<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _valueSizes: *mut usize,
    values: *mut fmi3Binary,
    n_values: usize,
) -> CStatus {
    no_variables::<M, C, _>(c, call, ("Binary", true), (vr, nvr, values.cast_const(), n_values))
}

pub unsafe fn set_binary<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _valueSizes: *const usize,
    values: *const fmi3Binary,
    n_values: usize,
) -> CStatus {
    no_variables::<M, C, _>(c, call, ("Binary", false), (vr, nvr, values, n_values))
}

pub unsafe fn get_clock<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Clock,
) -> CStatus {
    no_variables::<M, C, _>(c, call, ("Clock", true), (vr, nvr, values.cast_const(), nvr))
}

pub unsafe fn set_clock<M: Model, C: CallTable>(
    call: C,
    c: Component,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Clock,
) -> CStatus {
    no_variables::<M, C, _>(c, call, ("Clock", false), (vr, nvr, values, nvr))
}

/// The dependencies are in the modelDescription.xml's ModelStructure, which every importer reads;
/// this inquiry is not offered.
pub unsafe fn get_number_of_variable_dependencies<M: Model, C: CallTable>(
    call: C,
    c: Component,
    valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || format!("valueReference={valueReference}"));
        crate::fail!("not provided: the dependencies of every output and derivative are in modelDescription.xml's ModelStructure")
    })
}

pub unsafe fn get_variable_dependencies<M: Model, C: CallTable>(
    call: C,
    c: Component,
    dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || format!("dependent={dependent}"));
        crate::fail!("not provided: the dependencies of every output and derivative are in modelDescription.xml's ModelStructure")
    })
}

/// What the directional and the adjoint derivative share: the arrays read and checked (the
/// variables are scalars, so a seed and a sensitivity have one element per known and unknown),
/// then `derive(unknowns, knowns, seed, sensitivity)`.
///
/// # Safety
/// The standard's contract: each array holds as many elements as announced.
unsafe fn derivative<M: Model, C: CallTable>(
    call: C,
    c: Component,
    (unknowns, n_unknowns, knowns, n_knowns): (*const fmi3ValueReference, usize, *const fmi3ValueReference, usize),
    (seed, n_seed, sensitivity, n_sensitivity): (*const fmi3Float64, usize, *mut fmi3Float64, usize),
    adjoint: bool,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: per this function's contract.
        let (unknowns, knowns, seed, sensitivity) = unsafe {
            (
                slice(unknowns, n_unknowns, "unknowns[]")?,
                slice(knowns, n_knowns, "knowns[]")?,
                slice(seed, n_seed, "seed[]")?,
                slice_mut(sensitivity, n_sensitivity, "sensitivity[]")?,
            )
        };
        instance.trace(call.name(), move || format!("unknowns={unknowns:?}, knowns={knowns:?}, seed={seed:?}"));
        // The directional derivative seeds the knowns, the adjoint the unknowns.
        let (seeded, sensed) = if adjoint { (unknowns, knowns) } else { (knowns, unknowns) };
        crate::model::check_scalars(seeded.len(), seed.len())?;
        crate::model::check_scalars(sensed.len(), sensitivity.len())?;
        if adjoint {
            for (&vr, &delta) in seeded.iter().zip(seed) {
                check_finite_seed(vr, delta)?;
            }
            instance.get_adjoint_derivative(unknowns, knowns, seed, sensitivity)
        } else {
            instance.get_directional_derivative(unknowns, knowns, seed, sensitivity)
        }
    })
}

/// The directional derivative J·seed (the seed over the knowns) and the adjoint seedᵀ·J (the seed
/// over the unknowns): the same arguments, one body.
macro_rules! derivative_bodies {
    ($($name:ident: adjoint = $adjoint:literal;)*) => {$(
        pub unsafe fn $name<M: Model, C: CallTable>(
            call: C,
            c: Component,
            unknowns: *const fmi3ValueReference,
            nUnknowns: usize,
            knowns: *const fmi3ValueReference,
            nKnowns: usize,
            seed: *const fmi3Float64,
            nSeed: usize,
            sensitivity: *mut fmi3Float64,
            nSensitivity: usize,
        ) -> CStatus {
            let references = (unknowns, nUnknowns, knowns, nKnowns);
            // SAFETY: the caller keeps the standard's contract.
            unsafe { derivative::<M, C>(call, c, references, (seed, nSeed, sensitivity, nSensitivity), $adjoint) }
        }
    )*};
}

derivative_bodies! {
    get_directional_derivative: adjoint = false;
    get_adjoint_derivative: adjoint = true;
}
