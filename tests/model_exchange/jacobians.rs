//! (b) The Jacobians, and (c) the ModelStructure: the directional derivatives are the equations'
//! Jacobians, and the declared dependencies are their nonzero pattern.

use std::collections::BTreeSet;

use halfvehicleroll::fmi2::exports::*;

use crate::cases::{Case, Random};
use crate::common::physics::{self, Physics, DERIVATIVES, INPUTS, OUTPUTS, STATES};
use crate::common::COMFORT_NAMES;
use crate::described::{described, is_vehicle_state, vr, vrs};
use crate::instance::Instance;
use crate::{close, OK};

/// The directional derivatives of `unknowns` for the seed `seed` on `knowns`.
pub fn directional(fmu: &Instance, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
    let mut result = vec![f64::NAN; unknowns.len()];
    let status = unsafe {
        fmi2GetDirectionalDerivative(
            fmu.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            result.as_mut_ptr(),
        )
    };
    assert_eq!(status, OK, "{:?}", fmu.errors());
    result
}

/// The oracle's row of an unknown (a derivative of a state, or an output) at `case`, with the
/// sign of a magnitude's signal there (|s| varies as sign(s)·s).
fn jacobian_row(case: &Case, unknown: &str, is_derivative: bool) -> physics::Row {
    if is_derivative {
        let state = DERIVATIVES.iter().position(|d| *d == unknown).unwrap();
        return case.physics.derivative_row(state);
    }
    let output = case.physics.output(unknown);
    if !output.magnitude {
        return output.row;
    }
    let (signal, size) = physics::apply(&output.row, &case.x, &case.u);
    assert!(signal.abs() > 1e-9 * size, "{unknown}: a magnitude at its kink, {case:?}");
    let sign = signal.signum();
    (output.row.0.map(|v| sign * v), output.row.1.map(|v| sign * v))
}

#[test]
fn directional_derivatives_are_the_equations_jacobians() {
    let mut random = Random::new(1818);
    // Knowns: the states (their outputs zv … theta_a_dot) and the inputs; unknowns: the declared
    // derivatives, then every output.
    let knowns: Vec<u32> = vrs(&STATES).into_iter().chain(vrs(&INPUTS)).collect();
    let unknown_names: Vec<(&str, bool)> =
        DERIVATIVES.iter().map(|d| (*d, true)).chain(OUTPUTS.iter().map(|o| (*o, false))).collect();
    let unknowns: Vec<u32> = unknown_names.iter().map(|(n, _)| vr(n)).collect();
    for n in 0..40 {
        let case = Case::random(&mut random);
        let fmu = Instance::me_at(&case, 0.0, "jacobian");
        if n % 2 == 1 {
            // In event mode as in continuous-time mode.
            assert_eq!(unsafe { fmi2EnterEventMode(fmu.c) }, OK);
        }
        let rows: Vec<physics::Row> =
            unknown_names.iter().map(|(name, derivative)| jacobian_row(&case, name, *derivative)).collect();
        for (j, known) in STATES.iter().chain(&INPUTS).enumerate() {
            let mut seed = vec![0.0; knowns.len()];
            seed[j] = 1.0;
            let column = directional(&fmu, &unknowns, &knowns, &seed);
            for (((name, _), row), fmu_value) in unknown_names.iter().zip(&rows).zip(&column) {
                let expected = if j < 8 { row.0[j] } else { row.1[j - 8] };
                assert!(
                    close(*fmu_value, expected, expected.abs()),
                    "case {n}: ∂{name}/∂{known} = {fmu_value}, the equations give {expected}; {case:?}"
                );
            }
        }
        // A seed on every known at once: A δx + B δu, C δx + D δu.
        let dx: [f64; 8] = std::array::from_fn(|_| random.symmetric(1.0));
        let du: [f64; 6] = std::array::from_fn(|_| random.symmetric(1.0));
        let seed: Vec<f64> = dx.iter().chain(&du).copied().collect();
        let result = directional(&fmu, &unknowns, &knowns, &seed);
        for (((name, _), row), fmu_value) in unknown_names.iter().zip(&rows).zip(&result) {
            let (expected, size) = physics::apply(row, &dx, &du);
            assert!(
                close(*fmu_value, expected, size),
                "case {n}: δ{name} = {fmu_value}, the equations give {expected}"
            );
        }
        assert!(fmu.errors().is_empty(), "{:?}", fmu.errors());
    }
}

