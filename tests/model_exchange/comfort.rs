//! (f) Comfort in Model Exchange: the comfort states' derivatives and the comfort outputs have the
//! Jacobian that central differences of the FMU's own derivatives and outputs give, and
//! ModelStructure declares its nonzero pattern.

use std::collections::BTreeSet;

use crate::cases::{Case, Random};
use crate::common::physics::INPUTS;
use crate::common::COMFORT_NAMES;
use crate::described::{described, is_vehicle_state, to_me, vrs};
use crate::instance::Instance;
use crate::jacobians::directional;
use crate::OK;

/// The comfort states' part of Model Exchange's state vector, and their derivatives' names.
fn comfort_states() -> Vec<&'static str> {
    described().me_states.iter().map(String::as_str).filter(|s| !is_vehicle_state(s)).collect()
}

fn comfort_derivatives() -> Vec<&'static str> {
    let named = described().derivative_dependencies.iter().map(|(d, _)| d.as_str());
    named.filter(|d| d.starts_with("der(")).collect()
}

/// A random case with comfort states of the size the study's roads give: filter states ±1, the
/// integrals and mean square positive.
fn state(random: &mut Random, case: &Case) -> Vec<f64> {
    let mut x = to_me(&case.x);
    for (value, name) in x.iter_mut().zip(&described().me_states) {
        if !is_vehicle_state(name) {
            *value = if name.starts_with("w_") { random.symmetric(1.0) } else { random.between(0.1, 10.0) };
        }
    }
    x
}

/// The comfort derivatives (fmi2GetDerivatives' comfort part) and outputs at `x` and inputs `u`.
fn unknowns_at(fmu: &Instance, x: &[f64], u: &[f64]) -> Vec<f64> {
    assert_eq!(fmu.set_states(x), OK);
    assert_eq!(fmu.set(&INPUTS, u), OK);
    let derivatives = fmu.derivatives().unwrap();
    let comfort = described().me_states.iter().zip(derivatives).filter(|(s, _)| !is_vehicle_state(s));
    let outputs = fmu.get(&COMFORT_NAMES).unwrap();
    comfort.map(|(_, d)| d).chain(outputs).collect()
}

#[test]
fn comfort_jacobian_is_central_differences_and_its_pattern_is_declared() {
    let mut random = Random::new(2631);
    let knowns: Vec<&str> = described().me_states.iter().map(String::as_str).chain(INPUTS).collect();
    let unknowns: Vec<&str> = comfort_derivatives().into_iter().chain(COMFORT_NAMES).collect();
    assert_eq!(comfort_derivatives().len(), comfort_states().len(), "{unknowns:?}");
    let mut pattern: Vec<BTreeSet<&str>> = vec![BTreeSet::new(); unknowns.len()];
    for n in 0..6 {
        let case = Case::random(&mut random);
        let fmu = Instance::me_at(&case, 0.0, "comfort-jacobian");
        // T = 2 s into the run, for the r.m.s.
        assert_eq!(fmu.set_time(2.0), OK);
        let (x, u) = (state(&mut random, &case), case.u.to_vec());
        for (j, known) in knowns.iter().enumerate() {
            let mut seed = vec![0.0; knowns.len()];
            seed[j] = 1.0;
            assert_eq!(fmu.set_states(&x), OK);
            assert_eq!(fmu.set(&INPUTS, &u), OK);
            let column = directional(&fmu, &vrs(&unknowns), &vrs(&knowns), &seed);
            // Central differences: the unknowns are polynomials of degree ≤ 4 in the knowns (the
            // r.m.s. are square roots, smooth away from 0), so their error is ~h² of the fourth.
            let h = 1e-5 * if j < x.len() { x[j].abs().max(1e-2) } else { u[j - x.len()].abs().max(1e-2) };
            let moved = |sign: f64| {
                let (mut x, mut u) = (x.clone(), u.clone());
                match j.checked_sub(x.len()) {
                    None => x[j] += sign * h,
                    Some(i) => u[i] += sign * h,
                }
                unknowns_at(&fmu, &x, &u)
            };
            let (plus, minus) = (moved(1.0), moved(-1.0));
            for (i, (unknown, value)) in unknowns.iter().zip(&column).enumerate() {
                let difference = (plus[i] - minus[i]) / (2.0 * h);
                let size = plus[i].abs().max(minus[i].abs()) / h;
                assert!(
                    (value - difference).abs() <= 1e-6 * difference.abs() + 1e-9 * size,
                    "case {n}: ∂{unknown}/∂{known} = {value}, central differences {difference}"
                );
                if *value != 0.0 {
                    pattern[i].insert(known);
                }
            }
        }
        assert!(fmu.errors().is_empty(), "{:?}", fmu.errors());
    }
    check_declared(&unknowns, &pattern);
}

/// ModelStructure's dependencies of each comfort unknown are the Jacobian's nonzero pattern; a
/// filter driven by the vehicle depends on what its input (z̈_v, θ̈_v) depends on in any mode, the
/// declared dependencies of that output.
fn check_declared(unknowns: &[&str], pattern: &[BTreeSet<&str>]) {
    let declared_of = |name: &str| -> BTreeSet<&str> {
        let all = described().output_dependencies.iter().chain(&described().derivative_dependencies);
        let (_, dependencies) = all.into_iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name} declared"));
        dependencies.iter().map(String::as_str).collect()
    };
    let is_vehicle = |known: &&str| is_vehicle_state(known) || INPUTS.contains(known);
    for (unknown, pattern) in unknowns.iter().zip(pattern) {
        let declared = declared_of(unknown);
        let split = |set: &BTreeSet<&str>| -> (BTreeSet<String>, BTreeSet<String>) {
            let (vehicle, comfort): (Vec<&str>, Vec<&str>) = set.iter().copied().partition(is_vehicle);
            (vehicle.into_iter().map(String::from).collect(), comfort.into_iter().map(String::from).collect())
        };
        let ((declared_vehicle, declared_comfort), (found_vehicle, found_comfort)) = (split(&declared), split(pattern));
        assert_eq!(declared_comfort, found_comfort, "{unknown}: its comfort-state dependencies");
        let input: &[&str] = match unknown {
            _ if found_vehicle.is_empty() => &[],
            u if u.starts_with("der(w_z[") => &["zv_ddot"],
            u if u.starts_with("der(w_seat[") => &["zv_ddot", "theta_v_ddot"],
            u if u.starts_with("der(w_roll[") => &["theta_v_ddot"],
            other => panic!("{other} depends on the vehicle: {found_vehicle:?}"),
        };
        let expected: BTreeSet<String> = input.iter().flat_map(|s| declared_of(s)).map(String::from).collect();
        assert!(found_vehicle.is_subset(&expected), "{unknown}: {found_vehicle:?} beyond {expected:?}");
        assert_eq!(declared_vehicle, expected, "{unknown}: its vehicle dependencies");
    }
    // MTVV moves at accepted points only: it depends on no state.
    assert!(declared_of("aw_z_mtvv").is_empty());
}
