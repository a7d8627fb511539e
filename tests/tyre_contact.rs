//! Tyre lift-off and bump stops through the packaged FMU (docs/model.md, "Tyre contact and bump
//! stops"): energy kept over 1000 s of bouncing, and the corner cases that could make a switching
//! model hang, chatter or return NaN.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use halfvehicleroll::variables::{Input, Output, Parameter};

use common::{import_packaged, messages_of, record_log_messages};

/// A Co-Simulation instance with lift-off on, `settings` set before initialisation.
fn lifting_off(import: &Fmi2Import, name: &str, settings: &[(Parameter, f64)]) -> InstanceCS {
    let mut fmu = import.instantiate_cs(name, false, true).expect("instantiates");
    fmu.setup_experiment(None, 0.0, None).unwrap();
    let (vrs, values): (Vec<u32>, Vec<f64>) = settings.iter().map(|(p, v)| (p.value_reference(), *v)).unzip();
    fmu.set_real(&vrs, &values).unwrap();
    fmu.set_boolean(&[Parameter::tyre_lift_off.value_reference()], &[1]).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    fmu
}

fn read(fmu: &mut InstanceCS, outputs: &[Output]) -> Vec<f64> {
    let vrs: Vec<u32> = outputs.iter().map(|o| o.value_reference()).collect();
    let mut values = vec![f64::NAN; vrs.len()];
    fmu.get_real(&vrs, &mut values).unwrap();
    values
}

fn contact(fmu: &mut InstanceCS) -> [bool; 2] {
    let mut values = [-1; 2];
    fmu.get_boolean(&[Output::contact_l.value_reference(), Output::contact_r.value_reference()], &mut values).unwrap();
    values.map(|v| v != 0)
}

/// The events the instance logged, as (time, text after the time).
fn events(name: &str) -> Vec<(f64, String)> {
    let parse = |m: &str| {
        let rest = m.strip_prefix("t = ")?;
        let (time, what) = rest.split_once(" s: ")?;
        Some((time.parse().ok()?, what.to_string()))
    };
    messages_of(name).iter().filter_map(|(_, m)| parse(m)).collect()
}

const STATES: [Output; 8] = [
    Output::zv,
    Output::theta_v,
    Output::za,
    Output::theta_a,
    Output::zv_dot,
    Output::theta_v_dot,
    Output::za_dot,
    Output::theta_a_dot,
];

const UNDAMPED: [(Parameter, f64); 5] = [
    (Parameter::c, 0.0),
    (Parameter::c_t, 0.0),
    (Parameter::k_stop, 3e5),
    (Parameter::clearance_jounce, 0.03),
    (Parameter::clearance_rebound, 0.03),
];

/// docs/model.md, "Energy", with the study's masses, stiffnesses and lever arms (Table 1).
fn energy(x: &[f64]) -> f64 {
    let (m_v, i_vx, m_a, i_ax, k, k_t, d, b, g) = (2125.0, 744.0, 232.0, 45.08, 55e3, 2e5, 0.47, 0.743, 9.81);
    let (k_stop, s_j, s_r) = (3e5, 0.03, 0.03);
    let (zv, tv, za, ta, dzv, dtv, dza, dta) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
    let static_load = (m_v + m_a) * g / 2.0;
    let mut e = 0.5 * (m_v * dzv * dzv + i_vx * dtv * dtv + m_a * dza * dza + i_ax * dta * dta) + (m_v + m_a) * g * za;
    for side in [1.0, -1.0] {
        let deflection = zv + side * d * tv - za - side * d * ta;
        let compression = static_load / k_t - za - side * b * ta;
        let penetration = (-deflection - s_j).max(0.0) + (deflection - s_r).max(0.0);
        e += 0.5 * k * deflection * deflection + 0.5 * k_t * compression.max(0.0).powi(2);
        e += 0.5 * k_stop * penetration * penetration;
    }
    e
}

#[test]
fn without_damping_the_energy_is_kept_over_1000_s_of_bouncing() {
    record_log_messages();
    let import = import_packaged();
    // Dropped from 12 cm with the body further up and tilted: wheels in the air, rebound stops.
    let start = [
        (Parameter::zv_start, 0.17),
        (Parameter::theta_v_start, 0.03),
        (Parameter::za_start, 0.12),
        (Parameter::theta_a_start, -0.02),
    ];
    let settings: Vec<(Parameter, f64)> = UNDAMPED.iter().chain(&start).copied().collect();
    let name = "energy-1000s";
    let mut fmu = lifting_off(&import, name, &settings);
    let e0 = energy(&read(&mut fmu, &STATES));
    let h = 0.01;
    let mut worst = 0.0_f64;
    for n in 0..100_000 {
        fmu.do_step(n as f64 * h, h, true).unwrap();
        if n % 100 == 99 {
            worst = worst.max((energy(&read(&mut fmu, &STATES)) - e0).abs() / e0.abs());
        }
    }
    assert!(worst <= 1e-9, "the energy drifts by {worst:e} of {e0} J");
    let switches = events(name).len();
    assert!(switches > 10_000, "{switches} switches: the vehicle bounces, on and off its wheels and stops");
}

