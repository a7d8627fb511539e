//! RoadProfile's generated variables mapped onto the road: where each parameter lives in the
//! settings (one table, from which a reading and a writing accessor are made) and which profile
//! and quantity each output is. Exhaustive matches without wildcards, so a variable added to the
//! XML and not mapped here is a compile error.

use roads::{Profile, RoadSample};

use crate::model::road::RoadSettings;
use crate::variables::{Output, Parameter};

/// Where a parameter lives in the settings, to be written.
pub enum Slot<'a> {
    Real(&'a mut f64),
    Integer(&'a mut i32),
}

/// A parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setting {
    Real(f64),
    Integer(i32),
}

impl Setting {
    /// As a number: Integers are exact in an f64.
    pub fn as_f64(self) -> f64 {
        match self {
            Self::Real(value) => value,
            Self::Integer(value) => f64::from(value),
        }
    }
}

macro_rules! setting_places {
    ($($parameter:ident => $kind:ident($field:ident),)*) => {
        /// Where to write `parameter`.
        pub fn slot(parameter: Parameter, settings: &mut RoadSettings) -> Slot<'_> {
            match parameter {
                $(Parameter::$parameter => Slot::$kind(&mut settings.$field),)*
            }
        }

        /// The value of `parameter`.
        pub fn setting(parameter: Parameter, settings: &RoadSettings) -> Setting {
            match parameter {
                $(Parameter::$parameter => Setting::$kind(settings.$field),)*
            }
        }
    };
}

setting_places! {
    road => Integer(road),
    V => Real(speed),
    sinusoid_h => Real(sinusoid_h),
    sinusoid_lambda => Real(sinusoid_lambda),
    obstacle_h => Real(obstacle_h),
    obstacle_L => Real(obstacle_l),
    obstacle_t1 => Real(obstacle_t1),
    bumps_h => Real(bumps_h),
    bumps_L => Real(bumps_l),
    bumps_t1 => Real(bumps_t1),
    iso_class => Integer(iso_class),
    iso_seed => Integer(iso_seed),
    iso_rho => Real(iso_rho),
    iso_fade_in => Real(iso_fade_in),
}

/// Which profile an output is taken from: the road under its wheel.
pub fn output_profile(output: Output, sample: &RoadSample) -> Profile {
    match output {
        Output::z0l | Output::dz0l => sample.left,
        Output::z0r | Output::dz0r => sample.right,
    }
}

/// An output's value, and its time derivative, from the road's profile under its wheel.
pub fn output_value(output: Output, profile: &Profile) -> (f64, f64) {
    match output {
        Output::z0l | Output::z0r => (profile.height, profile.rate),
        Output::dz0l | Output::dz0r => (profile.rate, profile.acceleration),
    }
}
