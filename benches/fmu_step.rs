//! Native benchmarks of the release library through its exported C functions, loaded at run time
//! as a native master loads them, beside the limit (the bare exact update) and the fixed-step
//! integrators users would otherwise use, on the same model and the same road.
//!
//! `cargo xtask bench` runs this with HALFVEHICLEROLL_LIBRARY set, reads criterion's estimates and
//! the accuracy file this writes (target/bench/native.json), and prints the report.

#[path = "../tests/common/mod.rs"]
mod common;

use std::ffi::CString;
use std::hint::black_box;
use std::path::PathBuf;
use std::ptr::null;

use criterion::{criterion_group, BenchmarkId, Criterion};
use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::Instance;
use halfvehicleroll::model::{
    Comfort, Discretization, HalfVehicle, InputVector, Mode, Parameters, StateSpace, StateVector,
};
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};

/// The communication steps of the report.
const STEP_SIZES: [f64; 4] = [1e-4, 1e-3, 1e-2, 1e-1];
/// The fixed internal step of the baseline integrators (the study's Simulink step).
const BASELINE_STEP: f64 = 1e-3;

type SetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
type GetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;

/// An initialised instance of the release library, with the function pointers a master keeps.
struct Fmu {
    binding: Fmi2Binding,
    component: fmi2Component,
    set_real: SetReal,
    get_real: GetReal,
    do_step: DoStep,
    time: f64,
    road_vrs: [u32; 2],
    output_vrs: [u32; 12],
}

fn library_path() -> PathBuf {
    let path = std::env::var_os("HALFVEHICLEROLL_LIBRARY")
        .map(PathBuf::from)
        .unwrap_or_else(|| panic!("HALFVEHICLEROLL_LIBRARY is not set: run the benchmarks with `cargo xtask bench`"));
    assert!(path.exists(), "{} is missing", path.display());
    path
}

/// A function the library exports, as a plain pointer (what a master keeps after loading).
fn resolve<F: Copy>(function: &Result<F, libloading::Error>) -> F {
    *function.as_ref().expect("the FMU exports every fmi2 function")
}

