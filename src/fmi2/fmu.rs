//! HalfVehicleRoll as the FMI layer drives it: its variables, by value reference, mapped onto the
//! model's inputs, parameters, state and signals. Safe Rust over the generated variable table.

use fmi2_layer::state_codec::Reader as StateReader;
use fmi2_layer::{fail, CallError, CallResult, Model, Phase};

use crate::model::{self, all_finite, HalfVehicle, InputVector, Parameters, Signal, StateVector, INPUTS, STATES};
use crate::variables::{Input, Output, Parameter, Variable, GUID, MAX_VALUE_REFERENCE, MODEL_IDENTIFIER};

/// The model behind one instance, with the inputs it is driven by.
#[derive(Clone, Debug)]
pub struct HalfVehicleFmu {
    pub inputs: InputVector,
    /// Input time derivatives from `fmi2SetRealInputDerivatives`: over a step the inputs are the
    /// ramp `inputs + input_slopes·t`. They stay until set again.
    pub input_slopes: InputVector,
    pub initial_state: StateVector,
    pub model: HalfVehicle,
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

/// The serialized part of an FMU state: inputs, input slopes, every parameter in modelDescription
/// order (the initial state included), the state, all f64.
const STATE_FLOATS: usize = 2 * INPUTS + Parameter::COUNT + STATES;

impl Model for HalfVehicleFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID: &'static str = GUID;
    const STATE_MAGIC: [u8; 8] = *b"HVRSTATE";
    const STATE_LENGTH: usize = 8 * STATE_FLOATS;

    fn instantiate() -> CallResult<Self> {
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
        Ok(Self { inputs, input_slopes: InputVector::zeros(), initial_state, model })
    }

    #[inline]
    fn get_real(&self, _time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        self.read(references, values)
    }

    #[inline]
    fn set_real(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        self.write(phase, references, values)
    }

    fn set_input_derivatives(&mut self, references: &[u32], orders: &[i32], values: &[f64]) -> CallResult {
        self.set_input_slopes(references, orders, values)
    }

    fn get_output_derivatives(&self, _time: f64, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        self.output_rates(references, orders, values)
    }

    fn get_directional_derivative(
        &self,
        _time: f64,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> CallResult {
        self.directional_derivative(unknowns, knowns, seed, result)
    }

    /// One exact step; the inputs follow their ramp to the new communication point.
    #[inline]
    fn step(&mut self, _time: f64, step_size: f64) -> CallResult {
        let ramp = self.input_slopes.iter().any(|&slope| slope != 0.0).then_some(&self.input_slopes);
        self.model.step(step_size, &self.inputs, ramp).map_err(step_error)?;
        if let Some(slopes) = ramp {
            self.inputs += slopes * step_size;
        }
        Ok(())
    }

    fn encode(&self, bytes: &mut Vec<u8>) {
        let (mut parameters, mut initial_state) = (*self.model.parameters(), self.initial_state);
        let floats = self
            .inputs
            .iter()
            .copied()
            .chain(self.input_slopes.iter().copied())
            .chain(Parameter::ALL.map(|p| *slot(p, &mut parameters, &mut initial_state)))
            .chain(self.model.state().iter().copied());
        for value in floats {
            bytes.extend_from_slice(&value.to_le_bytes());
        }
    }

    fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut reader = StateReader::new(bytes);
        let mut floats = [0.0; STATE_FLOATS];
        for value in &mut floats {
            *value = reader.finite("value")?;
        }
        let (inputs, rest) = floats.split_at(INPUTS);
        let (slopes, rest) = rest.split_at(INPUTS);
        let (parameter_values, state) = rest.split_at(Parameter::COUNT);
        let mut parameters = Parameters::default();
        let mut initial_state = StateVector::zeros();
        for (parameter, value) in Parameter::ALL.into_iter().zip(parameter_values) {
            *slot(parameter, &mut parameters, &mut initial_state) = *value;
        }
        let mut model = HalfVehicle::new(parameters).map_err(|e| format!("stored {e}"))?;
        model.set_state(StateVector::from_column_slice(state));
        Ok(Self {
            inputs: InputVector::from_column_slice(inputs),
            input_slopes: InputVector::from_column_slice(slopes),
            initial_state,
            model,
        })
    }
}

impl HalfVehicleFmu {
    #[inline]
    fn read(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        if self.read_motion(references, values) {
            return Ok(());
        }
        self.read_in_general(references, values)
    }

