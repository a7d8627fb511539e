//! (d) Bad input: every refused call explained and without effect, and what Model Exchange lets a
//! master set in which mode.

use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;

use crate::cases::{Case, Random};
use crate::common::physics::{Physics, INPUTS};
use crate::described::from_me;
use crate::instance::Instance;
use crate::{assert_derivatives_are_the_equations, bits, ERROR, NX, OK};

/// A refused call: fmi2Error, a message naming the function and `words`, nothing applied.
fn assert_refused(name: &str, words: &[&str], setup: impl Fn(&Instance), call: impl Fn(&Instance) -> fmi2Status) {
    let case = Case::random(&mut Random::new(8));
    let fmu = Instance::me_at(&case, 1.0, "bad");
    setup(&fmu);
    let (states, values) = (fmu.states().unwrap(), fmu.all_bits());
    assert_eq!(call(&fmu), ERROR, "{name}");
    let function = name.split(' ').next().unwrap();
    fmu.assert_error_mentions(&[&[function][..], words].concat(), name);
    // In the error state the values are still readable, and they are what they were.
    assert_eq!(fmu.states().map(|x| bits(&x)), Ok(bits(&states)), "{name}");
    assert_eq!(fmu.all_bits(), values, "{name} changed a value");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK, "{name}: fmi2Reset after the error");
}

#[test]
fn bad_arguments_are_refused_with_a_message_and_change_nothing() {
    let nothing = |_: &Instance| {};
    let event_mode = |fmu: &Instance| assert_eq!(unsafe { fmi2EnterEventMode(fmu.c) }, OK);
    let mut buffer = [0.0; 9];
    let b = buffer.as_mut_ptr();
    unsafe {
        // Counts other than the model description's.
        for nx in [0, 7, 9] {
            assert_refused("fmi2GetDerivatives nx", &[&format!("nx = {nx}")], nothing, |f| {
                fmi2GetDerivatives(f.c, b, nx)
            });
            assert_refused("fmi2GetContinuousStates nx", &["nx"], nothing, |f| fmi2GetContinuousStates(f.c, b, nx));
            assert_refused("fmi2GetNominalsOfContinuousStates nx", &["nx"], nothing, |f| {
                fmi2GetNominalsOfContinuousStates(f.c, b, nx)
            });
            assert_refused("fmi2SetContinuousStates nx", &["nx"], nothing, |f| fmi2SetContinuousStates(f.c, b, nx));
        }
        assert_refused("fmi2GetEventIndicators ni", &["ni = 1"], nothing, |f| fmi2GetEventIndicators(f.c, b, 1));
        // NULL arrays, and a count no array can have.
        assert_refused("fmi2GetDerivatives NULL", &["NULL"], nothing, |f| fmi2GetDerivatives(f.c, null_mut(), NX));
        assert_refused("fmi2GetContinuousStates NULL", &["NULL"], nothing, |f| {
            fmi2GetContinuousStates(f.c, null_mut(), NX)
        });
        assert_refused("fmi2GetNominalsOfContinuousStates NULL", &["NULL"], nothing, |f| {
            fmi2GetNominalsOfContinuousStates(f.c, null_mut(), NX)
        });
        assert_refused("fmi2GetEventIndicators NULL", &["NULL"], nothing, |f| {
            fmi2GetEventIndicators(f.c, null_mut(), 3)
        });
        assert_refused("fmi2SetContinuousStates NULL", &["NULL"], nothing, |f| {
            fmi2SetContinuousStates(f.c, null(), NX)
        });
        assert_refused("fmi2GetDerivatives huge", &["more than any array"], nothing, |f| {
            fmi2GetDerivatives(f.c, b, usize::MAX / 2)
        });
        // States that are not numbers: none of them is applied.
        for (i, bad) in [(3, f64::NAN), (0, f64::INFINITY), (7, f64::NEG_INFINITY)] {
            let mut x = [0.01; NX];
            x[i] = bad;
            let words = format!("x[{i}] = {bad}");
            assert_refused("fmi2SetContinuousStates non-finite", &[&words], nothing, move |f| {
                fmi2SetContinuousStates(f.c, x.as_ptr(), NX)
            });
        }
        // Times before the start (1 s here) or not finite, in both modes that take a time.
        for time in [0.5, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let words = format!("time = {time}");
            assert_refused("fmi2SetTime", &[&words], nothing, |f| fmi2SetTime(f.c, time));
            assert_refused("fmi2SetTime", &[&words], event_mode, |f| fmi2SetTime(f.c, time));
        }
        // NULL out-pointers.
        assert_refused("fmi2NewDiscreteStates NULL", &["fmi2eventInfo"], event_mode, |f| {
            fmi2NewDiscreteStates(f.c, null_mut())
        });
        assert_refused("fmi2CompletedIntegratorStep NULL", &["enterEventMode"], nothing, |f| {
            fmi2CompletedIntegratorStep(f.c, 1, null_mut(), &mut 0)
        });
        assert_refused("fmi2CompletedIntegratorStep NULL", &["terminateSimulation"], nothing, |f| {
            fmi2CompletedIntegratorStep(f.c, 1, &mut 0, null_mut())
        });
        // A NULL instance has no logger: a bare fmi2Error, and nothing crashes.
        let mut info = fmi2EventInfo::default();
        let (mut event, mut terminate) = (0, 0);
        let statuses = [
            fmi2EnterEventMode(null_mut()),
            fmi2NewDiscreteStates(null_mut(), &mut info),
            fmi2EnterContinuousTimeMode(null_mut()),
            fmi2CompletedIntegratorStep(null_mut(), 1, &mut event, &mut terminate),
            fmi2SetTime(null_mut(), 0.0),
            fmi2SetContinuousStates(null_mut(), buffer.as_ptr(), 8),
            fmi2GetDerivatives(null_mut(), b, 8),
            fmi2GetEventIndicators(null_mut(), b, 0),
            fmi2GetContinuousStates(null_mut(), b, 8),
            fmi2GetNominalsOfContinuousStates(null_mut(), b, 8),
        ];
        assert_eq!(statuses, [ERROR; 10]);
    }
}