impl Fmu {
    /// With the ISO 2631-1 comfort outputs computed (`comfort`, the default) or not.
    fn new(comfort: bool) -> Self {
        // SAFETY: the library is this project's FMU; its functions have the standard's signatures.
        let binding = unsafe { Fmi2Binding::new(library_path()) }.expect("the FMU library loads");
        let (name, guid) = (CString::new("bench").unwrap(), CString::new(GUID).unwrap());
        // SAFETY: valid strings and no callbacks; then the legal initialisation sequence.
        let component = unsafe {
            let c =
                binding.fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0);
            assert!(!c.is_null());
            let switch = (Parameter::comfort.value_reference(), fmi2Boolean::from(comfort));
            assert_eq!(binding.fmi2SetBoolean(c, &switch.0, 1, &switch.1), fmi2Status_fmi2OK);
            assert_eq!(binding.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(binding.fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            c
        };
        Self {
            set_real: resolve(&binding.fmi2SetReal),
            get_real: resolve(&binding.fmi2GetReal),
            do_step: resolve(&binding.fmi2DoStep),
            binding,
            component,
            time: 0.0,
            road_vrs: [Input::z0l, Input::z0r].map(Input::value_reference),
            output_vrs: common::MOTION_OUTPUTS.map(Output::value_reference),
        }
    }

    /// One communication step as a master makes it: set the road, step, read the 12 state outputs.
    fn communication_step(&mut self, road: [f64; 2], h: f64, outputs: &mut [f64; 12]) {
        // SAFETY: a live component and arrays of the announced lengths.
        unsafe {
            (self.set_real)(self.component, self.road_vrs.as_ptr(), 2, road.as_ptr());
            (self.do_step)(self.component, self.time, h, 1);
            (self.get_real)(self.component, self.output_vrs.as_ptr(), 12, outputs.as_mut_ptr());
        }
        self.time += h;
    }

    fn set_parameter(&mut self, parameter: Parameter, value: f64) {
        let vr = parameter.value_reference();
        // SAFETY: as above.
        unsafe { (self.set_real)(self.component, &vr, 1, &value) };
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed once.
        unsafe { self.binding.fmi2FreeInstance(self.component) }
    }
}

/// The next index in a cycle, without the division a `%` costs inside a loop timed in nanoseconds.
fn next_index(i: usize, len: usize) -> usize {
    if i + 1 == len {
        0
    } else {
        i + 1
    }
}

fn road_heights(t: f64) -> [f64; 2] {
    let road = common::sinusoidal_road(t);
    [road[0], road[1]]
}

fn road_inputs(t: f64) -> InputVector {
    let road = common::sinusoidal_road(t);
    InputVector::from_column_slice(&[road[0], road[1], road[2], road[3], 0.0, 0.0])
}

/// The benchmark groups' names with the comfort outputs and with `comfort = false`.
const WITH_AND_WITHOUT_COMFORT: [(bool, &str); 2] = [(true, ""), (false, "_no_comfort")];

fn communication_steps(c: &mut Criterion) {
    for (comfort, suffix) in WITH_AND_WITHOUT_COMFORT {
        let mut group = c.benchmark_group(format!("communication_step{suffix}"));
        communication_steps_of(&mut group, comfort);
        group.finish();
    }
}

fn communication_steps_of(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>, comfort: bool) {
    for h in STEP_SIZES {
        let mut fmu = Fmu::new(comfort);
        let mut outputs = [0.0; 12];
        let roads: Vec<[f64; 2]> = (0..1000).map(|i| road_heights(i as f64 * 1e-3)).collect();
        let mut i = 0;
        group.bench_with_input(BenchmarkId::from_parameter(h), &h, |b, &h| {
            b.iter(|| {
                i = next_index(i, roads.len());
                fmu.communication_step(black_box(roads[i]), h, &mut outputs);
                black_box(&outputs);
            })
        });
    }
}

/// The bare update as one call, the way it was timed before the step matrices moved to
/// `crates/exact-lti`: from another crate it was a call then, and its `#[inline]` version would
/// now vanish into the loop (21 ns against 29), which would change the baseline of the ratio
/// target, not the FMU. Since the ISO 2631-1 filters are part of the state (issue #16), the bare
/// update is that of the whole augmented state: the vehicle's x ← Φx + Γu and the filters' and
/// comfort integrals' exact panel (the filters' poles, 2π·100 rad/s, are the Defender's fastest
/// rates, so the vehicle's own bound does not change the panel).
#[inline(never)]
fn update(
    exact: &Discretization,
    comfort: &mut Comfort,
    system: &StateSpace,
    x: &StateVector,
    u: &InputVector,
) -> StateVector {
    let held = InputVector::zeros();
    comfort.advance((Mode::STUDY.dynamics(), system, 0.0), x, u, &held, 1e-3).expect("a finite panel");
    exact.step_held(x, u)
}

/// The vehicle's x ← Φx + Γu alone: the bare update of a step with `comfort = false`.
#[inline(never)]
fn vehicle_update(exact: &Discretization, x: &StateVector, u: &InputVector) -> StateVector {
    exact.step_held(x, u)
}

fn bare_update(c: &mut Criterion) {
    let system = StateSpace::new(&Parameters::default());
    let exact = system.discretize(1e-3).unwrap();
    let mut comfort = Comfort::new(Parameters::default().y_seat, true);
    let inputs: Vec<InputVector> = (0..1000).map(|i| road_inputs(i as f64 * 1e-3)).collect();
    let (mut x, mut i) = (StateVector::zeros(), 0);
    c.bench_function("bare_update", |b| {
        b.iter(|| {
            i = next_index(i, inputs.len());
            x = update(&exact, &mut comfort, &system, &x, black_box(&inputs[i]));
            black_box(&x);
        })
    });
    c.bench_function("bare_update_no_comfort", |b| {
        b.iter(|| {
            i = next_index(i, inputs.len());
            x = vehicle_update(&exact, &x, black_box(&inputs[i]));
            black_box(&x);
        })
    });
}

/// A tunable parameter changed before every step: each step rebuilds the state space and its
/// exponential.
fn parameter_change(c: &mut Criterion) {
    for (comfort, suffix) in WITH_AND_WITHOUT_COMFORT {
        let mut fmu = Fmu::new(comfort);
        let mut outputs = [0.0; 12];
        let mut flip = false;
        c.bench_function(&format!("parameter_change_and_step{suffix}"), |b| {
            b.iter(|| {
                flip = !flip;
                fmu.set_parameter(Parameter::k, if flip { 55_000.0 } else { 56_000.0 });
                fmu.communication_step([0.01, 0.02], 1e-3, &mut outputs);
            })
        });
    }
}

/// More distinct step sizes than the caches hold (eight each, the vehicle's and the comfort
/// panels'), in turn: every step is a first step at its size.
fn new_step_size(c: &mut Criterion) {
    let sizes: [f64; 10] = std::array::from_fn(|i| 1e-3 + i as f64 * 1e-4);
    for (comfort, suffix) in WITH_AND_WITHOUT_COMFORT {
        let mut fmu = Fmu::new(comfort);
        let mut outputs = [0.0; 12];
        let mut i = 0;
        c.bench_function(&format!("first_step_at_new_size{suffix}"), |b| {
            b.iter(|| {
                i = next_index(i, sizes.len());
                fmu.communication_step([0.01, 0.02], sizes[i], &mut outputs);
            })
        });
    }
}

/// A 1 ms step of the model in which the left wheel leaves the road (tyre_lift_off): the event is
/// located on the exact solution and the step split there. The wheel starts 0.1 mm short of
/// lifting off, moving up at 1 m/s: it leaves 0.1 ms into the step (the axle is tilted so that
/// the right tyre stays compressed).
fn step_with_one_event(c: &mut Criterion) {
    let p = Parameters { tyre_lift_off: true, ..Parameters::default() };
    let mut vehicle = HalfVehicle::new(p).unwrap();
    let tilt = 0.01;
    let lifted = p.static_tyre_load() / p.k_t - 1e-4 - p.b * tilt;
    vehicle.set_state(StateVector::from_column_slice(&[0.0, 0.0, lifted, tilt, 0.0, 0.0, 1.0, 0.0]));
    let (u, zero) = (InputVector::zeros(), InputVector::zeros());
    let mut probe = vehicle.clone();
    probe.step(1e-3, &u, Some(&zero)).unwrap();
    assert_eq!(probe.events().len(), 1, "one event: {:?}", probe.events());
    c.bench_function("step_with_one_event", |b| {
        b.iter(|| {
            let mut stepped = vehicle.clone();
            stepped.step(1e-3, black_box(&u), None).unwrap();
            black_box(stepped.state());
        })
    });
}

/// The integrators an FMU framework would otherwise use: inputs held over the communication step,
/// fixed internal steps of at most 1 ms.
#[derive(Clone, Copy, Debug)]
enum Baseline {
    Euler,
    Rk4,
}

impl Baseline {
    fn name(self) -> &'static str {
        match self {
            Self::Euler => "euler_1ms",
            Self::Rk4 => "rk4_1ms",
        }
    }