#[test]
fn a_wheel_resting_at_exactly_zero_load_does_not_chatter() {
    record_log_messages();
    let import = import_packaged();
    // Without gravity the static load is zero: at rest both tyres carry exactly nothing.
    let name = "zero-load";
    let mut fmu = lifting_off(&import, name, &[(Parameter::g, 0.0)]);
    for n in 0..1000 {
        fmu.do_step(n as f64 * 1e-3, 1e-3, true).unwrap();
    }
    assert_eq!(read(&mut fmu, &[Output::Fz_l, Output::Fz_r, Output::LTR]), [0.0, 0.0, 0.0], "no load, LTR 0, no NaN");
    assert_eq!(contact(&mut fmu), [true, true], "it stays where it was");
    assert!(events(name).is_empty(), "{:?}", events(name));
}

#[test]
fn both_wheels_in_the_air_and_a_touch_down_at_a_communication_point() {
    record_log_messages();
    let import = import_packaged();
    // Raised 30 cm: both wheels leave at once; the body and axle fall.
    let name = "airborne";
    let raised = [(Parameter::zv_start, 0.3), (Parameter::za_start, 0.3)];
    let mut fmu = lifting_off(&import, name, &raised);
    assert_eq!(contact(&mut fmu), [false, false], "in the air from the start");
    assert_eq!(events(name).len(), 2, "{:?}", events(name));
    fmu.do_step(0.0, 0.05, true).unwrap();
    assert_eq!(read(&mut fmu, &[Output::Fz_l, Output::Fz_r, Output::LTR]), [0.0, 0.0, 0.0], "no loads: LTR 0, no NaN");
    // With no tyre on the road the centre of mass falls at g (the springs' preload acts within).
    let [body, axle] = read(&mut fmu, &[Output::zv_ddot, Output::za_ddot])[..] else { unreachable!() };
    let falling = (2125.0 * body + 232.0 * axle) / 2357.0;
    assert!((falling + 9.81).abs() < 1e-9, "the centre of mass falls at {falling} m/s²");
    // The road rises under the left wheel at the communication point, into it: it lands there.
    let za = read(&mut fmu, &[Output::za])[0];
    let road = [Input::z0l.value_reference()];
    fmu.set_real(&road, &[za - 0.05]).unwrap();
    fmu.do_step(0.05, 1e-3, true).unwrap();
    let landed = events(name);
    assert_eq!(
        landed.last().map(|(t, what)| (*t, what.as_str())),
        Some((0.05, "left tyre air -> contact")),
        "{landed:?}"
    );
    assert!(contact(&mut fmu)[0], "the left wheel is on the road");
}

#[test]
fn a_switch_in_the_last_ulp_of_a_step_is_taken_once() {
    record_log_messages();
    let import = import_packaged();
    let raised = [(Parameter::zv_start, 0.1), (Parameter::za_start, 0.1)];
    // Where the wheels land, from a first run with 1 ms steps.
    let first = "last-ulp-probe";
    let fmu = lifting_off(&import, first, &raised);
    for n in 0..300 {
        fmu.do_step(n as f64 * 1e-3, 1e-3, true).unwrap();
    }
    let (landing, _) = events(first).into_iter().find(|(_, what)| what.ends_with("air -> contact")).expect("a landing");
    // Then steps that end a few ulps either side of it, and exactly on it.
    for ulps in [-2i64, -1, 0, 1, 2] {
        let name = format!("last-ulp{ulps}");
        let mut fmu = lifting_off(&import, &name, &raised);
        let end = f64::from_bits((landing.to_bits() as i64 + ulps) as u64);
        fmu.do_step(0.0, end, true).unwrap();
        fmu.do_step(end, 1e-3, true).unwrap();
        let landings: Vec<f64> =
            events(&name).into_iter().filter(|(_, what)| what.ends_with("air -> contact")).map(|(t, _)| t).collect();
        assert!(!landings.is_empty() && landings.len() <= 2, "{ulps} ulps: {landings:?}");
        assert!((landings[0] - landing).abs() <= 1e-12, "{ulps} ulps: {landings:?} against {landing}");
        assert!(read(&mut fmu, &STATES).iter().all(|x| x.is_finite()));
    }
}
