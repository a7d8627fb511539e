//! The design sweep's rate for `cargo xtask bench`: five-second runs of the sinusoidal road at 1 ms
//! steps per second, the native sweep (tools/sweep, one FMU instance per thread) on every core and
//! on one, beside the same grid in shards run natively on a Dask LocalCluster (examples/sweep_dask.py,
//! one worker process per core), whose rate should be at least 0.8·N times one thread's; and designs
//! per second on a random road (`--road iso:C`), whose statistics are computed, not run.

use std::ffi::{OsStr, OsString};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::workspace::{cargo, execute, read_json, workspace_root, Result};

/// The target: five-second runs (1 ms steps) per second of the native sweep on this 2-core machine.
const TARGET: f64 = 1000.0;
/// The target of the Dask sweep on N workers: this fraction of N times one thread's native rate.
const DASK_EFFICIENCY: f64 = 0.8;
/// The sweeps are repeated, in turn, and each one's median taken: a run of the grid takes a second
/// or two on a machine shared with other work, whose load then weighs on each sweep alike.
const REPEATS: usize = 5;
/// 40 × 50 = 2000 runs of the study's 5 s sinusoidal road: enough that a Dask task's overhead (a
/// process start and the FMU's unpacking per shard) is small beside its shard's runs.
const GRID: [&str; 6] = ["--road", "sinusoidal", "--vary", "k=40000:80000:40", "--vary", "c=2000:10000:50"];

/// The target on a random road: designs per second on this 2-core machine.
const RANDOM_ROAD_TARGET: f64 = 100_000.0;
/// 500 × 400 = 200,000 designs on an ISO 8608 class C road at 20 m/s.
const RANDOM_ROAD_GRID: [&str; 8] =
    ["--road", "iso:C", "--V", "20", "--vary", "k=40000:80000:500", "--vary", "c=2000:10000:400"];

/// runs/s of each repeat of a sweep, sorted.
pub struct Repeats(Vec<f64>);

impl Repeats {
    fn median(&self) -> f64 {
        self.0[self.0.len() / 2]
    }

    fn list(&self) -> String {
        self.0.iter().map(|r| format!("{r:.0}")).collect::<Vec<_>>().join(", ")
    }
}

pub struct Rates {
    pub runs: u64,
    pub cores: u64,
    pub native: Repeats,
    pub native_one_thread: Repeats,
    pub dask: Repeats,
    /// The native sweep on every core with `--set comfort=false` (no ISO 2631-1 columns).
    pub native_no_comfort: Repeats,
    pub dask_workers: u64,
    pub dask_shards: u64,
    /// The last Dask repeat's: the cluster's start, and the check and the merge on the client.
    pub dask_cluster_seconds: f64,
    pub dask_check_merge_seconds: f64,
    /// designs/s of the random-road sweep.
    pub random_road: Repeats,
}

impl Rates {
    /// The Dask sweep's rate over N times one thread's native rate.
    fn dask_efficiency(&self) -> f64 {
        self.dask.median() / (self.dask_workers as f64 * self.native_one_thread.median())
    }
}

fn number(json: &Value, key: &str, path: &Path) -> Result<f64> {
    json[key].as_f64().ok_or_else(|| format!("{}: no {key}", path.display()))
}

/// Where a sweep `name` writes: its folder (with its sweep.csv) and its stats, `name`.json.
fn bench_file(name: &str) -> PathBuf {
    workspace_root().join("target/bench").join(name)
}

/// Runs the sweep `program` `args` once, with `--out` and `--stats` added; returns its stats.
fn timed(program: &Path, args: &[OsString], name: &str, what: &str) -> Result<Value> {
    let stats = bench_file(&format!("{name}.json"));
    let mut command = Command::new(program);
    command.args(args).arg("--out").arg(bench_file(name)).arg("--stats").arg(&stats);
    execute(&mut command, what)?;
    read_json(&stats)
}

