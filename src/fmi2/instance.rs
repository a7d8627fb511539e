//! One FMU instance: the FMI state machine, the variables, the inputs and the model behind them.
//! Safe Rust: the exports hand it checked slices and strings, and it answers with `Result`.

use crate::model::{self, HalfVehicle, InputVector, Parameters, Signal, StateVector};
use crate::variables::{Input, Output, Parameter, Variable};

use super::logger::{Category, Logger, Status};
use super::state_machine::{Call, Phase};

/// Why a call failed; the exports log it and return `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError(pub String);

pub type CallResult<T = ()> = Result<T, CallError>;

macro_rules! fail {
    ($($arg:tt)*) => {
        return Err(CallError(format!($($arg)*)))
    };
}

/// Relative tolerance on a master's `currentCommunicationPoint`: rounding in a master's time
/// arithmetic must not fail a run, a step from the wrong time must.
const TIME_TOLERANCE: f64 = 1e-9;

/// An experiment's time frame, from `fmi2SetupExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Experiment {
    start_time: f64,
    stop_time: Option<f64>,
}

/// Everything `fmi2SetReal` can change, so that a call is applied all at once or not at all.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Settable {
    inputs: InputVector,
    parameters: Parameters,
    initial_state: StateVector,
}

pub struct Instance {
    logger: Logger,
    phase: Phase,
    /// The worst status reported during the current call.
    status: Status,
    experiment: Experiment,
    time: f64,
    inputs: InputVector,
    initial_state: StateVector,
    model: HalfVehicle,
}

impl Instance {
    pub fn new(logger: Logger) -> CallResult<Self> {
        let defaults = Self::defaults()?;
        Ok(Self {
            logger,
            phase: Phase::Instantiated,
            status: Status::Ok,
            experiment: Experiment { start_time: 0.0, stop_time: None },
            time: 0.0,
            inputs: defaults.inputs,
            initial_state: defaults.initial_state,
            model: HalfVehicle::new(defaults.parameters).map_err(|e| CallError(format!("start values: {e}")))?,
        })
    }

