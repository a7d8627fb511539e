//! `sweep --road iso:C --V 20 ...` and `optimize --road iso:C ...`: designs judged on an ISO 8608
//! random road by the linear model's stationary statistics (crates/spectral), computed exactly per
//! design instead of by a time simulation, with the same grid, Pareto front, figure and optimiser
//! as the study's roads. Comfort is the r.m.s. of aw_z = Wk(z̈_v) (or of z̈_v), road holding the
//! r.m.s. dynamic tyre load.

use std::fmt::Write as _;

use halfvehicleroll::model::Parameters;
use halfvehicleroll::variables::Parameter;
use iso2631::ComfortBands;
use roads::iso8608::RoadClass;
use spectral::{check_parameters, cli as road_cli, RandomRoad, Statistics, Vehicle, Weightings, DEFAULT_Y_SEAT};

use crate::objective::Named;

/// What `--road` names a random road by: `iso:` and the class.
pub const PREFIX: &str = "iso:";

/// A design's statistics: (name in --objective, column in sweep.csv, unit, meaning).
pub const COLUMNS: [(&str, &str, &str, &str); 8] = [
    ("zv_ddot", "rms_zv_ddot", "m/s2", "r.m.s. z̈_v, body acceleration"),
    ("aw_z", "rms_aw_z", "m/s2", "r.m.s. Wk(z̈_v), ISO 2631-1 weighted, at the centre"),
    ("aw_seat", "rms_aw_seat", "m/s2", "r.m.s. Wk(z̈_v + y_seat θ̈_v), at the seat"),
    ("aw_roll", "rms_aw_roll", "rad/s2", "r.m.s. We(θ̈_v), ISO 2631-1 weighted roll"),
    ("theta_v", "rms_theta_v", "rad", "r.m.s. θ_v, body roll"),
    ("defl", "rms_spring_defl", "m", "r.m.s. spring deflection, each side"),
    ("Ft", "rms_Ft", "N", "r.m.s. dynamic tyre load, each side"),
    ("p_lift", "p_lift_off", "1", "P(F_z < 0), each wheel"),
];

/// A design's statistics in the order of [`COLUMNS`] (both sides are equal: the vehicle is
/// symmetric, and heave and roll are uncorrelated).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadStatistics(pub [f64; 8]);

impl RoadStatistics {
    fn of(s: &Statistics) -> Self {
        Self([
            s.zv_ddot,
            s.aw_z,
            s.aw_seat,
            s.aw_roll,
            s.theta_v,
            s.spring_deflection[0],
            s.tyre_force[0],
            s.lift_off[0],
        ])
    }

    pub fn aw_z(&self) -> f64 {
        self.0[1]
    }
}

impl Named for RoadStatistics {
    fn names() -> String {
        COLUMNS.map(|c| c.0).join(", ")
    }

    fn knows(name: &str) -> bool {
        COLUMNS.iter().any(|c| c.0 == name || c.1 == name)
    }

    fn get(&self, name: &str) -> Option<f64> {
        COLUMNS.iter().position(|c| c.0 == name || c.1 == name).map(|i| self.0[i])
    }
}

/// Whether the command line asks for a random road (`--road iso:X` or `--road=iso:X`).
pub fn asked_for(args: &[String]) -> bool {
    args.iter().zip(args.iter().skip(1).map(Some).chain([None])).any(|(arg, next)| {
        arg.strip_prefix("--road=").is_some_and(|v| v.starts_with(PREFIX))
            || (arg == "--road" && next.is_some_and(|v| v.starts_with(PREFIX)))
    })
}

/// The ride-comfort criterion: r.m.s. aw_z (default) or r.m.s. z̈_v.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comfort {
    Weighted,
    Unweighted,
}

impl Comfort {
    pub fn parse(text: &str) -> Result<Self, String> {
        match text {
            "aw" => Ok(Self::Weighted),
            "rms" => Ok(Self::Unweighted),
            _ => Err(format!(
                "--comfort {text}: on a random road, expected aw (r.m.s. Wk-weighted body acceleration) or rms (r.m.s. z̈_v)"
            )),
        }
    }

    /// (comfort, road holding), both to be minimised.
    pub fn criteria(self, s: &RoadStatistics) -> (f64, f64) {
        (if self == Self::Weighted { s.aw_z() } else { s.0[0] }, s.0[6])
    }