    /// The read a master makes at every step: signed states and accelerations only, all finite.
    /// One table load per value and one finiteness check per batch (the states, then the
    /// accelerations once the first is asked for); says whether it served the whole call. If not
    /// (another variable, an unknown reference, a value that is not finite), it stopped at the
    /// first such value having written only finite motion values before it, the same that
    /// [`Self::read_in_general`] writes there, which then serves the call from the start.
    #[inline]
    fn read_motion(&self, references: &[u32], values: &mut [f64]) -> bool {
        let mut motion = [0.0; MOTION_SLOTS];
        motion[..STATES].copy_from_slice(self.model.state().as_slice());
        if !all_finite(&motion[..STATES]) {
            return false;
        }
        let mut accelerations = false;
        for (&vr, value) in references.iter().zip(values) {
            let slot = MOTION_SLOT.get(vr as usize).copied().unwrap_or(NOT_MOTION);
            if slot >= STATES as u8 {
                if slot == NOT_MOTION {
                    return false;
                }
                if !accelerations {
                    motion[STATES..].copy_from_slice(self.model.accelerations(&self.inputs).as_slice());
                    if !all_finite(&motion[STATES..]) {
                        return false;
                    }
                    accelerations = true;
                }
            }
            *value = motion[usize::from(slot)];
        }
        true
    }

