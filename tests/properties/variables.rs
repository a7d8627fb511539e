//! The vehicle FMU's variables as its model description declares them, and the README's rules
//! for its parameters: what the oracle knows of the FMU beyond the standard.

use halfvehicleroll::model::{HalfVehicle, Parameters};
use halfvehicleroll::variables::{Input, Output, Parameter};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Input,
    Output,
    Parameter(usize),
    /// A Boolean output (contact_l, contact_r): fmi2GetBoolean's, not a Real.
    BooleanOutput,
    /// A Boolean parameter (tyre_lift_off), by its index in Parameter::ALL.
    BooleanParameter(usize),
    Unknown,
}

pub fn kind(vr: u32) -> Kind {
    if Input::ALL.iter().any(|v| v.value_reference() == vr) {
        Kind::Input
    } else if let Some(output) = Output::ALL.iter().find(|v| v.value_reference() == vr) {
        if output.is_boolean() {
            Kind::BooleanOutput
        } else {
            Kind::Output
        }
    } else if let Some(i) = Parameter::ALL.iter().position(|p| p.value_reference() == vr) {
        if Parameter::ALL[i].is_boolean() {
            Kind::BooleanParameter(i)
        } else {
            Kind::Parameter(i)
        }
    } else {
        Kind::Unknown
    }
}

/// The outputs that are states: allowed as knowns of fmi2GetDirectionalDerivative.
pub fn is_state_output(vr: u32) -> bool {
    use Output::*;
    [zv, zv_dot, theta_v, theta_v_dot, za, za_dot, theta_a, theta_a_dot].iter().any(|o| o.value_reference() == vr)
}

/// README: masses, inertias, stiffnesses, d and b must be > 0, dampings, g, k_stop and the
/// clearances >= 0, |y_seat| <= 10 m; the initial state may be any finite value (and a Boolean
/// either value).
pub fn parameters_valid(values: &[f64; Parameter::COUNT]) -> bool {
    let each_valid = Parameter::ALL.iter().zip(values).all(|(p, &v)| match p.name() {
        "c" | "c_t" | "g" | "k_stop" | "clearance_jounce" | "clearance_rebound" => v >= 0.0,
        "tyre_lift_off" => true,
        "y_seat" => v.abs() <= 10.0,
        name if name.ends_with("_start") => true,
        _ => v > 0.0,
    });
    // Valid one by one, a set is still refused when it makes the system's rates absurd (beyond
    // model::MAX_RATE); the model's own check is the oracle for that rule.
    each_valid && HalfVehicle::check(&model_parameters(values)).is_ok()
}

/// The model's parameters among the FMU's (which also hold the initial state).
pub fn model_parameters(values: &[f64; Parameter::COUNT]) -> Parameters {
    let value = |name: &str| Parameter::ALL.iter().position(|p| p.name() == name).map_or(f64::NAN, |i| values[i]);
    Parameters {
        m_v: value("m_v"),
        i_vx: value("I_vx"),
        m_a: value("m_a"),
        i_ax: value("I_ax"),
        k: value("k"),
        c: value("c"),
        k_t: value("k_t"),
        c_t: value("c_t"),
        d: value("d"),
        b: value("b"),
        g: value("g"),
        k_stop: value("k_stop"),
        clearance_jounce: value("clearance_jounce"),
        clearance_rebound: value("clearance_rebound"),
        tyre_lift_off: value("tyre_lift_off") != 0.0,
        y_seat: value("y_seat"),
        comfort: value("comfort") != 0.0,
    }
}

/// The longest step the FMU takes with these parameters (model::MAX_STIFFNESS_TIMES_STEP over the
/// fastest rate, or 10⁶ panels of the comfort quadrature), from the model as the oracle.
pub fn longest_step(values: &[f64; Parameter::COUNT]) -> f64 {
    HalfVehicle::check(&model_parameters(values)).unwrap_or(f64::INFINITY)
}

/// Values this FMU accepts but that drive its state out of the finite numbers (see the ignored
/// tests at the end): kept apart so that the main property checks everything else.
pub fn extreme_parameter(p: Parameter, v: f64) -> bool {
    if p.name().ends_with("_start") {
        v.abs() > 1e6
    } else {
        v != 0.0 && !(1e-3..=1e9).contains(&v.abs())
    }
}

pub fn extreme_input(v: f64) -> bool {
    v.abs() > 1e6
}
