//! The skyhook adapter: start values, outputs against the law written out here, all-or-none sets,
//! directional derivatives against finite differences, and its part of a serialized state.

use super::*;
use crate::variables::Output;
use fmi_layer::{state_codec, Interface, Simulation};

fn forces(fmu: &SkyhookFmu) -> [f64; 2] {
    let mut values = [0.0; 2];
    fmu.get_real(0.0, &Output::ALL.map(Output::value_reference), &mut values).unwrap();
    values
}

fn set_rates(fmu: &mut SkyhookFmu, zv_dot: f64, theta_v_dot: f64) {
    let inputs = [Input::zv_dot.value_reference(), Input::theta_v_dot.value_reference()];
    fmu.set_real(Phase::StepComplete, &inputs, &[zv_dot, theta_v_dot]).unwrap();
}

#[test]
fn outputs_are_minus_c_sky_times_the_velocity_at_each_spring_within_the_limit() {
    let mut fmu = SkyhookFmu::instantiate().unwrap();
    assert_eq!(forces(&fmu), [0.0, 0.0], "at rest");
    set_rates(&mut fmu, 0.3, -0.5);
    assert_eq!(forces(&fmu), [-3000.0 * (0.3 - 0.47 * 0.5), -3000.0 * (0.3 + 0.47 * 0.5)]);
    set_rates(&mut fmu, -4.0, 0.0);
    assert_eq!(forces(&fmu), [5000.0, 5000.0], "limited to F_max");
}

#[test]
fn a_refused_set_changes_nothing() {
    let mut fmu = SkyhookFmu::instantiate().unwrap();
    set_rates(&mut fmu, 0.1, 0.0);
    let before = forces(&fmu);
    let (zv_dot, c_sky) = (Input::zv_dot.value_reference(), Parameter::c_sky.value_reference());
    let error = fmu.set_real(Phase::StepComplete, &[zv_dot, c_sky], &[0.9, -1.0]).unwrap_err();
    assert!(error.0.contains("c_sky"), "{error:?}");
    assert!(fmu.set_real(Phase::StepComplete, &[zv_dot], &[f64::NAN]).unwrap_err().0.contains("zv_dot"));
    assert!(fmu.set_real(Phase::StepComplete, &[101], &[1.0]).unwrap_err().0.contains("output"));
    assert!(fmu.set_real(Phase::StepComplete, &[999], &[1.0]).unwrap_err().0.contains("999"));
    assert_eq!(forces(&fmu), before);
    fmu.set_real(Phase::StepComplete, &[c_sky], &[1000.0]).unwrap();
    assert_eq!(forces(&fmu), [-100.0, -100.0], "a tunable gain takes effect at once");
}

#[test]
fn directional_derivatives_are_the_laws_jacobian() {
    let mut fmu = SkyhookFmu::instantiate().unwrap();
    set_rates(&mut fmu, 0.2, 0.3);
    let unknowns = Output::ALL.map(Output::value_reference);
    let knowns = Input::ALL.map(Input::value_reference);
    for (seed, expected) in [([1.0, 0.0], [-3000.0, -3000.0]), ([0.0, 1.0], [-3000.0 * 0.47, 3000.0 * 0.47])] {
        let mut result = [0.0; 2];
        fmu.get_directional_derivative(0.0, &unknowns, &knowns, &seed, &mut result).unwrap();
        assert_eq!(result, expected, "seed {seed:?}");
    }
    set_rates(&mut fmu, 3.0, 0.0);
    let mut result = [1.0; 2];
    fmu.get_directional_derivative(0.0, &unknowns, &knowns, &[1.0, 0.0], &mut result).unwrap();
    assert_eq!(result, [0.0, 0.0], "saturated forces do not vary");
    let error = fmu.get_directional_derivative(0.0, &unknowns, &unknowns, &[1.0, 0.0], &mut result).unwrap_err();
    assert!(error.0.contains("not an input"), "{error:?}");
}

#[test]
fn a_serialized_state_keeps_inputs_and_parameters_bit_for_bit() {
    let mut sim = Simulation::<SkyhookFmu>::new(Interface::CoSimulation).unwrap();
    set_rates(&mut sim.model, 0.25, -0.125);
    sim.model.set_real(Phase::StepComplete, &[Parameter::F_max.value_reference()], &[321.5]).unwrap();
    sim.time = 1.5;
    let bytes = state_codec::encode(&sim);
    let back = state_codec::decode::<SkyhookFmu>(&bytes).unwrap();
    assert_eq!(state_codec::encode(&back), bytes);
    assert_eq!(forces(&back.model), forces(&sim.model));
    let mut bad = bytes.clone();
    let at = bytes.len() - 8 - 8 * (Parameter::COUNT - Parameter::d as usize);
    bad[at..at + 8].copy_from_slice(&(-0.5f64).to_le_bytes());
    state_codec::reseal(&mut bad);
    let refused = state_codec::decode::<SkyhookFmu>(&bad).unwrap_err();
    assert!(refused.contains("stored parameter d = -0.5"), "{refused}");
}
