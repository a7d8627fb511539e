//! The packaged FMU loaded the way a Rust master loads it, with the `fmi` crate: it must give the
//! model's exact-discretisation results and the study's order of magnitude on the sinusoidal road,
//! and, for Model Exchange, the derivatives of docs/model.md's equations to a Rust solver, which then
//! arrives where Co-Simulation's exact steps do.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;
use fmi::EventFlags;
use halfvehicleroll::model::{HalfVehicle, InputVector, Parameters, Signal};
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};

use common::physics::{self, Physics, DERIVATIVES, INPUTS, STATES};
use common::{errors_of, import_packaged, messages_of, record_log_messages, sinusoidal_road};

/// Model Exchange's number of continuous states: the vehicle's eight, then the comfort states.
const NX: usize = halfvehicleroll::variables::CONTINUOUS_STATES.len();

#[test]
fn model_description_is_the_one_the_library_was_built_from() {
    let import = import_packaged();
    let md = import.model_description();
    assert_eq!(md.guid, GUID);
    assert_eq!(md.co_simulation.as_ref().map(|cs| cs.model_identifier.as_str()), Some("HalfVehicleRoll"));
    let names: Vec<String> = md.get_model_variables().map(|v| v.name.clone()).collect();
    for output in Output::ALL {
        assert!(names.iter().any(|n| n == output.name()), "{} missing", output.name());
    }
}

#[test]
fn sinusoidal_road_matches_the_model_and_the_study() {
    record_log_messages();
    let import = import_packaged();
    let mut fmu = import.instantiate_cs("sinusoidal", false, true).expect("instantiates");
    fmu.setup_experiment(None, 0.0, Some(5.0)).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();

    let mut model = HalfVehicle::new(Parameters::default()).unwrap();
    let road_vrs = [Input::z0l, Input::z0r, Input::dz0l, Input::dz0r].map(Input::value_reference);
    let output_vrs = [Output::zv, Output::theta_v, Output::za, Output::theta_a, Output::zv_ddot, Output::f3]
        .map(Output::value_reference);
    let signals = [Signal::Zv, Signal::ThetaV, Signal::Za, Signal::ThetaA, Signal::ZvDdot, Signal::BodyOverAxle];
    let h = 1e-3;
    let mut peaks = [0.0_f64; 6];
    for i in 0..5000 {
        let t = i as f64 * h;
        let road = sinusoidal_road(t);
        fmu.set_real(&road_vrs, &road).unwrap();
        let u = InputVector::from_column_slice(&[road[0], road[1], road[2], road[3], 0.0, 0.0]);
        let mut values = [0.0; 6];
        fmu.get_real(&output_vrs, &mut values).unwrap();
        for (k, signal) in signals.iter().enumerate() {
            let signed = model.signal(*signal, &u);
            let expected = if *signal == Signal::BodyOverAxle { signed.abs() } else { signed }; // f3 = |z_v − z_a|
            assert!((values[k] - expected).abs() <= 1e-12 * expected.abs().max(1e-3), "t={t} {signal:?}");
            peaks[k] = peaks[k].max(values[k].abs());
        }
        fmu.do_step(t, h, true).unwrap();
        model.step(h, &u, None).unwrap();
    }
    // The study's ADAMS/CAR maxima for this road (max z̈_v, max |z_v − z_a|, max |θ_v|): the 4-DOF
    // model agrees to the few percent the study reports for its own Simulink model.
    for (peak, adams) in [(peaks[4], 6.96), (peaks[5], 0.113), (peaks[1], 0.101)] {
        assert!((peak - adams).abs() / adams < 0.15, "peak {peak} vs ADAMS {adams}");
    }
    let calls = messages_of("sinusoidal");
    assert!(calls.iter().any(|(_, m)| m.starts_with("fmi2Instantiate(")), "logCalls traces the instantiation");
    assert!(calls.iter().any(|(_, m)| m.starts_with("fmi2DoStep(")), "logCalls traces the steps");
    assert!(calls.iter().all(|(level, _)| *level == log::Level::Info), "no warning or error: {calls:?}");
}

