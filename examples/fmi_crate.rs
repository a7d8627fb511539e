//! The packaged FMU driven from Rust with the `fmi` crate (0.8, feature `fmi2`), as a Rust
//! co-simulation master drives it: the study's sinusoidal road for 5 s at 1 ms.
//!
//! ```sh
//! cargo xtask fmu
//! cargo run --example fmi_crate -- target/fmu/HalfVehicleRoll.fmu [OUT.csv]
//! ```
//!
//! Prints the peak body acceleration; with OUT.csv also writes every sample: `time`, then the 23
//! outputs in modelDescription.xml order, each number in its shortest lossless form. Sample 0 is
//! read after initialisation, sample n >= 1 right after the n-th step, with that step's inputs
//! still set: the samples `fmpy.simulate_fmu` records, which tests/python/test_importers.py
//! compares them with.

use std::f64::consts::PI;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::schema::{Causality, ScalarVariable, ScalarVariableElement};
use fmi::traits::FmiImport;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let fmu_path = args.first().ok_or("usage: fmi_crate FMU [OUT.csv]")?;

    // Unpack the archive, parse modelDescription.xml, load the binary for this platform.
    let import: Fmi2Import = fmi::import::from_path(fmu_path)?;
    let variables: Vec<_> = import.model_description().get_model_variables().collect();
    let vr = |name: &str| variables.iter().find(|v| v.name == name).map(|v| v.value_reference).unwrap();
    // The Real outputs (the contact flags are Booleans, read with get_boolean).
    let is_real = |v: &&&ScalarVariable| matches!(v.elem, ScalarVariableElement::Real(_));
    let outputs: Vec<_> = variables.iter().filter(|v| v.causality == Causality::Output).filter(is_real).collect();
    let output_vrs: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    let road_vrs = ["z0l", "z0r", "dz0l", "dz0r"].map(vr);
    let zv_ddot = outputs.iter().position(|v| v.name == "zv_ddot").unwrap();

    let (h, stop_time) = (1e-3, 5.0);
    let mut fmu = import.instantiate_cs("vehicle", false, false)?;
    fmu.setup_experiment(None, 0.0, Some(stop_time))?;
    fmu.set_real(&[vr("c")], &[5700.0])?; // parameters are set here, before initialisation
    fmu.enter_initialization_mode()?;
    fmu.exit_initialization_mode()?;

    // The study's sinusoidal road: 0.102 m at 1 Hz under the right tyre, half that under the left.
    let road = |t: f64| {
        let (a, w) = (0.102, 2.0 * PI);
        let (c, s) = ((w * t).cos(), (w * t).sin());
        [a / 2.0 * (c - 1.0), a * (c - 1.0), -a / 2.0 * w * s, -a * w * s] // z0l, z0r, dz0l, dz0r
    };
    let mut y = vec![0.0; output_vrs.len()];
    fmu.get_real(&output_vrs, &mut y)?;
    let mut samples = vec![(0.0, y.clone())];
    for n in 0..(stop_time / h).round() as usize {
        // Communication points n h; the step is their difference, as FMPy and libcosim compute it.
        let (t, next) = (n as f64 * h, (n + 1) as f64 * h);
        fmu.set_real(&road_vrs, &road(t))?; // held over the step; Fa_l, Fa_r stay 0
        fmu.do_step(t, next - t, true)?;
        fmu.get_real(&output_vrs, &mut y)?;
        samples.push((next, y.clone()));
    }
    fmu.terminate()?;

    let peak = samples.iter().map(|(_, y)| y[zv_ddot].abs()).fold(0.0, f64::max);
    println!("{} steps of {h} s: max |zv_ddot| = {peak:.4} m/s2", samples.len() - 1);
    if let Some(out) = args.get(1) {
        let header = std::iter::once("time").chain(outputs.iter().map(|v| v.name.as_str()));
        let mut csv = header.collect::<Vec<_>>().join(",") + "\n";
        for (t, y) in &samples {
            let row: Vec<String> = std::iter::once(t).chain(y).map(|v| format!("{v:e}")).collect();
            csv += &(row.join(",") + "\n");
        }
        std::fs::write(out, csv)?;
        println!("wrote {out}");
    }
    Ok(())
}
