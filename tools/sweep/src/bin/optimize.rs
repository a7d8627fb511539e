//! `optimize`: a bounded optimisation of an objective of the study's characteristics, under
//! constraints, over parameters of the packaged HalfVehicleRoll FMU on one of the study's roads.
//! Prints the optimum, its characteristics and a comparison with the study's default design.
//! `optimize --help` tells the options.

use std::process::ExitCode;
use std::time::Instant;

use fmu_driver::Fmu;
use indicatif::{ProgressBar, ProgressStyle};
use sweep::grid::{corners, parse_all_bounds};
use sweep::objective::{self, Problem};
use sweep::optimize::{optimize, Request};
use sweep::study::{Characteristics, Study, CHARACTERISTICS};
use sweep::{cli, report};

const USAGE: &str = "usage: optimize --road ROAD --vary NAME=LOW:HIGH [--vary ...] --objective EXPRESSION
                [--constraint CONSTRAINT ...] [OPTIONS]
  --vary NAME=LOW:HIGH  an FMU parameter to optimise (by its modelDescription.xml name: k, c, k_t, ...)
                        between LOW and HIGH; repeat for more parameters
  --objective EXPR      what to minimise: numbers and characteristics with + - * / and parentheses,
                        e.g. \"f1+10*f3\" or \"rms/2 + f2/0.08\"
  --constraint C        EXPR <= EXPR or EXPR >= EXPR, e.g. \"f3<=0.12\"; may be repeated
  --seed N              the particle swarm's seed (default 0): the same command finds the same optimum
  --particles N         the swarm's size (default 24)
  --iterations N        the swarm's iterations (default 30), before Nelder-Mead polishes its best";

const DETAILS: &str = "
Characteristics, each over one run of the road from static equilibrium, as `sweep` computes them:
  f1   max |z̈_v| (ride comfort), m/s2           f2l  max |z_a − z_0l| (road holding, left), m
  f2r  max |z_a − z_0r| (road holding, right), m f2   the larger of f2l and f2r, m
  f3   max |z_v − z_a| (working space), m        f4   max |θ_v| (body roll), rad
  rms  RMS of z̈_v over the run, m/s2
