//! Instances are independent: several instances with different parameters, step sizes and roads,
//! stepped in parallel threads (and interleaved within threads, and moved between threads between
//! calls, which FMI 2.0 allows), give bit for bit the results of stepping them one after another.
//! Checked on the library linked into this test and on the packaged FMU's shared library.

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::sync::Barrier;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports as direct;
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};

const OK: fmi2Status = fmi2Status_fmi2OK;

/// The functions a run needs, from the linked library or from a loaded one.
#[derive(Clone, Copy)]
struct Fns {
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free_instance: unsafe extern "C" fn(fmi2Component),
    set_debug_logging: unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    setup_experiment:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    set_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    get_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    set_input_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    get_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    set_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    free_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    state_size: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    serialize: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    deserialize: unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status,
}

fn linked() -> Fns {
    Fns {
        instantiate: direct::fmi2Instantiate,
        free_instance: direct::fmi2FreeInstance,
        set_debug_logging: direct::fmi2SetDebugLogging,
        setup_experiment: direct::fmi2SetupExperiment,
        enter_initialization_mode: direct::fmi2EnterInitializationMode,
        exit_initialization_mode: direct::fmi2ExitInitializationMode,
        terminate: direct::fmi2Terminate,
        set_real: direct::fmi2SetReal,
        get_real: direct::fmi2GetReal,
        set_input_derivatives: direct::fmi2SetRealInputDerivatives,
        do_step: direct::fmi2DoStep,
        get_state: direct::fmi2GetFMUstate,
        set_state: direct::fmi2SetFMUstate,
        free_state: direct::fmi2FreeFMUstate,
        state_size: direct::fmi2SerializedFMUstateSize,
        serialize: direct::fmi2SerializeFMUstate,
        deserialize: direct::fmi2DeSerializeFMUstate,
    }
}

fn loaded(binding: &Fmi2Binding) -> Fns {
    macro_rules! get {
        ($f:ident) => {
            *binding.$f.as_ref().expect(stringify!($f))
        };
    }
    Fns {
        instantiate: get!(fmi2Instantiate),
        free_instance: get!(fmi2FreeInstance),
        set_debug_logging: get!(fmi2SetDebugLogging),
        setup_experiment: get!(fmi2SetupExperiment),
        enter_initialization_mode: get!(fmi2EnterInitializationMode),
        exit_initialization_mode: get!(fmi2ExitInitializationMode),
        terminate: get!(fmi2Terminate),
        set_real: get!(fmi2SetReal),
        get_real: get!(fmi2GetReal),
        set_input_derivatives: get!(fmi2SetRealInputDerivatives),
        do_step: get!(fmi2DoStep),
        get_state: get!(fmi2GetFMUstate),
        set_state: get!(fmi2SetFMUstate),
        free_state: get!(fmi2FreeFMUstate),
        state_size: get!(fmi2SerializedFMUstateSize),
        serialize: get!(fmi2SerializeFMUstate),
        deserialize: get!(fmi2DeSerializeFMUstate),
    }
}

/// One instance's experiment.
#[derive(Clone, Copy, Debug)]
struct Scenario {
    k: f64,
    c: f64,
    m_v: f64,
    h: f64,
    /// Time shift of the sinusoidal road.
    shift: f64,
    steps: usize,
    log_calls: bool,
}

fn scenarios() -> Vec<Scenario> {
    let base = Scenario { k: 55_000.0, c: 5_700.0, m_v: 2125.0, h: 1e-3, shift: 0.0, steps: 1200, log_calls: false };
    vec![
        base,
        Scenario { k: 40_000.0, c: 3_000.0, ..base },
        Scenario { k: 70_000.0, m_v: 1800.0, h: 2e-3, shift: 0.13, ..base },
        Scenario { c: 9_000.0, m_v: 2600.0, h: 5e-4, shift: 0.4, log_calls: true, ..base },
        // Same parameters and step as the first: anything shared between instances would show.
        Scenario { shift: 0.25, ..base },
        Scenario { k: 90_000.0, c: 1_000.0, m_v: 1500.0, h: 4e-3, shift: 0.7, steps: 600, ..base },
    ]
}

/// An instance handle that may move between threads: FMI 2.0 allows calls from any thread as long
/// as one instance is not called concurrently, which the tests ensure.
struct Instance(fmi2Component);

