//! `cargo xtask bench`: the native benchmarks (criterion, through the release library's C
//! functions) and the Python ones (FMPy and scipy), in one report with the ratios that the
//! project's performance targets are stated in.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use serde_json::Value;

use crate::workspace::{cargo, execute, read_json, workspace_root, Result};
use crate::{bench_sweep, fmus, packaging, test};

const STEP_SIZES: [&str; 4] = ["0.0001", "0.001", "0.01", "0.1"];

pub fn run() -> Result {
    let fmus = packaging::build_all()?;
    let packaging::Packaged { path: fmu, library, .. } = fmus.of(&fmus::VEHICLE);
    let root = workspace_root();
    let criterion = root.join("target/criterion");
    // Stale estimates from an earlier run must not end up in this report.
    if criterion.exists() {
        std::fs::remove_dir_all(&criterion).map_err(|e| format!("cannot clear {}: {e}", criterion.display()))?;
    }
    execute(
        cargo()
            .args(["bench", "--bench", "fmu_step", "--", "--warm-up-time", "1", "--measurement-time", "3"])
            .env("HALFVEHICLEROLL_LIBRARY", library),
        "the native benchmarks",
    )?;
    execute(cargo().args(["test", "--quiet", "--test", "allocations"]), "the allocation test")?;
    let python = test::python_environment()?;
    let python_results = root.join("target/bench/python.json");
    execute(
        Command::new(&python).arg(root.join("benches/fmpy_vs_scipy.py")).arg(fmu).arg(&python_results),
        "the Python benchmarks",
    )?;
    let sweep = bench_sweep::measure(fmu, &python)?;
    let native = read_json(&root.join("target/bench/native.json"))?;
    let report = render(&criterion, &native, &read_json(&python_results)?, &sweep)?;
    let path = root.join("target/bench/report.md");
    std::fs::write(&path, &report).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("{report}\n(written to {})", path.display());
    Ok(())
}

/// Criterion's median estimate for a benchmark, in nanoseconds.
fn median_ns(criterion: &Path, id: &str) -> Result<f64> {
    let path = criterion.join(id).join("new/estimates.json");
    read_json(&path)?["median"]["point_estimate"].as_f64().ok_or_else(|| format!("{}: no median", path.display()))
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**missed**"
    }
}

