//! HalfVehicleRoll as the FMI layer drives it, in both versions: reads, writes, steps, derivatives
//! and its part of a serialized state, through the mapping of its variables (`mapping.rs`). Safe
//! Rust over the generated variable table; the FMI 3.0-only variables are `fmi3::extra`'s.

use fmi_layer::state_codec::Reader as StateReader;
use fmi_layer::{fail, CallError, CallResult, Model, Notes, Phase};

mod contact;
mod mapping;
/// The FMU's parameters by name onto the model's, for tools that take them so (crates/spectral).
pub use mapping::set_parameter;

use crate::fmi3::extra;
use crate::fmi3_variables::Fmi3Only;
use crate::model::{
    self, all_finite, ComfortState, ComfortVector, HalfVehicle, InputVector, Mode, Parameters, Side, Signal, State,
    StateVector, COMFORT_STATES, INPUTS, STATES, SWITCHING_FUNCTIONS,
};
use crate::variables::{Input, Parameter, Variable, GUID, MODEL_EXCHANGE, MODEL_IDENTIFIER, STATE_NOMINALS};
use mapping::{
    input_channel, local_role, output_source, output_state, parameter_value, LocalRole, OutputSource, ValueSource,
    MOTION_SLOT, MOTION_SLOTS, NOT_MOTION, VALUE_SOURCES,
};

/// The model behind one instance, with the inputs it is driven by.
#[derive(Clone, Debug)]
pub struct HalfVehicleFmu {
    inputs: InputVector,
    /// Input time derivatives from `fmi2SetRealInputDerivatives`: over a step the inputs are the
    /// ramp `inputs + input_slopes·t`. They stay until set again.
    input_slopes: InputVector,
    /// The inputs at the start of a step in FMI 3.0's intermediate update, while the importer sets
    /// those at its end: not part of an FMU state (no state is taken in the middle of a step).
    ramp_start: InputVector,
    initial_state: StateVector,
    vehicle: HalfVehicle,
}

/// The serialized part of an FMU state: inputs, input slopes, every parameter in modelDescription
/// order (the initial state included; a Boolean as 0 or 1), the state, the comfort state
/// ([`ComfortState::floats`]), all f64; then the mode's code and which sides' negative loads were
/// reported (bit 0 left, bit 1 right), a byte each.
const STATE_FLOATS: usize = 2 * INPUTS + Parameter::COUNT + STATES + ComfortState::FLOATS;

