//! The event-locating step against what docs/model.md says must hold: energy conserved without
//! damping, switches where the switching functions cross zero, one step the same as many.

use super::*;
use crate::model::{Parameters, Side, Signal};

/// docs/model.md, "Energy": kinetic, springs, tyres (only while compressed), stops, gravity.
pub(crate) fn energy(p: &Parameters, x: &StateVector) -> f64 {
    let (zv, tv, za, ta, dzv, dtv, dza, dta) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
    let kinetic = 0.5 * (p.m_v * dzv * dzv + p.i_vx * dtv * dtv + p.m_a * dza * dza + p.i_ax * dta * dta);
    let fs = (p.m_v + p.m_a) * p.g / 2.0;
    let mut potential = (p.m_v + p.m_a) * p.g * za;
    for sign in [1.0, -1.0] {
        let deflection = zv + sign * p.d * tv - za - sign * p.d * ta;
        potential += 0.5 * p.k * deflection * deflection;
        let compression = fs / p.k_t - za - sign * p.b * ta;
        potential += 0.5 * p.k_t * compression.max(0.0).powi(2);
        let beyond = (-deflection - p.clearance_jounce).max(0.0) + (deflection - p.clearance_rebound).max(0.0);
        potential += 0.5 * p.k_stop * beyond * beyond;
    }
    kinetic + potential
}

fn undamped() -> Parameters {
    Parameters {
        c: 0.0,
        c_t: 0.0,
        tyre_lift_off: true,
        k_stop: 3e5,
        clearance_jounce: 0.03,
        clearance_rebound: 0.03,
        ..Parameters::default()
    }
}

fn dropped(p: Parameters) -> HalfVehicle {
    let mut vehicle = HalfVehicle::new(p).unwrap();
    // Raised 12 cm with the body 5 cm further up and tilted: both wheels in the air, the
    // suspensions on their rebound stops.
    vehicle.set_state(StateVector::from_column_slice(&[0.17, 0.03, 0.12, -0.02, 0.0, 0.0, 0.0, 0.0]));
    vehicle
}

#[test]
fn a_dropped_vehicle_without_damping_keeps_its_energy_through_lift_offs_and_stops() {
    let p = undamped();
    let mut vehicle = dropped(p);
    let e0 = energy(&p, vehicle.state());
    let zero = InputVector::zeros();
    let (mut lift_offs, mut touch_downs, mut stops) = (0, 0, 0);
    for _ in 0..1000 {
        vehicle.step(5e-3, &zero, None).unwrap();
        for event in vehicle.events() {
            match event.change {
                Change::Tyre(Tyre::Contact, _) => lift_offs += 1,
                Change::Tyre(_, Tyre::Contact) => touch_downs += 1,
                Change::Stop(..) => stops += 1,
                _ => {}
            }
        }
        let e = energy(&p, vehicle.state());
        assert!((e - e0).abs() <= 1e-9 * e0.abs(), "energy {e} against {e0}");
    }
    assert!(
        lift_offs > 10 && touch_downs > 10 && stops > 10,
        "{lift_offs} lift-offs, {touch_downs} touch-downs, {stops} stops"
    );
}

#[test]
fn a_switch_is_where_its_function_crosses_zero() {
    let p = undamped();
    let mut vehicle = dropped(p);
    let zero = InputVector::zeros();
    let mut checked = 0;
    for _ in 0..400 {
        let before = vehicle.clone();
        vehicle.step(5e-3, &zero, None).unwrap();
        for event in vehicle.events().to_vec() {
            if let Change::Tyre(Tyre::Air, Tyre::Contact) = event.change {
                // Step a copy exactly to the event: the compression there is zero to the time's precision.
                let mut copy = before.clone();
                copy.step(event.at, &zero, None).unwrap();
                let side = event.side as usize;
                let compression = copy.switching.values(copy.state(), &zero)
                    [super::super::switching::Function::Compression(event.side).index()];
                let rate = copy.state()[6] + [1.0, -1.0][side] * p.b * copy.state()[7];
                assert!(compression.abs() <= 1e-12 * rate.abs() + 1e-15, "compression {compression} at {event:?}");
                checked += 1;
            }
        }
    }
    assert!(checked > 3, "{checked} touch-downs checked");
    let _ = Signal::TyreLoadLeft;
}

#[test]
fn one_long_step_gives_what_many_short_ones_give() {
    let p = Parameters { c_t: 500.0, ..undamped() };
    let zero = InputVector::zeros();
    let mut one = dropped(p);
    let mut many = dropped(p);
    one.step(0.8, &zero, None).unwrap();
    for _ in 0..800 {
        many.step(1e-3, &zero, None).unwrap();
    }
    let difference = (one.state() - many.state()).amax();
    assert!(difference <= 1e-9, "{difference}: {} against {}", one.state(), many.state());
    assert_eq!(one.mode(), many.mode());
}

