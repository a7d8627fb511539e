//! One road, the parameters fixed with `--set` and those varied, and the runs: each one an FMU
//! instance driven through the road from static equilibrium, reduced on the fly to the study's
//! five maxima, the RMS body acceleration and ISO 2631-1's a_w, MTVV and VDV. Runs go to worker
//! threads, one FMU instance each, reused from run to run with fmi2Reset.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use fmu_driver::cli::check_communication_points;
use fmu_driver::drive::{self, InputMode, RoadTable, StartError};
use fmu_driver::settings::{self, Assignment};
use fmu_driver::values;
use fmu_driver::{Fmu, Instance, Kind, Variable};
use indicatif::ProgressBar;
use roads::{Road, RoadName};

/// How a characteristic reduces its FMU output's values at the communication points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    /// The largest.
    Max,
    /// The RMS over the points.
    Rms,
    /// The value at the run's end: an output that is itself a total since the start (ISO 2631-1's,
    /// which the FMU integrates exactly inside its steps, and only with its `comfort` switch on).
    Last,
}

/// A characteristic of a run: one FMU output reduced over the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Characteristic {
    /// Its name in `--objective` and `--constraint`.
    pub name: &'static str,
    /// Its column in sweep.csv.
    pub column: &'static str,
    /// The FMU output it is computed from (its unit is that output's).
    pub output: &'static str,
    pub reduce: Reduce,
    /// What it is, in words.
    pub meaning: &'static str,
}

/// How many characteristics a run has.
pub const COUNT: usize = 9;

/// The study's five maxima (the columns of its results table), the RMS body acceleration, then
/// ISO 2631-1's a_w, MTVV and VDV of the body's vertical acceleration.
pub const CHARACTERISTICS: [Characteristic; COUNT] = [
    Characteristic {
        name: "f1",
        column: "max_f1",
        output: "f1",
        reduce: Reduce::Max,
        meaning: "max |z̈_v|, ride comfort",
    },
    Characteristic {
        name: "f2l",
        column: "max_f2l",
        output: "f2l",
        reduce: Reduce::Max,
        meaning: "max |z_a − z_0l|, road holding left",
    },
    Characteristic {
        name: "f2r",
        column: "max_f2r",
        output: "f2r",
        reduce: Reduce::Max,
        meaning: "max |z_a − z_0r|, road holding right",
    },
    Characteristic {
        name: "f3",
        column: "max_f3",
        output: "f3",
        reduce: Reduce::Max,
        meaning: "max |z_v − z_a|, suspension working space",
    },
    Characteristic {
        name: "f4", column: "max_f4", output: "f4", reduce: Reduce::Max, meaning: "max |θ_v|, body roll"
    },
    Characteristic {
        name: "rms",
        column: "rms_zv_ddot",
        output: "f1",
        reduce: Reduce::Rms,
        meaning: "RMS z̈_v, ride comfort",
    },
    Characteristic {
        name: "aw",
        column: "aw_z_rms",
        output: "aw_z_rms",
        reduce: Reduce::Last,
        meaning: "a_w, r.m.s. of Wk-weighted z̈_v (ISO 2631-1), ride comfort",
    },
    Characteristic {
        name: "mtvv",
        column: "aw_z_mtvv",
        output: "aw_z_mtvv",
        reduce: Reduce::Last,
        meaning: "MTVV, the largest 1 s running r.m.s. of aw_z",
    },
    Characteristic { name: "vdv", column: "vdv_z", output: "vdv_z", reduce: Reduce::Last, meaning: "VDV of aw_z" },
];

/// The FMU's switch of its ISO 2631-1 comfort outputs (a fixed Boolean parameter).
const COMFORT_SWITCH: &str = "comfort";

impl Characteristic {
    /// Whether it is one of ISO 2631-1's totals, which the FMU computes only with `comfort` on.
    pub fn needs_comfort(&self) -> bool {
        self.reduce == Reduce::Last
    }
}

/// A run's characteristics, in the order of [`CHARACTERISTICS`]; NaN for those the run did not
/// compute (ISO 2631-1's with `comfort = false`), which sweep.csv leaves empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Characteristics(pub [f64; COUNT]);

impl Characteristics {
    pub fn max_f1(&self) -> f64 {
        self.0[0]
    }

    pub fn rms_zv_ddot(&self) -> f64 {
        self.0[5]
    }

    /// ISO 2631-1's overall a_w of the body's vertical acceleration.
    pub fn aw_z(&self) -> f64 {
        self.0[6]
    }

