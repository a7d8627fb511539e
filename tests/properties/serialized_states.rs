//! fmi2DeSerializeFMUstate on damaged and random bytes: refused, or a state that then works.

use std::ptr::null_mut;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Input, Parameter, GUID};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::common::{self, all_real_vrs, take_messages_of};
use crate::*;

/// A valid state from a short run with random (valid) parameters and inputs.
pub fn valid_state_bytes(parameters: &[(usize, f64)], inputs: &[f64; 6], steps: usize) -> Vec<u8> {
    let run = Run::new("source", false);
    let c = run.c;
    unsafe {
        // Moderate values only (the strict tests take the extreme ones), each kept if the set with
        // it stays valid and takes the 10 ms steps below (the model's longest step is the oracle: a
        // stiff enough set, d = 10 km say, allows only microseconds to the comfort quadrature): a
        // combination can be refused where each value alone is not.
        let mut set = Parameter::ALL.map(Parameter::start);
        let mut valid: Vec<(u32, f64)> = Vec::new();
        for &(i, v) in parameters {
            let mut with = set;
            with[i] = v;
            let real = !Parameter::ALL[i].is_boolean();
            let steps_of_10ms = || longest_step(&with) >= 0.01;
            if real && parameters_valid(&with) && !extreme_parameter(Parameter::ALL[i], v) && steps_of_10ms() {
                set = with;
                valid.retain(|&(vr, _)| vr != Parameter::ALL[i].value_reference());
                valid.push((Parameter::ALL[i].value_reference(), v));
            }
        }
        let (vrs, values): (Vec<u32>, Vec<f64>) = valid.into_iter().unzip();
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 100.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        let input_vrs: Vec<u32> = Input::ALL.iter().map(|i| i.value_reference()).collect();
        assert_eq!(fmi2SetReal(c, input_vrs.as_ptr(), 6, inputs.as_ptr()), OK);
        // The linear tyre may warn of a negative load (docs/model.md): the state is still valid.
        assert!(matches!(fmi2ExitInitializationMode(c), OK | WARNING));
        for n in 0..steps {
            assert!(matches!(fmi2DoStep(c, n as f64 * 0.01, 0.01, 1), OK | WARNING));
        }
    }
    let mut state = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(c, &mut state) }, OK);
    let bytes = run.serialize(state).unwrap();
    assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut state) }, OK);
    run.finish().unwrap();
    bytes
}

/// What a deserialized state must then allow: setting it, reading, stepping from it, and
/// serializing it again into bytes that deserialize.
pub fn check_accepted_state(run: &Run, state: fmi2FMUstate, step: bool) -> Result<(), TestCaseError> {
    let c = run.c;
    prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
    let vrs = all_real_vrs();
    let mut values = vec![0.0; vrs.len()];
    let read = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
    prop_assert!(read == OK || read == ERROR, "fmi2GetReal: {}", read);
    prop_assert_eq!(run.round_trip()?, OK, "an accepted state must serialize into bytes that deserialize");
    // Whatever it holds, the next calls answer with a status and never crash.
    prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
    let mut t = 0.0;
    let time = unsafe { fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
    prop_assert!(time == OK || time == ERROR);
    for h in if step { &[1e-3, 0.5][..] } else { &[] } {
        let status = unsafe { fmi2DoStep(c, t, *h, 0) };
        // A warning is a step taken (the linear tyre's negative load, docs/model.md).
        prop_assert!(status == OK || status == WARNING || status == ERROR, "fmi2DoStep: {}", status);
        t += h;
        if run.strict && status != ERROR {
            // What the step computed is finite, and its state round-trips.
            // Outputs are finite, or (inputs near f64's limits overflow them) refused with a reason.
            let outputs = common::output_vrs();
            let mut y = vec![0.0; outputs.len()];
            let read = unsafe { fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()) };
            if read == ERROR {
                let messages = take_messages_of(&run.name);
                prop_assert!(messages.iter().any(|(_, m)| m.contains("too large to compute with")), "{:?}", messages);
                prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
                continue;
            }
            prop_assert_eq!(read, OK);
            prop_assert!(y.iter().all(|v| v.is_finite()), "outputs {:?} after fmi2DoStep returned fmi2OK", y);
            prop_assert_eq!(run.round_trip()?, OK, "the state after an fmi2OK step does not deserialize");
        }
    }
    prop_assert_eq!(unsafe { fmi2Reset(c) }, OK);
    Ok(())
}

