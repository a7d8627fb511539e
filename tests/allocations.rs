//! Once a step size has been seen, a communication step — set the inputs, fmi2DoStep or
//! fmi3DoStep, read the outputs — allocates nothing: a counting global allocator proves it.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr::null;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::fmi3_variables::INSTANTIATION_TOKEN;
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};

/// Counts the allocations made by the current thread (the test harness's other threads allocate
/// at will and must not be counted).
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: defers every operation to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|count| count.set(count.get() + 1));
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|count| count.set(count.get() + 1));
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn a_communication_step_allocates_nothing_once_its_step_size_was_seen() {
    let (name, guid) = (CString::new("allocations").unwrap(), CString::new(GUID).unwrap());
    let road = [Input::z0l, Input::z0r].map(Input::value_reference);
    let states = common::MOTION_OUTPUTS.map(Output::value_reference);
    let mut outputs = [0.0; 12];
    // SAFETY: a live component and arrays of the announced lengths throughout.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        let mut t = 0.0;
        let mut step = |h: f64, t: &mut f64| {
            let values = [0.01 * (*t).sin(), -0.02 * (*t).cos()];
            assert_eq!(fmi2SetReal(c, road.as_ptr(), 2, values.as_ptr()), fmi2Status_fmi2OK);
            assert_eq!(fmi2DoStep(c, *t, h, 1), fmi2Status_fmi2OK);
            assert_eq!(fmi2GetReal(c, states.as_ptr(), 12, outputs.as_mut_ptr()), fmi2Status_fmi2OK);
            *t += h;
        };
        // Warm-up: the first step at each size computes and caches its discretisation.
        for h in [1e-3, 2e-3] {
            step(h, &mut t);
        }
        let before = allocations();
        for i in 0..2000 {
            step(if i % 2 == 0 { 1e-3 } else { 2e-3 }, &mut t);
        }
        assert_eq!(allocations() - before, 0, "allocations in 2000 steady-state steps");
        // The counter does count: instantiating allocates.
        let before = allocations();
        let other = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0);
        assert!(allocations() > before);
        fmi2FreeInstance(other);
        fmi2FreeInstance(c);
    }
}

/// With lift-off and bump stops a step that switches modes, locating each switch on the exact
/// solution, allocates nothing either (logging off: an event's message is built only when logged).
#[test]
fn a_step_with_mode_switches_allocates_nothing() {
    let (name, guid) = (CString::new("allocations-switching").unwrap(), CString::new(GUID).unwrap());
    let contact = [Output::contact_l, Output::contact_r].map(Output::value_reference);
    // Dropped from 10 cm with the body 5 cm higher: wheels leave and land, the rebound stops engage.
    let settings = [
        (Parameter::k_stop, 5e5),
        (Parameter::clearance_jounce, 0.02),
        (Parameter::clearance_rebound, 0.02),
        (Parameter::za_start, 0.1),
        (Parameter::zv_start, 0.15),
    ];
    let (vrs, values): (Vec<u32>, Vec<f64>) = settings.iter().map(|(p, v)| (p.value_reference(), *v)).unzip();
    let lift_off = [Parameter::tyre_lift_off.value_reference()];
    let mut flags = [0; 2];
    // SAFETY: a live component and arrays of the announced lengths throughout.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()), fmi2Status_fmi2OK);
        assert_eq!(fmi2SetBoolean(c, lift_off.as_ptr(), 1, [1].as_ptr()), fmi2Status_fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        let h = 1e-3;
        assert_eq!(fmi2DoStep(c, 0.0, h, 1), fmi2Status_fmi2OK); // the step size's discretisation
        let (before, mut landings) = (allocations(), 0);
        for n in 1..2000 {
            let was_in_air = flags[0] == 0;
            assert_eq!(fmi2DoStep(c, n as f64 * h, h, 1), fmi2Status_fmi2OK);
            assert_eq!(fmi2GetBoolean(c, contact.as_ptr(), 2, flags.as_mut_ptr()), fmi2Status_fmi2OK);
            landings += usize::from(was_in_air && flags[0] != 0);
        }
        assert_eq!(allocations() - before, 0, "allocations in 2000 steps with switches");
        assert!(landings >= 1, "{landings} landings: the wheels do switch");
        fmi2FreeInstance(c);
    }
}

