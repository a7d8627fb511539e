//! Skyhook's generated variables mapped onto the law: exhaustive matches without wildcards, so a
//! variable added to the XML and not mapped here is a compile error.

use crate::model::{BodyRates, Forces, Skyhook};
use crate::variables::{Input, Output, Parameter};

/// Where an input goes in the body's rates.
pub fn input_slot(input: Input, body: &mut BodyRates) -> &mut f64 {
    match input {
        Input::zv_dot => &mut body.zv_dot,
        Input::theta_v_dot => &mut body.theta_v_dot,
    }
}

/// An input's value.
pub fn input_value(input: Input, body: &BodyRates) -> f64 {
    match input {
        Input::zv_dot => body.zv_dot,
        Input::theta_v_dot => body.theta_v_dot,
    }
}

/// Where a parameter lives in the law.
pub fn parameter_slot(parameter: Parameter, law: &mut Skyhook) -> &mut f64 {
    match parameter {
        Parameter::c_sky => &mut law.c_sky,
        Parameter::d => &mut law.d,
        Parameter::F_max => &mut law.f_max,
    }
}

/// A parameter's value.
pub fn parameter_value(parameter: Parameter, law: &Skyhook) -> f64 {
    match parameter {
        Parameter::c_sky => law.c_sky,
        Parameter::d => law.d,
        Parameter::F_max => law.f_max,
    }
}

/// Which force an output is.
pub fn output_value(output: Output, forces: &Forces) -> f64 {
    match output {
        Output::Fa_l => forces.left,
        Output::Fa_r => forces.right,
    }
}
