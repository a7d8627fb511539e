//! One generator per class of bad result an FMU must never give (a hang, a non-finite value with
//! fmi2OK, a step that does not advance, a decoded state no instance can reach, a nameless
//! instance, an impossible count), on the vehicle through its C functions. Values of every
//! magnitude, 1e-320 (subnormals) to 1e308; each property runs in a child process with a time
//! limit, so a call that never returns fails its test instead of the suite.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::common::{self, errors_of, take_messages_of};
use crate::serialized_states::valid_state_bytes;
use crate::*;

/// A positive magnitude from 1e-320 (subnormal) to 1e308, log-uniform, and the edges.
fn any_magnitude() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => (-320.0..308.0f64).prop_map(|e| 10f64.powf(e)),
        1 => proptest::sample::select(vec![5e-324, 1e-310, f64::MIN_POSITIVE, 1e308, f64::MAX]),
        2 => 1e-3..1e6f64,
    ]
    .boxed()
}

/// `status` is fmi2OK with finite `values`, or fmi2Error with an error message of `instance`
/// naming `function`.
fn finite_or_refused(
    instance: &str,
    function: &str,
    status: fmi2Status,
    values: &[f64],
) -> Result<bool, TestCaseError> {
    match status {
        // A warning is a success: the vehicle's linear tyre warns of a negative load.
        OK | WARNING => {
            prop_assert!(values.iter().all(|v| v.is_finite()), "{function} handed back {values:?} with fmi2OK");
            Ok(true)
        }
        ERROR => {
            let errors = errors_of(instance);
            prop_assert!(errors.iter().any(|m| m.contains(function)), "{function}: fmi2Error without a message");
            Ok(false)
        }
        other => Err(TestCaseError::fail(format!("{function} returned {other}"))),
    }
}

/// Any parameter set (the ten model parameters at any magnitude), any step: every call is refused
/// with a message or gives finite values, and each returns (classes 1 to 3: the exponential that
/// would loop, the NaN from 0·∞ in the matrices, unchecked results).
fn any_parameters_and_steps(parameters: [f64; 10], h: f64, seed: f64, slope: f64) -> Result<bool, TestCaseError> {
    let run = Run::new("any-parameters", false);
    let (c, name) = (run.c, run.name.clone());
    let vrs: Vec<u32> = Parameter::ALL[..10].iter().map(|p| p.value_reference()).collect();
    let outputs = common::output_vrs();
    let inputs: Vec<u32> = Input::ALL.iter().map(|i| i.value_reference()).collect();
    let mut y = vec![0.0; outputs.len()];
    unsafe {
        let set = fmi2SetReal(c, vrs.as_ptr(), vrs.len(), parameters.as_ptr());
        if !finite_or_refused(&name, "fmi2SetReal", set, &[])? {
            return run.finish().map(|()| false);
        }
        prop_assert_eq!(fmi2EnterInitializationMode(c), OK);
        prop_assert_eq!(fmi2ExitInitializationMode(c), OK);
        let slopes = vec![slope; inputs.len()];
        let orders = vec![1; inputs.len()];
        let set_slopes =
            fmi2SetRealInputDerivatives(c, inputs.as_ptr(), inputs.len(), orders.as_ptr(), slopes.as_ptr());
        prop_assert!(set_slopes == OK, "finite slopes are taken: {set_slopes}");
        let stepped = finite_or_refused(&name, "fmi2DoStep", fmi2DoStep(c, 0.0, h, 1), &[])?;
        let status = fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
        finite_or_refused(&name, "fmi2GetReal", status, &y)?;
        if stepped {
            let status = fmi2GetReal(c, inputs.as_ptr(), inputs.len(), y.as_mut_ptr());
            prop_assert_eq!(status, OK, "an accepted step leaves the inputs readable");
            prop_assert!(y[..inputs.len()].iter().all(|v| v.is_finite()), "inputs after the step {:?}", &y[..6]);
        }
        let status = fmi2Reset(c);
        prop_assert_eq!(status, OK);
        prop_assert_eq!(fmi2SetReal(c, vrs.as_ptr(), vrs.len(), parameters.as_ptr()), OK, "accepted once, again");
        prop_assert_eq!(fmi2EnterInitializationMode(c), OK);
        let orders = vec![1; outputs.len()];
        let status = fmi2GetRealOutputDerivatives(c, outputs.as_ptr(), outputs.len(), orders.as_ptr(), y.as_mut_ptr());
        prop_assert_eq!(status, ERROR, "no output derivatives before stepComplete");
        prop_assert_eq!(fmi2Reset(c), OK);
        prop_assert_eq!(fmi2SetReal(c, vrs.as_ptr(), vrs.len(), parameters.as_ptr()), OK);
        prop_assert_eq!(fmi2EnterInitializationMode(c), OK);
        prop_assert_eq!(fmi2ExitInitializationMode(c), OK);
        let status = fmi2GetRealOutputDerivatives(c, outputs.as_ptr(), outputs.len(), orders.as_ptr(), y.as_mut_ptr());
        finite_or_refused(&name, "fmi2GetRealOutputDerivatives", status, &y)?;
        let mut result = vec![0.0; outputs.len()];
        let status = fmi2GetDirectionalDerivative(
            c,
            outputs.as_ptr(),
            outputs.len(),
            inputs.as_ptr(),
            1,
            &seed,
            result.as_mut_ptr(),
        );
        finite_or_refused(&name, "fmi2GetDirectionalDerivative", status, &result)?;
        // Whatever was accepted serializes into bytes that deserialize.
        prop_assert_eq!(run.round_trip()?, OK, "its own state deserializes");
    }
    run.finish().map(|()| true)
}

