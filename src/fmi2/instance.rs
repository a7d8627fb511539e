//! One FMU instance: the FMI state machine, the variables, the inputs and the model behind them.
//! Safe Rust: the exports hand it checked slices and strings, and it answers with `Result`.

use crate::model::{self, HalfVehicle, InputVector, Parameters, Signal, StateVector};
use crate::variables::{Input, Output, Parameter, Variable, MAX_VALUE_REFERENCE};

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
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Everything that determines the instance's future: what `fmi2GetFMUstate` captures and
/// `fmi2SerializeFMUstate` writes. The logger and the current call's status are not part of it.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub phase: Phase,
    pub experiment: Experiment,
    pub time: f64,
    pub inputs: InputVector,
    /// Input time derivatives from `fmi2SetRealInputDerivatives`: over a step the inputs are the
    /// ramp `inputs + input_slopes·t`. They stay until set again.
    pub input_slopes: InputVector,
    pub initial_state: StateVector,
    pub model: HalfVehicle,
}

impl Simulation {
    /// Just instantiated, with the start values of modelDescription.xml.
    pub fn new() -> CallResult<Self> {
        let mut parameters = Parameters::default();
        let mut initial_state = StateVector::zeros();
        for parameter in Parameter::ALL {
            *slot(parameter, &mut parameters, &mut initial_state) = parameter.start();
        }
        let mut inputs = InputVector::zeros();
        for input in Input::ALL {
            inputs[model_input(input) as usize] = input.start();
        }
        let mut model = HalfVehicle::new(parameters).map_err(|e| CallError(format!("start values: {e}")))?;
        model.set_state(initial_state);
        Ok(Self {
            phase: Phase::Instantiated,
            experiment: Experiment { start_time: 0.0, stop_time: None },
            time: 0.0,
            inputs,
            input_slopes: InputVector::zeros(),
            initial_state,
            model,
        })
    }
}

/// How an output is made from its linear signal: as it is, or its magnitude (the study's f1–f4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Signed,
    Magnitude,
}

impl Shape {
    fn value(self, signal: f64) -> f64 {
        match self {
            Self::Signed => signal,
            Self::Magnitude => signal.abs(),
        }
    }

    /// The rate (or directional derivative) of the output from that of its signal: |s|' = sign(s)·s',
    /// and at s = 0 the one-sided derivative in the direction of travel, |s'|.
    fn rate(self, signal: f64, signal_rate: f64) -> f64 {
        match self {
            Self::Signed => signal_rate,
            Self::Magnitude if signal == 0.0 => signal_rate.abs(),
            Self::Magnitude => signal.signum() * signal_rate,
        }
    }
}

/// An `fmi2FMUstate` as the master holds it: the address of one of the instance's saved states.
pub type StateHandle = *mut std::ffi::c_void;

pub struct Instance {
    logger: Logger,
    /// The worst status reported during the current call.
    status: Status,
    simulation: Simulation,
    /// The FMU states handed out, owned here: `fmi2FreeInstance` frees what the master left, and a
    /// handle is only ever compared with these addresses, never followed, so a foreign or freed
    /// one is refused safely. (Boxed, so an address stays put while the list grows.)
    saved_states: Vec<Box<Simulation>>,
}

