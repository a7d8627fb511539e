//! Instances are independent: several instances with different parameters, step sizes and roads,
//! stepped in parallel threads (and interleaved within threads, and moved between threads between
//! calls, which FMI 2.0 allows), give bit for bit the results of stepping them one after another.
//! Checked on the vehicle's library linked into this test and on every packaged FMU's shared
//! library (tests/common/every_fmu.rs).

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::sync::Barrier;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports as direct;

use common::every_fmu::{self, FmuUnderTest};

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
    /// The factor on the FMU's changed parameter (tests/common/every_fmu.rs).
    factor: f64,
    h: f64,
    /// Where the experiment starts: the inputs and a time-dependent FMU's outputs shift with it.
    start: f64,
    steps: usize,
    log_calls: bool,
}

fn scenarios() -> Vec<Scenario> {
    let base = Scenario { factor: 1.0, h: 1e-3, start: 0.0, steps: 1200, log_calls: false };
    vec![
        base,
        Scenario { factor: 0.8, ..base },
        Scenario { factor: 1.2, h: 2e-3, start: 0.13, ..base },
        Scenario { factor: 1.3, h: 5e-4, start: 0.4, log_calls: true, ..base },
        // Same parameters and step as the first: anything shared between instances would show.
        Scenario { start: 0.25, ..base },
        Scenario { factor: 0.7, h: 4e-3, start: 0.7, steps: 600, ..base },
    ]
}

/// An instance handle that may move between threads: FMI 2.0 allows calls from any thread as long
/// as one instance is not called concurrently, which the tests ensure.
struct Instance(fmi2Component);

// SAFETY: see above; the instance is used by one thread at a time.
unsafe impl Send for Instance {}