impl Model for HalfVehicleFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID: &'static str = GUID;
    const INSTANTIATION_TOKEN: &'static str = crate::fmi3_variables::INSTANTIATION_TOKEN;
    const STATE_MAGIC: [u8; 8] = *b"HVRSTATE";
    const STATE_LENGTH: usize = 8 * STATE_FLOATS + 2;

    fn instantiate() -> CallResult<Self> {
        let mut parameters = Parameters::default();
        let mut initial_state = StateVector::zeros();
        for parameter in Parameter::ALL {
            set_parameter(parameter, &mut parameters, &mut initial_state, parameter.start());
        }
        let mut inputs = InputVector::zeros();
        for input in Input::ALL {
            inputs[input_channel(input) as usize] = input.start();
        }
        let mut vehicle = HalfVehicle::new(parameters).map_err(|e| CallError(format!("start values: {e}")))?;
        vehicle.set_state(initial_state);
        Ok(Self { inputs, input_slopes: InputVector::zeros(), ramp_start: inputs, initial_state, vehicle })
    }

    #[inline]
    fn get_real(&self, _time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        self.read(references, values)
    }

    #[inline]
    fn set_real(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        self.write(phase, references, values)
    }

    /// FMI 2.0's variables as `fmi2GetReal` reads them, the FMI 3.0-only ones (arrays among them)
    /// through `fmi3::extra`.
    fn get_float64(&self, time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        // The usual call, a master reading outputs, names FMI 2.0's scalars only.
        if values.len() == references.len() && references.iter().all(|&vr| Fmi3Only::lookup(vr).is_none()) {
            return self.read(references, values);
        }
        let needed: usize = references.iter().map(|&vr| Fmi3Only::lookup(vr).map_or(1, Fmi3Only::len)).sum();
        if needed != values.len() {
            fail!("nValues = {}, but these variables have {needed} values", values.len());
        }
        let indicators = |out: &mut [f64; SWITCHING_FUNCTIONS]| self.event_indicators(time, out);
        let sources = extra::Sources::new(time, self.vehicle.parameters(), &indicators);
        let mut at = 0;
        for &vr in references {
            let variable = Fmi3Only::lookup(vr);
            let n = variable.map_or(1, Fmi3Only::len);
            let out = &mut values[at..at + n];
            match variable {
                Some(variable) => sources.read(variable, out)?,
                None => self.read(std::slice::from_ref(&vr), out)?,
            }
            at += n;
        }
        Ok(())
    }

    fn set_float64(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        if let Some(variable) = references.iter().find_map(|&vr| Fmi3Only::lookup(vr)) {
            return Err(extra::not_settable(variable));
        }
        fmi_layer::check_scalars(references.len(), values.len())?;
        self.write(phase, references, values)
    }

    fn get_boolean(&self, references: &[u32], values: &mut [i32]) -> CallResult {
        self.read_booleans(references, values)
    }

    fn set_boolean(&mut self, phase: Phase, references: &[u32], values: &[i32]) -> CallResult {
        self.write_booleans(phase, references, values)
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

    const INTERMEDIATE_INPUTS: &'static [u32] = &crate::fmi3_variables::INTERMEDIATE_UPDATE_INPUTS;

    fn hold_inputs_for_ramp(&mut self) {
        self.ramp_start = self.inputs;
    }

    /// The ramp from the held inputs to those set since, as if their slopes had been set by
    /// `fmi2SetRealInputDerivatives`: the same exact step follows it.
    fn ramp_to_set_inputs(&mut self, step_size: f64) -> CallResult {
        let slopes = (self.inputs - self.ramp_start) / step_size;
        if !all_finite(slopes.as_slice()) {
            return Err(step_error(model::StepError::Overflow));
        }
        self.input_slopes = slopes;
        self.inputs = self.ramp_start;
        Ok(())
    }

    fn end_ramp(&mut self) {
        self.input_slopes = InputVector::zeros();
    }

    /// One exact step; the inputs follow their ramp to the new communication point.
    #[inline]
    fn step(&mut self, time: f64, step_size: f64, notes: &mut Notes) -> CallResult {
        let ramp = self.input_slopes.iter().any(|&slope| slope != 0.0).then_some(&self.input_slopes);
        // Where the inputs' ramps end, checked before anything moves: an accepted step leaves
        // every stored number finite.
        let next_inputs = ramp.map(|slopes| self.inputs + slopes * step_size);
        if next_inputs.is_some_and(|inputs| !all_finite(inputs.as_slice())) {
            return Err(step_error(model::StepError::Overflow));
        }
        self.vehicle.step(step_size, &self.inputs, ramp).map_err(step_error)?;
        if let Some(inputs) = next_inputs {
            self.inputs = inputs;
        }
        if !self.vehicle.events().is_empty() {
            self.report_events(time, Some(time + step_size), notes);
        }
        Ok(())
    }

    /// The first mode, at the initial state and inputs, as at an event.
    fn exit_initialization_mode(&mut self, time: f64, notes: &mut Notes) -> CallResult {
        self.update_discrete_states(time, notes)
    }

    // Model Exchange: the continuous states are the model's state vector, then comfort's
    // (mapping.rs checks the order at compile time); their derivatives are ẋ = A x + B u at the
    // inputs as set and the comfort filters' and integrals' rates there, which a solver integrates
    // itself (the input slopes are Co-Simulation's and play no part).
    const MODEL_EXCHANGE: bool = MODEL_EXCHANGE;
    const CONTINUOUS_STATES: usize = STATES + COMFORT_STATES;
    const EVENT_INDICATORS: usize = SWITCHING_FUNCTIONS;
    const LOGS_EVENTS: bool = true;

    fn continuous_states(&self, states: &mut [f64]) -> CallResult {
        let (vehicle, comfort) = states.split_at_mut(STATES);
        vehicle.copy_from_slice(self.vehicle.state().as_slice());
        comfort.copy_from_slice(&self.vehicle.comfort().state.continuous());
        Ok(())
    }

    fn set_continuous_states(&mut self, states: &[f64]) -> CallResult {
        let (vehicle, comfort) = states.split_at(STATES);
        self.vehicle.set_state(StateVector::from_column_slice(vehicle));
        let comfort: &ComfortVector = comfort.try_into().map_err(|_| CallError("comfort states' length".into()))?;
        self.vehicle.comfort_mut().state.set_continuous(comfort);
        Ok(())
    }

    fn derivatives(&self, _time: f64, derivatives: &mut [f64]) -> CallResult {
        let rate = self.vehicle.system().derivative(self.vehicle.state(), &self.inputs);
        // The filters are driven by z̈_v and θ̈_v: the body's velocities' rates.
        let (zv_ddot, theta_v_ddot) = (rate[State::ZvDot as usize], rate[State::ThetaVDot as usize]);
        let comfort = self.vehicle.comfort().derivatives(zv_ddot, theta_v_ddot);
        if !all_finite(rate.as_slice()) || !all_finite(&comfort) {
            fail!("the derivatives are not finite: the inputs or the states are too large to compute with");
        }
        let (vehicle_rate, comfort_rate) = derivatives.split_at_mut(STATES);
        vehicle_rate.copy_from_slice(rate.as_slice());
        comfort_rate.copy_from_slice(&comfort);
        Ok(())
    }

    /// Comfort's T in Model Exchange: the solver's time since the start.
    fn set_time(&mut self, time: f64, start_time: f64) {
        // A time before the start is no duration (and a stored duration must be >= 0).
        self.vehicle.comfort_mut().set_duration((time - start_time).max(0.0));
    }

    /// MTVV in Model Exchange: the largest running r.m.s. at the accepted points.
    fn completed_integrator_step(&mut self, _time: f64) -> CallResult {
        self.vehicle.comfort_mut().take_peak();
        Ok(())
    }

    fn nominals_of_continuous_states(&self, nominals: &mut [f64]) -> CallResult {
        nominals.copy_from_slice(&STATE_NOMINALS);
        Ok(())
    }

    /// The switching functions of the tyres and stops, ≥ 0 while the mode holds (1 where the mode
    /// watches none).
    fn event_indicators(&self, _time: f64, indicators: &mut [f64]) -> CallResult {
        let mut values = [0.0; SWITCHING_FUNCTIONS];
        self.vehicle.event_indicators(&self.inputs, &mut values);
        if !all_finite(&values) {
            fail!("the event indicators are not finite: the inputs or the states are too large to compute with");
        }
        indicators.copy_from_slice(&values);
        Ok(())
    }

    /// At an event the mode follows the tyres and stops, as at the start of a Co-Simulation step,
    /// and MTVV takes the running r.m.s. there.
    fn update_discrete_states(&mut self, time: f64, notes: &mut Notes) -> CallResult {
        self.settle(time, notes)?;
        self.vehicle.comfort_mut().take_peak();
        Ok(())
    }

    fn encode(&self, bytes: &mut Vec<u8>) {
        let (parameters, initial_state) = (self.vehicle.parameters(), &self.initial_state);
        let floats = self
            .inputs
            .iter()
            .copied()
            .chain(self.input_slopes.iter().copied())
            .chain(Parameter::ALL.map(|p| parameter_value(p, parameters, initial_state)))
            .chain(self.vehicle.state().iter().copied())
            .chain(self.vehicle.comfort().state.floats());
        for value in floats {
            bytes.extend_from_slice(&value.to_le_bytes());
        }
        let [left, right] = self.vehicle.negative_load_reported();
        bytes.extend_from_slice(&[self.vehicle.mode().code(), u8::from(left) | u8::from(right) << 1]);
    }

    fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut reader = StateReader::new(bytes);
        let mut floats = [0.0; STATE_FLOATS];
        for value in &mut floats {
            *value = reader.finite("value")?;
        }
        let (inputs, rest) = floats.split_at(INPUTS);
        let (slopes, rest) = rest.split_at(INPUTS);
        let (parameter_values, rest) = rest.split_at(Parameter::COUNT);
        let (state, comfort) = rest.split_at(STATES);
        let mut parameters = Parameters::default();
        let mut initial_state = StateVector::zeros();
        for (parameter, value) in Parameter::ALL.into_iter().zip(parameter_values) {
            set_parameter(parameter, &mut parameters, &mut initial_state, *value);
        }
        let mut vehicle = HalfVehicle::new(parameters).map_err(|e| format!("stored {e}"))?;
        vehicle.set_state(StateVector::from_column_slice(state));
        let comfort: &[f64; ComfortState::FLOATS] = comfort.try_into().map_err(|_| "comfort state length")?;
        vehicle.set_comfort(ComfortState::from_floats(comfort)?);
        let code = reader.u8()?;
        let mode = Mode::from_code(code).ok_or_else(|| format!("stored mode code {code} is not a mode"))?;
        let reported = reader.u8()?;
        if reported > 3 {
            return Err(format!("stored reports {reported:#04b} are not two flags"));
        }
        vehicle.restore(mode, [reported & 1 != 0, reported & 2 != 0]);
        Ok(Self {
            inputs: InputVector::from_column_slice(inputs),
            input_slopes: InputVector::from_column_slice(slopes),
            ramp_start: InputVector::zeros(),
            initial_state,
            vehicle,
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
        motion[..STATES].copy_from_slice(self.vehicle.state().as_slice());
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
                    motion[STATES..].copy_from_slice(self.vehicle.accelerations(&self.inputs).as_slice());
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
        let state = self.vehicle.state();
        // The four accelerations, the comfort states and their derivatives each together, once per
        // call, when the first is asked for.
        let (mut accelerations, mut comfort_states, mut comfort_rates) = (None, None, None);
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match fmi_layer::resolve(vr, |vr| VALUE_SOURCES.get(vr as usize).copied().flatten())? {
                ValueSource::Input(i) => self.inputs[i],
                ValueSource::State(i, shape) => shape.value(state[i]),
                ValueSource::Acceleration(i, shape) => {
                    shape.value(accelerations.get_or_insert_with(|| self.vehicle.accelerations(&self.inputs))[i])
                }
                ValueSource::Signal(signal, shape) => shape.value(self.vehicle.signal(signal, &self.inputs)),
                ValueSource::LoadTransfer => self.vehicle.load_transfer(&self.inputs, None),
                ValueSource::Comfort(quantity) => self.vehicle.comfort().value(quantity),
                ValueSource::Local(LocalRole::ComfortState(i)) => {
                    comfort_states.get_or_insert_with(|| self.vehicle.comfort().state.continuous())[i]
                }
                ValueSource::Local(LocalRole::ComfortDerivative(i)) => comfort_rates.get_or_insert_with(|| {
                    let a = accelerations.get_or_insert_with(|| self.vehicle.accelerations(&self.inputs));
                    self.vehicle.comfort().derivatives(a[0], a[1])
                })[i],
                ValueSource::Parameter(parameter) => self.parameter(parameter),
                ValueSource::Boolean(variable) => return Err(boolean_not_real(variable)),
            };
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// Out of line: inlined, its parameter lookups get hoisted into every `get_real`.
    #[inline(never)]
    fn parameter(&self, parameter: Parameter) -> f64 {
        parameter_value(parameter, self.vehicle.parameters(), &self.initial_state)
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
            matches!(VALUE_SOURCES.get(vr as usize), Some(Some(ValueSource::Input(_)))) && value.is_finite()
        };
        if !references.iter().zip(values).all(is_finite_input) {
            return self.write_in_general(phase, references, values);
        }
        for (&vr, &value) in references.iter().zip(values) {
            if let Some(Some(ValueSource::Input(i))) = VALUE_SOURCES.get(vr as usize) {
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
            fmi_layer::check_finite_setting(variable.name(), value, vr)?;
            match variable {
                Variable::Input(input) => inputs[input_channel(input) as usize] = value,
                Variable::Output(output) => return Err(fmi_layer::output_not_settable(output.name())),
                Variable::Local(local) => fail!(
                    "{} is a local: Model Exchange's states are set with fmi2SetContinuousStates (fmi3SetContinuousStates)",
                    local.name()
                ),
                Variable::Parameter(parameter) if parameter.is_boolean() => return Err(boolean_not_real(variable)),
                Variable::Parameter(parameter) => {
                    fmi_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
                    let (parameters, initial_state) =
                        changed_parameters.get_or_insert((*self.vehicle.parameters(), self.initial_state));
                    set_parameter(parameter, parameters, initial_state, value);
                }
            }
        }
        if let Some((parameters, initial_state)) = changed_parameters {
            self.apply_parameters(phase, parameters, initial_state)?;
        }
        self.inputs = inputs;
        Ok(())
    }

    /// A new parameter set (all valid or none taken) and, before the first step, initial state.
    fn apply_parameters(&mut self, phase: Phase, parameters: Parameters, initial_state: StateVector) -> CallResult {
        self.vehicle.set_parameters(parameters).map_err(|e| CallError(e.to_string()))?;
        if phase != Phase::StepComplete && initial_state != self.initial_state {
            self.initial_state = initial_state;
            self.vehicle.set_state(initial_state);
        }
        Ok(())
    }

    /// An output's variation for a variation (δx, δu, `comfort`) of the state, inputs and comfort
    /// states, or its rate for (ẋ, u̇) when `comfort` is none, in the current mode.
    fn variation(
        &self,
        output: crate::variables::Output,
        dx: &StateVector,
        du: &InputVector,
        comfort: Option<&ComfortVector>,
    ) -> CallResult<f64> {
        let system = self.vehicle.system();
        Ok(match output_source(output) {
            OutputSource::Signal(signal, shape) => {
                shape.rate(self.vehicle.signal(signal, &self.inputs), system.signal_variation(signal, dx, du))
            }
            OutputSource::LoadTransfer => {
                let loads = Side::BOTH.map(|side| system.signal_variation(Signal::tyre_load(side), dx, du));
                self.vehicle.load_transfer(&self.inputs, Some((loads[0], loads[1])))
            }
            OutputSource::Contact(_) => fail!("{} is a Boolean: it has no derivative", output.name()),
            // A comfort quantity is a function of the comfort states alone (no direct dependence on
            // the vehicle's state and inputs), and its rate follows from the filters' equations.
            OutputSource::Comfort(quantity) => match comfort {
                Some(dc) => self.vehicle.comfort().value_variation(quantity, dc),
                None => {
                    let accelerations = self.vehicle.accelerations(&self.inputs);
                    self.vehicle.comfort().rate(quantity, accelerations[0], accelerations[1])
                }
            },
        })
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
            slopes[input_channel(input) as usize] = value;
        }
        self.input_slopes = slopes;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: exact first time derivatives, with the inputs' slopes.
    fn output_rates(&self, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        let system = self.vehicle.system();
        let state_rate = system.derivative(self.vehicle.state(), &self.inputs);
        for ((&vr, &order), value) in references.iter().zip(orders).zip(values.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: only outputs have derivatives to get", other.name()),
            };
            fmi_layer::first_output_derivative(order, output.name())?;
            *value = self.variation(output, &state_rate, &self.input_slopes, None)?;
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative`: δy = ∂y/∂x δx + ∂y/∂u δu for unknowns that are outputs or the
    /// comfort states' derivatives, with knowns that are inputs, the outputs that are states (z_v …
    /// θ̇_a) or the comfort states.
    fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], result: &mut [f64]) -> CallResult {
        let (mut state_seed, mut input_seed) = (StateVector::zeros(), InputVector::zeros());
        let mut comfort_seed: ComfortVector = [0.0; COMFORT_STATES];
        for (&vr, &delta) in knowns.iter().zip(seed) {
            fmi_layer::check_finite_seed(vr, delta)?;
            match resolve(vr)? {
                Variable::Input(input) => input_seed[input_channel(input) as usize] += delta,
                Variable::Output(output) => {
                    // The magnitudes (f4 = |θ_v|) are outputs of a state, not the state.
                    match output_state(output) {
                        Some(state) => state_seed[state as usize] += delta,
                        None => fail!("{} is not a state: knowns are inputs or the state outputs", output.name()),
                    }
                }
                Variable::Local(local) => match local_role(local) {
                    LocalRole::ComfortState(i) => comfort_seed[i] += delta,
                    LocalRole::ComfortDerivative(_) => {
                        fail!("{} is a derivative: knowns are inputs or the states", local.name())
                    }
                },
                Variable::Parameter(p) => fail!("{} is a parameter: knowns are inputs or the state outputs", p.name()),
            }
        }
        // The comfort derivatives' variations, once, when the first is asked for.
        let mut comfort_rates = None;
        for (&vr, value) in unknowns.iter().zip(result.iter_mut()) {
            let variable = resolve(vr)?;
            *value = match variable {
                Variable::Output(output) => self.variation(output, &state_seed, &input_seed, Some(&comfort_seed))?,
                Variable::Local(local) => match local_role(local) {
                    LocalRole::ComfortDerivative(i) => comfort_rates.get_or_insert_with(|| {
                        let signal = |s| self.vehicle.system().signal_variation(s, &state_seed, &input_seed);
                        let (zv_ddot, theta_v_ddot) = (signal(Signal::ZvDdot), signal(Signal::ThetaVDdot));
                        self.vehicle.comfort().derivative_variation(&comfort_seed, zv_ddot, theta_v_ddot)
                    })[i],
                    LocalRole::ComfortState(_) => {
                        fail!("{} is a state: unknowns are outputs or derivatives", local.name())
                    }
                },
                other => fail!("{} is not an output: unknowns are outputs or derivatives", other.name()),
            };
            if !value.is_finite() {
                fail!(
                    "the variation of {} = {value} is not finite: the seed is too large to compute with",
                    variable.name()
                );
            }
        }
        Ok(())
    }
}

#[cold]
fn boolean_not_real(variable: Variable) -> CallError {
    CallError(format!(
        "{} is a Boolean: it is read with fmi2GetBoolean and set with fmi2SetBoolean (fmi3GetBoolean, fmi3SetBoolean)",
        variable.name()
    ))
}

#[cold]
fn step_error(error: model::StepError) -> CallError {
    CallError(error.to_string())
}

fn resolve(vr: u32) -> CallResult<Variable> {
    fmi_layer::resolve(vr, Variable::from_value_reference)
}

#[cold]
fn not_finite(vr: u32, value: f64) -> CallError {
    let name = Variable::from_value_reference(vr).map_or("?", Variable::name);
    CallError(format!("{name} = {value}: the inputs or the state are too large to compute with"))
}

#[cfg(test)]
mod tests;