/// Runs `cases` of the property, counting those whose parameters were accepted (and so went on
/// to the step and the reads): at least `share` of them must be, or the property checked little.
fn with_accepted_share(test: &'static str, share: f64, strategy: impl Strategy<Value = ([f64; 10], f64, f64, f64)>) {
    let (_watchdog, mut runner) = watched_runner(test);
    let accepted = std::cell::Cell::new(0usize);
    let total = std::cell::Cell::new(0usize);
    runner
        .run(&strategy, |(parameters, h, seed, slope)| {
            total.set(total.get() + 1);
            let taken = any_parameters_and_steps(parameters, h, seed, slope)?;
            accepted.set(accepted.get() + usize::from(taken));
            Ok(())
        })
        .unwrap();
    let (accepted, total) = (accepted.get(), total.get());
    println!("{test}: {accepted} of {total} parameter sets accepted");
    assert!(accepted as f64 >= share * total as f64, "{test}: only {accepted} of {total} parameter sets were accepted");
}

#[test]
fn any_parameter_set_and_step_is_refused_or_gives_finite_results() {
    in_child_process("robustness::child_any_parameter_set_and_step", CHILD_LIMIT);
}

/// A step size: any magnitude, or log-uniform over the steps a vehicle's rates allow (1 µs to
/// 1e9 s: ‖A‖·h ≤ 1e12 with its rates of ~1e3).
fn step() -> BoxedStrategy<f64> {
    prop_oneof![any_magnitude(), (-6.0..9.0f64).prop_map(|e| 10f64.powf(e))].boxed()
}

fn seed() -> BoxedStrategy<f64> {
    (any_magnitude(), any::<bool>()).prop_map(|(seed, negative)| if negative { -seed } else { seed }).boxed()
}

#[test]
#[ignore = "run in a child process by any_parameter_set_and_step_is_refused_or_gives_finite_results"]
fn child_any_parameter_set_and_step() {
    // Each parameter at any magnitude on its own (k = 1e308 with d = 1e-160 once gave 0·∞ = NaN):
    // mostly refused, as such sets should be; a few go on to the step.
    let damping = prop_oneof![1 => Just(0.0), 3 => any_magnitude()];
    let parameters = (
        (any_magnitude(), any_magnitude(), any_magnitude(), any_magnitude(), any_magnitude()),
        (damping.clone(), any_magnitude(), damping, any_magnitude(), any_magnitude()),
    )
        .prop_map(|((m_v, i_vx, m_a, i_ax, k), (c, k_t, c_t, d, b))| [m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b]);
    with_accepted_share("any_parameter_set_and_step", 0.002, (parameters, step(), seed(), any_magnitude()));
}

/// The Defender's ten model parameters with masses, stiffnesses and dampings times `mass`, the
/// lever arms times `arm` and the inertias times mass·arm²: the same rates (A), any B.
fn scaled_defender(mass: f64, arm: f64) -> [f64; 10] {
    let defender = Parameter::ALL.map(Parameter::start);
    let mut p = [0.0; 10];
    for (i, value) in p.iter_mut().enumerate() {
        *value = defender[i]
            * match i {
                1 | 3 => mass * arm * arm,
                8 | 9 => arm,
                _ => mass,
            };
    }
    p
}

#[test]
fn any_scale_of_the_vehicle_is_refused_or_gives_finite_results() {
    in_child_process("robustness::child_any_scale_of_the_vehicle", CHILD_LIMIT);
}