/// A run in progress: the instance and where its scenario is.
struct Run<'a> {
    fns: Fns,
    under: &'a FmuUnderTest,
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
impl<'a> Run<'a> {
    fn start(fns: Fns, under: &'a FmuUnderTest, scenario: Scenario, index: usize) -> Self {
        let callbacks = common::recording_callbacks();
        let name = CString::new(format!("parallel-{}-{index}", under.model_identifier)).unwrap();
        unsafe {
            let guid = under.guid.as_ptr();
            let c = (fns.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid, null(), &*callbacks, 0, 0);
            assert!(!c.is_null());
            if scenario.log_calls {
                let categories = [c"logCalls".as_ptr()];
                assert_eq!((fns.set_debug_logging)(c, 1, 1, categories.as_ptr()), OK);
            }
            assert_eq!((fns.setup_experiment)(c, 0, 0.0, scenario.start, 0, 0.0), OK);
            if let Some((vr, value)) = under.changed_parameter() {
                assert_eq!((fns.set_real)(c, &vr, 1, &(value * scenario.factor)), OK);
            }
            assert_eq!((fns.enter_initialization_mode)(c), OK);
            assert_eq!((fns.exit_initialization_mode)(c), OK);
            Self {
                fns,
                under,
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
    /// tunable parameter change on the way, where the FMU can.
    fn advance(&mut self, count: usize) {
        let (fns, c, s, under) = (self.fns, self.instance.0, self.scenario, self.under);
        let (inputs, outputs) = (under.input_vrs(), under.output_vrs());
        let mut y = vec![0.0; outputs.len()];
        for _ in 0..count {
            if self.done() {
                return;
            }
            let n = self.n;
            let time = |n: usize| s.start + n as f64 * s.h;
            unsafe {
                if let (true, Some(tunable)) = (n == s.steps / 2, under.tunable.first()) {
                    let value = tunable.start.unwrap_or(1.0) * 1.2;
                    assert_eq!((fns.set_real)(c, &tunable.vr, 1, &value), OK);
                }
                // A rollback: 40 steps, then back to where they started, then on as if not taken.
                if n == s.steps / 4 && under.fmu_states {
                    let mut saved = null_mut();
                    assert_eq!((fns.get_state)(c, &mut saved), OK);
                    for i in 0..40 {
                        assert_eq!((fns.do_step)(c, time(n + i), s.h, 0), OK);
                    }
                    assert_eq!((fns.set_state)(c, saved), OK);
                    assert_eq!((fns.free_state)(c, &mut saved), OK);
                }
                // The state through its bytes and back into the instance.
                if n == 3 * s.steps / 4 && under.serializes {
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
                let t = time(n);
                let (now, next) = (under.input_values(t), under.input_values(t + s.h));
                assert_eq!((fns.set_real)(c, inputs.as_ptr(), inputs.len(), now.as_ptr()), OK);
                if under.interpolates_inputs {
                    let slopes: Vec<f64> = now.iter().zip(&next).map(|(a, b)| (b - a) / s.h).collect();
                    let orders = vec![1; inputs.len()];
                    let status =
                        (fns.set_input_derivatives)(c, inputs.as_ptr(), inputs.len(), orders.as_ptr(), slopes.as_ptr());
                    assert_eq!(status, OK);
                }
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

fn one_after_another(fns: Fns, under: &FmuUnderTest) -> Vec<Vec<u64>> {
    scenarios()
        .into_iter()
        .enumerate()
        .map(|(i, s)| {
            let mut run = Run::start(fns, under, s, i);
            run.advance(usize::MAX);
            run.finish()
        })
        .collect()
}

/// Each instance in a thread of its own, all created first and released together.
fn in_parallel_threads(fns: Fns, under: &FmuUnderTest) -> Vec<Vec<u64>> {
    let scenarios = scenarios();
    let barrier = Barrier::new(scenarios.len());
    std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut run = Run::start(fns, under, s, i);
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
fn interleaved_and_moved(fns: Fns, under: &FmuUnderTest) -> Vec<Vec<u64>> {
    let mut runs: Vec<Run> = scenarios().into_iter().enumerate().map(|(i, s)| Run::start(fns, under, s, i)).collect();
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

fn assert_same(under: &FmuUnderTest, expected: &[Vec<u64>], got: &[Vec<u64>], how: &str) {
    assert_eq!(expected.len(), got.len());
    let outputs = &under.outputs;
    for (i, (e, g)) in expected.iter().zip(got).enumerate() {
        let how = format!("{}, scenario {i} {how}", under.model_identifier);
        assert_eq!(e.len(), g.len(), "{how}: number of values");
        if let Some(at) = e.iter().zip(g).position(|(a, b)| a != b) {
            let (step, output) = (at / outputs.len(), &outputs[at % outputs.len()].name);
            panic!(
                "{how}: {output} after step {step} is {} instead of {}",
                f64::from_bits(g[at]),
                f64::from_bits(e[at])
            );
        }
    }
}

fn check(fns: Fns, under: &FmuUnderTest) {
    let expected = one_after_another(fns, under);
    // The scenarios differ from each other: the comparison could not pass by accident.
    for (i, a) in expected.iter().enumerate() {
        for b in &expected[i + 1..] {
            assert_ne!(a, b, "{}: two scenarios give the same run", under.model_identifier);
        }
    }
    for attempt in 0..2 {
        let how = format!("in parallel threads (attempt {attempt})");
        assert_same(under, &expected, &in_parallel_threads(fns, under), &how);
    }
    assert_same(under, &expected, &interleaved_and_moved(fns, under), "interleaved and moved between threads");
}

/// The vehicle's library linked into this test, described by its package (the same build).
#[test]
fn parallel_instances_give_the_sequential_results_bit_for_bit() {
    let vehicle = every_fmu::load(&common::packaged_fmu());
    check(linked(), &vehicle);
}

#[test]
fn parallel_instances_of_every_packaged_library_give_the_sequential_results_bit_for_bit() {
    for under in every_fmu::every_fmu() {
        check(loaded(&under.library), &under);
    }
}
