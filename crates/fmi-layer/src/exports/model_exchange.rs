//! The Model Exchange functions both versions share: the master's solver sets the time and the
//! continuous states and asks for their derivatives and event indicators. Each checks its
//! pointers and makes one call into [`Instance`].

use crate::boundary::{slice, slice_mut, with_instance, CStatus, Component};
use crate::error::CallResult;
use crate::instance::Instance;
use crate::model::Model;
use crate::state_machine::CallTable;

pub unsafe fn enter_event_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.enter_event_mode()
    })
}

pub unsafe fn enter_continuous_time_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.enter_continuous_time_mode();
        Ok(())
    })
}

pub unsafe fn set_time<M: Model, C: CallTable>(call: C, c: Component, time: f64) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || format!("time={time}"));
        instance.set_time(time)
    })
}

pub unsafe fn set_continuous_states<M: Model, C: CallTable>(
    call: C,
    c: Component,
    x: *const f64,
    nx: usize,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract: x holds nx elements.
        let states = unsafe { slice(x, nx, "x[]")? };
        instance.trace(call.name(), move || format!("x={states:?}"));
        instance.set_continuous_states(states)
    })
}

/// The getters of an array of `n` values (the states' derivatives, the event indicators, the
/// states, their nominals): the master's array, zeroed, then filled by `fill`.
///
/// # Safety
/// The standard's contract: `values` holds `n` elements.
unsafe fn get_array<M: Model, C: CallTable>(
    c: Component,
    call: C,
    values: *mut f64,
    n: usize,
    what: &'static str,
    fill: impl FnOnce(&Instance<M>, &mut [f64]) -> CallResult,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: this function's contract.
        let values = unsafe { slice_mut(values, n, what)? };
        instance.trace(call.name(), move || format!("n={n}"));
        fill(instance, values)
    })
}

pub unsafe fn get_derivatives<M: Model, C: CallTable>(
    call: C,
    c: Component,
    derivatives: *mut f64,
    nx: usize,
) -> CStatus {
    // SAFETY: the standard's contract: derivatives holds nx elements.
    unsafe { get_array(c, call, derivatives, nx, "derivatives[]", Instance::<M>::derivatives) }
}

pub unsafe fn get_event_indicators<M: Model, C: CallTable>(
    call: C,
    c: Component,
    eventIndicators: *mut f64,
    ni: usize,
) -> CStatus {
    // SAFETY: the standard's contract: eventIndicators holds ni elements.
    unsafe { get_array(c, call, eventIndicators, ni, "eventIndicators[]", Instance::<M>::event_indicators) }
}

pub unsafe fn get_continuous_states<M: Model, C: CallTable>(call: C, c: Component, x: *mut f64, nx: usize) -> CStatus {
    // SAFETY: the standard's contract: x holds nx elements.
    unsafe { get_array(c, call, x, nx, "x[]", Instance::<M>::continuous_states) }
}

pub unsafe fn get_nominals_of_continuous_states<M: Model, C: CallTable>(
    call: C,
    c: Component,
    x_nominal: *mut f64,
    nx: usize,
) -> CStatus {
    // SAFETY: the standard's contract: x_nominal holds nx elements.
    unsafe { get_array(c, call, x_nominal, nx, "x_nominal[]", Instance::<M>::nominals_of_continuous_states) }
}
