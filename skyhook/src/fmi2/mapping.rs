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

/// An input's value: read through [`input_slot`] of a copy, so that the match is written once.
pub fn input_value(input: Input, body: &BodyRates) -> f64 {
    *input_slot(input, &mut { *body })
}

/// Where a parameter lives in the law.
pub fn parameter_slot(parameter: Parameter, law: &mut Skyhook) -> &mut f64 {
    match parameter {
        Parameter::c_sky => &mut law.c_sky,
        Parameter::d => &mut law.d,
        Parameter::F_max => &mut law.f_max,
    }
}

/// A parameter's value, through [`parameter_slot`] of a copy.
pub fn parameter_value(parameter: Parameter, law: &Skyhook) -> f64 {
    *parameter_slot(parameter, &mut { *law })
}

/// Which force an output is.
pub fn output_value(output: Output, forces: &Forces) -> f64 {
    match output {
        Output::Fa_l => forces.left,
        Output::Fa_r => forces.right,
    }
}