    fn internal_step(h: f64) -> (usize, f64) {
        let n = (h / BASELINE_STEP).ceil().max(1.0) as usize;
        (n, h / n as f64)
    }

    fn communication_step(self, system: &StateSpace, x: &StateVector, u: &InputVector, h: f64) -> StateVector {
        let (n, dt) = Self::internal_step(h);
        let f = |x: &StateVector| system.derivative(x, u);
        let mut x = *x;
        for _ in 0..n {
            x = match self {
                Self::Euler => x + f(&x) * dt,
                Self::Rk4 => rk4_step(&f, &x, dt),
            };
        }
        x
    }
}

fn rk4_step(f: &impl Fn(&StateVector) -> StateVector, x: &StateVector, dt: f64) -> StateVector {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (dt / 2.0)));
    let k3 = f(&(x + k2 * (dt / 2.0)));
    let k4 = f(&(x + k3 * dt));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}

/// The cost of one simulated second of the sinusoidal road at each communication step: the FMU
/// through its C API, and the two baselines.
fn simulated_second(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulated_second");
    group.sample_size(20);
    let system = StateSpace::new(&Parameters::default());
    for h in STEP_SIZES {
        let steps = (1.0 / h).round() as usize;
        for (comfort, suffix) in WITH_AND_WITHOUT_COMFORT {
            let mut fmu = Fmu::new(comfort);
            let mut outputs = [0.0; 12];
            group.bench_with_input(BenchmarkId::new(format!("exact_fmu{suffix}"), h), &h, |b, &h| {
                b.iter(|| {
                    for n in 0..steps {
                        fmu.communication_step(road_heights(n as f64 * h), h, &mut outputs);
                    }
                    black_box(&outputs);
                })
            });
        }
        for baseline in [Baseline::Euler, Baseline::Rk4] {
            group.bench_with_input(BenchmarkId::new(baseline.name(), h), &h, |b, &h| {
                b.iter(|| {
                    let mut x = StateVector::zeros();
                    for n in 0..steps {
                        x = baseline.communication_step(&system, &x, &road_inputs(n as f64 * h), h);
                    }
                    black_box(x)
                })
            });
        }
    }
    group.finish();
}