/// Triangles 0.1 m high over 40 ms, ramped at 1 ms steps: each wheel is thrown off and lands
/// twice, with no chattering at a switch.
#[test]
fn wheels_thrown_off_ramped_triangles_leave_and_land_without_chattering() {
    let p = Parameters { tyre_lift_off: true, ..Parameters::default() };
    let mut vehicle = HalfVehicle::new(p).unwrap();
    let triangle = |t: f64, peak: f64| 0.1 * (1.0 - ((t - peak) / 0.02).abs()).max(0.0);
    let road = |t: f64| [triangle(t, 0.32) + triangle(t, 1.02), triangle(t, 0.36) + triangle(t, 0.98)];
    let h = 1e-3;
    let mut events = Vec::new();
    for k in 0..1600 {
        let t = k as f64 * h;
        let (now, next) = (road(t), road(t + h));
        let slopes = [(next[0] - now[0]) / h, (next[1] - now[1]) / h];
        let u = InputVector::from_column_slice(&[now[0], now[1], slopes[0], slopes[1], 0.0, 0.0]);
        let du = InputVector::from_column_slice(&[slopes[0], slopes[1], 0.0, 0.0, 0.0, 0.0]);
        vehicle.step(h, &u, Some(&du)).unwrap();
        events.extend(vehicle.events().iter().map(|e| (t + e.at, e.side, e.change)));
    }
    for side in Side::BOTH {
        let changes: Vec<Change> = events.iter().filter(|e| e.1 == side).map(|e| e.2).collect();
        let (off, on) = (Change::Tyre(Tyre::Contact, Tyre::Air), Change::Tyre(Tyre::Air, Tyre::Contact));
        assert!(changes.len() >= 2 && changes.chunks(2).all(|pair| pair == [off, on]), "{side:?}: {events:?}");
    }
}

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random parameters (within a factor of two of the study's, tyre damping 0 or not, stops or
    /// not), a random start and a random ramped road: one step of 0.3 s and 2 to 40 steps over the
    /// same 0.3 s give the same state and mode, whatever switches happen in between.
    #[test]
    fn one_step_or_many_give_the_same_run(
        scales in prop::array::uniform8(0.5f64..2.0),
        damped_tyre in any::<bool>(),
        stops in any::<bool>(),
        start in prop::array::uniform8(-1.0f64..1.0),
        road in prop::array::uniform4(-1.0f64..1.0),
        pieces in 2usize..40,
    ) {
        let study = Parameters::default();
        let p = Parameters {
            m_v: study.m_v * scales[0],
            i_vx: study.i_vx * scales[1],
            m_a: study.m_a * scales[2],
            i_ax: study.i_ax * scales[3],
            k: study.k * scales[4],
            c: study.c * scales[5],
            k_t: study.k_t * scales[6],
            c_t: if damped_tyre { 1000.0 * scales[7] } else { 0.0 },
            k_stop: if stops { 5e5 } else { 0.0 },
            clearance_jounce: 0.02,
            clearance_rebound: 0.02,
            tyre_lift_off: true,
            ..study
        };
        let mut one = HalfVehicle::new(p).unwrap();
        // Up to 10 cm and 1 m/s off equilibrium: wheels leave and land, stops are hit.
        let scale = [0.1, 0.05, 0.1, 0.05, 1.0, 1.0, 1.0, 2.0];
        one.set_state(StateVector::from_fn(|i, _| start[i] * scale[i]));
        let mut many = one.clone();
        // Heights and rates at t = 0 and their slopes: one ramp over the whole run.
        let u = InputVector::from_column_slice(&[0.05 * road[0], 0.05 * road[1], 0.0, 0.0, 0.0, 0.0]);
        let du = InputVector::from_column_slice(&[0.5 * road[2], 0.5 * road[3], 0.0, 0.0, 0.0, 0.0]);
        let total = 0.3;
        one.step(total, &u, Some(&du)).unwrap();
        let h = total / pieces as f64;
        for n in 0..pieces {
            many.step(h, &(u + du * (n as f64 * h)), Some(&du)).unwrap();
        }
        let difference = (one.state() - many.state()).amax();
        prop_assert!(difference <= 1e-9 * one.state().amax().max(1.0), "{difference:e}: {} against {}", one.state(), many.state());
        prop_assert_eq!(one.mode(), many.mode());
    }
}
