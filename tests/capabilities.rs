//! The optional FMI 2.0 Co-Simulation capabilities the FMU claims, each checked against an
//! independent way of getting the same number: rollback against re-running, serialized states
//! against a second process, input interpolation against fine stepping, output and directional
//! derivatives against finite differences.

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Input, Output, GUID};

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// A bare instance (no logger needed here) stepped from t = 0.
struct Fmu(fmi2Component);

// SAFETY (every unsafe block in this file): a live component from fmi2Instantiate and arrays of the
// announced lengths, as the standard requires of a master.
impl Fmu {
    /// A fresh instance, in Instantiated.
    fn new() -> Self {
        let (name, guid) = (CString::new("capabilities").unwrap(), CString::new(GUID).unwrap());
        let c =
            unsafe { fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0) };
        assert!(!c.is_null());
        Self(c)
    }

    fn initialized() -> Self {
        let fmu = Self::new();
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(fmu.0), OK);
            assert_eq!(fmi2ExitInitializationMode(fmu.0), OK);
        }
        fmu
    }

    fn set(&self, vrs: &[u32], values: &[f64]) {
        assert_eq!(unsafe { fmi2SetReal(self.0, vrs.as_ptr(), vrs.len(), values.as_ptr()) }, OK);
    }

    fn set_slopes(&self, vrs: &[u32], slopes: &[f64]) {
        let orders = vec![1; vrs.len()];
        let status =
            unsafe { fmi2SetRealInputDerivatives(self.0, vrs.as_ptr(), vrs.len(), orders.as_ptr(), slopes.as_ptr()) };
        assert_eq!(status, OK);
    }

    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut values = vec![0.0; vrs.len()];
        assert_eq!(unsafe { fmi2GetReal(self.0, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }, OK);
        values
    }

    fn time(&self) -> f64 {
        let mut time = 0.0;
        assert_eq!(unsafe { fmi2GetRealStatus(self.0, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time) }, OK);
        time
    }

    fn step(&self, h: f64) {
        assert_eq!(unsafe { fmi2DoStep(self.0, self.time(), h, 0) }, OK);
    }

    fn save(&self) -> fmi2FMUstate {
        let mut state = null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.0, &mut state) }, OK);
        state
    }

    fn restore(&self, state: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2SetFMUstate(self.0, state) }, OK);
    }

    fn free(&self, mut state: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.0, &mut state) }, OK);
        assert!(state.is_null());
    }

    fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        common::serialize_state(self.0, state).unwrap_or_else(|(f, status)| panic!("{f} returned {status}"))
    }

    fn deserialize(&self, bytes: &[u8]) -> Result<fmi2FMUstate, fmi2Status> {
        let mut state = null_mut();
        match unsafe { fmi2DeSerializeFMUstate(self.0, bytes.as_ptr().cast(), bytes.len(), &mut state) } {
            OK => Ok(state),
            status => Err(status),
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

fn road_vrs() -> [u32; 4] {
    [Input::z0l, Input::z0r, Input::dz0l, Input::dz0r].map(Input::value_reference)
}

/// Drives the sinusoidal road with slopes for `steps` steps of `h` and returns all outputs after each.
fn drive(fmu: &Fmu, steps: usize, h: f64) -> Vec<Vec<f64>> {
    (0..steps)
        .map(|_| {
            let t = fmu.time();
            let road = common::sinusoidal_road(t);
            let ahead = common::sinusoidal_road(t + h);
            fmu.set(&road_vrs(), &road);
            let slopes: Vec<f64> = road.iter().zip(&ahead).map(|(a, b)| (b - a) / h).collect();
            fmu.set_slopes(&road_vrs(), &slopes);
            fmu.step(h);
            fmu.get(&common::output_vrs())
        })
        .collect()
}

#[test]
fn rolling_back_and_restepping_is_bit_identical() {
    let fmu = Fmu::initialized();
    drive(&fmu, 300, 1e-3);
    let saved = fmu.save();
    let first = drive(&fmu, 500, 1e-3);
    // Change what a rollback must undo: parameters, inputs, slopes, time.
    fmu.set(&[halfvehicleroll::variables::Parameter::c.value_reference()], &[1234.0]);
    drive(&fmu, 10, 0.01);
    fmu.restore(saved);
    assert!((fmu.time() - 0.3).abs() < 1e-12);
    assert_eq!(drive(&fmu, 500, 1e-3), first);
    // Updating a saved state in place, then restoring it.
    let mut in_place = saved;
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.0, &mut in_place) }, OK);
    assert_eq!(in_place, saved);
    let after = drive(&fmu, 5, 1e-3);
    fmu.restore(saved);
    assert_eq!(drive(&fmu, 5, 1e-3), after);
    fmu.free(saved);
}

