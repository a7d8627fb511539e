//! `spectral`'s command line (`cargo xtask spectral`), and what the sweep's `--road iso:C` shares
//! with it: the road class, the FMU's parameter names and the report.

use std::fmt::Write as _;

use fmu_driver::cli::{flag_and_value, print};
use fmu_driver::output::significant;
use halfvehicleroll::fmu::set_parameter;
use halfvehicleroll::model::{Parameters, StateVector};
use halfvehicleroll::variables::Parameter;
use iso2631::ComfortBands;
use roads::iso8608::RoadClass;

use crate::{Band, RandomRoad, Statistics, DEFAULT_Y_SEAT};

pub const USAGE: &str = "usage: spectral --iso-class CLASS --V SPEED [OPTIONS]
  --iso-class CLASS     the ISO 8608 road class, A (very good) to H (very poor)
  --V SPEED             the vehicle's speed, m/s
  --rho R               the right track's coherence with the left is R² (R in [0, 1]; default 0, RoadProfile's
                        iso_rho: independent tracks)
  --band LOW:HIGH       the road's band of spatial frequencies, cycles/m (default 0.011:2.83, ISO 8608's and
                        RoadProfile's), or `white`: the road's rate white at every frequency
  --y-seat Y            the seat's lateral offset from the centre, m, toward the left wheel (default 0.4)
  --set NAME=VALUE      an FMU parameter (m_v, I_vx, m_a, I_ax, k, c, k_t, c_t, d, b, g; may be repeated)
  -h, --help            this text";

pub const DETAILS: &str = "
The stationary r.m.s. of the linear half vehicle (both wheels on the road, no bump stop) on an
ISO 8608 random road under both wheels, computed from its frequency response and the road's
displacement PSD G_d(n) = G_d(0.1)(n/0.1)^-2 over the band, as exact integrals (no simulation):
body acceleration, its ISO 2631-1 weighted values at the centre (Wk), at the seat (Wk) and in roll
(We), body roll, each side's spring deflection and dynamic tyre load, and each wheel's probability
of a negative load, P(F_z < 0) = Phi(-F_s/sigma_Ft) for a Gaussian load. That probability is
where the linear model stops being valid: tyre_lift_off and bump stops are refused.
";

/// What a command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub road: RandomRoad,
    pub parameters: Parameters,
    pub y_seat: f64,
    /// The `--set` assignments as given, for the report.
    pub set: Vec<String>,
}

pub fn parse_class(text: &str) -> Result<RoadClass, String> {
    RoadClass::parse(text).map_err(|e| e.to_string())
}

pub fn parse_number(flag: &str, text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        _ => Err(format!("{flag} {text}: expected a finite number")),
    }
}

pub fn parse_band(text: &str) -> Result<Band, String> {
    if text == "white" {
        return Ok(Band::WhiteUnbounded);
    }
    let (low, high) =
        text.split_once(':').ok_or_else(|| format!("--band {text}: expected LOW:HIGH in cycles/m, or white"))?;
    Ok(Band::Spatial(parse_number("--band", low)?, parse_number("--band", high)?))
}

/// The FMU parameter `name` (from `given`, for messages): one of the model's, not an initial
/// state's (`zv_start`, ...), which stationary statistics do not depend on.
pub fn parameter(given: &str, name: &str) -> Result<Parameter, String> {
    match Parameter::ALL.into_iter().find(|p| p.name() == name) {
        Some(p) if name.ends_with("_start") => {
            Err(format!("{given}: {} is an initial state, which a stationary statistic does not depend on", p.name()))
        }
        Some(Parameter::comfort) => Err(format!(
            "{given}: comfort switches the FMU's time-domain comfort integration; the random road's statistics, \
             a_w among them, are computed in closed form without it"
        )),
        Some(p) => Ok(p),
        None => {
            let names: Vec<&str> = Parameter::ALL.iter().map(|p| p.name()).filter(|n| !n.ends_with("_start")).collect();
            Err(format!("{given}: the FMU has no parameter {name}; its parameters are {}", names.join(", ")))
        }
    }
}

/// Sets `parameter` to `value` (a Boolean: any value but 0 is true, as in the FMU).
pub fn assign(parameters: &mut Parameters, parameter: Parameter, value: f64) {
    set_parameter(parameter, parameters, &mut StateVector::zeros(), value);
}

