//! Huge and tiny values: refused, or computed with; never a non-finite value with fmi2OK, never
//! a hang.

use std::ptr::null_mut;

use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Input, Output, Parameter};
use proptest::prelude::*;

use crate::common::{self};
use crate::serialized_states::*;
use crate::*;

/// The random sequences again, now also demanding that every value returned with fmi2OK is finite
/// and that every state the FMU serialized deserializes, after any value it accepted. In a child
/// process (as every test with values of every magnitude), so that a hang fails this test only.
#[test]
fn random_call_sequences_never_report_non_finite_values_as_ok() {
    in_child_process("extreme_values::child_random_call_sequences_never_report_non_finite_values_as_ok", CHILD_LIMIT);
}

#[test]
#[ignore = "run in a child process by random_call_sequences_never_report_non_finite_values_as_ok"]
fn child_random_call_sequences_never_report_non_finite_values_as_ok() {
    sequence_property("random_call_sequences_never_report_non_finite_values_as_ok", Range::Full, true);
}

/// Damaged states with any values in their fields (huge and tiny ones too): refused, or they work,
/// stepping from them included.
#[test]
fn damaged_states_with_any_values_are_refused_or_work() {
    in_child_process("extreme_values::child_damaged_states_with_any_values_are_refused_or_work", CHILD_LIMIT);
}

#[test]
#[ignore = "run in a child process by damaged_states_with_any_values_are_refused_or_work"]
fn child_damaged_states_with_any_values_are_refused_or_work() {
    let (_watchdog, mut runner) = watched_runner("damaged_states_with_any_values_are_refused_or_work");
    let damage = prop::collection::vec(mutation(Range::Full), 1..5);
    runner
        .run(&(source_state(), damage), |((parameters, inputs, steps), damage)| {
            let damaged = reseal(mutate(&valid_state_bytes(&parameters, &inputs, steps), &damage));
            let run = Run::new("any-values", true);
            let mut state = null_mut();
            let status = unsafe { fmi2DeSerializeFMUstate(run.c, damaged.as_ptr().cast(), damaged.len(), &mut state) };
            if status == OK {
                check_accepted_state(&run, state, true)?;
                prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
            }
            run.finish()
        })
        .unwrap();
}

/// fmi2DoStep returns, whatever parameter values fmi2SetReal accepted: with c = 1e53 or k = 1e90
/// the step's matrix exponential (nalgebra's Matrix::exp) overflows its norm estimate to +inf and
/// squares 2^64 times. Each case runs in a thread of its own, given 10 s.
#[test]
fn a_step_returns_whatever_parameters_were_accepted() {
    let cases = [(Parameter::c, 1e53), (Parameter::c, 1e60), (Parameter::k, 1e90)];
    let mut hung = Vec::new();
    for (parameter, value) in cases {
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let run = Run::new("hang", false);
            let c = run.c;
            let vr = parameter.value_reference();
            let statuses = unsafe {
                let set = fmi2SetReal(c, &vr, 1, &value);
                fmi2EnterInitializationMode(c);
                fmi2ExitInitializationMode(c);
                (set, fmi2DoStep(c, 0.0, 1e-3, 0))
            };
            run.finish().unwrap();
            let _ = sender.send(statuses);
        });
        match receiver.recv_timeout(std::time::Duration::from_secs(10)) {
            Ok(statuses) => println!("{} = {value}: fmi2SetReal, fmi2DoStep {statuses:?}", parameter.name()),
            // The thread spins on; the test process ends it when it exits.
            Err(_) => hung.push(format!(
                "{} = {value}: fmi2SetReal accepted it, fmi2DoStep(0, 1e-3) did not return in 10 s",
                parameter.name()
            )),
        }
    }
    assert!(hung.is_empty(), "{}", hung.join("\n"));
}

/// The smallest cases: one accepted value or step, then a step, a read, and a serialized round trip.
#[test]
fn accepted_values_never_lead_to_non_finite_results_reported_as_ok() {
    type Case<'a> = (&'a str, &'a [(u32, f64)], f64);
    let cases: [Case; 5] = [
        ("communicationStepSize = 1e300", &[], 1e300),
        ("k = 1e308", &[(Parameter::k.value_reference(), 1e308)], 0.01),
        ("m_v = 5e-324", &[(Parameter::m_v.value_reference(), 5e-324)], 0.01),
        ("z0l = 1e308", &[(Input::z0l.value_reference(), 1e308)], 0.01),
        ("zv_start = 1e308", &[(Parameter::zv_start.value_reference(), 1e308)], 0.01),
    ];
    let mut failures = Vec::new();
    for (case, values, h) in cases {
        let run = Run::new("non-finite", true);
        let c = run.c;
        let outputs = common::output_vrs();
        let mut y = vec![0.0; outputs.len()];
        let (vrs, vs): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
        let (set, step, get) = unsafe {
            let set = fmi2SetReal(c, vrs.as_ptr(), vrs.len(), vs.as_ptr());
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            let step = fmi2DoStep(c, 0.0, h, 0);
            (set, step, fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()))
        };
        let deserialized = run.round_trip().unwrap();
        let non_finite = y.iter().filter(|v| !v.is_finite()).count();
        // Either the value (or step) is refused, or everything after it is finite and round-trips.
        let refused = set == ERROR || step == ERROR;
        if !refused && (get == OK && non_finite > 0 || deserialized != OK) {
            failures.push(format!(
                "{case}: fmi2SetReal {set}, fmi2DoStep {step}, fmi2GetReal {get} with {non_finite}/23 non-finite outputs, fmi2DeSerializeFMUstate of its own state {deserialized}"
            ));
        }
        run.finish().unwrap();
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// fmi2GetDirectionalDerivative takes as knowns the inputs and the outputs that are states
/// (README). f4 = |theta_v| is not a state, like f1 = |zv_ddot|, which is refused.
#[test]
fn a_magnitude_output_is_not_a_known_of_directional_derivatives() {
    let run = Run::new("f4-known", false);
    let c = run.c;
    let unknowns = [Output::zv_ddot.value_reference(), Output::theta_v_ddot.value_reference()];
    let mut statuses = Vec::new();
    unsafe {
        assert_eq!(fmi2SetReal(c, [Parameter::theta_v_start.value_reference()].as_ptr(), 1, [-0.01].as_ptr()), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        for known in [Output::f1, Output::f4] {
            let mut result = [0.0; 2];
            let status = fmi2GetDirectionalDerivative(
                c,
                unknowns.as_ptr(),
                2,
                &known.value_reference(),
                1,
                [1.0].as_ptr(),
                result.as_mut_ptr(),
            );
            statuses.push((known.name(), status, result));
            assert_eq!(fmi2Reset(c), OK);
            assert_eq!(fmi2SetReal(c, [Parameter::theta_v_start.value_reference()].as_ptr(), 1, [-0.01].as_ptr()), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
        }
    }
    run.finish().unwrap();
    assert!(statuses.iter().all(|(_, status, _)| *status == ERROR), "{statuses:?}");
}