(the sweep's column names max_f1 ... rms_zv_ddot are accepted too).

Method: a particle swarm (argmin's ParticleSwarm, its generator seeded with --seed) searches the box
of --vary bounds; Nelder-Mead (argmin's NelderMead) then polishes the swarm's best design on the box
mapped onto all of R^n by x = LOW + (HIGH − LOW)(1 + sin u)/2, so no design tried leaves the bounds.
The swarm's particles run in parallel, one FMU instance per thread.

Constraints are handled by the feasibility rules (Deb), a rejection method: every design that
breaks a constraint ranks below every design that keeps them all, and among those that break them
the one with the smaller total violation ranks higher (each constraint's excess relative to its
bound, summed). Both methods only compare designs, so there is no penalty weight to tune and the
optimum keeps every constraint exactly, unless no design tried could (then it is reported as
infeasible, with the smallest violation found).

Before anything runs, the FMU is asked to accept each bound of each parameter (and each --set).
The result is printed as a table: the optimum, the study's default design (the model
description's start values of the varied parameters, with the --set values) and the change.
";

fn main() -> ExitCode {
    fmu_driver::cli::main("optimize", run)
}

fn run(args: impl IntoIterator<Item = String>) -> Result<(), String> {
    let args: Vec<String> = args.into_iter().collect();
    if sweep::stationary::asked_for(&args) {
        return sweep::random_road::optimize(args);
    }
    let mut request = Request::default();
    let usage = format!("{USAGE}\n{}", cli::COMMON_OPTIONS);
    let parsed = cli::parse(args, &usage, DETAILS, |flag, value| request.take::<Characteristics>(flag, value))?;
    let Some(options) = parsed else { return Ok(()) };
    let Request { objective, constraints, settings } = request;
    let objective = objective.ok_or_else(|| {
        format!("what to minimise? give --objective EXPRESSION of {}, e.g. \"f1+10*f3\"", objective::names())
    })?;
    let problem = Problem { objective, constraints };
    let bounds = parse_all_bounds(&options.varies)?;
    let fmu = Fmu::load(&options.fmu)?;
    let names: Vec<(&str, &str)> = bounds.iter().map(|b| (b.name.as_str(), b.text.as_str())).collect();
    let study = Study::new(&fmu, options.road, &options.assignments, &names, options.step)?;
    study.require_comfort("the objective or a constraint", problem.names())?;
    let ends: Vec<[f64; 2]> = bounds.iter().map(|b| [b.low, b.high]).collect();
    let axes: Vec<(&str, &[f64])> = bounds.iter().zip(&ends).map(|(b, e)| (b.text.as_str(), &e[..])).collect();
    study.validate(&axes, corners(&bounds))?;

    let default_point = study.default_point()?;
    let default = study.run_all(1, &|_| default_point.clone(), 1, &ProgressBar::hidden())?[0];
    let progress = ProgressBar::new_spinner();
    progress.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {pos} runs, {per_sec}")
            .map_err(|e| e.to_string())?,
    );
    let evaluate =
        |points: &[Vec<f64>]| study.run_all(points.len(), &|i| points[i].clone(), options.threads, &progress);
    let started = Instant::now();
    let range: Vec<(f64, f64)> = bounds.iter().map(|b| (b.low, b.high)).collect();
    let outcome = optimize(&range, &problem, &evaluate, settings)?;
    progress.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();

    let mut text = report(&study, &problem, &outcome.point, &outcome.characteristics, &default_point, &default);
    text += &format!(
        "\n{} runs in {seconds:.1} s: a swarm of {} particles over {} iterations ({} runs, seed {}), then \
         Nelder-Mead ({} runs) from the swarm's best, {}.\n",
        // The swarm's runs, Nelder-Mead's, and the optimum's own.
        outcome.swarm_evaluations + outcome.polish_evaluations + 1,
        settings.particles,
        settings.iterations,
        outcome.swarm_evaluations,
        settings.seed,
        outcome.polish_evaluations,
        describe(&study, &outcome.swarm_point)
    );
    fmu_driver::cli::print(&text);
    Ok(())
}

fn describe(study: &Study, point: &[f64]) -> String {
    let parts: Vec<String> = study
        .varied
        .iter()
        .zip(point)
        .map(|(v, &x)| format!("{} = {} {}", v.name, report::parameter_value(x), v.unit))
        .collect();
    parts.join(", ")
}

/// The optimum beside the default design, as a Markdown table.
fn report(
    study: &Study,
    problem: &Problem,
    optimum: &[f64],
    at_optimum: &Characteristics,
    default_point: &[f64],
    at_default: &Characteristics,
) -> String {
    let mut text = format!(
        "Optimum on the {} road ({} s, step {} s): minimise {}",
        study.road.name(),
        study.road.duration(),
        study.step,
        problem.objective.text
    );
    if !problem.constraints.is_empty() {
        let constraints: Vec<&str> = problem.constraints.iter().map(|c| c.text.as_str()).collect();
        text += &format!(" subject to {}", constraints.join(", "));
    }
    let changed = study.road.changed_settings();
    let mut fixed: Vec<String> = changed.map(|(s, _)| format!("{} = {} {}", s.name, s.value, s.unit)).collect();
    fixed.extend(study.fixed_settings());
    if !fixed.is_empty() {
        text += &format!(", with {}", fixed.join(", "));
    }
    text += report::HEAD;
    for ((variable, &new), &old) in study.varied.iter().zip(optimum).zip(default_point) {
        text += &report::parameter_row(&variable.name, &variable.unit, new, old);
    }
    for (i, characteristic) in CHARACTERISTICS.iter().enumerate() {
        if at_optimum.0[i].is_nan() {
            // Not computed: ISO 2631-1's with comfort = false.
            continue;
        }
        // A bare | would end a Markdown table's cell.
        let meaning = characteristic.meaning.replace('|', "\\|");
        let name = format!("{} = {meaning} [{}]", characteristic.name, study.unit(characteristic));
        text += &report::row(&name, at_optimum.0[i], at_default.0[i]);
    }
    let (new, old) = (problem.objective.value(at_optimum), problem.objective.value(at_default));
    text += &report::row(&format!("objective {}", problem.objective.text), new, old);
    if !problem.constraints.is_empty() {
        let verdict = |c: &Characteristics| {
            let broken: Vec<&str> =
                problem.constraints.iter().filter(|k| k.violation(c) > 0.0).map(|k| k.text.as_str()).collect();
            if broken.is_empty() {
                "all kept".to_string()
            } else {
                format!("breaks {}", broken.join(", "))
            }
        };
        text += &format!("| constraints | {} | {} | |\n", verdict(at_optimum), verdict(at_default));
    }
    if problem.violation(at_optimum) > 0.0 {
        text += "\nNo design tried keeps every constraint: the optimum shown breaks them the least.\n";
    }
    text
}
