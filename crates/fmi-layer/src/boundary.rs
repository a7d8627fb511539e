//! What every exported function of both versions shares, and the only place besides the bodies
//! with `unsafe` and C types: the instance behind a handle (checked by its tag), panics caught
//! around every body, the statuses folded to the worst, and the checks of the master's arrays and
//! out-pointers. The bodies are in `exports` (those both versions share), `fmi2` and `fmi3`.
//!
//! The functions that take pointers are `unsafe`: their safety contract is the standard's (an
//! instance from this library's instantiate, arrays as long as their announced lengths,
//! NUL-terminated strings). Within that contract nothing a caller passes can crash or unwind.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names
#![allow(clippy::missing_safety_doc)] // the contract is the standard's, stated above

use std::panic::{catch_unwind, AssertUnwindSafe};

use std::ffi::c_void;

use crate::error::{CallError, CallResult};
use crate::instance::Instance;
use crate::logger::Status;
use crate::model::Model;
use crate::state_codec;
use crate::state_machine::{CallTable, Version};

/// An instance as the master holds it (`fmi2Component`, `fmi3Instance`).
pub type Component = *mut c_void;
/// A status as the exports return it: FMI 2.0 and 3.0 number theirs alike (OK 0, Warning 1,
/// Discard 2, Error 3).
pub type CStatus = std::ffi::c_uint;

/// What instantiate hands out: the instance behind a tag that marks it as a live instance of this
/// FMU and version, so that a freed or foreign pointer (an instance of another FMU of the
/// workspace, which shares this code, or of the other version) is refused instead of used in most
/// cases. `repr(C)` puts the tag first, so checking it reads only the first 8 bytes behind a
/// pointer.
#[repr(C)]
pub(crate) struct Handle<M: Model> {
    pub(crate) tag: u64,
    pub(crate) instance: Instance<M>,
}

impl<M: Model> Handle<M> {
    /// Hashes of the FMU's GUID (FMI 2.0) and instantiation token (FMI 3.0), computed at compile
    /// time.
    const LIVE_FMI2: u64 = state_codec::fnv1a(M::GUID.as_bytes());
    const LIVE_FMI3: u64 = state_codec::fnv1a(M::INSTANTIATION_TOKEN.as_bytes()) ^ 3;

    /// The tag of a live instance of `C`'s version.
    #[inline]
    pub(crate) const fn live<C: CallTable>() -> u64 {
        match C::VERSION {
            Version::Fmi2 => Self::LIVE_FMI2,
            Version::Fmi3 => Self::LIVE_FMI3,
        }
    }

    /// The handle the master gets.
    pub(crate) fn into_component<C: CallTable>(instance: Instance<M>) -> Component {
        Box::into_raw(Box::new(Handle { tag: Self::live::<C>(), instance })).cast()
    }
}

/// Runs `body` on the instance behind `c` within the state machine of `call`'s version, folding
/// its statuses.
pub(crate) fn with_instance<M: Model, C: CallTable>(
    c: Component,
    call: C,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> CStatus {
    run(c, call, true, body)
}

/// [`with_instance`] for the part of a call after a callback into the importer (FMI 3.0's
/// intermediate update within fmi3DoStep): the call was checked when it began, so only its
/// status starts afresh (the importer's calls in between had their own); the caller folds the
/// two parts' statuses.
pub(crate) fn with_instance_resumed<M: Model, C: CallTable>(
    c: Component,
    call: C,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> CStatus {
    run(c, call, false, body)
}

fn run<M: Model, C: CallTable>(
    c: Component,
    call: C,
    begins: bool,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> CStatus {
    let Some(handle) = handle::<M, C>(c) else {
        return Status::Error.to_fmi();
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let instance = &mut handle.instance;
        let began = if begins { instance.begin(call) } else { instance.resume() };
        let result = began.and_then(|()| body(instance));
        instance.finish(call, result)
    }));
    match outcome {
        Ok(status) => status.to_fmi(),
        Err(_) => {
            let result = Err(CallError("internal error (a panic was caught); please report it".into()));
            handle.instance.finish(call, result);
            Status::Error.to_fmi()
        }
    }
}

pub(crate) fn handle<'a, M: Model, C: CallTable>(c: Component) -> Option<&'a mut Handle<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: a non-null instance is, by the FMI contract, a pointer this library returned from
    // instantiate and has not freed. The tag, first in the repr(C) Handle, is read alone before
    // the whole is used, which refuses most violations of that contract.
    unsafe { (c.cast::<u64>().read() == Handle::<M>::live::<C>()).then(|| &mut *c.cast::<Handle<M>>()) }
}