/// Sets the FMU parameter of a `--set NAME=VALUE` on `parameters`.
pub fn set(parameters: &mut Parameters, assignment: &str) -> Result<(), String> {
    let given = format!("--set {assignment}");
    let (name, text) = assignment
        .split_once('=')
        .map(|(n, v)| (n.trim(), v.trim()))
        .ok_or_else(|| format!("{given}: expected NAME=VALUE, e.g. --set c=4000"))?;
    let parameter = parameter(&given, name)?;
    let value = if parameter.is_boolean() {
        match text {
            "true" | "1" => 1.0,
            "false" | "0" => 0.0,
            _ => return Err(format!("{given}: {name} is a Boolean: give true, false, 1 or 0")),
        }
    } else {
        match text.parse::<f64>() {
            Ok(value) if value.is_finite() => value,
            _ => return Err(format!("{given}: \"{text}\" is not a finite number")),
        }
    };
    assign(parameters, parameter, value);
    Ok(())
}

/// Reads the command line; None: help was asked for (and printed).
pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Option<Options>, String> {
    let (mut class, mut speed) = (None, None);
    let mut options = Options {
        road: RandomRoad::new(RoadClass::A, 1.0),
        parameters: Parameters::default(),
        y_seat: DEFAULT_Y_SEAT,
        set: Vec::new(),
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = flag_and_value(&arg);
        let mut value = |what: &str| {
            inline.clone().or_else(|| args.next()).ok_or_else(|| format!("{flag} needs {what}\n\n{USAGE}"))
        };
        match flag.as_str() {
            "-h" | "--help" => {
                print(&format!("{USAGE}\n{DETAILS}"));
                return Ok(None);
            }
            "--iso-class" => class = Some(parse_class(&value("a class, A to H")?)?),
            "--V" => speed = Some(parse_number("--V", &value("a speed in m/s")?)?),
            "--rho" => options.road.rho = parse_number("--rho", &value("a number in [0, 1]")?)?,
            "--band" => options.road.band = parse_band(&value("LOW:HIGH")?)?,
            "--y-seat" => options.y_seat = parse_number("--y-seat", &value("an offset in m")?)?,
            "--set" => {
                let assignment = value("NAME=VALUE")?;
                set(&mut options.parameters, &assignment)?;
                options.set.push(assignment);
            }
            _ => return Err(format!("unknown option {arg}\n\n{USAGE}")),
        }
    }
    options.road.class = class.ok_or_else(|| format!("which road? give --iso-class CLASS (A to H)\n\n{USAGE}"))?;
    options.road.speed = speed.ok_or_else(|| format!("how fast? give --V SPEED in m/s\n\n{USAGE}"))?;
    Ok(Some(options))
}

/// The table `spectral` prints.
pub fn report(options: &Options, stats: &Statistics) -> String {
    let road = &options.road;
    let band = match road.band {
        Band::Spatial(low, high) => format!(
            "band {low}–{high} cycles/m ({}–{} Hz)",
            significant(low * road.speed),
            significant(high * road.speed)
        ),
        Band::WhiteUnbounded => "rate white at every frequency".into(),
    };
    let mut text = format!(
        "ISO 8608 class {} road at V = {} m/s, rho = {}, {band}; linear model",
        road.class, road.speed, road.rho
    );
    if !options.set.is_empty() {
        text += &format!(", set: {}", options.set.join(", "));
    }
    let y = options.y_seat;
    let rows = [
        ("z̈_v, body acceleration".to_string(), "m/s²", stats.zv_ddot),
        ("aw_z = Wk(z̈_v)".into(), "m/s²", stats.aw_z),
        (format!("aw_seat = Wk(z̈_v + y_seat·θ̈_v), y_seat = {y} m"), "m/s²", stats.aw_seat),
        ("aw_roll = We(θ̈_v)".into(), "rad/s²", stats.aw_roll),
        ("θ_v, body roll".into(), "rad", stats.theta_v),
        ("δ_l, spring deflection left".into(), "m", stats.spring_deflection[0]),
        ("δ_r, spring deflection right".into(), "m", stats.spring_deflection[1]),
        ("F_t,l, dynamic tyre load left".into(), "N", stats.tyre_force[0]),
        ("F_t,r, dynamic tyre load right".into(), "N", stats.tyre_force[1]),
    ];
    text += "\n\n| quantity | unit | r.m.s. |\n|---|---|---:|\n";
    for (quantity, unit, value) in rows {
        let _ = writeln!(text, "| {quantity} | {unit} | {} |", significant(value));
    }
    let static_load = options.parameters.static_tyre_load();
    text += "\n| wheel | static load F_s | P(F_z < 0) = Φ(−F_s/σ_Ft) |\n|---|---:|---:|\n";
    for (side, p) in ["left", "right"].iter().zip(stats.lift_off) {
        let _ = writeln!(text, "| {side} | {static_load:.0} N | {} |", significant(p));
    }
    let _ = writeln!(
        text,
        "\nISO 2631-1 comfort (Annex C.2.3) of aw_z = {} m/s²: {}",
        significant(stats.aw_z),
        ComfortBands::describe(stats.aw_z)
    );
    text
}
