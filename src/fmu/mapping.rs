//! HalfVehicleRoll's generated variables mapped onto the model: which input channel each input
//! drives, which signal each output is and how it is shaped, where each parameter lives, and the
//! compile-time tables `fmi2GetReal` reads through. Exhaustive matches without wildcards, so a
//! variable added to the XML and not mapped here is a compile error.

use crate::model::{
    ComfortQuantity, InputChannel, Parameters, Side, Signal, State, StateVector, COMFORT_STATES, STATES,
};
use crate::variables::{
    Input, Local, Output, Parameter, Variable, CONTINUOUS_STATES, MAX_VALUE_REFERENCE, STATE_DERIVATIVES,
};

/// How an output is made from its linear signal: as it is, or its magnitude (the study's f1–f4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Signed,
    Magnitude,
}

impl Shape {
    pub fn value(self, signal: f64) -> f64 {
        match self {
            Self::Signed => signal,
            Self::Magnitude => signal.abs(),
        }
    }

    /// The rate (or directional derivative) of the output from that of its signal: |s|' = sign(s)·s',
    /// and at s = 0 the one-sided derivative in the direction of travel, |s'|.
    pub fn rate(self, signal: f64, signal_rate: f64) -> f64 {
        match self {
            Self::Signed => signal_rate,
            Self::Magnitude if signal == 0.0 => signal_rate.abs(),
            Self::Magnitude => signal.signum() * signal_rate,
        }
    }
}

/// What each output is made from: an affine signal of the model, shaped; the load transfer ratio,
/// a quotient of two signals; a wheel's contact, a Boolean; or an ISO 2631-1 comfort quantity,
/// which depends on the trajectory so far, not on the present state and inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputSource {
    Signal(Signal, Shape),
    LoadTransfer,
    Contact(Side),
    Comfort(ComfortQuantity),
}

/// Which signal each output is, and how it is shaped from it.
pub const fn output_source(output: Output) -> OutputSource {
    use OutputSource::Signal as S;
    use Shape::{Magnitude, Signed};
    match output {
        Output::zv => S(Signal::Zv, Signed),
        Output::zv_dot => S(Signal::ZvDot, Signed),
        Output::zv_ddot => S(Signal::ZvDdot, Signed),
        Output::theta_v => S(Signal::ThetaV, Signed),
        Output::theta_v_dot => S(Signal::ThetaVDot, Signed),
        Output::theta_v_ddot => S(Signal::ThetaVDdot, Signed),
        Output::za => S(Signal::Za, Signed),
        Output::za_dot => S(Signal::ZaDot, Signed),
        Output::za_ddot => S(Signal::ZaDdot, Signed),
        Output::theta_a => S(Signal::ThetaA, Signed),
        Output::theta_a_dot => S(Signal::ThetaADot, Signed),
        Output::theta_a_ddot => S(Signal::ThetaADdot, Signed),
        Output::f1 => S(Signal::ZvDdot, Magnitude),
        Output::f2l => S(Signal::AxleOverRoadLeft, Magnitude),
        Output::f2r => S(Signal::AxleOverRoadRight, Magnitude),
        Output::f3 => S(Signal::BodyOverAxle, Magnitude),
        Output::f4 => S(Signal::ThetaV, Magnitude),
        Output::spring_defl_l => S(Signal::SpringDeflectionLeft, Signed),
        Output::spring_defl_r => S(Signal::SpringDeflectionRight, Signed),
        Output::Fs_l => S(Signal::SuspensionForceLeft, Signed),
        Output::Fs_r => S(Signal::SuspensionForceRight, Signed),
        Output::Ft_l => S(Signal::TyreForceLeft, Signed),
        Output::Ft_r => S(Signal::TyreForceRight, Signed),
        Output::Fz_l => S(Signal::TyreLoadLeft, Signed),
        Output::Fz_r => S(Signal::TyreLoadRight, Signed),
        Output::LTR => OutputSource::LoadTransfer,
        Output::Fstop_l => S(Signal::StopForceLeft, Signed),
        Output::Fstop_r => S(Signal::StopForceRight, Signed),
        Output::contact_l => OutputSource::Contact(Side::Left),
        Output::contact_r => OutputSource::Contact(Side::Right),
        Output::aw_z => OutputSource::Comfort(ComfortQuantity::AwZ),
        Output::aw_seat => OutputSource::Comfort(ComfortQuantity::AwSeat),
        Output::aw_roll => OutputSource::Comfort(ComfortQuantity::AwRoll),
        Output::aw_z_rms => OutputSource::Comfort(ComfortQuantity::AwZRms),
        Output::aw_seat_rms => OutputSource::Comfort(ComfortQuantity::AwSeatRms),
        Output::aw_roll_rms => OutputSource::Comfort(ComfortQuantity::AwRollRms),
        Output::aw_z_running_rms => OutputSource::Comfort(ComfortQuantity::AwZRunningRms),
        Output::aw_z_mtvv => OutputSource::Comfort(ComfortQuantity::AwZMtvv),
        Output::vdv_z => OutputSource::Comfort(ComfortQuantity::VdvZ),
    }
}