// SAFETY: see above; the instance is used by one thread at a time.
unsafe impl Send for Instance {}

/// A run in progress: the instance and where its scenario is.
struct Run {
    fns: Fns,
    scenario: Scenario,
    instance: Instance,
    index: usize,
    n: usize,
    outputs: Vec<u64>,
    _callbacks: Callbacks,
}

/// The callbacks an instance keeps a pointer to, moving with it.
struct Callbacks(#[allow(dead_code)] Box<fmi2CallbackFunctions>);

// SAFETY: a logger function pointer and a NULL environment, only read by the instance's calls.
unsafe impl Send for Callbacks {}

// SAFETY (every unsafe block below): a live instance from `fns.instantiate`, FMU states it handed
// out, arrays of the announced lengths and writable out-pointers, as the standard requires.
impl Run {
    fn start(fns: Fns, scenario: Scenario, index: usize) -> Self {
        let callbacks = common::recording_callbacks();
        let (name, guid) = (CString::new(format!("parallel-{index}")).unwrap(), CString::new(GUID).unwrap());
        unsafe {
            let c =
                (fns.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), &*callbacks, 0, 0);
            assert!(!c.is_null());
            if scenario.log_calls {
                let categories = [c"logCalls".as_ptr()];
                assert_eq!((fns.set_debug_logging)(c, 1, 1, categories.as_ptr()), OK);
            }
            let vrs = [Parameter::k, Parameter::c, Parameter::m_v].map(Parameter::value_reference);
            assert_eq!((fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((fns.set_real)(c, vrs.as_ptr(), 3, [scenario.k, scenario.c, scenario.m_v].as_ptr()), OK);
            assert_eq!((fns.enter_initialization_mode)(c), OK);
            assert_eq!((fns.exit_initialization_mode)(c), OK);
            Self {
                fns,
                scenario,
                instance: Instance(c),
                index,
                n: 0,
                outputs: Vec::new(),
                _callbacks: Callbacks(callbacks),
            }
        }
    }

    fn done(&self) -> bool {
        self.n >= self.scenario.steps
    }

    /// The next `count` steps (or fewer at the end), with a rollback, a serialized round trip and a
    /// parameter change on the way.
    fn advance(&mut self, count: usize) {
        let (fns, c, s) = (self.fns, self.instance.0, self.scenario);
        let road = [Input::z0l, Input::z0r, Input::dz0l, Input::dz0r].map(Input::value_reference);
        let outputs = common::output_vrs();
        let mut y = vec![0.0; outputs.len()];
        for _ in 0..count {
            if self.done() {
                return;
            }
            let n = self.n;
            unsafe {
                if n == s.steps / 2 {
                    let vr = Parameter::c.value_reference();
                    assert_eq!((fns.set_real)(c, &vr, 1, &(s.c * 1.2)), OK);
                }
                // A rollback: 40 steps, then back to where they started, then on as if not taken.
                if n == s.steps / 4 {
                    let mut saved = null_mut();
                    assert_eq!((fns.get_state)(c, &mut saved), OK);
                    for i in 0..40 {
                        assert_eq!((fns.do_step)(c, (n + i) as f64 * s.h, s.h, 0), OK);
                    }
                    assert_eq!((fns.set_state)(c, saved), OK);
                    assert_eq!((fns.free_state)(c, &mut saved), OK);
                }
                // The state through its bytes and back into the instance.
                if n == 3 * s.steps / 4 {
                    let mut saved = null_mut();
                    assert_eq!((fns.get_state)(c, &mut saved), OK);
                    let mut size = 0;
                    assert_eq!((fns.state_size)(c, saved, &mut size), OK);
                    let mut bytes = vec![0u8; size];
                    assert_eq!((fns.serialize)(c, saved, bytes.as_mut_ptr().cast(), size), OK);
                    let mut copy = null_mut();
                    assert_eq!((fns.deserialize)(c, bytes.as_ptr().cast(), size, &mut copy), OK);
                    assert_eq!((fns.set_state)(c, copy), OK);
                    for mut state in [saved, copy] {
                        assert_eq!((fns.free_state)(c, &mut state), OK);
                    }
                }
                let t = n as f64 * s.h;
                let now = common::sinusoidal_road(t + s.shift);
                let next = common::sinusoidal_road(t + s.shift + s.h);
                let slopes: Vec<f64> = now.iter().zip(&next).map(|(a, b)| (b - a) / s.h).collect();
                assert_eq!((fns.set_real)(c, road.as_ptr(), 4, now.as_ptr()), OK);
                assert_eq!((fns.set_input_derivatives)(c, road.as_ptr(), 4, [1; 4].as_ptr(), slopes.as_ptr()), OK);
                assert_eq!((fns.do_step)(c, t, s.h, 1), OK);
                assert_eq!((fns.get_real)(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()), OK);
            }
            self.outputs.extend(y.iter().map(|v| v.to_bits()));
            self.n += 1;
        }
    }

    fn finish(self) -> Vec<u64> {
        unsafe {
            assert_eq!((self.fns.terminate)(self.instance.0), OK);
            (self.fns.free_instance)(self.instance.0);
        }
        self.outputs
    }
}

fn one_after_another(fns: Fns) -> Vec<Vec<u64>> {
    scenarios()
        .into_iter()
        .enumerate()
        .map(|(i, s)| {
            let mut run = Run::start(fns, s, i);
            run.advance(usize::MAX);
            run.finish()
        })
        .collect()
}

/// Each instance in a thread of its own, all created first and released together.
fn in_parallel_threads(fns: Fns) -> Vec<Vec<u64>> {
    let scenarios = scenarios();
    let barrier = Barrier::new(scenarios.len());
    std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut run = Run::start(fns, s, i);
                    barrier.wait();
                    while !run.done() {
                        run.advance(7);
                    }
                    run.finish()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("a thread panicked")).collect()
    })
}