#[test]
fn a_deserialized_state_continues_bit_identically_and_damage_is_refused() {
    let fmu = Fmu::initialized();
    drive(&fmu, 777, 1e-3);
    let saved = fmu.save();
    let bytes = fmu.serialize(saved);
    let expected = drive(&fmu, 400, 1e-3);

    let other = Fmu::initialized();
    let restored = other.deserialize(&bytes).expect("deserializes");
    other.restore(restored);
    assert_eq!(drive(&other, 400, 1e-3), expected);
    other.free(restored);

    for damaged in [&bytes[..bytes.len() - 1], &bytes[..3], &[][..]] {
        assert_eq!(Fmu::initialized().deserialize(damaged), Err(ERROR));
    }
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 1;
    assert_eq!(Fmu::initialized().deserialize(&flipped), Err(ERROR));
    let too_small = fmu.serialize(saved).len() - 1;
    let mut buffer = vec![0u8; too_small];
    assert_eq!(unsafe { fmi2SerializeFMUstate(fmu.0, saved, buffer.as_mut_ptr().cast(), too_small) }, ERROR);
}

/// The parent writes a serialized state and the expected continuation; this test, run in a child
/// process, reads them and must continue bit for bit.
#[test]
#[ignore = "run by a_state_serialized_in_one_process_continues_in_another"]
fn child_process_continues_a_serialized_state() {
    let folder = std::path::PathBuf::from(std::env::var("STATE_FOLDER").expect("set by the parent test"));
    let bytes = std::fs::read(folder.join("state.bin")).unwrap();
    let fmu = Fmu::initialized();
    let state = fmu.deserialize(&bytes).expect("deserializes");
    fmu.restore(state);
    let continued: Vec<String> = drive(&fmu, 250, 1e-3).iter().flatten().map(|v| v.to_bits().to_string()).collect();
    std::fs::write(folder.join("child.txt"), continued.join("\n")).unwrap();
}

#[test]
fn a_state_serialized_in_one_process_continues_in_another() {
    let fmu = Fmu::initialized();
    drive(&fmu, 1234, 1e-3);
    let saved = fmu.save();
    let folder = std::env::temp_dir().join(format!("hvr-state-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("state.bin"), fmu.serialize(saved)).unwrap();
    let expected: Vec<String> = drive(&fmu, 250, 1e-3).iter().flatten().map(|v| v.to_bits().to_string()).collect();
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--ignored", "--exact", "child_process_continues_a_serialized_state", "--quiet"])
        .env("STATE_FOLDER", &folder)
        .status()
        .unwrap();
    assert!(status.success());
    let continued = std::fs::read_to_string(folder.join("child.txt")).unwrap();
    assert_eq!(continued, expected.join("\n"));
    std::fs::remove_dir_all(&folder).unwrap();
}

/// With first-order hold a ramp input is integrated exactly: one 100 ms step with a slope equals
/// a hundred 1 ms steps along the same ramp.
#[test]
fn ramps_are_integrated_exactly_whatever_the_step() {
    let (coarse, fine) = (Fmu::initialized(), Fmu::initialized());
    let vrs = [Input::z0l, Input::z0r, Input::Fa_l].map(Input::value_reference);
    let (start, slope) = ([0.01, -0.02, 100.0], [0.3, 0.1, -2000.0]);
    for fmu in [&coarse, &fine] {
        fmu.set(&vrs, &start);
        fmu.set_slopes(&vrs, &slope);
    }
    coarse.step(0.1);
    for _ in 0..100 {
        fine.step(1e-3);
    }
    let (a, b) = (coarse.get(&common::output_vrs()), fine.get(&common::output_vrs()));
    // Accelerations and forces are differences of large tyre terms (k_t·z_0 ≈ 10⁴ N here), so they
    // are compared at the scale of those terms, not of their small sum.
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= 1e-11 * x.abs().max(1.0), "output {i}: {x} vs {y}");
    }
    // The inputs have followed the ramp to the end of the step.
    let z0l = coarse.get(&[Input::z0l.value_reference()])[0];
    assert!((z0l - (0.01 + 0.3 * 0.1)).abs() < 1e-15);
}