/// Maximum error of the four positions (relative to each one's peak) over 5 s of the sinusoidal
/// road with inputs held over each communication step, against RK4 with 10 µs steps on the same
/// held inputs (an independent near-exact solution).
fn accuracy() -> serde_json::Value {
    let system = StateSpace::new(&Parameters::default());
    let mut rows = Vec::new();
    for h in STEP_SIZES {
        let steps = (5.0 / h).round() as usize;
        let reference = {
            let fine = (h / 1e-5).round() as usize;
            let dt = h / fine as f64;
            let mut x = StateVector::zeros();
            let mut trajectory = Vec::with_capacity(steps);
            for n in 0..steps {
                let u = road_inputs(n as f64 * h);
                for _ in 0..fine {
                    x = rk4_step(&|x: &StateVector| system.derivative(x, &u), &x, dt);
                }
                trajectory.push(x);
            }
            trajectory
        };
        let peaks: Vec<f64> = (0..4).map(|i| reference.iter().map(|x| x[i].abs()).fold(0.0, f64::max)).collect();
        let error = |trajectory: &[StateVector]| {
            trajectory
                .iter()
                .zip(&reference)
                .flat_map(|(x, r)| (0..4).map(move |i| (x[i] - r[i]).abs()))
                .enumerate()
                .map(|(k, e)| e / peaks[k % 4])
                .fold(0.0, f64::max)
        };
        let mut fmu = Fmu::new(true);
        let mut outputs = [0.0; 12];
        let exact: Vec<StateVector> = (0..steps)
            .map(|n| {
                fmu.communication_step(road_heights(n as f64 * h), h, &mut outputs);
                let [zv, _, _, tv, _, _, za, _, _, ta, _, _] = outputs;
                StateVector::from_column_slice(&[zv, tv, za, ta, 0.0, 0.0, 0.0, 0.0])
            })
            .collect();
        let mut baseline_errors = serde_json::Map::new();
        for baseline in [Baseline::Euler, Baseline::Rk4] {
            let mut x = StateVector::zeros();
            let trajectory: Vec<StateVector> = (0..steps)
                .map(|n| {
                    x = baseline.communication_step(&system, &x, &road_inputs(n as f64 * h), h);
                    x
                })
                .collect();
            baseline_errors.insert(baseline.name().into(), error(&trajectory).into());
        }
        baseline_errors.insert("exact_fmu".into(), error(&exact).into());
        rows.push(serde_json::json!({ "step": h, "max_relative_error": baseline_errors }));
    }
    serde_json::json!({
        "accuracy": rows,
        "instance_bytes": std::mem::size_of::<Instance>(),
    })
}

criterion_group!(
    benches,
    bare_update,
    communication_steps,
    parameter_change,
    new_step_size,
    step_with_one_event,
    simulated_second
);

fn main() {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench");
    std::fs::create_dir_all(&folder).expect("target/bench");
    let report = serde_json::to_string_pretty(&accuracy()).expect("json");
    std::fs::write(folder.join("native.json"), report).expect("write native.json");
    benches();
    criterion::Criterion::default().configure_from_args().final_summary();
}