#[test]
fn bad_input_through_the_fmi_crate_is_an_error_with_a_message() {
    record_log_messages();
    let import = import_packaged();
    let mut fmu = import.instantiate_cs("bad-input", false, true).expect("instantiates");
    assert!(fmu.do_step(0.0, 1e-3, true).is_err(), "doStep before initialisation");
    fmu.reset().unwrap();
    assert!(fmu.set_real(&[Parameter::k.value_reference()], &[-1.0]).is_err());
    let errors = errors_of("bad-input");
    assert!(errors.iter().any(|m| m.contains("fmi2DoStep") && m.contains("illegal call sequence")), "{errors:?}");
    assert!(errors.iter().any(|m| m.contains("parameter k = -1")), "{errors:?}");
}

/// The variables' value references by name, from the packaged model description.
fn value_references(import: &Fmi2Import) -> impl Fn(&str) -> u32 + '_ {
    let md = import.model_description();
    move |name: &str| md.get_model_variables().find(|v| v.name == name).map(|v| v.value_reference).unwrap()
}

#[test]
fn model_exchange_gives_a_rust_solver_the_equations_derivatives() {
    record_log_messages();
    let import = import_packaged();
    let md = import.model_description();
    assert_eq!(md.model_exchange.as_ref().map(|me| me.model_identifier.as_str()), Some("HalfVehicleRoll"));
    assert_eq!((md.num_states(), md.num_event_indicators()), (NX, 8));
    let vr = value_references(&import);
    // The state vector is in ModelStructure/Derivatives' order: the states whose derivatives it
    // lists, which must be docs/model.md's x (then the comfort states) for the oracle's A x + B u to
    // apply as it is.
    let variables = &md.model_variables.variables;
    let me_states: Vec<&str> = (md.model_structure.derivatives.unknowns.iter())
        .map(|unknown| match &variables[unknown.index as usize - 1].elem {
            ScalarVariableElement::Real(real) => variables[real.derivative.unwrap() as usize - 1].name.as_str(),
            other => panic!("a derivative that is not Real: {other:?}"),
        })
        .collect();
    assert_eq!(me_states[..8], STATES);
    let physics = Physics { c_t: 300.0, ..Physics::study() };
    let road_vrs: Vec<u32> = INPUTS[..4].iter().map(|name| vr(name)).collect();

    let mut fmu = import.instantiate_me("me-crate", false, true).expect("instantiates for Model Exchange");
    fmu.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    fmu.set_real(&[vr("c_t")], &[physics.c_t]).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    fmu.new_discrete_states(&mut flags).unwrap();
    assert_eq!(flags, EventFlags::default(), "no events: the iteration ends at once");
    fmu.enter_continuous_time_mode().unwrap();
    let mut nominals = [0.0; NX];
    fmu.get_nominals_of_continuous_states(&mut nominals).unwrap();
    assert!(nominals.iter().all(|n| n.is_finite() && *n > 0.0), "{nominals:?}");

    // The Jacobian ∂ẋ/∂x, a column per seed. (The crate's get_directional_derivative requires as
    // many knowns as unknowns: it checks the seed's length against the result's.)
    let (derivative_vrs, state_vrs) = (DERIVATIVES.map(&vr), STATES.map(&vr));
    let a = physics.a();
    for j in 0..8 {
        let mut seed = [0.0; 8];
        seed[j] = 1.0;
        let mut column = [f64::NAN; 8];
        fmu.get_directional_derivative(&derivative_vrs, &state_vrs, &seed, &mut column).unwrap();
        for i in 0..8 {
            assert!(
                (column[i] - a[i][j]).abs() <= 1e-15 * a[i][j].abs(),
                "A[{i}][{j}] = {}, not {}",
                column[i],
                a[i][j]
            );
        }
    }

    // Classic Runge-Kutta over 1 s of the sinusoidal road, held over each step as Co-Simulation
    // holds it, the vehicle's eight states and the comfort states after them; every evaluation of
    // the vehicle's is checked against the equations.
    let (h, steps) = (1e-3, 1000);
    let mut x = [0.0; NX];
    let derivative = |fmu: &mut fmi::fmi2::instance::InstanceME, t: f64, x: &[f64; NX], u: &[f64; 6]| {
        fmu.set_time(t).unwrap();
        fmu.set_continuous_states(x).unwrap();
        let mut dx = [f64::NAN; NX];
        fmu.get_derivatives(&mut dx).unwrap();
        let vehicle: &[f64; 8] = x[..8].try_into().unwrap();
        for (i, (value, size)) in physics::derivatives(&physics, vehicle, u).iter().enumerate() {
            assert!(
                (dx[i] - value).abs() <= 1e-15 * size,
                "t = {t}: d{}/dt = {}, the equations give {value}",
                STATES[i],
                dx[i]
            );
        }
        dx
    };
    for n in 0..steps {
        let t = n as f64 * h;
        let road = sinusoidal_road(t);
        fmu.set_real(&road_vrs, &road).unwrap();
        let u = [road[0], road[1], road[2], road[3], 0.0, 0.0];
        let along =
            |x: &[f64; NX], k: &[f64; NX], f: f64| -> [f64; NX] { std::array::from_fn(|i| x[i] + f * h * k[i]) };
        let k1 = derivative(&mut fmu, t, &x, &u);
        let k2 = derivative(&mut fmu, t + h / 2.0, &along(&x, &k1, 0.5), &u);
        let k3 = derivative(&mut fmu, t + h / 2.0, &along(&x, &k2, 0.5), &u);
        let k4 = derivative(&mut fmu, t + h, &along(&x, &k3, 1.0), &u);
        x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        fmu.set_time(t + h).unwrap();
        fmu.set_continuous_states(&x).unwrap();
        let (mut enter_event_mode, mut terminate) = (true, true);
        fmu.completed_integrator_step(true, &mut enter_event_mode, &mut terminate).unwrap();
        assert!(!enter_event_mode && !terminate, "no events, no end");
    }
    let mut states = [f64::NAN; NX];
    fmu.get_continuous_states(&mut states).unwrap();
    assert_eq!(states, x, "the states the solver set");
    let comfort_vrs = common::COMFORT.map(|(output, _)| output.value_reference());
    let mut comfort = [f64::NAN; common::COMFORT.len()];
    fmu.get_real(&comfort_vrs, &mut comfort).unwrap();
    fmu.terminate().unwrap();

    // Co-Simulation's exact steps of the same held road arrive at the same states, to Runge-Kutta's
    // error (h·λ is about 0.1 at the fastest eigenvalue: some 1e-8 of each state's scale here).
    let mut cs = import.instantiate_cs("me-crate-cs", false, false).unwrap();
    cs.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    cs.set_real(&[vr("c_t")], &[physics.c_t]).unwrap();
    cs.enter_initialization_mode().unwrap();
    cs.exit_initialization_mode().unwrap();
    for n in 0..steps {
        let t = n as f64 * h;
        cs.set_real(&road_vrs, &sinusoidal_road(t)).unwrap();
        cs.do_step(t, h, true).unwrap();
    }
    let mut exact = [f64::NAN; 8];
    cs.get_real(&state_vrs, &mut exact).unwrap();
    let scale = [0.1, 0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 1.0];
    for i in 0..8 {
        assert!(
            (x[i] - exact[i]).abs() <= 1e-7 * scale[i],
            "{} at 1 s: {} by Runge-Kutta, {} exact",
            STATES[i],
            x[i],
            exact[i]
        );
    }
    // The comfort outputs: Co-Simulation integrates the filters and statistics exactly over the held
    // road, Runge-Kutta here (h·|pole| ≤ 0.63 at Wk's fastest, 100 Hz, which the 1 Hz road hardly
    // excites): 5e-10 seen. MTVV here is the largest running r.m.s. at the 1 ms steps,
    // Co-Simulation's anywhere: the same while the running r.m.s. still rises at 1 s.
    let mut exact = [f64::NAN; common::COMFORT.len()];
    cs.get_real(&comfort_vrs, &mut exact).unwrap();
    for (((output, _), me), cs) in common::COMFORT.iter().zip(comfort).zip(exact) {
        assert!(cs.abs() > 1e-3, "{}: {cs}, the road excites it", output.name());
        assert!((me - cs).abs() <= 1e-8 * cs.abs(), "{} at 1 s: {me} by Runge-Kutta, {cs} exact", output.name());
    }
    let messages = messages_of("me-crate");
    assert!(messages.iter().any(|(_, m)| m.starts_with("fmi2GetDerivatives(")), "logCalls traces the ME calls");
    assert!(errors_of("me-crate").is_empty() && errors_of("me-crate-cs").is_empty());
}