    /// Road holding over both wheels: the larger of max f2l and max f2r.
    pub fn max_f2(&self) -> f64 {
        self.0[1].max(self.0[2])
    }

    /// By the name used in `--objective`: one of [`CHARACTERISTICS`], or `f2`, the worse wheel.
    pub fn get(&self, name: &str) -> Option<f64> {
        if name == "f2" {
            return Some(self.max_f2());
        }
        CHARACTERISTICS.iter().position(|c| c.name == name || c.column == name).map(|i| self.0[i])
    }
}

/// The FMU outputs the characteristics are computed from, each once, in their order.
const OUTPUTS: [&str; 8] = ["f1", "f2l", "f2r", "f3", "f4", "aw_z_rms", "aw_z_mtvv", "vdv_z"];

/// Each characteristic's output, as an index into [`OUTPUTS`].
fn output_index(characteristic: &Characteristic) -> usize {
    OUTPUTS.iter().position(|&o| o == characteristic.output).expect("every characteristic's output is in OUTPUTS")
}

/// Each characteristic of a run so far: a maximum, a sum of squares or the last value.
struct Reduction {
    values: [f64; COUNT],
    /// Each characteristic's output in [`OUTPUTS`], looked up once: a run adds thousands of points.
    outputs: [usize; COUNT],
    points: usize,
}

impl Reduction {
    fn new() -> Self {
        Self {
            values: CHARACTERISTICS.map(|c| if c.reduce == Reduce::Max { f64::NEG_INFINITY } else { 0.0 }),
            outputs: CHARACTERISTICS.map(|c| output_index(&c)),
            points: 0,
        }
    }

    /// One communication point's [`OUTPUTS`].
    fn add(&mut self, outputs: &[f64]) {
        for ((value, characteristic), &index) in self.values.iter_mut().zip(&CHARACTERISTICS).zip(&self.outputs) {
            let output = outputs[index];
            match characteristic.reduce {
                Reduce::Max => *value = value.max(output),
                Reduce::Rms => *value += output * output,
                Reduce::Last => *value = output,
            }
        }
        self.points += 1;
    }

    /// RMS over the communication points t_0 … t_N, t_0 included (as in the scenarios' CSV).
    fn finish(mut self) -> Characteristics {
        for (value, characteristic) in self.values.iter_mut().zip(&CHARACTERISTICS) {
            if characteristic.reduce == Reduce::Rms {
                *value = (*value / self.points as f64).sqrt();
            }
        }
        Characteristics(self.values)
    }
}