/// FMI 2.0.4's footnotes to fmi2SetReal in Model Exchange: inputs and tunable parameters in event
/// mode, only continuous inputs in continuous-time mode, fixed parameters (the initial state)
/// before fmi2ExitInitializationMode only.
#[test]
fn parameters_and_inputs_are_set_where_model_exchange_allows_them() {
    let case = Case::random(&mut Random::new(9));
    let fmu = Instance::me_at(&case, 0.0, "settable");
    let x = from_me(&fmu.states().unwrap());
    // Continuous-time mode: the inputs, and nothing else.
    assert_eq!(fmu.set(&INPUTS, &case.u.map(|u| 0.5 * u)), OK);
    let before = fmu.all_bits();
    assert_eq!(fmu.set(&["k"], &[60_000.0]), ERROR, "a tunable parameter in continuous-time mode");
    fmu.assert_error_mentions(&["fmi2SetReal", "k"], "k in continuous-time mode");
    assert_eq!(fmu.all_bits(), before, "k in continuous-time mode was applied");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);

    let fmu = Instance::me_at(&case, 0.0, "settable-event");
    assert_eq!(unsafe { fmi2EnterEventMode(fmu.c) }, OK);
    // Event mode: a tunable parameter is set, and the derivatives follow it.
    assert_eq!(fmu.set(&["k", "c_t"], &[60_000.0, 300.0]), OK, "{:?}", fmu.errors());
    let physics = Physics { k: 60_000.0, c_t: 300.0, ..case.physics };
    let derivatives = from_me(&fmu.derivatives().unwrap());
    assert_derivatives_are_the_equations(&derivatives, &physics, &x, &case.u, "after k in event mode");
    // ... but not a fixed one: the initial state is the state before initialisation only.
    let before = fmu.all_bits();
    assert_eq!(fmu.set(&["zv_start"], &[0.2]), ERROR, "a fixed parameter in event mode");
    fmu.assert_error_mentions(&["fmi2SetReal", "zv_start"], "zv_start in event mode");
    assert_eq!(fmu.all_bits(), before, "zv_start in event mode was applied");
}