/// The state an output is, if it is one (signed, not a magnitude).
pub const fn output_state(output: Output) -> Option<State> {
    match output_source(output) {
        OutputSource::Signal(signal, Shape::Signed) => signal.as_state(),
        _ => None,
    }
}

/// What a local is: Model Exchange's comfort state `i` (in [`crate::model::ComfortVector`]'s order)
/// or its derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LocalRole {
    ComfortState(usize),
    ComfortDerivative(usize),
}

/// A local's place after the vehicle's states in ModelStructure/Derivatives (the compile-time check
/// below makes every local one).
pub const fn local_role(local: Local) -> LocalRole {
    const fn is(v: Variable, local: Local) -> bool {
        matches!(v, Variable::Local(l) if l as usize == local as usize)
    }
    let mut i = STATES;
    while i < CONTINUOUS_STATES.len() {
        if is(CONTINUOUS_STATES[i], local) {
            return LocalRole::ComfortState(i - STATES);
        }
        if is(STATE_DERIVATIVES[i], local) {
            return LocalRole::ComfortDerivative(i - STATES);
        }
        i += 1;
    }
    panic!("a local that is neither a comfort state nor its derivative")
}

/// Model Exchange's state vector is the model's, then comfort's: ModelStructure/Derivatives must
/// list the vehicle's states in the order of [`State`], each with its time derivative (the
/// velocities, then the accelerations), then the comfort states (locals), or the build fails here.
const _: () = {
    assert!(CONTINUOUS_STATES.len() == STATES + COMFORT_STATES && STATE_DERIVATIVES.len() == CONTINUOUS_STATES.len());
    let mut i = 0;
    while i < STATES {
        let Variable::Output(state) = CONTINUOUS_STATES[i] else { panic!("a vehicle state is an output") };
        assert!(matches!(output_state(state), Some(s) if s as usize == i));
        let is_derivative = match STATE_DERIVATIVES[i] {
            Variable::Output(output) => match output_source(output) {
                OutputSource::Signal(derivative, Shape::Signed) if i < STATES / 2 => {
                    matches!(derivative.as_state(), Some(s) if s as usize == i + STATES / 2)
                }
                OutputSource::Signal(derivative, Shape::Signed) => {
                    matches!(derivative.as_acceleration(), Some(a) if a == i - STATES / 2)
                }
                _ => false,
            },
            _ => false,
        };
        assert!(is_derivative);
        i += 1;
    }
};

/// Where `fmi2GetReal` finds a variable's value: the mappings above, resolved at compile time into a
/// table indexed by value reference, so that a read on the master's hot path is one load and one
/// branch.
#[derive(Clone, Copy, Debug)]
pub enum ValueSource {
    Input(usize),
    State(usize, Shape),
    Acceleration(usize, Shape),
    Signal(Signal, Shape),
    LoadTransfer,
    Comfort(ComfortQuantity),
    Local(LocalRole),
    Parameter(Parameter),
    /// A Boolean variable: `fmi2GetBoolean`'s, not `fmi2GetReal`'s.
    Boolean(Variable),
}

const fn value_source(variable: Variable) -> ValueSource {
    match variable {
        Variable::Input(input) => ValueSource::Input(input_channel(input) as usize),
        Variable::Output(output) => match output_source(output) {
            OutputSource::Signal(signal, shape) => match (signal.as_state(), signal.as_acceleration()) {
                (Some(state), _) => ValueSource::State(state as usize, shape),
                (None, Some(i)) => ValueSource::Acceleration(i, shape),
                (None, None) => ValueSource::Signal(signal, shape),
            },
            OutputSource::LoadTransfer => ValueSource::LoadTransfer,
            OutputSource::Contact(_) => ValueSource::Boolean(variable),
            OutputSource::Comfort(quantity) => ValueSource::Comfort(quantity),
        },
        Variable::Parameter(parameter) if parameter.is_boolean() => ValueSource::Boolean(variable),
        Variable::Parameter(parameter) => ValueSource::Parameter(parameter),
        Variable::Local(local) => ValueSource::Local(local_role(local)),
    }
}

