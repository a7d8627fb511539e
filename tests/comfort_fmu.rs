//! The comfort outputs through the packaged FMUs as a Rust master loads them (the `fmi` crate):
//! readable in FMI 2.0 and FMI 3.0 Co-Simulation with the model's values, cleared by a reset,
//! carried by an FMU state; Model Exchange's from its comfort states; the `comfort` switch off
//! leaves them at 0 and the vehicle as it is.

mod common;

use fmi::fmi2::instance::{Common as _, ModelExchange as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use halfvehicleroll::model::{HalfVehicle, InputVector, Parameters};
use halfvehicleroll::variables::{Input, Output, CONTINUOUS_STATES};

use common::packages::packaged_fmi3_fmu;
use common::{import_packaged, real_outputs, sinusoidal_road, COMFORT};

const H: f64 = 1e-3;

/// Steps `from..to` of the sinusoidal road, inputs held.
fn drive(fmu: &mut impl fmi::fmi2::instance::CoSimulation, from: usize, to: usize) {
    for i in from..to {
        let t = i as f64 * H;
        fmu.set_real(&road_vrs(), &sinusoidal_road(t)).unwrap();
        fmu.do_step(t, H, true).unwrap();
    }
}
const STEPS: usize = 1500;

fn comfort_vrs() -> Vec<u32> {
    COMFORT.iter().map(|(output, _)| output.value_reference()).collect()
}

fn road_vrs() -> [u32; 4] {
    [Input::z0l, Input::z0r, Input::dz0l, Input::dz0r].map(Input::value_reference)
}

/// Asserts that `values` are, bit for bit, the model's comfort values after `STEPS` steps of the
/// sinusoidal road (inputs held), and returns those.
fn assert_models_comfort(values: &[f64]) -> Vec<f64> {
    let mut model = HalfVehicle::new(Parameters::default()).unwrap();
    for i in 0..STEPS {
        let road = sinusoidal_road(i as f64 * H);
        let u = InputVector::from_column_slice(&[road[0], road[1], road[2], road[3], 0.0, 0.0]);
        model.step(H, &u, None).unwrap();
    }
    let expected: Vec<f64> = COMFORT.iter().map(|(_, q)| model.comfort().value(*q)).collect();
    for ((output, _), (got, want)) in COMFORT.iter().zip(values.iter().zip(&expected)) {
        assert_eq!(got.to_bits(), want.to_bits(), "{}: {got} vs the model's {want}", output.name());
    }
    expected
}

#[test]
fn fmi2_co_simulation_gives_the_models_comfort_resets_it_and_keeps_it_in_states() {
    let import = import_packaged();
    let mut fmu = import.instantiate_cs("comfort-fmi2", false, false).expect("instantiates");
    initialize(&mut fmu, None);
    let vrs = comfort_vrs();
    let mut values = vec![f64::NAN; vrs.len()];
    fmu.get_real(&vrs, &mut values).unwrap();
    assert_eq!(values, vec![0.0; vrs.len()], "all 0 at the start time");
    drive(&mut fmu, 0, 1000);
    let saved = fmu.get_fmu_state().unwrap();
    drive(&mut fmu, 1000, STEPS);
    fmu.get_real(&vrs, &mut values).unwrap();
    let expected = assert_models_comfort(&values);
    assert!(expected[3] > 0.1 && expected[8] > 0.1, "the road shakes the body: {expected:?}");
    // Back to the saved state and on again: the same values, bit for bit.
    fmi::traits::FmiStatus::ok(fmu.set_fmu_state(&saved)).unwrap();
    drive(&mut fmu, 1000, STEPS);
    let mut again = vec![f64::NAN; vrs.len()];
    fmu.get_real(&vrs, &mut again).unwrap();
    assert_eq!(again, values);
    fmu.reset().unwrap();
    initialize(&mut fmu, None);
    fmu.get_real(&vrs, &mut values).unwrap();
    assert_eq!(values, vec![0.0; vrs.len()], "a reset clears the comfort state");
}

#[test]
fn fmi3_co_simulation_gives_the_models_comfort_and_a_reset_clears_it() {
    let import: Fmi3Import = fmi::import::from_path(packaged_fmi3_fmu()).expect("the FMI 3.0 package loads");
    let mut fmu = import.instantiate_cs("comfort-fmi3", false, false, false, false, &[]).expect("instantiates");
    fmu.enter_initialization_mode(None, 0.0, None).unwrap();
    fmu.exit_initialization_mode().unwrap();
    let vrs = comfort_vrs();
    let (mut event, mut terminate, mut early, mut reached) = (false, false, false, 0.0);
    for i in 0..STEPS {
        let t = i as f64 * H;
        fmu.set_float64(&road_vrs(), &sinusoidal_road(t)).unwrap();
        fmu.do_step(t, H, true, &mut event, &mut terminate, &mut early, &mut reached).unwrap();
    }
    let mut values = vec![f64::NAN; vrs.len()];
    fmu.get_float64(&vrs, &mut values).unwrap();
    assert_models_comfort(&values);
    fmu.reset().unwrap();
    fmu.enter_initialization_mode(None, 0.0, None).unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu.get_float64(&vrs, &mut values).unwrap();
    assert_eq!(values, vec![0.0; vrs.len()]);
}

/// Initialises at t = 0, with the fixed `comfort` switch set if given.
fn initialize<I: fmi::fmi2::instance::Common>(fmu: &mut I, comfort: Option<bool>) {
    let switch = halfvehicleroll::variables::Parameter::comfort.value_reference();
    fmu.setup_experiment(None, 0.0, None).unwrap();
    if let Some(comfort) = comfort {
        fmu.set_boolean(&[switch], &[i32::from(comfort)]).unwrap();
    }
    fmi::fmi2::instance::Common::enter_initialization_mode(fmu).unwrap();
    fmi::fmi2::instance::Common::exit_initialization_mode(fmu).unwrap();
}

/// `comfort = false` (a fixed parameter) leaves the comfort outputs at rest and the vehicle's
/// outputs as they are with it on, bit for bit: the switch takes only the comfort's cost away.
#[test]
fn switched_off_the_comfort_outputs_stay_0_and_the_vehicle_is_unchanged() {
    let import = import_packaged();
    let vehicle_vrs: Vec<u32> = real_outputs()
        .into_iter()
        .filter(|o| !COMFORT.iter().any(|(c, _)| c == o))
        .map(Output::value_reference)
        .collect();
    let run = |comfort: bool| {
        let mut fmu = import.instantiate_cs(&format!("comfort-{comfort}"), false, false).expect("instantiates");
        initialize(&mut fmu, Some(comfort));
        drive(&mut fmu, 0, STEPS);
        let (mut vehicle, mut comfort_values) = (vec![f64::NAN; vehicle_vrs.len()], vec![f64::NAN; COMFORT.len()]);
        fmu.get_real(&vehicle_vrs, &mut vehicle).unwrap();
        fmu.get_real(&comfort_vrs(), &mut comfort_values).unwrap();
        (vehicle.into_iter().map(f64::to_bits).collect::<Vec<_>>(), comfort_values)
    };
    let ((on, with_comfort), (off, without)) = (run(true), run(false));
    assert_eq!(on, off, "the vehicle's outputs do not depend on the switch");
    assert!(with_comfort[3] > 0.1, "switched on, the road shakes the body: {with_comfort:?}");
    assert_eq!(without, vec![0.0; COMFORT.len()], "switched off, nothing is weighted or integrated");
}

/// With `comfort = false` Model Exchange's comfort states do not move: their derivatives are 0
/// where, switched on, the moving body drives the filters.
#[test]
fn switched_off_model_exchanges_comfort_states_keep_their_values() {
    let import = import_packaged();
    let comfort_rates = |comfort: bool| {
        let mut fmu = import.instantiate_me(&format!("comfort-me-{comfort}"), false, true).expect("instantiates");
        initialize(&mut fmu, Some(comfort));
        let mut flags = fmi::EventFlags::default();
        fmu.new_discrete_states(&mut flags).unwrap();
        fmu.enter_continuous_time_mode().unwrap();
        let mut x = vec![0.0; CONTINUOUS_STATES.len()];
        x[..8].copy_from_slice(&[0.01, 0.02, 0.0, 0.0, 0.3, -0.2, 0.1, 0.0]);
        // A filter already moving, so that its own dynamics and the integrals have rates too.
        x[8] = 0.5;
        fmu.set_continuous_states(&x).unwrap();
        let mut rates = vec![f64::NAN; x.len()];
        fmu.get_derivatives(&mut rates).unwrap();
        rates.split_off(8)
    };
    let (on, off) = (comfort_rates(true), comfort_rates(false));
    assert!(on.iter().filter(|r| r.abs() > 0.0).count() >= 6, "switched on, the comfort states move: {on:?}");
    assert_eq!(off, vec![0.0; on.len()], "switched off, none does");
}

/// Model Exchange's comfort states are the integrals behind the outputs (docs/model.md, "Comfort in
/// Model Exchange"): with T the time since the start, aw_z_rms = sqrt(∫aw_z²/T) (ISO 2631-1 Eq. 1),
/// the running r.m.s. sqrt(m) (Eq. 3), VDV (∫aw_z⁴)^¼ (Eq. 5), and MTVV the largest running r.m.s.
/// (Eq. 4) at the points the solver completed, not where it only evaluated.
#[test]
fn model_exchange_gives_the_comfort_outputs_of_its_states() {
    let import = import_packaged();
    let mut fmu = import.instantiate_me("comfort-me", false, true).expect("instantiates");
    fmu.setup_experiment(None, 0.25, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let mut flags = fmi::EventFlags::default();
    fmu.new_discrete_states(&mut flags).unwrap();
    fmu.enter_continuous_time_mode().unwrap();
    let names: Vec<&str> = CONTINUOUS_STATES.iter().map(|v| v.name()).collect();
    let at = |name: &str| names.iter().position(|n| *n == name).unwrap_or_else(|| panic!("{name} in {names:?}"));
    let mut x = vec![0.0; names.len()];
    x[..8].copy_from_slice(&[0.01, 0.02, 0.0, 0.0, 0.3, -0.2, 0.1, 0.0]);
    let (squares, fourth) = ([1.5, 2.0, 0.5], 3.0);
    for (name, value) in ["int_aw_z2", "int_aw_seat2", "int_aw_roll2"].into_iter().zip(squares) {
        x[at(name)] = value;
    }
    x[at("int_aw_z4")] = fourth;
    let mut set = |fmu: &mut fmi::fmi2::instance::InstanceME, time: f64, m: f64| {
        x[at("aw_z_ms_running")] = m;
        fmu.set_time(time).unwrap();
        fmu.set_continuous_states(&x).unwrap();
    };
    let (vrs, mut values) = (comfort_vrs(), vec![f64::NAN; COMFORT.len()]);
    let completed = |fmu: &mut fmi::fmi2::instance::InstanceME| {
        let (mut event, mut terminate) = (true, true);
        fmu.completed_integrator_step(true, &mut event, &mut terminate).unwrap();
        assert!(!event && !terminate);
    };
    // Accepted at m = 0.81, then at 0.36; then evaluated (not accepted) at 1.44.
    for m in [0.81, 0.36] {
        set(&mut fmu, 2.25, m);
        completed(&mut fmu);
    }
    set(&mut fmu, 2.25, 1.44);
    fmu.get_real(&vrs, &mut values).unwrap();
    let t = 2.25 - 0.25;
    let rms = squares.map(|s: f64| (s / t).sqrt());
    let expected = [rms[0], rms[1], rms[2], 1.2, 0.9, fourth.powf(0.25)];
    let got = [values[3], values[4], values[5], values[6], values[7], values[8]];
    for (got, want) in got.iter().zip(expected) {
        assert!((got - want).abs() <= 1e-15 * want, "{got} vs {want}: {values:?}");
    }
    // The filters at rest weigh nothing.
    assert_eq!(values[..3], [0.0; 3]);
    completed(&mut fmu);
    fmu.get_real(&vrs, &mut values).unwrap();
    assert_eq!(values[7], 1.2, "MTVV after the step at m = 1.44 was accepted");
}