#[test]
#[ignore = "run in a child process by any_scale_of_the_vehicle_is_refused_or_gives_finite_results"]
fn child_any_scale_of_the_vehicle() {
    // The Defender's set with masses, stiffnesses and dampings scaled by one factor, the lever arms
    // by another and the inertias by mass·arm², so that its rates (A) stay the Defender's while B
    // (1/mass, d/inertia) goes anywhere: m_v = 1e-280 with k = 1e-281 and a step of 1e6 s once
    // made the exponential square without end.
    // Factors of any magnitude, tiny ones (where B explodes), and moderate ones (mostly accepted,
    // so that the property reaches the step and the reads).
    let factor = || {
        prop_oneof![
            any_magnitude(),
            (-320.0..0.0f64).prop_map(|e| 10f64.powf(e)),
            (-12.0..12.0f64).prop_map(|e| 10f64.powf(e))
        ]
    };
    let scaled = (factor(), factor()).prop_map(|(mass, arm)| scaled_defender(mass, arm));
    with_accepted_share("any_scale_of_the_vehicle", 0.1, (scaled, step(), seed(), any_magnitude()));
    // The region of that hang itself: tiny masses (B = 1/mass beyond 1e200) and long steps, where
    // B·h overflowed the exponential's norm estimates. Refused (B's rate bound), never a hang.
    let tiny = (-320.0..-200.0f64).prop_map(|e| 10f64.powf(e));
    let long = (3.0..9.0f64).prop_map(|e| 10f64.powf(e));
    let tiny_masses = (tiny, 1e-2..1e2f64).prop_map(|(mass, arm)| scaled_defender(mass, arm));
    with_accepted_share("tiny_masses_and_long_steps", 0.0, (tiny_masses, long, seed(), any_magnitude()));
}

/// Class 4: a step never starts where the last one started, and a step must advance the time,
/// at any time and step size; a master's rounding (a few ulps) is still taken.
#[test]
fn a_step_never_starts_where_the_last_one_started() {
    in_child_process("robustness::child_a_step_never_starts_where_the_last_one_started", CHILD_LIMIT);
}

#[test]
#[ignore = "run in a child process by a_step_never_starts_where_the_last_one_started"]
fn child_a_step_never_starts_where_the_last_one_started() {
    let (_watchdog, mut runner) = watched_runner("a_step_never_starts_where_the_last_one_started");
    let magnitude = (-6.0..9.0f64).prop_map(|e| 10f64.powf(e));
    let start = prop_oneof![1 => Just(0.0), 3 => magnitude.clone(), 1 => magnitude.prop_map(|m| -m)];
    let h = (-12.0..2.0f64).prop_map(|e| 10f64.powf(e));
    runner
        .run(&(start, h, -4i32..=4), |(start, h, ulps)| {
            let run = Run::new("repeat", false);
            let c = run.c;
            unsafe {
                prop_assert_eq!(fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0), OK);
                prop_assert_eq!(fmi2EnterInitializationMode(c), OK);
                prop_assert_eq!(fmi2ExitInitializationMode(c), OK);
                let first = fmi2DoStep(c, start, h, 1);
                if start + h == start {
                    // The step is too short to advance a time this large.
                    prop_assert_eq!(first, ERROR, "a step that does not advance the time");
                    return run.finish();
                }
                prop_assert_eq!(first, OK);
                let time = start + h;
                for _ in 0..3 {
                    prop_assert_eq!(fmi2DoStep(c, start, h, 1), ERROR, "a second step from {} (h = {})", start, h);
                    prop_assert_eq!(fmi2Reset(c), OK);
                    prop_assert_eq!(fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0), OK);
                    prop_assert_eq!(fmi2EnterInitializationMode(c), OK);
                    prop_assert_eq!(fmi2ExitInitializationMode(c), OK);
                    prop_assert_eq!(fmi2DoStep(c, start, h, 1), OK);
                }
                // A master's rounding of the next point is taken (where the last step was long enough
                // for it: the rounding taken stays below half of it).
                let rounded = time + f64::from(ulps) * f64::EPSILON * time.abs();
                let h_next = h.max(64.0 * f64::EPSILON * time.abs());
                let status = fmi2DoStep(c, rounded, h_next, 1);
                if (rounded - time).abs() <= 0.25 * (time - start) {
                    prop_assert_eq!(status, OK, "from {} ({} ulps off {}) by {}", rounded, ulps, time, h_next);
                }
            }
            run.finish()
        })
        .unwrap();
}

