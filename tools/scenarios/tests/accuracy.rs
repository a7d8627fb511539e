//! The CSV time series against the continuous-time solution with the continuous road: the scalar
//! equations of docs/model.md ("Equations of motion"), typed in here, integrated by RK4 with 10 µs
//! steps that never straddle a bump's edge.
//!
//! Interpolated inputs follow the road over each step to within its curvature, so the FMU must
//! agree to 0.1 % of each signal's peak; held inputs lag the road by about half a step, which on
//! the 60 ms bumps costs up to ~3 %, so 4 % is their bound.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use roads::{Road, RoadName, RoadSample};

use common::{packaged_fmu, scenarios_ok, Table};

/// The study's vehicle (docs/model.md, "Parameters").
struct Vehicle {
    m_v: f64,
    i_vx: f64,
    m_a: f64,
    i_ax: f64,
    k: f64,
    c: f64,
    k_t: f64,
    c_t: f64,
    d: f64,
    b: f64,
}

const STUDY: Vehicle = Vehicle {
    m_v: 2125.0,
    i_vx: 744.0,
    m_a: 232.0,
    i_ax: 45.08,
    k: 55e3,
    c: 5700.0,
    k_t: 200e3,
    c_t: 0.0,
    d: 0.47,
    b: 0.743,
};

/// x = (z_v, θ_v, z_a, θ_a, and their rates).
type State = [f64; 8];

/// dx/dt from the four equations of motion, forces first, left side at +y.
fn derivative(p: &Vehicle, x: &State, road: &RoadSample) -> State {
    let [zv, thv, za, tha, dzv, dthv, dza, dtha] = *x;
    let (l, r) = (road.left, road.right);
    let fs_l = -p.k * (zv + p.d * thv - za - p.d * tha) - p.c * (dzv + p.d * dthv - dza - p.d * dtha);
    let fs_r = -p.k * (zv - p.d * thv - za + p.d * tha) - p.c * (dzv - p.d * dthv - dza + p.d * dtha);
    let ft_l = p.k_t * (l.height - za - p.b * tha) + p.c_t * (l.rate - dza - p.b * dtha);
    let ft_r = p.k_t * (r.height - za + p.b * tha) + p.c_t * (r.rate - dza + p.b * dtha);
    [
        dzv,
        dthv,
        dza,
        dtha,
        (fs_l + fs_r) / p.m_v,
        p.d * (fs_l - fs_r) / p.i_vx,
        (-(fs_l + fs_r) + ft_l + ft_r) / p.m_a,
        (-p.d * (fs_l - fs_r) + p.b * (ft_l - ft_r)) / p.i_ax,
    ]
}

/// One RK4 step of size h from t.
fn rk4(p: &Vehicle, road: &Road, t: f64, x: &State, h: f64) -> State {
    let add = |x: &State, k: &State, s: f64| std::array::from_fn(|i| x[i] + s * k[i]);
    // The road just after each stage's time, so that a stage at a bump's edge sees the piece it is in.
    let k1 = derivative(p, x, &road.at(t));
    let k2 = derivative(p, &add(x, &k1, h / 2.0), &road.at(t + h / 2.0));
    let k3 = derivative(p, &add(x, &k2, h / 2.0), &road.at(t + h / 2.0));
    let k4 = derivative(p, &add(x, &k3, h), &road.at(t + h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The reference (z_v, θ_v, z_a, θ_a, z̈_v) at each of `times`, from rest at t = 0.
fn continuous_solution(road: &Road, times: &[f64]) -> Vec<[f64; 5]> {
    const MAX_STEP: f64 = 1e-5;
    let edges = road.breakpoints();
    let mut x: State = [0.0; 8];
    let mut t = 0.0;
    let mut solution = Vec::with_capacity(times.len());
    for &target in times {
        // Pieces that end at every bump edge on the way, each in equal steps of at most MAX_STEP.
        let cuts = edges.iter().copied().filter(|&e| t < e && e < target).chain([target]);
        for end in cuts.collect::<Vec<_>>() {
            let steps = ((end - t) / MAX_STEP).ceil().max(1.0);
            let h = (end - t) / steps;
            for i in 0..steps as usize {
                x = rk4(&STUDY, road, t + i as f64 * h, &x, h);
            }
            t = end;
        }
        let zv_ddot = derivative(&STUDY, &x, &road.at(target))[4];
        solution.push([x[0], x[1], x[2], x[3], zv_ddot]);
    }
    solution
}

const SIGNALS: [&str; 5] = ["zv", "theta_v", "za", "theta_a", "zv_ddot"];

/// Runs every road with `extra` arguments and checks each signal against the reference to
/// `tolerance` of the reference's peak; returns the worst relative error seen.
fn agree_with_the_continuous_solution(extra: &[&str], tolerance: f64) -> f64 {
    let out = tempfile::tempdir().unwrap();
    scenarios_ok(&[&["--out", out.path().to_str().unwrap()], extra].concat());
    let mut failures = Vec::new();
    let mut worst: f64 = 0.0;
    for name in RoadName::ALL {
        let table = Table::read(&out.path().join(format!("{name}.csv")));
        let reference = continuous_solution(&Road::study(name), &table.column("time"));
        for (k, signal) in SIGNALS.iter().enumerate() {
            let got = table.column(signal);
            let peak = reference.iter().fold(0.0_f64, |m, r| m.max(r[k].abs()));
            let (index, error) = got
                .iter()
                .zip(&reference)
                .map(|(g, r)| (g - r[k]).abs())
                .enumerate()
                .fold((0, 0.0), |worst, (i, e)| if e > worst.1 { (i, e) } else { worst });
            worst = worst.max(error / peak);
            if error.is_nan() || error > tolerance * peak {
                failures.push(format!(
                    "{name} {signal}: max error {error:.3e} = {:.3e} of peak {peak:.4e} at t = {}",
                    error / peak,
                    table.rows[index][0]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "beyond {tolerance:e} of peak:\n  {}", failures.join("\n  "));
    worst
}

#[test]
fn interpolated_inputs_agree_with_the_continuous_road_to_a_thousandth_of_peak() {
    let import: Fmi2Import = fmi::import::from_path(packaged_fmu()).expect("the packaged FMU loads");
    let interpolates = import.model_description().co_simulation.as_ref().and_then(|cs| cs.can_interpolate_inputs);
    assert_eq!(interpolates, Some(true), "the packaged FMU does not declare canInterpolateInputs: repackage it");
    let worst = agree_with_the_continuous_solution(&[], 1e-3);
    eprintln!("interpolated inputs: worst error {worst:.2e} of peak");
}

#[test]
fn held_inputs_agree_with_the_continuous_road_to_four_percent_of_peak() {
    let worst = agree_with_the_continuous_solution(&["--hold"], 0.04);
    eprintln!("held inputs: worst error {worst:.2e} of peak");
}