pub fn source_state() -> impl Strategy<Value = (Vec<(usize, f64)>, [f64; 6], usize)> {
    (prop::collection::vec((0..Parameter::COUNT, moderate()), 0..4), prop::array::uniform6(-0.1..0.1f64), 0..20usize)
}

#[test]
fn damaged_serialized_states_are_refused_or_work() {
    let (_watchdog, mut runner) = watched_runner("damaged_serialized_states_are_refused_or_work");
    let damage = prop::collection::vec(mutation(Range::Moderate), 1..5);
    runner
        .run(
            &(source_state(), damage, any::<bool>(), any::<bool>()),
            |((parameters, inputs, steps), damage, resealed, stepping)| {
                let original = valid_state_bytes(&parameters, &inputs, steps);
                let damaged = if resealed { reseal(mutate(&original, &damage)) } else { mutate(&original, &damage) };
                let run = Run::new("damaged", false);
                if stepping {
                    unsafe {
                        prop_assert_eq!(fmi2EnterInitializationMode(run.c), OK);
                        prop_assert_eq!(fmi2ExitInitializationMode(run.c), OK);
                    }
                }
                take_messages_of(&run.name);
                let mut state = null_mut();
                let status =
                    unsafe { fmi2DeSerializeFMUstate(run.c, damaged.as_ptr().cast(), damaged.len(), &mut state) };
                let messages = take_messages_of(&run.name);
                prop_assert!(!messages.iter().any(|(_, m)| m.contains("panic")), "{:?}", messages);
                if damaged == original {
                    prop_assert_eq!(status, OK);
                } else if !resealed {
                    prop_assert_eq!(status, ERROR, "damaged bytes accepted");
                }
                match status {
                    OK => {
                        prop_assert!(!state.is_null());
                        check_accepted_state(&run, state, true)?;
                        prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
                    }
                    ERROR => {
                        prop_assert!(state.is_null(), "a refused state is not handed out");
                        prop_assert!(
                            messages
                                .iter()
                                .any(|(l, m)| *l == log::Level::Error && m.contains("fmi2DeSerializeFMUstate")),
                            "{:?}",
                            messages
                        );
                    }
                    other => prop_assert!(false, "status {}", other),
                }
                run.finish()
            },
        )
        .unwrap();
}

#[test]
fn random_bytes_are_refused() {
    let (_watchdog, mut runner) = watched_runner("random_bytes_are_refused");
    // Random bytes, also behind the right header (magic, version, GUID) and with a right checksum.
    let original = valid_state_bytes(&[], &[0.0; 6], 1);
    let header = 8 + 2 + 2 + GUID.len() + 4;
    let random = prop::collection::vec(any::<u8>(), 0..800);
    let behind_header = prop::collection::vec(any::<u8>(), original.len() - header..=original.len() - header);
    runner
        .run(&(random, behind_header, 0..3u8), |(random, rest, how)| {
            let bytes = match how {
                0 => random,
                1 => [&original[..header], &rest[..]].concat(),
                _ => reseal([&original[..header], &rest[..]].concat()),
            };
            let run = Run::new("random", false);
            let mut state = null_mut();
            let status = unsafe { fmi2DeSerializeFMUstate(run.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
            if how < 2 {
                prop_assert_eq!(status, ERROR);
            }
            match status {
                OK => {
                    check_accepted_state(&run, state, true)?;
                    prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
                }
                ERROR => prop_assert!(state.is_null()),
                other => prop_assert!(false, "status {}", other),
            }
            let messages = take_messages_of(&run.name);
            prop_assert!(!messages.iter().any(|(_, m)| m.contains("panic")), "{:?}", messages);
            run.finish()
        })
        .unwrap();
}