impl Instance {
    pub fn new(logger: Logger) -> CallResult<Self> {
        Ok(Self { logger, status: Status::Ok, simulation: Simulation::new()?, saved_states: Vec::new() })
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    pub fn phase(&self) -> Phase {
        self.simulation.phase
    }

    /// Starts a call: checks that it is legal now and resets the call's status.
    pub fn begin(&mut self, call: Call) -> CallResult {
        self.status = Status::Ok;
        if !call.is_allowed_in(self.phase()) {
            fail!("illegal call sequence: not allowed in state {}", self.phase().name());
        }
        Ok(())
    }

    /// Ends a call: the worst status it reported, or `fmi2Error` (and the error state) if it failed.
    #[inline]
    pub fn finish(&mut self, call: Call, result: CallResult) -> Status {
        match result {
            Ok(()) => self.status,
            Err(error) => self.fail(call, error),
        }
    }

    #[cold]
    fn fail(&mut self, call: Call, CallError(message): CallError) -> Status {
        self.logger.log(Status::Error, Category::StatusError, &format!("{}: {message}", call.name()));
        self.simulation.phase = Phase::Error;
        Status::Error
    }

    /// Reports a warning or discard: the call goes on, and returns at least this status.
    pub fn report(&mut self, status: Status, message: &str) {
        self.status = self.status.max(status);
        self.logger.log(status, Category::StatusWarning, message);
    }

    /// Logs a call with its arguments when `logCalls` is on; the text is built only then.
    #[inline]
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
        self.simulation.experiment = Experiment { start_time, stop_time };
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) {
        self.simulation.time = self.simulation.experiment.start_time;
        self.simulation.phase = Phase::InitializationMode;
    }

    pub fn exit_initialization_mode(&mut self) {
        self.simulation.phase = Phase::StepComplete;
    }

    pub fn terminate(&mut self) {
        self.simulation.phase = Phase::Terminated;
    }