/// The FMI 3.0 step allocates nothing either, with the importer's intermediate update setting the
/// road at each step's end, nor do its Float64 and Boolean reads.
#[test]
fn an_fmi3_step_with_intermediate_update_allocates_nothing() {
    use std::sync::atomic::{AtomicPtr, Ordering};

    use fmi_sys::fmi3::*;
    use halfvehicleroll::fmi3::exports::*;

    const ROAD: [u32; 2] = [Input::z0l.value_reference(), Input::z0r.value_reference()];
    /// The instance, for the callback: it exists only after instantiate, which takes the callback.
    static INSTANCE: AtomicPtr<std::ffi::c_void> = AtomicPtr::new(std::ptr::null_mut());

    /// Sets the road at the step's end.
    unsafe extern "C" fn update(
        _environment: fmi3InstanceEnvironment,
        time: fmi3Float64,
        set_requested: fmi3Boolean,
        _get_allowed: fmi3Boolean,
        _finished: fmi3Boolean,
        _can_return_early: fmi3Boolean,
        _early_return_requested: *mut fmi3Boolean,
        _early_return_time: *mut fmi3Float64,
    ) {
        assert!(set_requested);
        let values = [0.01 * time.sin(), -0.02 * time.cos()];
        let instance = INSTANCE.load(Ordering::Relaxed);
        // SAFETY: the live instance this test made, and arrays of the announced lengths.
        let status = unsafe { fmi3SetFloat64(instance, ROAD.as_ptr(), 2, values.as_ptr(), 2) };
        assert_eq!(status, fmi3Status_fmi3OK);
    }

    let (name, token) = (CString::new("allocations-fmi3").unwrap(), CString::new(INSTANTIATION_TOKEN).unwrap());
    let states = common::MOTION_OUTPUTS.map(Output::value_reference);
    let contact = [Output::contact_l, Output::contact_r].map(Output::value_reference);
    let (mut outputs, mut flags) = ([0.0; 12], [false; 2]);
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: a live instance and arrays of the announced lengths throughout.
    unsafe {
        let (registered, environment) = (ROAD.as_ptr(), std::ptr::null_mut());
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            registered,
            2,
            environment,
            None,
            Some(update),
        );
        assert!(!c.is_null());
        INSTANCE.store(c, Ordering::Relaxed);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), fmi3Status_fmi3OK);
        assert_eq!(fmi3ExitInitializationMode(c), fmi3Status_fmi3OK);
        let mut t = 0.0;
        let mut step = |h: f64, t: &mut f64| {
            let status = fmi3DoStep(c, *t, h, true, &mut event, &mut terminate, &mut early, &mut last);
            assert_eq!(status, fmi3Status_fmi3OK);
            assert_eq!(fmi3GetFloat64(c, states.as_ptr(), 12, outputs.as_mut_ptr(), 12), fmi3Status_fmi3OK);
            assert_eq!(fmi3GetBoolean(c, contact.as_ptr(), 2, flags.as_mut_ptr(), 2), fmi3Status_fmi3OK);
            *t += h;
        };
        // Warm-up: the first step at each size computes and caches its discretisation.
        for h in [1e-3, 2e-3] {
            step(h, &mut t);
        }
        let before = allocations();
        for i in 0..2000 {
            step(if i % 2 == 0 { 1e-3 } else { 2e-3 }, &mut t);
        }
        assert_eq!(allocations() - before, 0, "allocations in 2000 FMI 3.0 steps");
        assert!(outputs.iter().any(|&y| y != 0.0), "the road set in the callback moves the vehicle");
        fmi3FreeInstance(c);
    }
}