fn render(criterion: &Path, native: &Value, python: &Value, sweep: &bench_sweep::Rates) -> Result<String> {
    let mut out = String::new();
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0);
    let _ =
        writeln!(out, "# Benchmarks\n\nCPU: {cpu}, {cores} cores. Absolute times come from a shared, noisy machine;");
    let _ = writeln!(out, "the ratios, measured side by side in one run, are what holds.\n");

    // Each benchmark with the ISO 2631-1 comfort outputs (the default) and with `comfort = false`
    // (its id with `_no_comfort` after `name`, before the rest), in ns.
    let both = |name: &str, rest: &str| -> Result<[f64; 2]> {
        Ok([
            median_ns(criterion, &format!("{name}{rest}"))?,
            median_ns(criterion, &format!("{name}_no_comfort{rest}"))?,
        ])
    };
    let bare = both("bare_update", "")?;
    let at_sizes =
        STEP_SIZES.iter().map(|h| both("communication_step", &format!("/{h}"))).collect::<Result<Vec<_>>>()?;
    let steps = [0, 1].map(|i| at_sizes.iter().map(|s| s[i]).collect::<Vec<f64>>());
    let _ = writeln!(out, "## One communication step through the C API\n");
    let _ = writeln!(out, "Set the two road heights, `fmi2DoStep`, read the 12 state outputs; against the bare");
    let _ = writeln!(out, "exact update with the same matrices: with the comfort outputs (the default) the vehicle's");
    let _ = writeln!(out, "x ← Φx + Γu and one comfort panel, with `comfort = false` the vehicle's alone.\n");
    let _ = writeln!(
        out,
        "| communication step | with comfort | ratio | `comfort = false` | ratio |\n|---|---|---|---|---|"
    );
    let _ = writeln!(out, "| bare update | {:.1} ns | 1 | {:.1} ns | 1 |", bare[0], bare[1]);
    for (i, h) in STEP_SIZES.iter().enumerate() {
        let (on, off) = (steps[0][i], steps[1][i]);
        let _ = writeln!(out, "| {h} s | {on:.1} ns | {:.2} | {off:.1} ns | {:.2} |", on / bare[0], off / bare[1]);
    }
    let worst = steps.each_ref().map(|s| s.iter().copied().fold(0.0, f64::max));
    let best = steps.each_ref().map(|s| s.iter().copied().fold(f64::INFINITY, f64::min));
    let in_us = |[on, off]: [f64; 2]| [on / 1e3, off / 1e3];
    let (parameter, new_size) =
        (in_us(both("parameter_change_and_step", "")?), in_us(both("first_step_at_new_size", "")?));
    let _ = writeln!(
        out,
        "\nA tunable parameter changed before a step (rebuilding the discretisation): {:.1} µs ({:.1} µs with \
         `comfort = false`);",
        parameter[0], parameter[1]
    );
    let event = median_ns(criterion, "step_with_one_event")?;
    let _ = writeln!(
        out,
        "a first step at a new step size: {:.1} µs ({:.1} µs with `comfort = false`);",
        new_size[0], new_size[1]
    );
    let _ = writeln!(
        out,
        "a 1 ms step of the model in which a wheel leaves the road (tyre_lift_off: the switch located on the exact solution, the step split there): {:.1} µs.\n",
        event / 1e3
    );

    let _ = writeln!(out, "## One simulated second of the sinusoidal road\n");
    let _ = writeln!(out, "The FMU through its C API against forward Euler and classic RK4 with 1 ms internal steps");
    let _ = writeln!(out, "(inputs held over each communication step, as an FMU framework does), with the maximum");
    let _ = writeln!(out, "error of the four positions relative to their peaks over 5 s, against RK4 at 10 µs on the");
    let _ = writeln!(out, "same held inputs.\n");
    let _ = writeln!(out, "| communication step | exact FMU | `comfort = false` | error | Euler 1 ms | error | RK4 1 ms | error |\n|---|---|---|---|---|---|---|---|");
    let accuracy = native["accuracy"].as_array().ok_or("native.json has no accuracy")?;
    let mut at_10ms = None;
    for (h, row) in STEP_SIZES.iter().zip(accuracy) {
        let time = |method: &str| median_ns(criterion, &format!("simulated_second/{method}/{h}"));
        let error = |method: &str| row["max_relative_error"][method].as_f64().unwrap_or(f64::NAN);
        let [exact, vehicle_only] = both("simulated_second/exact_fmu", &format!("/{h}"))?;
        let (euler, rk4) = (time("euler_1ms")?, time("rk4_1ms")?);
        let _ = writeln!(
            out,
            "| {h} s | {:.1} µs | {:.1} µs | {:.1e} | {:.1} µs | {:.1e} | {:.1} µs | {:.1e} |",
            exact / 1e3,
            vehicle_only / 1e3,
            error("exact_fmu"),
            euler / 1e3,
            error("euler_1ms"),
            rk4 / 1e3,
            error("rk4_1ms")
        );
        if *h == "0.01" {
            at_10ms = Some(([rk4 / exact, rk4 / vehicle_only], error("rk4_1ms") / error("exact_fmu")));
        }
    }
    let (speedup, accuracy_gain) = at_10ms.ok_or("no 10 ms row")?;
    let _ = writeln!(out, "\n(The comfort outputs are not computed by Euler, RK4 or the FMU with `comfort = false`.)");

    let _ = writeln!(out, "\n## Python: 10 s of the sinusoidal road at 1 ms\n");
    let _ = writeln!(out, "Error: the largest of the four positions' maximum errors relative to their peaks, against");
    let _ = writeln!(out, "the exact solution of the continuous road.\n");
    let _ = writeln!(out, "| method | time | max error |\n|---|---|---|");
    for row in python.as_array().ok_or("python.json is not a list")? {
        let _ = writeln!(
            out,
            "| {} | {:.0} ms | {:.1e} |",
            row["method"].as_str().unwrap_or("?"),
            row["seconds"].as_f64().unwrap_or(f64::NAN) * 1e3,
            row["max_relative_error"].as_f64().unwrap_or(f64::NAN)
        );
    }

    let _ = writeln!(out);
    out += &bench_sweep::section(sweep);
    let _ = writeln!(out, "## Memory\n");
    let _ = writeln!(
        out,
        "One instance: {} bytes (plus its name); `tests/allocations.rs` counts zero heap",
        native["instance_bytes"]
    );
    let _ = writeln!(out, "allocations in 2000 steady-state communication steps (it passed in this run).\n");

    let _ = writeln!(out, "## Targets\n");
    let _ = writeln!(out, "| target | measured | |\n|---|---|---|");
    for (i, label) in ["with comfort", "`comfort = false`"].into_iter().enumerate() {
        let _ = writeln!(
            out,
            "| step with inputs and outputs ≤ 3× the bare update, {label} | {:.2}× (worst step size) | {} |",
            worst[i] / bare[i],
            verdict(worst[i] / bare[i] <= 3.0)
        );
        let _ = writeln!(
            out,
            "| within 20% of itself from 1e-4 to 1e-1 s, {label} | {:.0}% spread | {} |",
            (worst[i] / best[i] - 1.0) * 100.0,
            verdict(worst[i] / best[i] <= 1.2)
        );
        let _ = writeln!(
            out,
            "| 1 s at 10 ms ≥ 10× cheaper than RK4 at 1 ms, {label} | {:.1}× | {} |",
            speedup[i],
            verdict(speedup[i] >= 10.0)
        );
    }
    let _ = writeln!(
        out,
        "| error ≥ 1000× smaller than RK4's | {accuracy_gain:.1e}× | {} |",
        verdict(accuracy_gain >= 1000.0)
    );
    let _ = writeln!(out, "| zero heap allocations per step | 0 | met |");
    out += &bench_sweep::target_rows(sweep, verdict);
    Ok(out)
}