/// Runs `f`, or gives `fallback` if it panics: nothing unwinds into the host.
pub(crate) fn guard<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// Refuses a count no array of `T` could have (more than `isize::MAX` bytes), before any pointer
/// arithmetic or slice is made from it.
pub(crate) fn check_count<T>(n: usize, what: &str) -> CallResult {
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(too_many(what, n));
    }
    Ok(())
}

/// The `n` elements at `ptr`.
///
/// # Safety
/// A non-null `ptr` points to `n` initialised, aligned elements valid for the duration of the call.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    check_array(ptr, n, what)?;
    if n == 0 {
        return Ok(&[]);
    }
    // SAFETY: non-null, a possible array length, and valid for n elements per this function's
    // contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The numbers a master's output arrays hold.
///
/// # Safety
/// All-zero bytes must be a valid value of the type: [`slice_mut`] relies on it.
pub unsafe trait Plain: Copy {}
// SAFETY: all-zero bytes are 0.0 and 0.
unsafe impl Plain for f64 {}
// SAFETY: as above.
unsafe impl Plain for i32 {}
// SAFETY: as above (FMI 3.0's integer types).
unsafe impl Plain for i8 {}
// SAFETY: as above.
unsafe impl Plain for u8 {}
// SAFETY: as above.
unsafe impl Plain for i16 {}
// SAFETY: as above.
unsafe impl Plain for u16 {}
// SAFETY: as above.
unsafe impl Plain for u32 {}
// SAFETY: as above.
unsafe impl Plain for i64 {}
// SAFETY: as above.
unsafe impl Plain for u64 {}
// SAFETY: as above.
unsafe impl Plain for f32 {}
// SAFETY: all-zero bytes are false (FMI 3.0's fmi3Boolean is C's bool).
unsafe impl Plain for bool {}
// SAFETY: all-zero bytes are a null pointer. For every pointee: strings (`*const c_char`) and
// binaries (`*const u8`) are one type where C's char is unsigned (aarch64 Linux).
unsafe impl<T> Plain for *const T {}
// SAFETY: as above.
unsafe impl<T> Plain for *mut T {}

/// A master's Boolean argument: FMI 2.0's `int`, FMI 3.0's `bool`.
pub trait Flag: Copy + std::fmt::Display {
    fn is_set(self) -> bool;
}

impl Flag for i32 {
    fn is_set(self) -> bool {
        self != 0
    }
}

impl Flag for bool {
    fn is_set(self) -> bool {
        self
    }
}

/// The `n` writable elements at `ptr`, which the master need not have initialised: they are
/// zeroed through the raw pointer (a memset) before the slice is made, so the slice only ever
/// covers initialised values.
///
/// # Safety
/// A non-null `ptr` points to `n` aligned elements, writable and unaliased for the call.
pub(crate) unsafe fn slice_mut<'a, T: Plain>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    check_array(ptr.cast_const(), n, what)?;
    if n == 0 {
        return Ok(&mut []);
    }
    // SAFETY: within the n writable elements of this function's contract; a write needs no
    // initialised value behind it, and all-zero bytes are a value of a `Plain` type.
    unsafe { ptr.write_bytes(0, n) };
    // SAFETY: non-null, a possible array length, valid, exclusive and now initialised for n
    // elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// Checks an array argument: NULL with elements announced, or an impossible count, is an error.
/// Alone, it checks an array the call does not read (the value array of a type the FMU has no
/// variables of).
pub(crate) fn check_array<T>(ptr: *const T, n: usize, what: &str) -> CallResult {
    if n > 0 && ptr.is_null() {
        return Err(null_array(what, n));
    }
    check_count::<T>(n, what)
}

/// The error of a count larger than any array: out of line, like [`null_array`].
#[cold]
#[inline(never)]
fn too_many(what: &str, n: usize) -> CallError {
    CallError(format!("{what}: {n} elements were announced, more than any array can hold"))
}

/// The error of a NULL array with `n` > 0 elements announced: out of line, so that the hot paths do
/// not set up the message's arguments.
#[cold]
#[inline(never)]
fn null_array(what: &str, n: usize) -> CallError {
    CallError(format!("{what} is NULL but {n} elements were announced"))
}

/// Writes through an out-pointer.
///
/// # Safety
/// A non-null `ptr` is valid for a write of `T`.
pub(crate) unsafe fn write_out<T>(ptr: *mut T, value: T, what: &str) -> CallResult {
    if ptr.is_null() {
        return Err(CallError(format!("{what} is NULL")));
    }
    // SAFETY: non-null and writable per this function's contract.
    unsafe { ptr.write(value) };
    Ok(())
}