/// The knowns a row depends on: its nonzero entries, by name.
fn nonzero(row: &physics::Row) -> BTreeSet<String> {
    let states = STATES.iter().zip(row.0).filter(|(_, v)| *v != 0.0).map(|(s, _)| s.to_string());
    states.chain(INPUTS.iter().zip(row.1).filter(|(_, v)| *v != 0.0).map(|(i, _)| i.to_string())).collect()
}

#[test]
fn model_structure_dependencies_are_the_equations_nonzero_pattern() {
    let mut random = Random::new(3);
    // The study's parameters with and without tyre damping, and random sets: the union of their
    // patterns is the structure (an entry is zero for one set only by coincidence, c_t = 0 aside).
    let mut sets = vec![Physics::study(), Physics { c_t: 500.0, ..Physics::study() }];
    sets.extend((0..6).map(|_| Case::random(&mut random).physics));
    let pattern = |row: &dyn Fn(&Physics) -> physics::Row| -> BTreeSet<String> {
        sets.iter().flat_map(|p| nonzero(&row(p))).collect()
    };
    let described = described();

    let declared: BTreeSet<&str> = described.output_dependencies.iter().map(|(n, _)| n.as_str()).collect();
    let mut expected: BTreeSet<&str> = OUTPUTS.into_iter().collect();
    expected.extend(CONTACT_OUTPUTS);
    expected.extend(COMFORT_NAMES);
    assert_eq!(declared, expected, "ModelStructure/Outputs lists every output once");
    // The comfort outputs depend on the comfort states alone: `comfort.rs` checks them.
    for (output, dependencies) in described.output_dependencies.iter().filter(|(o, _)| OUTPUTS.contains(&o.as_str())) {
        let linear = pattern(&|p: &Physics| p.output(output).row);
        let declared: BTreeSet<String> = dependencies.iter().cloned().collect();
        check_dependencies(output, &declared, &linear);
    }
    // The derivatives: of each vehicle state once, named as the equations name them, in an order
    // that is Model Exchange's state vector, before the comfort states (`comfort.rs`).
    let vehicle: BTreeSet<_> = described.me_states.iter().take(8).collect();
    assert!(vehicle.len() == 8 && vehicle.iter().all(|s| is_vehicle_state(s)), "{:?}", described.me_states);
    for ((derivative, dependencies), state) in
        described.derivative_dependencies.iter().zip(&described.me_states).take(8)
    {
        let i = physics::state_index(state);
        assert_eq!(derivative, DERIVATIVES[i], "the derivative of {state}");
        let linear = pattern(&|p: &Physics| p.derivative_row(i));
        let declared: BTreeSet<String> = dependencies.iter().cloned().collect();
        check_dependencies(derivative, &declared, &linear);
    }
}

/// The outputs of the tyre contact and bump stops, beyond the linear equations' (docs/model.md).
const CONTACT_OUTPUTS: [&str; 7] = ["Fz_l", "Fz_r", "LTR", "Fstop_l", "Fstop_r", "contact_l", "contact_r"];

/// The study's equations give `linear`; a wheel off the road or one suspension on its stop
/// (docs/model.md, "The equations in a mode") couples heave and roll, so an acceleration (and f1)
/// may also depend on the other plane's positions, and the axle's on its own rates: the declared
/// dependencies are the union over the modes, which holds the linear ones and exactly those.
fn check_dependencies(output: &str, declared: &BTreeSet<String>, linear: &BTreeSet<String>) {
    let coupling: &[&str] = match output {
        "zv_ddot" | "f1" => &["theta_v", "theta_a"],
        "theta_v_ddot" => &["zv", "za"],
        "za_ddot" => &["theta_v", "theta_a", "theta_a_dot"],
        "theta_a_ddot" => &["zv", "za", "za_dot"],
        _ => &[],
    };
    let mut expected = linear.clone();
    expected.extend(coupling.iter().map(|s| s.to_string()));
    assert_eq!(declared, &expected, "the dependencies of {output}");
}
