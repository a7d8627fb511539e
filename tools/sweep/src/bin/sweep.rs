//! `sweep`: a full-factorial design of experiments over parameters of the packaged HalfVehicleRoll
//! FMU on one of the study's roads. Writes DIR/sweep.csv (a row per run) and DIR/sweep.png (the
//! comfort/road-holding trade-off with its Pareto front). `sweep --help` tells the options.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use fmu_driver::{output, Fmu};
use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use sweep::grid::{parse_axis, Grid};
use sweep::plot::{Comfort, Figure};
use sweep::shard::{self, Mode};
use sweep::study::{Characteristics, Study, CHARACTERISTICS};
use sweep::{cli, csv, pareto, plot};

const USAGE: &str = "usage: sweep --road ROAD --vary NAME=LOW:HIGH:COUNT [--vary ...] [OPTIONS]
  --vary NAME=LOW:HIGH:COUNT
                        an FMU parameter (by its modelDescription.xml name: m_v, I_vx, m_a, I_ax, k, c,
                        k_t, c_t, d, b, zv_start, ...) over COUNT evenly spaced values from LOW to HIGH,
                        both included; or NAME=V1,V2,... for the values listed. Repeat for more
                        parameters: the runs are every combination (a full-factorial grid)
  --out DIR             where to write sweep.csv and sweep.png (default: target/sweep)
  --comfort rms|max|aw  the figure's ride-comfort axis and the CSV's pareto column: RMS body
                        acceleration (default), its peak max f1, or ISO 2631-1's a_w
  --stats FILE          also write the runs' timing as JSON (runs, threads, seconds, runs_per_second)";

const DETAILS: &str = "
Each run starts at t = 0 from static equilibrium and follows the road to its end, with the road's
value and slope set at each communication point (fmi2SetRealInputDerivatives with the chord to the
next point, where the FMU declares canInterpolateInputs), on one FMU instance per worker thread,
reset with fmi2Reset between runs. Before any run, every value is checked against the FMU (each
parameter set on an instance, each value alone and every grid point in full), and a refused one
stops the sweep with the FMU's reason: nothing is run or written.

sweep.csv has one row per run, in grid order (nested loops over the --vary parameters as given,
the last innermost), whatever the number of threads: run (the index), each varied parameter, then
  max_f1       max |z̈_v| (ride comfort), m/s2        max_f2l  max |z_a − z_0l| (road holding left), m
  max_f2r      max |z_a − z_0r| (road holding right), m  max_f3   max |z_v − z_a| (working space), m
  max_f4       max |θ_v| (body roll), rad            rms_zv_ddot  RMS of z̈_v over the run, m/s2
  aw_z_rms     ISO 2631-1's a_w: r.m.s. of the Wk-weighted z̈_v over the run, exact (the FMU's), m/s2
  aw_z_mtvv    MTVV: the largest running r.m.s. (1 s) of it, m/s2   vdv_z  its VDV, m/s1.75
  comfort_band ISO 2631-1 Annex C's band(s) of a_w, e.g. \"a little uncomfortable\"
  pareto       1 if no other run is at least as good in both comfort (--comfort) and road holding
               (max f2 = the larger of max_f2l and max_f2r) and better in one
