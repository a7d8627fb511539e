//! (e) States and nominals: the continuous states round-trip, the nominals are the XML's, and the
//! event indicators are the switching functions of docs/model.md.

use halfvehicleroll::fmi2::exports::*;

use crate::cases::{Case, Random};
use crate::common::physics;
use crate::described::described;
use crate::instance::{solve, Instance};
use crate::{bits, NX, OK};

#[test]
fn continuous_states_round_trip_and_nominals_are_the_xmls() {
    let fmu = Instance::me("states");
    // FMI 2.0.4, 3.2.2: a state without a nominal has nominal 1.0.
    let nominals: Vec<f64> =
        described().me_states.iter().map(|s| described().nominals.get(s).copied().unwrap_or(1.0)).collect();
    assert!(nominals.iter().any(|n| *n != 1.0), "the XML gives the states nominals: {nominals:?}");
    assert_eq!(fmu.nominals().map(|v| bits(&v)), Ok(bits(&nominals)), "instantiated");
    fmu.initialize(0.0);
    assert_eq!(fmu.nominals().map(|v| bits(&v)), Ok(bits(&nominals)), "event mode");
    fmu.enter_continuous_time_mode();
    let mut random = Random::new(11);
    let mut cases: Vec<Vec<f64>> = (0..50).map(|_| (0..NX).map(|_| random.symmetric(1.0)).collect()).collect();
    // Values of every kind a solver may set: subnormal, signed zeros, huge.
    let kinds = [5e-324, -0.0, 0.0, -5e-324, 1e300, -1e300, f64::MIN_POSITIVE, f64::MAX];
    cases.push(kinds.iter().copied().cycle().take(NX).collect());
    for x in cases {
        assert_eq!(fmu.set_states(&x), OK);
        assert_eq!(
            fmu.states().map(|v| bits(&v)),
            Ok(bits(&x)),
            "fmi2GetContinuousStates after fmi2SetContinuousStates"
        );
        // The state outputs (and locals) are those states too.
        let outputs = fmu.get(&described().me_states.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(outputs.map(|v| bits(&v)), Ok(bits(&x)));
    }
    assert_eq!(fmu.nominals().map(|v| bits(&v)), Ok(bits(&nominals)), "continuous-time mode");
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK);
    assert_eq!(fmu.nominals().map(|v| bits(&v)), Ok(bits(&nominals)), "terminated");
}

/// docs/model.md: the event indicators are the switching functions, signed to be >= 0 while the
/// mode holds; with the study's linear tyre only the tyres' total loads F_s + F_t are watched
/// (for the warning), the stops' margins not at all (k_stop = 0): those report 1.
#[test]
fn the_event_indicators_are_the_tyre_loads_of_the_linear_model() {
    assert_eq!(described().event_indicators, 8, "numberOfEventIndicators");
    let mut case = Case::random(&mut Random::new(12));
    case.x = case.x.map(|x| x * 0.1); // small enough that both tyres stay loaded
    let fmu = Instance::me_at(&case, 0.0, "events");
    let mut indicators = [f64::NAN; 8];
    assert_eq!(unsafe { fmi2GetEventIndicators(fmu.c, indicators.as_mut_ptr(), 8) }, OK);
    let p = &case.physics;
    let static_load = (p.m_v + p.m_a) * 9.81 / 2.0;
    for (side, force) in ["Ft_l", "Ft_r"].into_iter().enumerate() {
        // The oracle's dynamic tyre force at the case's state and inputs (docs/model.md).
        let (force, size) = physics::output_value(&p.output(force), &case.x, &case.u);
        let load = static_load + force;
        assert!(load > 0.0, "case too large: {load}");
        let tolerance = 1e-12 * (static_load + size);
        assert!((indicators[side] - load).abs() <= tolerance, "{indicators:?} against {load}");
    }
    assert_eq!(indicators[2..], [1.0; 6], "nothing else is watched");
    assert_eq!(
        unsafe { fmi2GetEventIndicators(fmu.c, indicators.as_mut_ptr(), 1) },
        fmi_sys::fmi2::fmi2Status_fmi2Error,
        "ni = 1"
    );
}

#[test]
fn an_event_iteration_ends_at_once() {
    let fmu = Instance::me_at(&Case::random(&mut Random::new(12)), 0.0, "events");
    solve(&fmu, 0.0, 20, 1e-2);
    assert_eq!(unsafe { fmi2EnterEventMode(fmu.c) }, OK);
    // No discrete states to iterate on, no next time event, no state changed.
    assert_eq!(fmu.new_discrete_states(), Ok([0; 5]));
    fmu.enter_continuous_time_mode();
    assert!(fmu.errors().is_empty(), "{:?}", fmu.errors());
}
