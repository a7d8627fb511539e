//! The packaged FMU loaded the way a Rust master loads it, with the `fmi` crate: it must give the
//! model's exact-discretisation results and the study's order of magnitude on the sinusoidal road.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use halfvehicleroll::model::{HalfVehicle, InputVector, Parameters, Signal};
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};

use common::{errors_of, messages_of, packaged_fmu, record_log_messages, sinusoidal_road};

fn import() -> Fmi2Import {
    fmi::import::from_path(packaged_fmu()).expect("the packaged FMU loads")
}

#[test]
fn model_description_is_the_one_the_library_was_built_from() {
    let import = import();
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
    let import = import();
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
    let import = import();
    let mut fmu = import.instantiate_cs("bad-input", false, true).expect("instantiates");
    assert!(fmu.do_step(0.0, 1e-3, true).is_err(), "doStep before initialisation");
    fmu.reset().unwrap();
    assert!(fmu.set_real(&[Parameter::k.value_reference()], &[-1.0]).is_err());
    let errors = errors_of("bad-input");
    assert!(errors.iter().any(|m| m.contains("fmi2DoStep") && m.contains("illegal call sequence")), "{errors:?}");
    assert!(errors.iter().any(|m| m.contains("parameter k = -1")), "{errors:?}");
}