    /// Back to the just-instantiated state with the start values; debug-logging settings stay.
    pub fn reset(&mut self) -> CallResult {
        self.simulation = Simulation::new()?;
        Ok(())
    }

    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }

    fn saved_state_index(&self, handle: StateHandle) -> CallResult<usize> {
        let found = self.saved_states.iter().position(|saved| std::ptr::eq(&**saved, handle.cast::<Simulation>()));
        found.ok_or_else(|| CallError(format!("FMUstate {handle:?} is not a state of this instance (or was freed)")))
    }

    /// The saved state behind a handle.
    pub fn saved_state(&self, handle: StateHandle) -> CallResult<&Simulation> {
        Ok(&self.saved_states[self.saved_state_index(handle)?])
    }

    /// Keeps `simulation` in the saved state behind `handle`, or in a new one if `handle` is null;
    /// returns the state's handle.
    pub fn keep_state(&mut self, handle: StateHandle, simulation: Simulation) -> CallResult<StateHandle> {
        if handle.is_null() {
            self.saved_states.push(Box::new(simulation));
            let kept = self.saved_states.last().map(|saved| &**saved as *const Simulation);
            return Ok(kept.unwrap_or(std::ptr::null()).cast_mut().cast());
        }
        let index = self.saved_state_index(handle)?;
        *self.saved_states[index] = simulation;
        Ok(handle)
    }

    /// `fmi2SetFMUstate`: everything that determines the future, as it was captured.
    pub fn restore_state(&mut self, handle: StateHandle) -> CallResult {
        let index = self.saved_state_index(handle)?;
        self.simulation.clone_from(&self.saved_states[index]);
        Ok(())
    }

    pub fn free_state(&mut self, handle: StateHandle) -> CallResult {
        let index = self.saved_state_index(handle)?;
        self.saved_states.swap_remove(index);
        Ok(())
    }

    pub fn get_real(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        let sim = &self.simulation;
        let state = sim.model.state();
        // The four accelerations together, once per call, when the first is asked for.
        let mut accelerations = None;
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            let reader = READERS.get(vr as usize).copied().flatten();
            *value = match reader.ok_or_else(|| unknown_value_reference(vr))? {
                Reader::Input(i) => sim.inputs[i],
                Reader::State(i, shape) => shape.value(state[i]),
                Reader::Acceleration(i, shape) => {
                    shape.value(accelerations.get_or_insert_with(|| sim.model.accelerations(&sim.inputs))[i])
                }
                Reader::Signal(signal, shape) => shape.value(sim.model.signal(signal, &sim.inputs)),
                Reader::Parameter(parameter) => self.parameter(parameter),
            };
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// Out of line: inlined, its copies of the parameters get hoisted into every `get_real`.
    #[inline(never)]
    fn parameter(&self, parameter: Parameter) -> f64 {
        let (mut parameters, mut initial_state) = (*self.simulation.model.parameters(), self.simulation.initial_state);
        *slot(parameter, &mut parameters, &mut initial_state)
    }

    /// Applies all values or, if any is refused, none.
    pub fn set_real(&mut self, references: &[u32], values: &[f64]) -> CallResult {
        // A master's call at every step sets finite inputs only: that path neither copies nor
        // validates the parameters. Anything else takes the general path from the start.
        let mut inputs = self.simulation.inputs;
        for (&vr, &value) in references.iter().zip(values) {
            match READERS.get(vr as usize) {
                Some(Some(Reader::Input(i))) if value.is_finite() => inputs[*i] = value,
                _ => return self.set_real_in_general(references, values),
            }
        }
        self.simulation.inputs = inputs;
        Ok(())
    }

    #[inline(never)]
    fn set_real_in_general(&mut self, references: &[u32], values: &[f64]) -> CallResult {
        let sim = &mut self.simulation;
        let mut inputs = sim.inputs;
        // Inputs are set before every step; only a parameter set pays for copying, validating and
        // rebuilding the parameters.
        let mut changed_parameters: Option<(Parameters, StateVector)> = None;
        for (&vr, &value) in references.iter().zip(values) {
            let variable = resolve(vr)?;
            if !value.is_finite() {
                fail!("{} = {value} is not a finite number (value reference {vr})", variable.name());
            }
            match variable {
                Variable::Input(input) => inputs[model_input(input) as usize] = value,
                Variable::Output(output) => fail!("{} is an output: it cannot be set", output.name()),
                Variable::Parameter(parameter) => {
                    if sim.phase == Phase::StepComplete && !parameter.is_tunable() {
                        fail!(
                            "{} is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                            parameter.name()
                        );
                    }
                    let (parameters, initial_state) =
                        changed_parameters.get_or_insert((*sim.model.parameters(), sim.initial_state));
                    *slot(parameter, parameters, initial_state) = value;
                }
            }
        }
        if let Some((parameters, initial_state)) = changed_parameters {
            sim.model.set_parameters(parameters).map_err(|e| CallError(e.to_string()))?;
            if sim.phase != Phase::StepComplete && initial_state != sim.initial_state {
                sim.initial_state = initial_state;
                sim.model.set_state(initial_state);
            }
        }
        sim.inputs = inputs;
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: first derivatives of inputs, all or none.
    pub fn set_input_derivatives(&mut self, references: &[u32], orders: &[i32], values: &[f64]) -> CallResult {
        let mut slopes = self.simulation.input_slopes;
        for ((&vr, &order), &value) in references.iter().zip(orders).zip(values) {
            let input = match resolve(vr)? {
                Variable::Input(input) => input,
                other => fail!("{} is not an input: only inputs have derivatives to set", other.name()),
            };
            if order != 1 {
                fail!(
                    "order {order} for {}: this FMU interpolates inputs linearly (maxInputDerivativeOrder 1)",
                    input.name()
                );
            }
            if !value.is_finite() {
                fail!("the derivative of {} = {value} is not a finite number", input.name());
            }
            slopes[model_input(input) as usize] = value;
        }
        self.simulation.input_slopes = slopes;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: exact first time derivatives, with the inputs' slopes.
    pub fn get_output_derivatives(&self, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        let sim = &self.simulation;
        let system = sim.model.system();
        let state_rate = system.derivative(sim.model.state(), &sim.inputs);
        for ((&vr, &order), value) in references.iter().zip(orders).zip(values.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: only outputs have derivatives to get", other.name()),
            };
            if order != 1 {
                fail!(
                    "order {order} for {}: this FMU provides first derivatives (maxOutputDerivativeOrder 1)",
                    output.name()
                );
            }
            let (signal, shape) = output_signal(output);
            let rate = system.signal(signal, &state_rate, &sim.input_slopes);
            *value = shape.rate(sim.model.signal(signal, &sim.inputs), rate);
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative`: δy = ∂y/∂x δx + ∂y/∂u δu for output unknowns, with knowns that
    /// are inputs or the outputs that are states (z_v … θ̇_a).
    pub fn get_directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> CallResult {
        let (mut state_seed, mut input_seed) = (StateVector::zeros(), InputVector::zeros());
        for (&vr, &delta) in knowns.iter().zip(seed) {
            if !delta.is_finite() {
                fail!("dvKnown for value reference {vr} = {delta} is not a finite number");
            }
            match resolve(vr)? {
                Variable::Input(input) => input_seed[model_input(input) as usize] += delta,
                Variable::Output(output) => {
                    // The magnitudes (f4 = |θ_v|) are outputs of a state, not the state.
                    let state = match output_signal(output) {
                        (signal, Shape::Signed) => signal.as_state(),
                        (_, Shape::Magnitude) => None,
                    };
                    match state {
                        Some(state) => state_seed[state as usize] += delta,
                        None => fail!("{} is not a state: knowns are inputs or the state outputs", output.name()),
                    }
                }
                Variable::Parameter(p) => fail!("{} is a parameter: knowns are inputs or the state outputs", p.name()),
            }
        }
        let sim = &self.simulation;
        for (&vr, value) in unknowns.iter().zip(result.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: unknowns are outputs", other.name()),
            };
            let (signal, shape) = output_signal(output);
            let variation = sim.model.system().signal(signal, &state_seed, &input_seed);
            *value = shape.rate(sim.model.signal(signal, &sim.inputs), variation);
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

    /// One exact step; the inputs follow their ramp to the new communication point.
    pub fn do_step(&mut self, current_communication_point: f64, step_size: f64) -> CallResult {
        let sim = &mut self.simulation;
        let t = current_communication_point;
        if !(step_size.is_finite() && step_size > 0.0) {
            fail!("communicationStepSize = {step_size} must be finite and > 0");
        }
        let tolerance = TIME_TOLERANCE * sim.time.abs().max(1.0);
        if !t.is_finite() || (t - sim.time).abs() > tolerance {
            fail!("currentCommunicationPoint = {t} but the FMU is at time {}: steps must follow each other", sim.time);
        }
        let end = t + step_size;
        if let Some(stop) = sim.experiment.stop_time {
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                fail!("a step to {end} passes the stopTime {stop} given to fmi2SetupExperiment");
            }
        }
        let ramp = sim.input_slopes.iter().any(|&slope| slope != 0.0).then_some(&sim.input_slopes);
        sim.model.step(step_size, &sim.inputs, ramp).map_err(|e| CallError(e.to_string()))?;
        if let Some(slopes) = ramp {
            sim.inputs += slopes * step_size;
        }
        sim.time = end;
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.simulation.time
    }
}

/// Which linear signal each output is, and how it is shaped from it.
const fn output_signal(output: Output) -> (Signal, Shape) {
    use Shape::{Magnitude, Signed};
    match output {
        Output::zv => (Signal::Zv, Signed),
        Output::zv_dot => (Signal::ZvDot, Signed),
        Output::zv_ddot => (Signal::ZvDdot, Signed),
        Output::theta_v => (Signal::ThetaV, Signed),
        Output::theta_v_dot => (Signal::ThetaVDot, Signed),
        Output::theta_v_ddot => (Signal::ThetaVDdot, Signed),
        Output::za => (Signal::Za, Signed),
        Output::za_dot => (Signal::ZaDot, Signed),
        Output::za_ddot => (Signal::ZaDdot, Signed),
        Output::theta_a => (Signal::ThetaA, Signed),
        Output::theta_a_dot => (Signal::ThetaADot, Signed),
        Output::theta_a_ddot => (Signal::ThetaADdot, Signed),
        Output::f1 => (Signal::ZvDdot, Magnitude),
        Output::f2l => (Signal::AxleOverRoadLeft, Magnitude),
        Output::f2r => (Signal::AxleOverRoadRight, Magnitude),
        Output::f3 => (Signal::BodyOverAxle, Magnitude),
        Output::f4 => (Signal::ThetaV, Magnitude),
        Output::spring_defl_l => (Signal::SpringDeflectionLeft, Signed),
        Output::spring_defl_r => (Signal::SpringDeflectionRight, Signed),
        Output::Fs_l => (Signal::SuspensionForceLeft, Signed),
        Output::Fs_r => (Signal::SuspensionForceRight, Signed),
        Output::Ft_l => (Signal::TyreForceLeft, Signed),
        Output::Ft_r => (Signal::TyreForceRight, Signed),
    }
}

fn resolve(vr: u32) -> CallResult<Variable> {
    Variable::from_value_reference(vr).ok_or_else(|| unknown_value_reference(vr))
}

#[cold]
fn not_finite(vr: u32, value: f64) -> CallError {
    let name = Variable::from_value_reference(vr).map_or("?", Variable::name);
    CallError(format!("{name} = {value}: the inputs or the state are too large to compute with"))
}

fn unknown_value_reference(vr: u32) -> CallError {
    CallError(format!("unknown value reference {vr}"))
}

/// How `fmi2GetReal` reads a variable: the mappings below, resolved at compile time into a table
/// indexed by value reference, so that a read on the master's hot path is one load and one branch.
#[derive(Clone, Copy, Debug)]
enum Reader {
    Input(usize),
    State(usize, Shape),
    Acceleration(usize, Shape),
    Signal(Signal, Shape),
    Parameter(Parameter),
}

const fn reader(variable: Variable) -> Reader {
    match variable {
        Variable::Input(input) => Reader::Input(model_input(input) as usize),
        Variable::Output(output) => {
            let (signal, shape) = output_signal(output);
            match (signal.as_state(), signal.as_acceleration()) {
                (Some(state), _) => Reader::State(state as usize, shape),
                (None, Some(i)) => Reader::Acceleration(i, shape),
                (None, None) => Reader::Signal(signal, shape),
            }
        }
        Variable::Parameter(parameter) => Reader::Parameter(parameter),
    }
}

const READERS: [Option<Reader>; MAX_VALUE_REFERENCE as usize + 1] = {
    let mut table = [None; MAX_VALUE_REFERENCE as usize + 1];
    let mut vr = 0;
    while vr < table.len() {
        if let Some(variable) = Variable::from_value_reference(vr as u32) {
            table[vr] = Some(reader(variable));
        }
        vr += 1;
    }
    table
};

/// Where each FMU input goes in the model's input vector.
const fn model_input(input: Input) -> model::Input {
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
pub(super) fn slot<'a>(
    parameter: Parameter,
    parameters: &'a mut Parameters,
    initial: &'a mut StateVector,
) -> &'a mut f64 {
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
        assert_eq!(Simulation::new().unwrap().model.parameters(), &Parameters::default());
    }

    fn output_value(fmu: &Instance, output: Output) -> f64 {
        let mut value = [0.0];
        fmu.get_real(&[output.value_reference()], &mut value).unwrap();
        value[0]
    }

    /// ModelStructure/Outputs is true: an output depends directly on exactly the inputs whose D
    /// entries are non-zero (with every parameter non-zero, so no dependency hides behind a zero).
    #[test]
    fn declared_direct_dependencies_are_the_feedthrough_of_the_model() {
        let mut fmu = instance();
        let damped = Parameters { c_t: 300.0, ..Parameters::default() };
        fmu.simulation.model.set_parameters(damped).unwrap();
        fmu.simulation.model.set_state(StateVector::from_column_slice(&[0.01, -0.02, 0.03, 0.01, 0.1, 0.2, -0.3, 0.4]));
        for output in Output::ALL {
            let base = output_value(&fmu, output);
            let mut found = Vec::new();
            for input in Input::ALL {
                let i = model_input(input) as usize;
                let saved = fmu.simulation.inputs[i];
                fmu.simulation.inputs[i] += 1e-3;
                if output_value(&fmu, output) != base {
                    found.push(input);
                }
                fmu.simulation.inputs[i] = saved;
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
