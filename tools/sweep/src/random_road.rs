//! The `sweep` and `optimize` commands on a random road (`--road iso:CLASS`): their command lines,
//! runs and outputs, with [`crate::stationary`]'s statistics in place of the FMU's runs.

use std::path::PathBuf;
use std::time::Instant;

use fmu_driver::output::{self, significant};
use iso2631::ComfortBands;

use crate::cli::{parse_threads, read_flags, FlagValue};
use crate::grid::{corners, parse_all_bounds, parse_axis, Grid};
use crate::objective::Problem;
use crate::optimize::{optimize as minimise, Request};
use crate::plot::{self, Axis, Chart};
use crate::stationary::{self, Comfort, Options, RoadStatistics, COLUMNS};
use crate::{pareto, report};

/// The loop over a command line: the random road's options, then `specific(flag, value)`.
fn parse(
    args: impl IntoIterator<Item = String>,
    usage: &str,
    mut specific: impl FnMut(&str, &mut FlagValue) -> Result<bool, String>,
) -> Result<Option<(Options, Vec<String>, usize)>, String> {
    let (mut options, mut varies) = (Options::new(), Vec::new());
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let go_on = read_flags(args, usage, &format!("{usage}\n"), |flag, value| {
        match flag {
            "--vary" => varies.push(value("NAME=...")?),
            "--threads" => threads = parse_threads(&value("a number of threads")?)?,
            _ => return Ok(options.take(flag, value)? || specific(flag, value)?),
        }
        Ok(true)
    })?;
    Ok(go_on.then_some((options, varies, threads)))
}

const SWEEP_USAGE: &str = "usage: sweep --road iso:CLASS --V SPEED --vary NAME=LOW:HIGH:COUNT [--vary ...] [OPTIONS]
  --vary NAME=LOW:HIGH:COUNT
                        an FMU parameter over COUNT evenly spaced values (or NAME=V1,V2,...); the designs
                        are every combination
  --out DIR             where to write sweep.csv and sweep.png (default: target/sweep)
  --comfort aw|rms      the comfort axis: r.m.s. aw_z = Wk(z̈_v) (default) or r.m.s. z̈_v
  --stats FILE          also write the timing as JSON (runs, threads, seconds, runs_per_second)";

const SWEEP_DETAILS: &str = "
On a random road each design's stationary statistics are computed exactly from the linear model's
frequency response (crates/spectral, `cargo xtask spectral --help`), not simulated. sweep.csv has a
row per design in grid order: run, each varied parameter, rms_zv_ddot, rms_aw_z, rms_aw_seat,
rms_aw_roll, rms_theta_v, rms_spring_defl, rms_Ft (dynamic tyre load), p_lift_off (each wheel's
P(F_z < 0), Gaussian), comfort_band (ISO 2631-1 Annex C.2.3 of aw_z) and pareto (comfort against
road holding, the r.m.s. dynamic tyre load). sweep.png plots the same trade-off.";