    #[inline(never)]
    fn read_in_general(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        let state = self.model.state();
        // The four accelerations together, once per call, when the first is asked for.
        let mut accelerations = None;
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match fmi2_layer::resolve(vr, |vr| READERS.get(vr as usize).copied().flatten())? {
                Reader::Input(i) => self.inputs[i],
                Reader::State(i, shape) => shape.value(state[i]),
                Reader::Acceleration(i, shape) => {
                    shape.value(accelerations.get_or_insert_with(|| self.model.accelerations(&self.inputs))[i])
                }
                Reader::Signal(signal, shape) => shape.value(self.model.signal(signal, &self.inputs)),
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
        let (mut parameters, mut initial_state) = (*self.model.parameters(), self.initial_state);
        *slot(parameter, &mut parameters, &mut initial_state)
    }

    /// Applies all values or, if any is refused, none.
    #[inline]
    fn write(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        // A master's call at every step sets finite inputs only: that path neither copies nor
        // validates the parameters. Anything else takes the general path from the start. The
        // values are checked first and then stored one by one: a copy of the whole input vector
        // written back here makes the step's loads of it wait for store forwarding (a 35 ns stall
        // per step, measured), where single stores do not.
        let is_finite_input = |(&vr, value): (&u32, &f64)| {
            matches!(READERS.get(vr as usize), Some(Some(Reader::Input(_)))) && value.is_finite()
        };
        if !references.iter().zip(values).all(is_finite_input) {
            return self.write_in_general(phase, references, values);
        }
        for (&vr, &value) in references.iter().zip(values) {
            if let Some(Some(Reader::Input(i))) = READERS.get(vr as usize) {
                self.inputs[*i] = value;
            }
        }
        Ok(())
    }

    #[inline(never)]
    fn write_in_general(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        let mut inputs = self.inputs;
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
                Variable::Output(output) => return Err(fmi2_layer::output_not_settable(output.name())),
                Variable::Parameter(parameter) => {
                    fmi2_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
                    let (parameters, initial_state) =
                        changed_parameters.get_or_insert((*self.model.parameters(), self.initial_state));
                    *slot(parameter, parameters, initial_state) = value;
                }
            }
        }
        if let Some((parameters, initial_state)) = changed_parameters {
            self.model.set_parameters(parameters).map_err(|e| CallError(e.to_string()))?;
            if phase != Phase::StepComplete && initial_state != self.initial_state {
                self.initial_state = initial_state;
                self.model.set_state(initial_state);
            }
        }
        self.inputs = inputs;
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: first derivatives of inputs, all or none.
    fn set_input_slopes(&mut self, references: &[u32], orders: &[i32], values: &[f64]) -> CallResult {
        let mut slopes = self.input_slopes;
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
        self.input_slopes = slopes;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: exact first time derivatives, with the inputs' slopes.
    fn output_rates(&self, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        let system = self.model.system();
        let state_rate = system.derivative(self.model.state(), &self.inputs);
        for ((&vr, &order), value) in references.iter().zip(orders).zip(values.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: only outputs have derivatives to get", other.name()),
            };
            fmi2_layer::first_output_derivative(order, output.name())?;
            let (signal, shape) = output_signal(output);
            let rate = system.signal(signal, &state_rate, &self.input_slopes);
            *value = shape.rate(self.model.signal(signal, &self.inputs), rate);
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative`: δy = ∂y/∂x δx + ∂y/∂u δu for output unknowns, with knowns that
    /// are inputs or the outputs that are states (z_v … θ̇_a).
    fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], result: &mut [f64]) -> CallResult {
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
        for (&vr, value) in unknowns.iter().zip(result.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: unknowns are outputs", other.name()),
            };
            let (signal, shape) = output_signal(output);
            let variation = self.model.system().signal(signal, &state_seed, &input_seed);
            *value = shape.rate(self.model.signal(signal, &self.inputs), variation);
        }
        Ok(())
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

#[cold]
fn step_error(error: model::StepError) -> CallError {
    CallError(error.to_string())
}

fn resolve(vr: u32) -> CallResult<Variable> {
    fmi2_layer::resolve(vr, Variable::from_value_reference)
}

#[cold]
fn not_finite(vr: u32, value: f64) -> CallError {
    let name = Variable::from_value_reference(vr).map_or("?", Variable::name);
    CallError(format!("{name} = {value}: the inputs or the state are too large to compute with"))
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

/// The states, then the four accelerations: what [`HalfVehicleFmu::read_motion`] reads from.
const MOTION_SLOTS: usize = STATES + 4;
/// [`MOTION_SLOT`]'s entry for a value reference that is not a signed state or acceleration.
const NOT_MOTION: u8 = u8::MAX;

/// For `fmi2GetReal`'s fast path: each signed state output's place in the state vector, each signed
/// acceleration's STATES + its place in [`HalfVehicle::accelerations`], by value reference.
const MOTION_SLOT: [u8; MAX_VALUE_REFERENCE as usize + 1] = {
    let mut table = [NOT_MOTION; MAX_VALUE_REFERENCE as usize + 1];
    let mut vr = 0;
    while vr < table.len() {
        table[vr] = match READERS[vr] {
            Some(Reader::State(i, Shape::Signed)) => i as u8,
            Some(Reader::Acceleration(i, Shape::Signed)) => (STATES + i) as u8,
            _ => NOT_MOTION,
        };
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
    use fmi2_layer::state_codec;
    use fmi2_layer::Simulation;

    fn instance() -> HalfVehicleFmu {
        HalfVehicleFmu::instantiate().unwrap()
    }

    #[test]
    fn start_values_in_the_xml_are_the_models_defaults() {
        assert_eq!(instance().model.parameters(), &Parameters::default());
    }

    fn output_value(fmu: &HalfVehicleFmu, output: Output) -> f64 {
        let mut value = [0.0];
        fmu.get_real(0.0, &[output.value_reference()], &mut value).unwrap();
        value[0]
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
            let base = output_value(&fmu, output);
            let mut found = Vec::new();
            for input in Input::ALL {
                let i = model_input(input) as usize;
                let saved = fmu.inputs[i];
                fmu.inputs[i] += 1e-3;
                if output_value(&fmu, output) != base {
                    found.push(input);
                }
                fmu.inputs[i] = saved;
            }
            assert_eq!(found, output.direct_inputs(), "{}", output.name());
        }
    }

    /// The fast path of `fmi2GetReal` gives the general path's values bit for bit, and leaves every
    /// other request, and every value that is not finite, to it.
    #[test]
    fn the_motion_fast_path_reads_what_the_general_path_reads() {
        let mut fmu = instance();
        fmu.model.set_state(StateVector::from_column_slice(&[0.01, -0.02, 0.03, 0.01, 0.1, 0.2, -0.3, 0.4]));
        fmu.inputs = InputVector::from_column_slice(&[0.02, -0.01, 0.5, -0.7, 300.0, -120.0]);
        let motion: Vec<u32> = (0..=MAX_VALUE_REFERENCE).filter(|&vr| MOTION_SLOT[vr as usize] != NOT_MOTION).collect();
        assert_eq!(motion.len(), MOTION_SLOTS);
        let reversed: Vec<u32> = motion.iter().rev().copied().collect();
        for request in [motion.clone(), reversed, motion[..5].to_vec(), vec![motion[11], motion[0], motion[11]]] {
            let (mut fast, mut general) = (vec![0.0; request.len()], vec![0.0; request.len()]);
            assert!(fmu.read_motion(&request, &mut fast), "{request:?}");
            fmu.read_in_general(&request, &mut general).unwrap();
            let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&general), "{request:?}");
        }
        for other in [Output::f1.value_reference(), Input::z0l.value_reference(), Parameter::k.value_reference(), 9999]
        {
            assert!(!fmu.read_motion(&[motion[0], other], &mut [0.0; 2]), "{other}");
        }
        fmu.inputs[0] = f64::INFINITY;
        assert!(!fmu.read_motion(&motion, &mut [0.0; MOTION_SLOTS]), "accelerations that are not finite");
        let states: Vec<u32> = motion.iter().copied().filter(|&vr| MOTION_SLOT[vr as usize] < STATES as u8).collect();
        assert!(fmu.read_motion(&states, &mut [0.0; STATES]), "the states alone do not depend on the inputs");
    }

    #[test]
    fn a_refused_set_changes_nothing() {
        let mut fmu = instance();
        let (k, z0l) = (Parameter::k.value_reference(), Input::z0l.value_reference());
        let err = fmu.set_real(Phase::Instantiated, &[z0l, k], &[0.1, -5.0]).unwrap_err();
        assert!(err.0.contains("parameter k"), "{err:?}");
        let mut values = [0.0; 2];
        fmu.get_real(0.0, &[z0l, k], &mut values).unwrap();
        assert_eq!(values, [0.0, 55_000.0]);
        assert!(fmu.set_real(Phase::Instantiated, &[z0l], &[f64::NAN]).unwrap_err().0.contains("z0l"));
        assert!(fmu.set_real(Phase::Instantiated, &[9999], &[1.0]).unwrap_err().0.contains("9999"));
    }

    fn stepped() -> Simulation<HalfVehicleFmu> {
        let mut sim = Simulation::<HalfVehicleFmu>::new().unwrap();
        sim.phase = Phase::StepComplete;
        sim.experiment.stop_time = Some(9.0);
        let fmu = &mut sim.model;
        fmu.inputs[0] = 0.02;
        fmu.input_slopes[1] = -0.3;
        fmu.model.set_parameters(Parameters { c: 4000.0, ..Parameters::default() }).unwrap();
        fmu.step(0.0, 0.37).unwrap();
        sim.time = 0.37;
        sim
    }

    #[test]
    fn a_serialized_state_keeps_every_value_bit_for_bit() {
        let sim = stepped();
        let bytes = state_codec::encode(&sim);
        assert_eq!(bytes.len(), state_codec::serialized_length::<HalfVehicleFmu>());
        let back = state_codec::decode::<HalfVehicleFmu>(&bytes).unwrap();
        assert_eq!(state_codec::encode(&back), bytes);
        assert_eq!(back.model.model.state(), sim.model.model.state());
        assert_eq!(back.model.model.parameters(), sim.model.model.parameters());
        assert_eq!((back.model.inputs, back.model.input_slopes), (sim.model.inputs, sim.model.input_slopes));
        assert_eq!((back.phase, back.experiment, back.time), (sim.phase, sim.experiment, sim.time));
    }

    #[test]
    fn damaged_states_are_refused_with_a_reason() {
        let bytes = state_codec::encode(&stepped());
        for length in [0, 5, 8, 20, bytes.len() - 1] {
            assert!(state_codec::decode::<HalfVehicleFmu>(&bytes[..length]).is_err(), "truncated to {length}");
        }
        let damaged = |at: usize, flip: u8| {
            let mut copy = bytes.clone();
            copy[at] ^= flip;
            state_codec::decode::<HalfVehicleFmu>(&copy).unwrap_err()
        };
        assert!(damaged(bytes.len() - 20, 0x40).contains("checksum"));
        assert!(damaged(8, 3).contains("version 2"));
        assert!(damaged(13, 1).contains("GUID"));
        assert!(state_codec::decode::<HalfVehicleFmu>(b"definitely not a state").unwrap_err().contains("magic"));
        // A parameter the model refuses (k < 0), behind a good checksum.
        let mut negative_k = bytes.clone();
        let k_at = bytes.len() - 8 - 8 * (STATES + Parameter::COUNT - Parameter::k as usize);
        negative_k[k_at..k_at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
        state_codec::reseal(&mut negative_k);
        let refused = state_codec::decode::<HalfVehicleFmu>(&negative_k).unwrap_err();
        assert!(refused.contains("stored") && refused.contains('k'), "{refused}");
    }
}