/// Two threads, each taking turns over half of the instances; new threads every round, with the
/// halves regrouped, so every instance is called from many threads and beside different others.
fn interleaved_and_moved(fns: Fns) -> Vec<Vec<u64>> {
    let mut runs: Vec<Run> = scenarios().into_iter().enumerate().map(|(i, s)| Run::start(fns, s, i)).collect();
    while runs.iter().any(|r| !r.done()) {
        let (first, second) = runs.split_at_mut(3);
        std::thread::scope(|scope| {
            for group in [first, second] {
                scope.spawn(move || {
                    for _ in 0..5 {
                        for run in group.iter_mut() {
                            run.advance(13);
                        }
                    }
                });
            }
        });
        runs.rotate_left(1);
    }
    runs.sort_by_key(|r| r.index);
    runs.into_iter().map(Run::finish).collect()
}

fn assert_same(expected: &[Vec<u64>], got: &[Vec<u64>], how: &str) {
    assert_eq!(expected.len(), got.len());
    for (i, (e, g)) in expected.iter().zip(got).enumerate() {
        assert_eq!(e.len(), g.len(), "scenario {i} {how}: number of values");
        if let Some(at) = e.iter().zip(g).position(|(a, b)| a != b) {
            let (step, output) = (at / Output::COUNT, Output::ALL[at % Output::COUNT].name());
            panic!(
                "scenario {i} {how}: {output} after step {step} is {} instead of {}",
                f64::from_bits(g[at]),
                f64::from_bits(e[at])
            );
        }
    }
}

fn check(fns: Fns) {
    let expected = one_after_another(fns);
    // The scenarios differ from each other: the comparison could not pass by accident.
    for (i, a) in expected.iter().enumerate() {
        for b in &expected[i + 1..] {
            assert_ne!(a, b);
        }
    }
    for attempt in 0..2 {
        assert_same(&expected, &in_parallel_threads(fns), &format!("in parallel threads (attempt {attempt})"));
    }
    assert_same(&expected, &interleaved_and_moved(fns), "interleaved and moved between threads");
}

#[test]
fn parallel_instances_give_the_sequential_results_bit_for_bit() {
    check(linked());
}

#[test]
fn parallel_instances_of_the_packaged_library_give_the_sequential_results_bit_for_bit() {
    let (_import, library) = common::extracted_library();
    // SAFETY: the FMU's own shared library.
    let binding = unsafe { Fmi2Binding::new(&library) }.expect("loads");
    check(loaded(&binding));
}