pub fn measure(fmu: &Path, python: &Path) -> Result<Rates> {
    let root = workspace_root();
    execute(cargo().args(["build", "--release", "--quiet", "-p", "sweep", "--bin", "sweep"]), "building the sweep")?;
    let sweep = root.join("target/release/sweep");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = cores.to_string();
    let example = root.join("examples/sweep_dask.py");
    // A command's own words, then (for a sweep through the FMU) the FMU and the grid.
    let words = |words: &[&OsStr], grid: &[&str]| -> Vec<OsString> {
        words.iter().map(|w| w.to_os_string()).chain(grid.iter().map(OsString::from)).collect()
    };
    let on_grid = |own: &[&OsStr]| words(&[own, &["--fmu".as_ref(), fmu.as_os_str()]].concat(), &GRID);
    let dask = [example.as_os_str(), "--sweep".as_ref(), sweep.as_os_str(), "--workers".as_ref(), threads.as_ref()];
    let no_comfort = ["--threads".as_ref(), threads.as_ref(), "--set".as_ref(), "comfort=false".as_ref()];
    let sweeps: [(&Path, Vec<OsString>, &str, &str); 5] = [
        (&sweep, on_grid(&["--threads".as_ref(), threads.as_ref()]), "sweep_native", "the native sweep"),
        (&sweep, on_grid(&["--threads".as_ref(), "1".as_ref()]), "sweep_native_1", "the native sweep on one thread"),
        (python, on_grid(&dask), "sweep_dask", "the Dask sweep"),
        (&sweep, on_grid(&no_comfort), "sweep_native_no_comfort", "the native sweep without comfort"),
        (
            &sweep,
            words(&["--threads".as_ref(), threads.as_ref()], &RANDOM_ROAD_GRID),
            "sweep_random_road",
            "the random-road sweep",
        ),
    ];
    let mut rates: [Vec<f64>; 5] = Default::default();
    for _ in 0..REPEATS {
        for ((program, args, name, what), rates) in sweeps.iter().zip(&mut rates) {
            rates.push(number(&timed(program, args, name, what)?, "runs_per_second", Path::new(name))?);
        }
    }
    let csv = |name: &str| bench_file(name).join("sweep.csv");
    if std::fs::read(csv("sweep_dask")).ok() != std::fs::read(csv("sweep_native")).ok() {
        return Err(format!("{} differs from {}", csv("sweep_dask").display(), csv("sweep_native").display()));
    }
    // The last repeat's stats of the Dask sweep.
    let stats = bench_file("sweep_dask.json");
    let last = read_json(&stats)?;
    let [native, native_one_thread, dask, native_no_comfort, random_road] = rates.map(|mut r| {
        r.sort_by(f64::total_cmp);
        Repeats(r)
    });
    let stats = stats.as_path();
    Ok(Rates {
        runs: number(&last, "runs", stats)? as u64,
        cores: cores as u64,
        native,
        native_one_thread,
        dask,
        native_no_comfort,
        dask_workers: number(&last, "workers", stats)? as u64,
        dask_shards: number(&last, "shards", stats)? as u64,
        dask_cluster_seconds: number(&last, "cluster_seconds", stats)?,
        dask_check_merge_seconds: number(&last, "check_seconds", stats)? + number(&last, "merge_seconds", stats)?,
        random_road,
    })
}

/// The report's section on the sweep.
pub fn section(rates: &Rates) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "## Design sweep: five-second runs per second\n");
    let _ = writeln!(out, "The sinusoidal road for 5 s at 1 ms steps (5000 steps, input derivatives with the chord");
    let _ = writeln!(
        out,
        "slope, the study's five maxima and the RMS body acceleration per run), {} runs of a",
        rates.runs
    );
    let _ = writeln!(out, "40 × 50 grid of k and c; timed from the first run to the last (the FMU's unpacking, the");
    let _ = writeln!(out, "validation of the grid, the figure and the cluster's start are not counted; on Dask, the");
    let _ = writeln!(out, "sending of the binary and the FMU and every shard's process start are).\n");
    let _ = writeln!(out, "| sweep | workers | runs/s (median) | repeats |\n|---|---|---|---|");
    let threads = format!("{} threads", rates.cores);
    let rows = [
        ("native `cargo xtask sweep` (tools/sweep)".to_string(), threads.clone(), &rates.native),
        ("native, `--set comfort=false` (no ISO 2631-1 columns)".into(), threads, &rates.native_no_comfort),
        ("native, `--threads 1`".into(), "1 thread".into(), &rates.native_one_thread),
        (
            format!(
                "shards run natively on a Dask LocalCluster (examples/sweep_dask.py), {} shards",
                rates.dask_shards
            ),
            format!("{} processes", rates.dask_workers),
            &rates.dask,
        ),
    ];
    for (sweep, workers, repeats) in rows {
        let _ = writeln!(out, "| {sweep} | {workers} | {:.0} | {} |", repeats.median(), repeats.list());
    }
    let _ = writeln!(
        out,
        "\nThe Dask sweep on N = {} workers gives {:.2}·N times one thread's native rate, {:.0} % of the native sweep on \
         {} threads; the LocalCluster took a further {:.1} s to start, the check and the merge on the client {:.2} s.\n",
        rates.dask_workers,
        rates.dask_efficiency(),
        100.0 * rates.dask.median() / rates.native.median(),
        rates.cores,
        rates.dask_cluster_seconds,
        rates.dask_check_merge_seconds
    );
    let _ = writeln!(
        out,
        "On an ISO 8608 class C random road at 20 m/s (`--road iso:C --V 20`), where each design's stationary \
         statistics are computed exactly instead of simulated: 500 × 400 = 200,000 designs of k and c, \
         median of {REPEATS}: {} → **{:.0} designs/s** on {} threads.\n",
        rates.random_road.list(),
        rates.random_road.median(),
        rates.cores
    );
    out
}

/// The rows of the targets table.
pub fn target_rows(rates: &Rates, verdict: fn(bool) -> &'static str) -> String {
    let (median, without) = (rates.native.median(), rates.native_no_comfort.median());
    let efficiency = rates.dask_efficiency();
    format!(
        "| native sweep ≥ {TARGET:.0} five-second runs (1 ms steps) per second, with comfort | {median:.0} runs/s on {} threads | {} |\n\
         | the same, `--set comfort=false` | {without:.0} runs/s | {} |\n\
         | Dask sweep on N workers ≥ {DASK_EFFICIENCY}·N × one thread's native rate | {:.0} runs/s = {efficiency:.2}·N × {:.0} (N = {}) | {} |\n",
        rates.cores,
        verdict(median >= TARGET),
        verdict(without >= TARGET),
        rates.dask.median(),
        rates.native_one_thread.median(),
        rates.dask_workers,
        verdict(efficiency >= DASK_EFFICIENCY)
    ) + &format!(
        "| random-road sweep ≥ {RANDOM_ROAD_TARGET:.0} designs per second | {:.0} designs/s on {} threads | {} |\n",
        rates.random_road.median(),
        rates.cores,
        verdict(rates.random_road.median() >= RANDOM_ROAD_TARGET)
    )
}