pub struct Study<'fmu> {
    pub fmu: &'fmu Fmu,
    pub road: Road,
    pub step: f64,
    pub input_mode: InputMode,
    table: RoadTable,
    inputs: [u32; 4],
    /// The variables of [`OUTPUTS`].
    outputs: [&'fmu Variable; OUTPUTS.len()],
    /// The FMU parameters given with `--set`.
    pub fixed: Vec<(&'fmu Variable, f64)>,
    /// The parameters varied, in the order of a point's values.
    pub varied: Vec<&'fmu Variable>,
    /// Whether the runs compute ISO 2631-1 comfort: the FMU's `comfort` as set with `--set`, else
    /// its start value (true).
    pub comfort: bool,
}

impl<'fmu> Study<'fmu> {
    /// `varied`: each varied parameter's name with the `--vary` argument that gave it.
    pub fn new(
        fmu: &'fmu Fmu,
        road: RoadName,
        assignments: &[Assignment],
        varied: &[(&str, &str)],
        step: f64,
    ) -> Result<Self, String> {
        let mut roads = [Road::study(road)];
        let fixed = settings::apply(assignments, &mut roads, fmu)?;
        let [road] = roads;
        let varied = varied
            .iter()
            .map(|&(name, text)| {
                if road.has_setting(name) && fmu.variable(name).is_none() {
                    return Err(format!(
                        "--vary {text}: {name} is a setting of the {} road, and --vary takes FMU parameters ({}); \
                         fix the road's settings with --set {name}=VALUE",
                        road.name(),
                        settings::parameter_names(fmu)
                    ));
                }
                let variable = settings::fmu_parameter("--vary", text, name, fmu)?;
                if variable.kind != Kind::Real {
                    return Err(format!(
                        "--vary {text}: {name} is not a Real parameter; set it with --set {name}=VALUE"
                    ));
                }
                if let Some((_, value)) = fixed.iter().find(|(v, _)| v.name == name) {
                    return Err(format!(
                        "--vary {text}: {name} is also fixed with --set {name}={value}: vary it or set it, not both"
                    ));
                }
                Ok(variable)
            })
            .collect::<Result<Vec<_>, String>>()?;
        // `step` is a parsed `--step` (fmu_driver::cli::parse_step): finite and > 0.
        check_communication_points(&road, step)?;
        let mut outputs = Vec::with_capacity(OUTPUTS.len());
        for output in OUTPUTS {
            outputs.push(match fmu.variable(output) {
                Some(v) if v.causality == fmi::fmi2::schema::Causality::Output => v,
                _ => return Err(format!("the FMU has no output {output}")),
            });
        }
        let outputs = outputs.try_into().expect("one variable per output");
        let switch = fixed.iter().find(|(v, _)| v.name == COMFORT_SWITCH).map(|&(_, value)| value);
        let comfort = switch.or_else(|| fmu.variable(COMFORT_SWITCH).and_then(|v| v.start)).is_none_or(|on| on != 0.0);
        Ok(Self {
            fmu,
            table: RoadTable::sample(&road, step),
            road,
            step,
            input_mode: InputMode::best_for(fmu, false),
            inputs: drive::road_input_references(fmu)?,
            outputs,
            fixed,
            varied,
            comfort,
        })
    }

    /// Refuses, for `what` (an option), characteristics among `names` that the runs do not
    /// compute: ISO 2631-1's with `--set comfort=false`.
    pub fn require_comfort<'a>(&self, what: &str, names: impl IntoIterator<Item = &'a str>) -> Result<(), String> {
        if self.comfort {
            return Ok(());
        }
        for name in names {
            if let Some(c) = CHARACTERISTICS.iter().find(|c| (c.name == name || c.column == name) && c.needs_comfort())
            {
                return Err(format!(
                    "{what} uses {name} ({}), which the FMU computes only with comfort = true: drop --set comfort=false",
                    c.meaning
                ));
            }
        }
        Ok(())
    }

    /// The study's design: the model description's start value of each varied parameter.
    pub fn default_point(&self) -> Result<Vec<f64>, String> {
        self.varied.iter().map(|v| v.start.ok_or_else(|| format!("the FMU gives {} no start value", v.name))).collect()
    }

    /// The parameters and values a run at `point` sets: the fixed ones, then the varied.
    fn parameters(&self, point: &[f64]) -> Vec<(&'fmu Variable, f64)> {
        let varied = self.varied.iter().zip(point).map(|(v, &x)| (*v, x));
        self.fixed.iter().copied().chain(varied).collect()
    }

    /// `name = value unit` of each parameter given with `--set`, for the figures and reports.
    pub fn fixed_settings(&self) -> impl Iterator<Item = String> + '_ {
        self.fixed.iter().map(|(v, x)| format!("{} = {} {}", v.name, v.show(*x), v.unit))
    }

    /// `name = value, ...` of a point, for messages.
    pub fn describe(&self, point: &[f64]) -> String {
        let parts: Vec<String> = self.varied.iter().zip(point).map(|(v, x)| format!("{} = {x}", v.name)).collect();
        parts.join(", ")
    }

    /// Asks the FMU, before anything runs, whether it takes every value: each `--set` parameter,
    /// each value of each axis on its own (so that a refusal names the value), then every point
    /// in full. `axes`: each varied parameter's `--vary` text and values. All refused values are
    /// reported at once.
    pub fn validate(&self, axes: &[(&str, &[f64])], points: impl Iterator<Item = Vec<f64>>) -> Result<(), String> {
        let mut instance = self.fmu.instantiate("validation")?;
        // The fixed parameters alone, then with one varied value after them at a time.
        let mut parameters = self.parameters(&[]);
        if let Err(e) = values::set(&mut instance, &parameters) {
            return Err(settings::refused_parameters(&self.fixed, e));
        }
        let mut refused = Vec::new();
        for (variable, (text, axis)) in self.varied.iter().zip(axes) {
            let mut distinct: Vec<f64> = axis.to_vec();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup();
            for value in distinct {
                parameters.push((variable, value));
                if let Err(e) = values::set(&mut instance, &parameters) {
                    refused.push(format!("--vary {text}: the FMU refuses {} = {value}: {e}", variable.name));
                    instance.reset()?;
                }
                parameters.pop();
            }
        }
        if !refused.is_empty() {
            return Err(format!("{}\nnothing was run", refused.join("\n")));
        }
        for (index, point) in points.enumerate() {
            if let Err(e) = values::set(&mut instance, &self.parameters(&point)) {
                return Err(format!("the FMU refuses run {index} ({}): {e}\nnothing was run", self.describe(&point)));
            }
        }
        Ok(())
    }

    /// One run at `point` on `instance`, which is fresh or has run before (then it is reset).
    fn run_on(&self, instance: &mut Instance, reset: bool, point: &[f64]) -> Result<Characteristics, String> {
        if reset {
            instance.reset()?;
        }
        drive::start(instance, self.table.duration(), &self.parameters(point)).map_err(|e| match e {
            StartError::Parameters(e) | StartError::Call(e) => e,
        })?;
        let mut reduction = Reduction::new();
        let mut outputs = [0.0; OUTPUTS.len()];
        drive::drive(instance, &self.table, &self.inputs, self.input_mode, &self.outputs, &mut outputs, |_, _, y| {
            reduction.add(y)
        })?;
        let mut characteristics = reduction.finish();
        if !self.comfort {
            for (value, c) in characteristics.0.iter_mut().zip(&CHARACTERISTICS) {
                if c.needs_comfort() {
                    *value = f64::NAN;
                }
            }
        }
        Ok(characteristics)
    }

    /// Runs `count` points, `point_at(n)` the n-th, on up to `threads` workers, each with its own
    /// FMU instance; returns the characteristics in the order of n, whatever ran where. The first
    /// failure stops every worker.
    pub fn run_all(
        &self,
        count: usize,
        point_at: &(dyn Fn(usize) -> Vec<f64> + Sync),
        threads: usize,
        progress: &ProgressBar,
    ) -> Result<Vec<Characteristics>, String> {
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let results: Mutex<Vec<Option<Characteristics>>> = Mutex::new(vec![None; count]);
        let failure: Mutex<Option<(usize, String)>> = Mutex::new(None);
        let fail = |index: usize, message: String| {
            stop.store(true, Ordering::Relaxed);
            let mut failure = failure.lock().unwrap_or_else(|e| e.into_inner());
            if failure.as_ref().is_none_or(|(earlier, _)| index < *earlier) {
                *failure = Some((index, message));
            }
        };
        std::thread::scope(|scope| {
            for worker in 0..threads.clamp(1, count.max(1)) {
                let (next, stop, results, fail) = (&next, &stop, &results, &fail);
                scope.spawn(move || {
                    let mut instance = match self.fmu.instantiate(&format!("worker{worker}")) {
                        Ok(instance) => instance,
                        Err(e) => return fail(0, e),
                    };
                    let mut done = Vec::new();
                    while !stop.load(Ordering::Relaxed) {
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        if index >= count {
                            break;
                        }
                        let point = point_at(index);
                        match self.run_on(&mut instance, !done.is_empty(), &point) {
                            Ok(characteristics) => done.push((index, characteristics)),
                            Err(e) => return fail(index, format!("run {index} ({}): {e}", self.describe(&point))),
                        }
                        progress.inc(1);
                    }
                    let mut results = results.lock().unwrap_or_else(|e| e.into_inner());
                    for (index, characteristics) in done {
                        results[index] = Some(characteristics);
                    }
                });
            }
        });
        if let Some((_, message)) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(message);
        }
        let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
        results.into_iter().enumerate().map(|(i, r)| r.ok_or_else(|| format!("run {i} was not run"))).collect()
    }

    /// The unit of a characteristic (its FMU output's).
    pub fn unit(&self, characteristic: &Characteristic) -> &'fmu str {
        self.fmu.variable(characteristic.output).map_or("", |v| v.unit.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reduction_keeps_the_maxima_the_rms_of_f1_and_the_last_totals() {
        let mut reduction = Reduction::new();
        for outputs in [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.9, 1.0],
            [4.0, 0.5, 0.1, 0.2, 0.1, 0.45, 0.9, 1.1],
        ] {
            reduction.add(&outputs);
        }
        let c = reduction.finish();
        assert_eq!(c.0[..5], [4.0, 0.5, 0.2, 0.3, 0.4]);
        assert_eq!(c.rms_zv_ddot(), (25.0f64 / 3.0).sqrt());
        assert_eq!((c.aw_z(), c.get("mtvv"), c.get("vdv_z")), (0.45, Some(0.9), Some(1.1)));
        assert_eq!(
            (c.max_f2(), c.get("f2"), c.get("f3"), c.get("rms")),
            (0.5, Some(0.5), Some(0.3), c.get("rms_zv_ddot"))
        );
        assert_eq!(c.get("f5"), None);
    }
}