    pub fn axis(self) -> &'static str {
        match self {
            Self::Weighted => "ride comfort: r.m.s. aw_z = Wk(d²z_v/dt²), ISO 2631-1 [m/s2]",
            Self::Unweighted => "ride comfort: r.m.s. d²z_v/dt² [m/s2]",
        }
    }
}

/// The random road, the seat, the parameters fixed with `--set`, and those varied.
pub struct Setup {
    pub road: RandomRoad,
    pub y_seat: f64,
    pub fixed: Parameters,
    pub set: Vec<String>,
    pub varied: Vec<Parameter>,
    pub weightings: Weightings,
}

/// The options of a random road, read by the tool's own loop: true if `flag` was one of them.
pub struct Options {
    class: Option<RoadClass>,
    speed: Option<f64>,
    rho: f64,
    band: Option<spectral::Band>,
    y_seat: f64,
    set: Vec<String>,
}

pub const OPTIONS: &str = "  --road iso:CLASS      an ISO 8608 random road of CLASS A to H under both wheels (required)
  --V SPEED             its speed, m/s (required)
  --rho R               the right track's coherence with the left is R² (default 0, RoadProfile's)
  --band LOW:HIGH       its band of spatial frequencies, cycles/m (default 0.011:2.83, ISO 8608's)
  --y-seat Y            the seat's offset toward the left wheel for aw_seat, m (default 0.4)
  --set NAME=VALUE      an FMU parameter fixed for every design (m_v, I_vx, m_a, I_ax, k, c, k_t, c_t, d, b, g)
  --threads N           worker threads (default: the number of cores)
  --fmu PATH            accepted and unused: nothing is simulated
  -h, --help            this text";

impl Options {
    pub fn new() -> Self {
        Self { class: None, speed: None, rho: 0.0, band: None, y_seat: DEFAULT_Y_SEAT, set: Vec::new() }
    }

    /// Takes `flag` if it is a random road's option.
    pub fn take(&mut self, flag: &str, value: &mut dyn FnMut(&str) -> Result<String, String>) -> Result<bool, String> {
        match flag {
            "--road" => {
                let text = value("a road")?;
                let class = text.strip_prefix(PREFIX).ok_or_else(|| format!("--road {text}: expected iso:CLASS"))?;
                self.class = Some(road_cli::parse_class(class).map_err(|e| format!("--road {text}: {e}"))?);
            }
            "--V" => self.speed = Some(road_cli::parse_number("--V", &value("a speed in m/s")?)?),
            "--rho" => self.rho = road_cli::parse_number("--rho", &value("a number in [0, 1]")?)?,
            "--band" => self.band = Some(road_cli::parse_band(&value("LOW:HIGH")?)?),
            "--y-seat" => self.y_seat = road_cli::parse_number("--y-seat", &value("an offset in m")?)?,
            "--set" => self.set.push(value("NAME=VALUE")?),
            "--fmu" => drop(value("the path of the .fmu")?),
            "--step" => return Err("--step: a random road's statistics are computed, not simulated: no step".into()),
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The setup, `varied` the `--vary` parameters' names with their arguments. Refuses what the
    /// statistics cannot be computed for (the road, the fixed parameters, a varied Boolean).
    pub fn setup(self, varied: &[(&str, &str)]) -> Result<Setup, String> {
        let class = self.class.ok_or("which road? give --road iso:CLASS (A to H)")?;
        let speed = self.speed.ok_or("how fast? give --V SPEED in m/s")?;
        let mut road = RandomRoad { rho: self.rho, ..RandomRoad::new(class, speed) };
        if let Some(band) = self.band {
            road.band = band;
        }
        road.check().map_err(|e| e.to_string())?;
        let mut fixed = Parameters::default();
        for assignment in &self.set {
            road_cli::set(&mut fixed, assignment)?;
        }
        let varied = varied
            .iter()
            .map(|&(name, text)| {
                let parameter = road_cli::parameter(&format!("--vary {text}"), name)?;
                if parameter == Parameter::tyre_lift_off {
                    return Err(format!("--vary {text}: {name} is not a Real parameter"));
                }
                if self.set.iter().any(|a| a.split('=').next().map(str::trim) == Some(name)) {
                    return Err(format!("--vary {text}: {name} is also fixed with --set: vary it or set it, not both"));
                }
                Ok(parameter)
            })
            .collect::<Result<Vec<_>, String>>()?;
        let weightings = Weightings::iso2631();
        let setup = Setup { road, y_seat: self.y_seat, fixed, set: self.set, varied, weightings };
        // The fixed parameters alone, so that a refusal names them rather than a design.
        setup
            .evaluate(&setup.default_point())
            .map_err(|e| format!("{e} (the study's default design with the --set values)"))?;
        Ok(setup)
    }
}

impl Default for Options {
    fn default() -> Self {
        Self::new()
    }
}

impl Setup {
    /// The study's design: the model description's start value of each varied parameter.
    pub fn default_point(&self) -> Vec<f64> {
        self.varied.iter().map(|p| p.start()).collect()
    }

    /// One design's statistics.
    pub fn evaluate(&self, point: &[f64]) -> Result<RoadStatistics, String> {
        let mut p = self.fixed;
        for (&parameter, &value) in self.varied.iter().zip(point) {
            road_cli::assign(&mut p, parameter, value);
        }
        // The road was checked once, in [`Options::setup`].
        check_parameters(&p)
            .and_then(|()| Vehicle::checked(&p, &self.road, self.y_seat, &self.weightings)?.statistics())
            .map(|s| RoadStatistics::of(&s))
            .map_err(|e| e.to_string())
    }

    /// `count` designs, `point_at(i)` the i-th, on up to `threads` threads in contiguous shares;
    /// the first refused design (by index) stops them all with its reason.
    pub fn evaluate_all(
        &self,
        count: usize,
        point_at: &(dyn Fn(usize) -> Vec<f64> + Sync),
        threads: usize,
    ) -> Result<Vec<RoadStatistics>, String> {
        let threads = threads.clamp(1, count.max(1));
        let share = count.div_ceil(threads);
        let results: Vec<Result<Vec<RoadStatistics>, String>> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|worker| {
                    scope.spawn(move || {
                        (worker * share..((worker + 1) * share).min(count))
                            .map(|i| {
                                let point = point_at(i);
                                self.evaluate(&point)
                                    .map_err(|e| format!("design {i} ({}): {e}", self.describe(&point)))
                            })
                            .collect()
                    })
                })
                .collect();
            workers.into_iter().map(|w| w.join().unwrap_or_else(|_| Err("a worker panicked".into()))).collect()
        });
        let mut all = Vec::with_capacity(count);
        for result in results {
            all.extend(result?);
        }
        Ok(all)
    }

    /// `name = value, ...` of a point, for messages.
    pub fn describe(&self, point: &[f64]) -> String {
        let parts: Vec<String> = self.varied.iter().zip(point).map(|(p, x)| format!("{} = {x}", p.name())).collect();
        parts.join(", ")
    }

    /// The road in words, for titles and reports.
    pub fn road_name(&self) -> String {
        format!(
            "ISO 8608 class {} random road at V = {} m/s (rho = {})",
            self.road.class, self.road.speed, self.road.rho
        )
    }
}