/// Class 5: a decoded state's times must be in an order an instance can reach, written here from
/// the README: start ≤ the last step's start ≤ time ≤ stop (a state in stepComplete).
#[test]
fn decoded_states_keep_their_times_in_order() {
    let (_watchdog, mut runner) = watched_runner("decoded_states_keep_their_times_in_order");
    let bytes = valid_state_bytes(&[], &[0.01, 0.0, 0.0, 0.0, 0.0, 0.0], 3);
    // The layer's fields follow magic, version, GUID length, GUID and payload length; then
    // interface, phase and stop flag (one byte each) and four f64: start, stop, time, the last
    // step's start.
    let times_at = 8 + 2 + 2 + GUID.len() + 4 + 3;
    let time = prop_oneof![Just(-1.0f64), Just(0.0), Just(0.02), Just(0.03), Just(1.0), Just(100.0), Just(200.0)];
    runner
        .run(&(time.clone(), time.clone(), time.clone(), time), |(start, stop, now, step_start)| {
            let mut damaged = bytes.clone();
            for (i, value) in [start, stop, now, step_start].into_iter().enumerate() {
                let at = times_at + 8 * i;
                damaged[at..at + 8].copy_from_slice(&value.to_le_bytes());
            }
            let damaged = reseal(damaged);
            let reachable = start <= step_start && step_start <= now && now <= stop;
            let run = Run::new("times", false);
            let mut state = null_mut();
            let status = unsafe { fmi2DeSerializeFMUstate(run.c, damaged.as_ptr().cast(), damaged.len(), &mut state) };
            let expected = if reachable { OK } else { ERROR };
            prop_assert_eq!(
                status,
                expected,
                "start {}, stop {}, time {}, last step from {}",
                start,
                stop,
                now,
                step_start
            );
            if status == ERROR {
                let errors = errors_of(&run.name);
                prop_assert!(errors.iter().any(|m| m.contains("stored")), "{:?}", errors);
            } else {
                prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
            }
            run.finish()
        })
        .unwrap();
}

/// Class 6: an empty or blank instanceName is refused (FMI 2.0 requires a non-empty one).
#[test]
fn blank_instance_names_are_refused() {
    let (_watchdog, mut runner) = watched_runner("blank_instance_names_are_refused");
    let blank = prop::collection::vec(proptest::sample::select(vec![' ', '\t', '\n', '\r']), 0..6)
        .prop_map(|chars| chars.into_iter().collect::<String>());
    runner
        .run(&blank, |name| {
            let callbacks = common::recording_callbacks();
            let (c_name, guid) = (CString::new(name.clone()).unwrap(), CString::new(GUID).unwrap());
            let c = unsafe {
                fmi2Instantiate(c_name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), &*callbacks, 0, 0)
            };
            prop_assert!(c.is_null(), "instanceName {:?} was taken", name);
            // This case's messages only (names repeat across cases).
            let errors: Vec<String> = take_messages_of(&name).into_iter().map(|(_, m)| m).collect();
            prop_assert!(errors.iter().any(|m| m.contains("instanceName") && m.contains("empty")), "{:?}", errors);
            Ok(())
        })
        .unwrap();
}

/// Class 8: a count no array can have (more than isize::MAX bytes) is refused before any slice is
/// made of it, whatever pointer comes with it.
#[test]
fn impossible_counts_are_refused() {
    let (_watchdog, mut runner) = watched_runner("impossible_counts_are_refused");
    // Beyond isize::MAX bytes for every array these calls take (value references are 4 bytes).
    let count = (isize::MAX as usize / 4 + 1)..=usize::MAX;
    runner
        .run(&(count, 0..4usize), |(n, which)| {
            let run = Run::new("counts", false);
            let (c, vrs, mut values) = (run.c, [Output::zv.value_reference(); 4], [0.0f64; 4]);
            // In initializationMode, where each of these calls is legal.
            prop_assert_eq!(unsafe { fmi2EnterInitializationMode(c) }, OK);
            let status = unsafe {
                match which {
                    0 => fmi2GetReal(c, vrs.as_ptr(), n, values.as_mut_ptr()),
                    1 => fmi2SetReal(c, vrs.as_ptr(), n, values.as_ptr()),
                    2 => fmi2GetInteger(c, vrs.as_ptr(), n, [0; 4].as_mut_ptr()),
                    _ => fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, [1; 4].as_ptr(), values.as_ptr()),
                }
            };
            prop_assert_eq!(status, ERROR, "{} elements", n);
            let errors = errors_of(&run.name);
            prop_assert!(errors.iter().any(|m| m.contains("more than any array")), "{:?}", errors);
            run.finish()
        })
        .unwrap();
}