    /// The start values of modelDescription.xml.
    fn defaults() -> CallResult<Settable> {
        let mut values = Settable {
            inputs: InputVector::zeros(),
            parameters: Parameters::default(),
            initial_state: StateVector::zeros(),
        };
        for input in Input::ALL {
            values.inputs[model_input(input) as usize] = input.start();
        }
        for parameter in Parameter::ALL {
            *slot(parameter, &mut values.parameters, &mut values.initial_state) = parameter.start();
        }
        values.parameters.validate().map_err(|e| CallError(format!("start values: {e}")))?;
        Ok(values)
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Starts a call: checks that it is legal now and resets the call's status.
    pub fn begin(&mut self, call: Call) -> CallResult {
        self.status = Status::Ok;
        if !call.is_allowed_in(self.phase) {
            fail!("illegal call sequence: not allowed in state {}", self.phase.name());
        }
        Ok(())
    }

    /// Ends a call: the worst status it reported, or `fmi2Error` (and the error state) if it failed.
    pub fn finish(&mut self, call: Call, result: CallResult) -> Status {
        match result {
            Ok(()) => self.status,
            Err(CallError(message)) => {
                self.logger.log(Status::Error, Category::StatusError, &format!("{}: {message}", call.name()));
                self.phase = Phase::Error;
                Status::Error
            }
        }
    }

    /// Reports a warning or discard: the call goes on, and returns at least this status.
    pub fn report(&mut self, status: Status, message: &str) {
        self.status = self.status.max(status);
        self.logger.log(status, Category::StatusWarning, message);
    }

    /// Logs a call with its arguments when `logCalls` is on; the text is built only then.
    pub fn trace(&self, text: impl FnOnce() -> String) {
        if self.logger.is_enabled(Category::Calls) {
            self.logger.log(Status::Ok, Category::Calls, &text());
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) {
        let unknown = self.logger.set_debug_logging(on, categories);
        if !unknown.is_empty() {
            self.report(Status::Warning, &format!("fmi2SetDebugLogging: unknown log categories {unknown:?} ignored"));
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        if !start_time.is_finite() {
            fail!("startTime = {start_time} is not finite");
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                fail!("stopTime = {stop} must be finite and >= startTime = {start_time}");
            }
        }
        self.experiment = Experiment { start_time, stop_time };
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) {
        self.time = self.experiment.start_time;
        self.phase = Phase::InitializationMode;
    }

    pub fn exit_initialization_mode(&mut self) {
        self.phase = Phase::StepComplete;
    }

    pub fn terminate(&mut self) {
        self.phase = Phase::Terminated;
    }

    /// Back to the just-instantiated state with the start values; debug-logging settings stay.
    pub fn reset(&mut self) -> CallResult {
        let logger = std::mem::replace(&mut self.logger, Logger::new(None, std::ptr::null_mut(), "", false));
        *self = Self::new(logger)?;
        Ok(())
    }

    pub fn get_real(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match resolve(vr)? {
                Variable::Input(input) => self.inputs[model_input(input) as usize],
                Variable::Output(output) => self.output(output),
                Variable::Parameter(parameter) => {
                    let (mut parameters, mut initial_state) = (*self.model.parameters(), self.initial_state);
                    *slot(parameter, &mut parameters, &mut initial_state)
                }
            };
        }
        Ok(())
    }

    /// Applies all values or, if any is refused, none.
    pub fn set_real(&mut self, references: &[u32], values: &[f64]) -> CallResult {
        let mut next =
            Settable { inputs: self.inputs, parameters: *self.model.parameters(), initial_state: self.initial_state };
        for (&vr, &value) in references.iter().zip(values) {
            let variable = resolve(vr)?;
            if !value.is_finite() {
                fail!("{} = {value} is not a finite number (value reference {vr})", variable.name());
            }
            match variable {
                Variable::Input(input) => next.inputs[model_input(input) as usize] = value,
                Variable::Output(output) => fail!("{} is an output: it cannot be set", output.name()),
                Variable::Parameter(parameter) => {
                    if self.phase == Phase::StepComplete && !parameter.is_tunable() {
                        fail!(
                            "{} is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                            parameter.name()
                        );
                    }
                    *slot(parameter, &mut next.parameters, &mut next.initial_state) = value;
                }
            }
        }
        self.model.set_parameters(next.parameters).map_err(|e| CallError(e.to_string()))?;
        self.inputs = next.inputs;
        if self.phase != Phase::StepComplete && next.initial_state != self.initial_state {
            self.initial_state = next.initial_state;
            self.model.set_state(next.initial_state);
        }
        Ok(())
    }

    /// Any value reference given to the Integer, Boolean or String functions: the FMU has none.
    pub fn no_variables_of_type(&self, type_name: &str, references: &[u32]) -> CallResult {
        match references.first() {
            None => Ok(()),
            Some(vr) => fail!("value reference {vr} is not a {type_name} variable: this FMU has only Real variables"),
        }
    }

    pub fn do_step(&mut self, current_communication_point: f64, step_size: f64) -> CallResult {
        let t = current_communication_point;
        if !(step_size.is_finite() && step_size > 0.0) {
            fail!("communicationStepSize = {step_size} must be finite and > 0");
        }
        let tolerance = TIME_TOLERANCE * self.time.abs().max(step_size).max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            fail!("currentCommunicationPoint = {t} but the FMU is at time {}: steps must follow each other", self.time);
        }
        let end = t + step_size;
        if let Some(stop) = self.experiment.stop_time {
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                fail!("a step to {end} passes the stopTime {stop} given to fmi2SetupExperiment");
            }
        }
        self.model.step(step_size, &self.inputs, &InputVector::zeros()).map_err(|e| CallError(e.to_string()))?;
        self.time = end;
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    fn output(&self, output: Output) -> f64 {
        let signal = |s: Signal| self.model.signal(s, &self.inputs);
        match output {
            Output::zv => signal(Signal::Zv),
            Output::zv_dot => signal(Signal::ZvDot),
            Output::zv_ddot => signal(Signal::ZvDdot),
            Output::theta_v => signal(Signal::ThetaV),
            Output::theta_v_dot => signal(Signal::ThetaVDot),
            Output::theta_v_ddot => signal(Signal::ThetaVDdot),
            Output::za => signal(Signal::Za),
            Output::za_dot => signal(Signal::ZaDot),
            Output::za_ddot => signal(Signal::ZaDdot),
            Output::theta_a => signal(Signal::ThetaA),
            Output::theta_a_dot => signal(Signal::ThetaADot),
            Output::theta_a_ddot => signal(Signal::ThetaADdot),
            Output::f1 => signal(Signal::ZvDdot).abs(),
            Output::f2l => signal(Signal::AxleOverRoadLeft).abs(),
            Output::f2r => signal(Signal::AxleOverRoadRight).abs(),
            Output::f3 => signal(Signal::BodyOverAxle).abs(),
            Output::f4 => signal(Signal::ThetaV).abs(),
            Output::spring_defl_l => signal(Signal::SpringDeflectionLeft),
            Output::spring_defl_r => signal(Signal::SpringDeflectionRight),
            Output::Fs_l => signal(Signal::SuspensionForceLeft),
            Output::Fs_r => signal(Signal::SuspensionForceRight),
            Output::Ft_l => signal(Signal::TyreForceLeft),
            Output::Ft_r => signal(Signal::TyreForceRight),
        }
    }
}