pub const VALUE_SOURCES: [Option<ValueSource>; MAX_VALUE_REFERENCE as usize + 1] = {
    let mut table = [None; MAX_VALUE_REFERENCE as usize + 1];
    let mut vr = 0;
    while vr < table.len() {
        if let Some(variable) = Variable::from_value_reference(vr as u32) {
            table[vr] = Some(value_source(variable));
        }
        vr += 1;
    }
    table
};

/// The states, then the four accelerations: what `HalfVehicleFmu::read_motion` reads from.
pub const MOTION_SLOTS: usize = STATES + 4;
/// [`MOTION_SLOT`]'s entry for a value reference that is not a signed state or acceleration.
pub const NOT_MOTION: u8 = u8::MAX;

/// For `fmi2GetReal`'s fast path: each signed state output's place in the state vector, each signed
/// acceleration's STATES + its place in [`HalfVehicle::accelerations`], by value reference.
pub const MOTION_SLOT: [u8; MAX_VALUE_REFERENCE as usize + 1] = {
    let mut table = [NOT_MOTION; MAX_VALUE_REFERENCE as usize + 1];
    let mut vr = 0;
    while vr < table.len() {
        table[vr] = match VALUE_SOURCES[vr] {
            Some(ValueSource::State(i, Shape::Signed)) => i as u8,
            Some(ValueSource::Acceleration(i, Shape::Signed)) => (STATES + i) as u8,
            _ => NOT_MOTION,
        };
        vr += 1;
    }
    table
};

/// Where each FMU input goes in the model's input vector.
pub const fn input_channel(input: Input) -> InputChannel {
    match input {
        Input::z0l => InputChannel::RoadLeft,
        Input::z0r => InputChannel::RoadRight,
        Input::dz0l => InputChannel::RoadRateLeft,
        Input::dz0r => InputChannel::RoadRateRight,
        Input::Fa_l => InputChannel::ActuatorLeft,
        Input::Fa_r => InputChannel::ActuatorRight,
    }
}

/// Where each FMU parameter lives, in the model's parameters or in the initial state: one table,
/// from which a reading and a writing accessor are made. A Boolean reads as 1 or 0, and any value
/// but 0 writes true.
macro_rules! parameter_places {
    ($($parameter:ident => ($kind:ident $root:ident $($place:tt)+),)*) => {
        /// The value of `parameter`.
        pub fn parameter_value(parameter: Parameter, parameters: &Parameters, initial: &StateVector) -> f64 {
            match parameter {
                $(Parameter::$parameter => as_number!($kind, place!(parameters, initial, $root $($place)+)),)*
            }
        }

        /// Writes `value` to `parameter`.
        pub fn set_parameter(parameter: Parameter, parameters: &mut Parameters, initial: &mut StateVector, value: f64) {
            match parameter {
                $(Parameter::$parameter => place!(parameters, initial, $root $($place)+) = from_number!($kind, value),)*
            }
        }
    };
}

/// A place of `parameter_places!`, named by its root (`parameters` or `initial`).
macro_rules! place {
    ($parameters:ident, $initial:ident, parameters $($place:tt)+) => { $parameters $($place)+ };
    ($parameters:ident, $initial:ident, initial $($place:tt)+) => { $initial $($place)+ };
}

macro_rules! as_number {
    (real, $place:expr) => {
        $place
    };
    (boolean, $place:expr) => {
        f64::from(u8::from($place))
    };
}

macro_rules! from_number {
    (real, $value:expr) => {
        $value
    };
    (boolean, $value:expr) => {
        $value != 0.0
    };
}

parameter_places! {
    m_v => (real parameters.m_v),
    I_vx => (real parameters.i_vx),
    m_a => (real parameters.m_a),
    I_ax => (real parameters.i_ax),
    k => (real parameters.k),
    c => (real parameters.c),
    k_t => (real parameters.k_t),
    c_t => (real parameters.c_t),
    d => (real parameters.d),
    b => (real parameters.b),
    g => (real parameters.g),
    k_stop => (real parameters.k_stop),
    clearance_jounce => (real parameters.clearance_jounce),
    clearance_rebound => (real parameters.clearance_rebound),
    tyre_lift_off => (boolean parameters.tyre_lift_off),
    y_seat => (real parameters.y_seat),
    comfort => (boolean parameters.comfort),
    zv_start => (real initial[State::Zv as usize]),
    theta_v_start => (real initial[State::ThetaV as usize]),
    za_start => (real initial[State::Za as usize]),
    theta_a_start => (real initial[State::ThetaA as usize]),
    zv_dot_start => (real initial[State::ZvDot as usize]),
    theta_v_dot_start => (real initial[State::ThetaVDot as usize]),
    za_dot_start => (real initial[State::ZaDot as usize]),
    theta_a_dot_start => (real initial[State::ThetaADot as usize]),
}
