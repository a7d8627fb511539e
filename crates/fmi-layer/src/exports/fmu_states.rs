//! FMU states (get, set, free) and their serialisation, the same in both versions.

use crate::boundary::{check_array, slice, with_instance, write_out, CStatus, Component};
use crate::error::{CallError, CallResult};
use crate::instance::{Instance, Simulation, StateHandle};
use crate::model::Model;
use crate::state_codec;
use crate::state_machine::{CallTable, Version};

/// A byte of a serialized state: FMI 2.0's `char`, FMI 3.0's `uint8_t`.
pub trait Byte {}
impl Byte for i8 {}
impl Byte for u8 {}

/// Keeps `simulation` as an FMU state of the instance behind `*FMUstate`: in place when that already
/// is one of its states, else as a new one whose handle is written back.
///
/// # Safety
/// `FMUstate` is null or valid for reading and writing one pointer.
unsafe fn keep_state<M: Model>(
    instance: &mut Instance<M>,
    FMUstate: *mut StateHandle,
    simulation: Simulation<M>,
) -> CallResult {
    // SAFETY: per this function's contract.
    let slot = unsafe { FMUstate.as_mut() }.ok_or_else(|| CallError("FMUstate is NULL".into()))?;
    *slot = instance.keep_state(*slot, simulation)?;
    Ok(())
}

pub unsafe fn get_fmu_state<M: Model, C: CallTable>(call: C, c: Component, FMUstate: *mut StateHandle) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("FMUstate={FMUstate:?}"));
        let simulation = instance.simulation().clone();
        // SAFETY: the standard's contract: FMUstate points to one FMU state handle.
        unsafe { keep_state(instance, FMUstate, simulation) }
    })
}

pub unsafe fn set_fmu_state<M: Model, C: CallTable>(call: C, c: Component, FMUstate: StateHandle) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("FMUstate={FMUstate:?}"));
        instance.restore_state(FMUstate)?;
        match C::VERSION {
            Version::Fmi2 => Ok(()),
            Version::Fmi3 => instance.adapt_restored_state_to_fmi3(),
        }
    })
}

pub unsafe fn free_fmu_state<M: Model, C: CallTable>(call: C, c: Component, FMUstate: *mut StateHandle) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("FMUstate={FMUstate:?}"));
        // SAFETY: the standard's contract: FMUstate points to one FMU state handle.
        let Some(slot) = (unsafe { FMUstate.as_mut() }) else { return Ok(()) };
        if !slot.is_null() {
            instance.free_state(*slot)?;
            *slot = std::ptr::null_mut();
        }
        Ok(())
    })
}

pub unsafe fn serialized_fmu_state_size<M: Model, C: CallTable>(
    call: C,
    c: Component,
    FMUstate: StateHandle,
    size: *mut usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("FMUstate={FMUstate:?}"));
        instance.saved_state(FMUstate)?;
        // SAFETY: the standard's contract: size points to one writable size_t.
        unsafe { write_out(size, state_codec::serialized_length::<M>(), "size") }
    })
}

pub unsafe fn serialize_fmu_state<M: Model, C: CallTable>(
    call: C,
    c: Component,
    FMUstate: StateHandle,
    serializedState: *mut impl Byte,
    size: usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), || format!("FMUstate={FMUstate:?}, size={size}"));
        let bytes = state_codec::encode(instance.saved_state(FMUstate)?);
        if size < bytes.len() {
            return Err(CallError(format!(
                "size = {size}, but the state needs {} bytes (SerializedFMUStateSize)",
                bytes.len()
            )));
        }
        check_array(serializedState, size, "serializedState")?;
        // SAFETY: the standard's contract: serializedState holds `size` >= bytes.len() writable
        // bytes, which do not overlap the state's own buffer.
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), serializedState.cast::<u8>(), bytes.len()) };
        Ok(())
    })
}

pub unsafe fn deserialize_fmu_state<M: Model, C: CallTable>(
    call: C,
    c: Component,
    serializedState: *const impl Byte,
    size: usize,
    FMUstate: *mut StateHandle,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: serializedState holds `size` readable bytes.
        let bytes = unsafe { slice(serializedState.cast::<u8>(), size, "serializedState") }?;
        instance.trace(call.name(), || format!("size={size}"));
        let simulation = state_codec::decode(bytes).map_err(CallError)?;
        // SAFETY: the standard's contract: FMUstate points to one FMU state handle.
        unsafe { keep_state(instance, FMUstate, simulation) }
    })
}