fn resolve(vr: u32) -> CallResult<Variable> {
    Variable::from_value_reference(vr).ok_or_else(|| CallError(format!("unknown value reference {vr}")))
}

/// Where each FMU input goes in the model's input vector.
fn model_input(input: Input) -> model::Input {
    match input {
        Input::z0l => model::Input::RoadLeft,
        Input::z0r => model::Input::RoadRight,
        Input::dz0l => model::Input::RoadRateLeft,
        Input::dz0r => model::Input::RoadRateRight,
        Input::Fa_l => model::Input::ActuatorLeft,
        Input::Fa_r => model::Input::ActuatorRight,
    }
}

/// Where each FMU parameter lives: in the model's parameters or in the initial state.
fn slot<'a>(parameter: Parameter, parameters: &'a mut Parameters, initial: &'a mut StateVector) -> &'a mut f64 {
    use model::State;
    match parameter {
        Parameter::m_v => &mut parameters.m_v,
        Parameter::I_vx => &mut parameters.i_vx,
        Parameter::m_a => &mut parameters.m_a,
        Parameter::I_ax => &mut parameters.i_ax,
        Parameter::k => &mut parameters.k,
        Parameter::c => &mut parameters.c,
        Parameter::k_t => &mut parameters.k_t,
        Parameter::c_t => &mut parameters.c_t,
        Parameter::d => &mut parameters.d,
        Parameter::b => &mut parameters.b,
        Parameter::zv_start => &mut initial[State::Zv as usize],
        Parameter::theta_v_start => &mut initial[State::ThetaV as usize],
        Parameter::za_start => &mut initial[State::Za as usize],
        Parameter::theta_a_start => &mut initial[State::ThetaA as usize],
        Parameter::zv_dot_start => &mut initial[State::ZvDot as usize],
        Parameter::theta_v_dot_start => &mut initial[State::ThetaVDot as usize],
        Parameter::za_dot_start => &mut initial[State::ZaDot as usize],
        Parameter::theta_a_dot_start => &mut initial[State::ThetaADot as usize],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn instance() -> Instance {
        Instance::new(Logger::new(None, std::ptr::null_mut(), "test", false)).unwrap()
    }

    #[test]
    fn start_values_in_the_xml_are_the_models_defaults() {
        assert_eq!(Instance::defaults().unwrap().parameters, Parameters::default());
    }

    /// ModelStructure/Outputs is true: an output depends directly on exactly the inputs whose D
    /// entries are non-zero (with every parameter non-zero, so no dependency hides behind a zero).
    #[test]
    fn declared_direct_dependencies_are_the_feedthrough_of_the_model() {
        let mut fmu = instance();
        let damped = Parameters { c_t: 300.0, ..Parameters::default() };
        fmu.model.set_parameters(damped).unwrap();
        fmu.model.set_state(StateVector::from_column_slice(&[0.01, -0.02, 0.03, 0.01, 0.1, 0.2, -0.3, 0.4]));
        for output in Output::ALL {
            let base = fmu.output(output);
            let mut found = Vec::new();
            for input in Input::ALL {
                let i = model_input(input) as usize;
                let saved = fmu.inputs[i];
                fmu.inputs[i] += 1e-3;
                if fmu.output(output) != base {
                    found.push(input);
                }
                fmu.inputs[i] = saved;
            }
            assert_eq!(found, output.direct_inputs(), "{}", output.name());
        }
    }

    #[test]
    fn a_refused_set_changes_nothing() {
        let mut fmu = instance();
        let (k, z0l) = (Parameter::k.value_reference(), Input::z0l.value_reference());
        let err = fmu.set_real(&[z0l, k], &[0.1, -5.0]).unwrap_err();
        assert!(err.0.contains("parameter k"), "{err:?}");
        let mut values = [0.0; 2];
        fmu.get_real(&[z0l, k], &mut values).unwrap();
        assert_eq!(values, [0.0, 55_000.0]);
        assert!(fmu.set_real(&[z0l], &[f64::NAN]).unwrap_err().0.contains("z0l"));
        assert!(fmu.set_real(&[9999], &[1.0]).unwrap_err().0.contains("9999"));
    }

    #[test]
    fn communication_points_allow_rounding_but_not_gaps() {
        let mut fmu = instance();
        fmu.enter_initialization_mode();
        fmu.exit_initialization_mode();
        for i in 0..1000 {
            // Accumulated 1e-3 drifts away from i * 1e-3 by rounding: accepted.
            let t = (0..i).map(|_| 1e-3).sum::<f64>();
            fmu.do_step(t, 1e-3).unwrap();
        }
        assert!(fmu.do_step(1.5, 1e-3).is_err());
        assert!(fmu.do_step(fmu.time(), 0.0).is_err());
        assert!(fmu.do_step(fmu.time(), f64::NAN).is_err());
    }
}