/// sweep.csv: `run`, each varied parameter, the statistics of [`COLUMNS`], the ISO 2631-1 comfort
/// band of aw_z, and `pareto`; numbers in their shortest round-trip form, as the study's sweep.
pub fn csv(names: &[&str], points: &[Vec<f64>], runs: &[RoadStatistics], on_front: &[bool]) -> Vec<u8> {
    let mut text = String::from("run");
    for name in names.iter().copied().chain(COLUMNS.iter().map(|c| c.1)).chain(["comfort_band", "pareto"]) {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
    for (index, ((point, run), &front)) in points.iter().zip(runs).zip(on_front).enumerate() {
        let _ = write!(text, "{index}");
        for value in point.iter().chain(&run.0) {
            let _ = write!(text, ",{value:e}");
        }
        let _ = writeln!(text, ",{},{}", ComfortBands::describe(run.aw_z()), u8::from(front));
    }
    text.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<String> {
        text.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn a_random_road_is_asked_for_by_its_prefix() {
        assert!(asked_for(&words("--vary k=1:2:3 --road iso:C --V 20")));
        assert!(asked_for(&words("--road=iso:h")));
        assert!(!asked_for(&words("--road sinusoidal --vary k=1:2:3")));
        assert!(!asked_for(&words("--road")));
    }

    #[test]
    fn names_and_columns_look_up_the_same_statistic() {
        let s = RoadStatistics([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(
            (s.get("aw_z"), s.get("rms_aw_z"), s.get("p_lift"), s.get("f1")),
            (Some(2.0), Some(2.0), Some(8.0), None)
        );
        assert_eq!(Comfort::Weighted.criteria(&s), (2.0, 7.0));
        assert_eq!(Comfort::Unweighted.criteria(&s), (1.0, 7.0));
    }
}
