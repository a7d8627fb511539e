//! The road adapter: the study's road by default, types, ranges and phases, output derivatives
//! and its part of a serialized state.

use super::*;
use crate::variables::Output;
use fmi_layer::{state_codec, Interface, Simulation};

fn vr(parameter: Parameter) -> u32 {
    parameter.value_reference()
}

fn outputs(fmu: &RoadProfileFmu, time: f64) -> [f64; 4] {
    let mut values = [0.0; 4];
    fmu.get_real(time, &Output::ALL.map(Output::value_reference), &mut values).unwrap();
    values
}

#[test]
fn the_default_road_is_the_studys_sinusoidal_road() {
    let fmu = RoadProfileFmu::instantiate().unwrap();
    let (h, omega) = (0.102, 2.0 * std::f64::consts::PI);
    for t in [0.0, 0.1, 0.37, 2.0] {
        let expected = [
            h / 2.0 * ((omega * t).cos() - 1.0),
            h * ((omega * t).cos() - 1.0),
            -h / 2.0 * omega * (omega * t).sin(),
            -h * omega * (omega * t).sin(),
        ];
        let got = outputs(&fmu, t);
        for (g, e) in got.iter().zip(expected) {
            assert!((g - e).abs() <= 1e-12, "t = {t}: {got:?} vs {expected:?}");
        }
    }
}

#[test]
fn types_ranges_and_phases_are_checked_and_a_refused_set_changes_nothing() {
    let mut fmu = RoadProfileFmu::instantiate().unwrap();
    let before = outputs(&fmu, 0.3);
    let err = |r: CallResult| r.unwrap_err().0;
    assert!(err(fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road)], &[7])).contains("[1, 4]"));
    assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::road)], &[2.0])).contains("fmi2SetInteger"));
    assert!(err(fmu.set_integer(Phase::Instantiated, &[vr(Parameter::V)], &[2])).contains("fmi2SetReal"));
    assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V), 1], &[8.0, 0.0])).contains("output"));
    assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V)], &[-1.0])).contains("V = -1"));
    assert!(err(fmu.set_real(Phase::StepComplete, &[vr(Parameter::V)], &[10.0])).contains("fixed"));
    assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V)], &[f64::INFINITY])).contains("finite"));
    assert!(err(fmu.set_real(Phase::Instantiated, &[999], &[1.0])).contains("999"));
    let mut integers = [0; 1];
    assert!(err(fmu.get_integer(&[vr(Parameter::V)], &mut integers)).contains("Real"));
    assert_eq!(outputs(&fmu, 0.3), before);
    fmu.set_integer(Phase::InitializationMode, &[vr(Parameter::road)], &[2]).unwrap();
    fmu.get_integer(&[vr(Parameter::road)], &mut integers).unwrap();
    assert_eq!(integers, [2]);
}

#[test]
fn output_derivatives_are_the_rates_and_accelerations() {
    let mut fmu = RoadProfileFmu::instantiate().unwrap();
    fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road)], &[4]).unwrap();
    let references = Output::ALL.map(Output::value_reference);
    let (t, dt) = (1.3, 1e-6);
    let mut derivatives = [0.0; 4];
    fmu.get_output_derivatives(t, &references, &[1; 4], &mut derivatives).unwrap();
    let (before, after) = (outputs(&fmu, t - dt), outputs(&fmu, t + dt));
    for i in 0..4 {
        let difference = (after[i] - before[i]) / (2.0 * dt);
        assert!((difference - derivatives[i]).abs() <= 1e-5 * derivatives[i].abs().max(1e-2), "{i}");
    }
    assert!(fmu.get_output_derivatives(t, &references[..1], &[2], &mut derivatives[..1]).is_err());
}

#[test]
fn a_serialized_state_rebuilds_the_same_road() {
    let mut sim = Simulation::<RoadProfileFmu>::new(Interface::CoSimulation).unwrap();
    let fmu = &mut sim.model;
    fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road), vr(Parameter::iso_seed)], &[4, 77]).unwrap();
    fmu.set_real(Phase::Instantiated, &[vr(Parameter::iso_rho)], &[0.4]).unwrap();
    sim.time = 2.5;
    let bytes = state_codec::encode(&sim);
    let back = state_codec::decode::<RoadProfileFmu>(&bytes).unwrap();
    assert_eq!(outputs(&back.model, back.time), outputs(&sim.model, 2.5));
    assert_eq!(state_codec::encode(&back), bytes);
    let mut bad_class = bytes.clone();
    let at = bytes.len() - 8 - 8 * (Parameter::COUNT - Parameter::iso_class as usize);
    bad_class[at..at + 8].copy_from_slice(&3.5f64.to_le_bytes());
    state_codec::reseal(&mut bad_class);
    assert!(state_codec::decode::<RoadProfileFmu>(&bad_class).unwrap_err().contains("iso_class"));
}
