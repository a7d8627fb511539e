//! The vehicle's adapter: start values, feedthrough, the read fast path, all-or-none writes and its
//! part of a serialized state.

use super::mapping::input_channel;
use super::*;
use crate::variables::{Output, MAX_VALUE_REFERENCE};
use fmi_layer::state_codec;
use fmi_layer::{Interface, Simulation};

fn instance() -> HalfVehicleFmu {
    HalfVehicleFmu::instantiate().unwrap()
}

#[test]
fn start_values_in_the_xml_are_the_models_defaults() {
    assert_eq!(instance().vehicle.parameters(), &Parameters::default());
}

fn output_value(fmu: &HalfVehicleFmu, output: Output) -> f64 {
    let mut value = [0.0];
    fmu.get_real(0.0, &[output.value_reference()], &mut value).unwrap();
    value[0]
}

/// ModelStructure/Outputs is true: an output depends directly on exactly the inputs whose D
/// entries are non-zero (with every parameter non-zero, so no dependency hides behind a zero).
#[test]
fn declared_direct_dependencies_are_the_feedthrough_of_the_model() {
    let mut fmu = instance();
    let damped = Parameters { c_t: 300.0, ..Parameters::default() };
    fmu.vehicle.set_parameters(damped).unwrap();
    fmu.vehicle.set_state(StateVector::from_column_slice(&[0.01, -0.02, 0.03, 0.01, 0.1, 0.2, -0.3, 0.4]));
    for output in Output::ALL.into_iter().filter(|o| !o.is_boolean()) {
        let base = output_value(&fmu, output);
        let mut found = Vec::new();
        for input in Input::ALL {
            let i = input_channel(input) as usize;
            let saved = fmu.inputs[i];
            fmu.inputs[i] += 1e-3;
            if output_value(&fmu, output) != base {
                found.push(input);
            }
            fmu.inputs[i] = saved;
        }
        assert_eq!(found, output.direct_inputs(), "{}", output.name());
    }
}

/// The fast path of `fmi2GetReal` gives the general path's values bit for bit, and leaves every
/// other request, and every value that is not finite, to it.
#[test]
fn the_motion_fast_path_reads_what_the_general_path_reads() {
    let mut fmu = instance();
    fmu.vehicle.set_state(StateVector::from_column_slice(&[0.01, -0.02, 0.03, 0.01, 0.1, 0.2, -0.3, 0.4]));
    fmu.inputs = InputVector::from_column_slice(&[0.02, -0.01, 0.5, -0.7, 300.0, -120.0]);
    let motion: Vec<u32> = (0..=MAX_VALUE_REFERENCE).filter(|&vr| MOTION_SLOT[vr as usize] != NOT_MOTION).collect();
    assert_eq!(motion.len(), MOTION_SLOTS);
    let reversed: Vec<u32> = motion.iter().rev().copied().collect();
    for request in [motion.clone(), reversed, motion[..5].to_vec(), vec![motion[11], motion[0], motion[11]]] {
        let (mut fast, mut general) = (vec![0.0; request.len()], vec![0.0; request.len()]);
        assert!(fmu.read_motion(&request, &mut fast), "{request:?}");
        fmu.read_in_general(&request, &mut general).unwrap();
        let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fast), bits(&general), "{request:?}");
    }
    for other in [Output::f1.value_reference(), Input::z0l.value_reference(), Parameter::k.value_reference(), 9999] {
        assert!(!fmu.read_motion(&[motion[0], other], &mut [0.0; 2]), "{other}");
    }
    fmu.inputs[0] = f64::INFINITY;
    assert!(!fmu.read_motion(&motion, &mut [0.0; MOTION_SLOTS]), "accelerations that are not finite");
    let states: Vec<u32> = motion.iter().copied().filter(|&vr| MOTION_SLOT[vr as usize] < STATES as u8).collect();
    assert!(fmu.read_motion(&states, &mut [0.0; STATES]), "the states alone do not depend on the inputs");
}