/// `sweep --road iso:CLASS ...`.
pub fn sweep(args: Vec<String>) -> Result<(), String> {
    let (mut out, mut comfort, mut stats) = (PathBuf::from("target/sweep"), Comfort::Weighted, None);
    let usage = format!("{SWEEP_USAGE}\n{}\n{SWEEP_DETAILS}", stationary::OPTIONS);
    let parsed = parse(args, &usage, |flag, value| {
        match flag {
            "--out" => out = PathBuf::from(value("a folder")?),
            "--comfort" => comfort = Comfort::parse(&value("aw or rms")?)?,
            "--stats" => stats = Some(PathBuf::from(value("a file")?)),
            _ => return Ok(false),
        }
        Ok(true)
    })?;
    let Some((options, varies, threads)) = parsed else { return Ok(()) };
    let grid = Grid::new(varies.iter().map(|text| parse_axis(text)).collect::<Result<_, _>>()?)?;
    let names: Vec<(&str, &str)> = grid.axes.iter().map(|a| (a.name.as_str(), a.text.as_str())).collect();
    let setup = options.setup(&names)?;
    let default_point = setup.default_point();
    let default_run = setup.evaluate(&default_point)?;

    let points: Vec<Vec<f64>> = (0..grid.len()).map(|i| grid.point(i)).collect();
    let started = Instant::now();
    let runs = setup.evaluate_all(points.len(), &|i| points[i].clone(), threads)?;
    let seconds = started.elapsed().as_secs_f64();

    let criteria: Vec<(f64, f64)> = runs.iter().map(|r| comfort.criteria(r)).collect();
    let on_front = pareto::front(&criteria);
    let mut subtitle = String::new();
    if !setup.set.is_empty() {
        subtitle += &format!("; set: {}", setup.set.join(", "));
    }
    subtitle += &format!(" · stationary r.m.s., linear model, y_seat = {} m · no simulation", setup.y_seat);
    let chart = Chart {
        title: format!("{}: ride comfort against road holding, {} designs", setup.road_name(), runs.len()),
        subtitle,
        x_desc: comfort.axis().into(),
        y_desc: "road holding: r.m.s. dynamic tyre load F_t, each side [N]".into(),
        varied: setup.varied.iter().map(|p| Axis { name: p.name().into(), unit: p.unit().into() }).collect(),
        points: &points,
        criteria: &criteria,
        on_front: &on_front,
        default_point: &default_point,
        default_criteria: comfort.criteria(&default_run),
    };
    let parameters: Vec<&str> = setup.varied.iter().map(|p| p.name()).collect();
    let files = [
        ("sweep.csv".to_string(), stationary::csv(&parameters, &points, &runs, &on_front)),
        ("sweep.png".to_string(), plot::draw(&chart)?),
    ];
    let threads = threads.min(grid.len());
    let rate = grid.len() as f64 / seconds;
    let written = output::write_all_or_nothing(&out, &files)?;
    if let Some(path) = &stats {
        let json = format!(
            "{{\"runs\": {}, \"threads\": {threads}, \"seconds\": {seconds}, \"runs_per_second\": {rate}, \
             \"road\": \"iso:{}\", \"V\": {}}}\n",
            grid.len(),
            setup.road.class,
            setup.road.speed
        );
        std::fs::write(path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let front = on_front.iter().filter(|&&f| f).count();
    let mut summary = format!(
        "{} designs on the {} in {seconds:.3} s: {rate:.0} designs/s on {threads} thread(s)\n",
        grid.len(),
        setup.road_name()
    );
    summary += &format!("{front} on the Pareto front of {} against road holding (r.m.s. F_t)\n", comfort.axis());
    summary += &format!("study's default design ({}): {}\n", setup.describe(&default_point), values(&default_run));
    for path in written {
        summary += &format!("{}\n", path.display());
    }
    fmu_driver::cli::print(&summary);
    Ok(())
}

/// `name value unit, ...` of a design's statistics, and its comfort band.
fn values(run: &RoadStatistics) -> String {
    let parts: Vec<String> =
        COLUMNS.iter().zip(run.0).map(|(c, x)| format!("{} {} {}", c.1, significant(x), c.2)).collect();
    format!("{}; ISO 2631-1: {}", parts.join(", "), spectral_comfort(run))
}

fn spectral_comfort(run: &RoadStatistics) -> String {
    ComfortBands::describe(run.aw_z())
}

const OPTIMIZE_USAGE: &str =
    "usage: optimize --road iso:CLASS --V SPEED --vary NAME=LOW:HIGH [--vary ...] --objective EXPRESSION
                [--constraint CONSTRAINT ...] [OPTIONS]
  --vary NAME=LOW:HIGH  an FMU parameter to optimise between LOW and HIGH; repeat for more parameters
  --objective EXPR      what to minimise, of the statistics below, e.g. \"aw_z/0.5 + Ft/1000\"
  --constraint C        EXPR <= EXPR or EXPR >= EXPR, e.g. \"p_lift<=1e-6\"; may be repeated
  --seed N, --particles N, --iterations N
                        the particle swarm's seed (0), size (24) and iterations (30), as on the study's roads";

/// `optimize --road iso:CLASS ...`.
pub fn optimize(args: Vec<String>) -> Result<(), String> {
    let mut request = Request::default();
    let statistics: Vec<String> = COLUMNS.iter().map(|c| format!("  {:<8} {} [{}]", c.0, c.3, c.2)).collect();
    let usage = format!(
        "{OPTIMIZE_USAGE}\n{}\n\nStatistics (or their sweep.csv columns):\n{}",
        stationary::OPTIONS,
        statistics.join("\n")
    );
    let parsed = parse(args, &usage, |flag, value| request.take::<RoadStatistics>(flag, value))?;
    let Some((options, varies, threads)) = parsed else { return Ok(()) };
    let Request { objective, constraints, settings } = request;
    let objective = objective.ok_or_else(|| {
        format!(
            "what to minimise? give --objective EXPRESSION of {}, e.g. \"aw_z/0.5 + Ft/1000\"",
            COLUMNS.map(|c| c.0).join(", ")
        )
    })?;
    let problem = Problem { objective, constraints };
    let bounds = parse_all_bounds(&varies)?;
    let names: Vec<(&str, &str)> = bounds.iter().map(|b| (b.name.as_str(), b.text.as_str())).collect();
    let setup = options.setup(&names)?;
    for corner in corners(&bounds) {
        setup.evaluate(&corner).map_err(|e| format!("the corner {} of the bounds: {e}", setup.describe(&corner)))?;
    }
    let default_point = setup.default_point();
    let default = setup.evaluate(&default_point)?;
    let evaluate = |points: &[Vec<f64>]| setup.evaluate_all(points.len(), &|i| points[i].clone(), threads);
    let started = Instant::now();
    let range: Vec<(f64, f64)> = bounds.iter().map(|b| (b.low, b.high)).collect();
    let outcome = minimise(&range, &problem, &evaluate, settings)?;
    let seconds = started.elapsed().as_secs_f64();

    let mut text = format!("Optimum on the {}: minimise {}", setup.road_name(), problem.objective.text);
    if !problem.constraints.is_empty() {
        let constraints: Vec<&str> = problem.constraints.iter().map(|c| c.text.as_str()).collect();
        text += &format!(" subject to {}", constraints.join(", "));
    }
    if !setup.set.is_empty() {
        text += &format!(", with {}", setup.set.join(", "));
    }
    text += report::HEAD;
    for ((parameter, &new), &old) in setup.varied.iter().zip(&outcome.point).zip(&default_point) {
        text += &report::parameter_row(parameter.name(), parameter.unit(), new, old);
    }
    for (i, (name, _, unit, meaning)) in COLUMNS.iter().enumerate() {
        text += &report::row(&format!("{name} = {meaning} [{unit}]"), outcome.characteristics.0[i], default.0[i]);
    }
    text += &format!(
        "| ISO 2631-1 comfort of aw_z | {} | {} | |\n",
        spectral_comfort(&outcome.characteristics),
        spectral_comfort(&default)
    );
    let (new, old) = (problem.objective.value(&outcome.characteristics), problem.objective.value(&default));
    text += &report::row(&format!("objective {}", problem.objective.text), new, old);
    if problem.violation(&outcome.characteristics) > 0.0 {
        text += "\nNo design tried keeps every constraint: the optimum shown breaks them the least.\n";
    }
    text += &format!(
        "\n{} designs in {seconds:.3} s: a swarm of {} particles over {} iterations (seed {}), then Nelder-Mead.\n",
        outcome.swarm_evaluations + outcome.polish_evaluations + 1,
        settings.particles,
        settings.iterations,
        settings.seed
    );
    fmu_driver::cli::print(&text);
    Ok(())
}