/// Output derivatives against central differences of the outputs themselves, obtained by stepping
/// ±δ from a saved state.
#[test]
fn output_derivatives_match_finite_differences() {
    let fmu = Fmu::initialized();
    drive(&fmu, 600, 1e-3);
    let vrs = road_vrs();
    let road = common::sinusoidal_road(fmu.time());
    let slopes = [0.05, -0.1, 0.4, 0.2];
    fmu.set(&vrs, &road);
    fmu.set_slopes(&vrs, &slopes);
    let outputs = common::output_vrs();
    let mut derivatives = vec![0.0; outputs.len()];
    let orders = vec![1; outputs.len()];
    let status = unsafe {
        fmi2GetRealOutputDerivatives(fmu.0, outputs.as_ptr(), outputs.len(), orders.as_ptr(), derivatives.as_mut_ptr())
    };
    assert_eq!(status, OK);
    // One-sided second-order difference from two forward steps along the same ramp:
    // f'(t) ≈ (−3 f(t) + 4 f(t+δ) − f(t+2δ)) / 2δ.
    let saved = fmu.save();
    let here = fmu.get(&outputs);
    let delta = 1e-6;
    fmu.step(delta);
    let ahead = fmu.get(&outputs);
    fmu.restore(saved);
    fmu.step(2.0 * delta);
    let further = fmu.get(&outputs);
    for (i, name) in common::real_outputs().iter().map(|o| o.name()).enumerate() {
        let estimate = (-3.0 * here[i] + 4.0 * ahead[i] - further[i]) / (2.0 * delta);
        let scale = derivatives[i].abs().max(1e-3);
        assert!((estimate - derivatives[i]).abs() <= 1e-4 * scale, "{name}: {} vs {estimate}", derivatives[i]);
    }
    fmu.free(saved);
}

/// Directional derivatives against finite differences: of the outputs in the inputs (perturbing
/// an input), and in the states (perturbing the initial state before initialisation).
#[test]
fn directional_derivatives_match_finite_differences() {
    let outputs = common::output_vrs();
    let directional = |fmu: &Fmu, known: u32| {
        let mut result = vec![0.0; outputs.len()];
        let status = unsafe {
            fmi2GetDirectionalDerivative(
                fmu.0,
                outputs.as_ptr(),
                outputs.len(),
                [known].as_ptr(),
                1,
                [1.0].as_ptr(),
                result.as_mut_ptr(),
            )
        };
        assert_eq!(status, OK);
        result
    };
    let fmu = Fmu::initialized();
    drive(&fmu, 700, 1e-3);
    for input in Input::ALL {
        let derivative = directional(&fmu, input.value_reference());
        let base = fmu.get(&outputs);
        let current = fmu.get(&[input.value_reference()])[0];
        let eps = 1e-7;
        fmu.set(&[input.value_reference()], &[current + eps]);
        let moved = fmu.get(&outputs);
        fmu.set(&[input.value_reference()], &[current]);
        for (i, o) in common::real_outputs().iter().enumerate() {
            let estimate = (moved[i] - base[i]) / eps;
            assert!(
                (estimate - derivative[i]).abs() <= 1e-5 * derivative[i].abs().max(1.0),
                "∂{}/∂{}",
                o.name(),
                input.name()
            );
        }
    }
    // States: the state outputs are the knowns; perturb through the *_start parameters.
    let states = [
        (Output::zv, "zv_start"),
        (Output::theta_v, "theta_v_start"),
        (Output::za_dot, "za_dot_start"),
        (Output::theta_a_dot, "theta_a_dot_start"),
    ];
    for (state, start_name) in states {
        let start = halfvehicleroll::variables::Parameter::ALL.into_iter().find(|p| p.name() == start_name).unwrap();
        let at = |value: f64| {
            let fmu = Fmu::new();
            fmu.set(&[start.value_reference(), Input::z0l.value_reference()], &[value, 0.01]);
            assert_eq!(unsafe { fmi2EnterInitializationMode(fmu.0) }, OK);
            fmu
        };
        let base = at(0.002);
        let derivative = directional(&base, state.value_reference());
        let (y0, y1) = (base.get(&outputs), at(0.002 + 1e-7).get(&outputs));
        for (i, o) in common::real_outputs().iter().enumerate() {
            let estimate = (y1[i] - y0[i]) / 1e-7;
            assert!(
                (estimate - derivative[i]).abs() <= 1e-5 * derivative[i].abs().max(1.0),
                "∂{}/∂{}",
                o.name(),
                state.name()
            );
        }
    }
    // A non-state output is not a known.
    let mut result = [0.0];
    let status = unsafe {
        fmi2GetDirectionalDerivative(
            fmu.0,
            outputs.as_ptr(),
            1,
            [Output::f1.value_reference()].as_ptr(),
            1,
            [1.0].as_ptr(),
            result.as_mut_ptr(),
        )
    };
    assert_eq!(status, ERROR);
}