#[test]
fn a_refused_set_changes_nothing() {
    let mut fmu = instance();
    let (k, z0l) = (Parameter::k.value_reference(), Input::z0l.value_reference());
    let err = fmu.set_real(Phase::Instantiated, &[z0l, k], &[0.1, -5.0]).unwrap_err();
    assert!(err.0.contains("parameter k"), "{err:?}");
    let mut values = [0.0; 2];
    fmu.get_real(0.0, &[z0l, k], &mut values).unwrap();
    assert_eq!(values, [0.0, 55_000.0]);
    assert!(fmu.set_real(Phase::Instantiated, &[z0l], &[f64::NAN]).unwrap_err().0.contains("z0l"));
    assert!(fmu.set_real(Phase::Instantiated, &[9999], &[1.0]).unwrap_err().0.contains("9999"));
}

fn stepped() -> Simulation<HalfVehicleFmu> {
    let mut sim = Simulation::<HalfVehicleFmu>::new(Interface::CoSimulation).unwrap();
    sim.phase = Phase::StepComplete;
    sim.experiment.stop_time = Some(9.0);
    let fmu = &mut sim.model;
    fmu.inputs[0] = 0.02;
    fmu.input_slopes[1] = -0.3;
    fmu.vehicle.set_parameters(Parameters { c: 4000.0, ..Parameters::default() }).unwrap();
    Notes::discarded(|notes| fmu.step(0.0, 0.37, notes)).unwrap();
    sim.time = 0.37;
    sim
}

#[test]
fn a_serialized_state_keeps_every_value_bit_for_bit() {
    let sim = stepped();
    let bytes = state_codec::encode(&sim);
    assert_eq!(bytes.len(), state_codec::serialized_length::<HalfVehicleFmu>());
    let back = state_codec::decode::<HalfVehicleFmu>(&bytes).unwrap();
    assert_eq!(state_codec::encode(&back), bytes);
    assert_eq!(back.model.vehicle.state(), sim.model.vehicle.state());
    assert!(sim.model.vehicle.comfort().state.fourth_powers > 0.0, "the step moved the comfort state");
    assert_eq!(back.model.vehicle.comfort().state, sim.model.vehicle.comfort().state);
    assert_eq!(back.model.vehicle.parameters(), sim.model.vehicle.parameters());
    assert_eq!((back.model.inputs, back.model.input_slopes), (sim.model.inputs, sim.model.input_slopes));
    assert_eq!((back.phase, back.experiment, back.time), (sim.phase, sim.experiment, sim.time));
}

#[test]
fn damaged_states_are_refused_with_a_reason() {
    let bytes = state_codec::encode(&stepped());
    for length in [0, 5, 8, 20, bytes.len() - 1] {
        assert!(state_codec::decode::<HalfVehicleFmu>(&bytes[..length]).is_err(), "truncated to {length}");
    }
    let damaged = |at: usize, flip: u8| {
        let mut copy = bytes.clone();
        copy[at] ^= flip;
        state_codec::decode::<HalfVehicleFmu>(&copy).unwrap_err()
    };
    assert!(damaged(bytes.len() - 20, 0x40).contains("checksum"));
    assert!(damaged(8, 3).contains("version 6"));
    assert!(damaged(13, 1).contains("GUID"));
    assert!(state_codec::decode::<HalfVehicleFmu>(b"definitely not a state").unwrap_err().contains("magic"));
    // A parameter the model refuses (k < 0), behind a good checksum.
    let mut negative_k = bytes.clone();
    // The model's part ends with the mode and the reports, a byte each, before the checksum.
    let k_at = bytes.len() - 8 - 2 - 8 * (ComfortState::FLOATS + STATES + Parameter::COUNT - Parameter::k as usize);
    negative_k[k_at..k_at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    state_codec::reseal(&mut negative_k);
    let refused = state_codec::decode::<HalfVehicleFmu>(&negative_k).unwrap_err();
    assert!(refused.contains("stored") && refused.contains('k'), "{refused}");
    // A comfort state no trajectory gives: a negative MTVV peak (the last float).
    let mut negative_peak = bytes.clone();
    let peak_at = bytes.len() - 8 - 2 - 8;
    negative_peak[peak_at..peak_at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    state_codec::reseal(&mut negative_peak);
    let refused = state_codec::decode::<HalfVehicleFmu>(&negative_peak).unwrap_err();
    assert!(refused.contains("comfort"), "{refused}");
}