Maxima and RMS are over the communication points t = 0, step, ..., the road's duration. Numbers are
in the shortest form that reads back to the same double, so the same grid gives the same bytes.
sweep.png plots comfort against road holding for every run, the Pareto front, and the study's
default design (the model description's start values of the varied parameters, run as well).
";

fn main() -> ExitCode {
    fmu_driver::cli::main("sweep", run)
}

fn run(args: impl IntoIterator<Item = String>) -> Result<(), String> {
    let args: Vec<String> = args.into_iter().collect();
    if sweep::stationary::asked_for(&args) {
        return sweep::random_road::sweep(args);
    }
    let (mut out, mut comfort, mut stats, mut mode) = (PathBuf::from("target/sweep"), Comfort::Rms, None, Mode::Whole);
    let usage = format!("{USAGE}\n{}\n{}", shard::OPTIONS, cli::COMMON_OPTIONS);
    let parsed = cli::parse(args, &usage, DETAILS, |flag, value| {
        match flag {
            "--out" => out = PathBuf::from(value("a folder")?),
            "--comfort" => comfort = Comfort::parse(&value("rms, max or aw")?)?,
            "--stats" => stats = Some(PathBuf::from(value("a file")?)),
            _ => return mode.option(flag, value),
        }
        Ok(true)
    })?;
    let Some(options) = parsed else { return Ok(()) };
    // What the command line alone can tell comes first, before the FMU is even unpacked.
    if stats.is_some() {
        mode.allows_stats()?;
    }
    let grid = Grid::new(options.varies.iter().map(|text| parse_axis(text)).collect::<Result<_, _>>()?)?;
    let to_run = mode.runs(grid.len())?;
    let fmu = Fmu::load(&options.fmu)?;
    let names: Vec<(&str, &str)> = grid.axes.iter().map(|a| (a.name.as_str(), a.text.as_str())).collect();
    let study = Study::new(&fmu, options.road, &options.assignments, &names, options.step)?;
    if comfort == Comfort::Aw {
        study.require_comfort("--comfort aw", ["aw"])?;
    }
    let axes: Vec<(&str, &[f64])> = grid.axes.iter().map(|a| (a.text.as_str(), &a.values[..])).collect();
    let points: Vec<Vec<f64>> = to_run.clone().map(|i| grid.point(i)).collect();
    study.validate(&axes, points.iter().cloned())?;
    let parameters: Vec<&str> = grid.axes.iter().map(|a| a.name.as_str()).collect();
    match mode {
        Mode::Check => fmu_driver::cli::print(&format!("{{\"runs\": {}}}\n", grid.len())),
        Mode::Runs(..) => {
            let (runs, timing) = run_timed(&study, &points, options.threads)?;
            write_stats(stats.as_deref(), &study, &timing)?;
            fmu_driver::cli::print(&shard::render(&parameters, to_run.start, &points, &runs));
        }
        Mode::Merge(files) => {
            let runs = shard::read(&files, &grid)?;
            let points: Vec<Vec<f64>> = (0..grid.len()).map(|i| grid.point(i)).collect();
            let head = format!("{} runs merged from {} file(s) of shards\n", runs.len(), files.len());
            fmu_driver::cli::print(&write_sweep(&study, comfort, &parameters, &points, &runs, &out, head)?);
        }
        Mode::Whole => {
            let (runs, timing) = run_timed(&study, &points, options.threads)?;
            let head = format!(
                "{} runs of {} s on the {} road in {:.3} s: {:.0} runs/s on {} thread(s)\n",
                timing.runs,
                study.road.duration(),
                study.road.name(),
                timing.seconds,
                timing.rate(),
                timing.threads
            );
            let summary = write_sweep(&study, comfort, &parameters, &points, &runs, &out, head)?;
            write_stats(stats.as_deref(), &study, &timing)?;
            fmu_driver::cli::print(&summary);
        }
    }
    Ok(())
}

/// How long the runs took.
#[derive(Clone, Copy)]
struct Timing {
    runs: usize,
    threads: usize,
    seconds: f64,
}

impl Timing {
    fn rate(&self) -> f64 {
        self.runs as f64 / self.seconds
    }
}

/// Runs every point on `threads` threads with a progress bar, and times them.
fn run_timed(study: &Study, points: &[Vec<f64>], threads: usize) -> Result<(Vec<Characteristics>, Timing), String> {
    let progress = ProgressBar::new(points.len() as u64);
    progress.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, {rate}, {eta} left")
            .map_err(|e| e.to_string())?
            .with_key("rate", |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.0} runs/s", state.per_sec());
            }),
    );
    let started = Instant::now();
    let runs = study.run_all(points.len(), &|i| points[i].clone(), threads, &progress)?;
    let seconds = started.elapsed().as_secs_f64();
    progress.finish_and_clear();
    Ok((runs, Timing { runs: points.len(), threads: threads.min(points.len()), seconds }))
}

/// Writes sweep.csv and sweep.png of `runs` at `points` into `out`, all or nothing; returns the
/// summary to print: `head`, the Pareto front, the study's default design (run here) and the files.
fn write_sweep(
    study: &Study,
    comfort: Comfort,
    parameters: &[&str],
    points: &[Vec<f64>],
    runs: &[Characteristics],
    out: &Path,
    head: String,
) -> Result<String, String> {
    let default_point = study.default_point()?;
    let default_run = study.run_all(1, &|_| default_point.clone(), 1, &ProgressBar::hidden())?[0];
    let criteria: Vec<(f64, f64)> = runs.iter().map(|c| comfort.criteria(c)).collect();
    let on_front = pareto::front(&criteria);
    let figure = Figure {
        study,
        comfort,
        points,
        runs,
        criteria: &criteria,
        on_front: &on_front,
        default_point: &default_point,
        default_run: &default_run,
    };
    let files = [
        ("sweep.csv".to_string(), csv::render(parameters, points, runs, &on_front)),
        ("sweep.png".to_string(), plot::render(&figure)?),
    ];
    let written = output::write_all_or_nothing(out, &files)?;
    let mut summary = head;
    let front = on_front.iter().filter(|&&f| f).count();
    summary += &format!("{front} on the Pareto front of {} against road holding (max f2)\n", comfort_name(comfort));
    let default: Vec<String> = CHARACTERISTICS
        .iter()
        .zip(default_run.0)
        .map(|(c, value)| format!("{} {} {}", c.column, output::significant(value), study.unit(c)))
        .collect();
    summary += &format!("study's default design ({}): {}\n", study.describe(&default_point), default.join(", "));
    for path in written {
        summary += &format!("{}\n", path.display());
    }
    Ok(summary)
}

/// The runs' timing as JSON into `path`, if given.
fn write_stats(path: Option<&Path>, study: &Study, timing: &Timing) -> Result<(), String> {
    let Some(path) = path else { return Ok(()) };
    let json = format!(
        "{{\"runs\": {}, \"threads\": {}, \"seconds\": {}, \"runs_per_second\": {}, \"road\": \"{}\", \
         \"duration\": {}, \"step\": {}}}\n",
        timing.runs,
        timing.threads,
        timing.seconds,
        timing.rate(),
        study.road.name(),
        study.road.duration(),
        study.step
    );
    std::fs::write(path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn comfort_name(comfort: Comfort) -> &'static str {
    match comfort {
        Comfort::Rms => "RMS body acceleration",
        Comfort::Max => "max body acceleration",
        Comfort::Aw => "ISO 2631-1's a_w",
    }
}
