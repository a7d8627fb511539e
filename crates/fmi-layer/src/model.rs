//! What an FMU implements to be driven by the layer ([`Model`]), and the checks its variable
//! mapping shares.

use crate::error::{CallError, CallResult};
use crate::fail;
use crate::logger::{Category, Logger, Status};
use crate::state_machine::Phase;

/// What a model tells the importer besides a call's result, through the layer's logger: a
/// warning (the call then returns at least `fmi2Warning`) or an event (category `logEvents`).
pub struct Notes<'a> {
    logger: &'a Logger,
    status: &'a mut Status,
}

impl<'a> Notes<'a> {
    pub(crate) fn new(logger: &'a Logger, status: &'a mut Status) -> Self {
        Self { logger, status }
    }

    /// Runs `f` with notes that go nowhere: for a model's own tests, outside an instance.
    pub fn discarded<R>(f: impl FnOnce(&mut Notes) -> R) -> R {
        let logger = Logger::silent();
        let mut status = Status::Ok;
        f(&mut Notes::new(&logger, &mut status))
    }

    /// A warning, always logged (category `logStatusWarning`).
    #[cold]
    pub fn warning(&mut self, message: &str) {
        self.report(Status::Warning, message);
    }

    /// A warning or discard, always logged: the call goes on, and returns at least `status`.
    pub(crate) fn report(&mut self, status: Status, message: &str) {
        *self.status = (*self.status).max(status);
        self.logger.log(status, Category::StatusWarning, message);
    }

    /// Whether events are logged: a model builds their messages only then.
    pub fn logs_events(&self) -> bool {
        self.logger.is_enabled(Category::Events)
    }

    /// An event, logged if `logEvents` is on.
    pub fn event(&mut self, message: &str) {
        self.logger.log(Status::Ok, Category::Events, message);
    }
}

/// An FMU's model as the FMI layer drives it: its variables by value reference, a step, and its
/// part of a serialized FMU state. The layer owns the phase, the experiment and the time, checks
/// every call's legality and arguments before the model sees it, and turns an `Err` into a logged
/// `fmi2Error`.
///
/// The optional capabilities default to an error naming the missing capability: an FMU that
/// declares one in its modelDescription.xml implements the method.
pub trait Model: Clone + Sized + 'static {
    /// The modelIdentifier: the library's name and the prefix of its messages.
    const MODEL_IDENTIFIER: &'static str;
    /// The GUID of the packaged modelDescription.xml; `fmi2Instantiate` refuses any other.
    const GUID: &'static str;
    /// The instantiationToken of the packaged FMI 3.0 modelDescription.xml, for a model that
    /// offers FMI 3.0; `fmi3Instantiate…` refuses any other.
    const INSTANTIATION_TOKEN: &'static str = "";
    /// The eight bytes a serialized state of this FMU starts with.
    const STATE_MAGIC: [u8; 8];
    /// The length of [`Model::encode`]'s output, the same for every state of the FMU.
    const STATE_LENGTH: usize;

    /// The model as instantiated, with the start values of modelDescription.xml.
    fn instantiate() -> CallResult<Self>;

    /// `fmi2GetReal` at `time`.
    fn get_real(&self, time: f64, references: &[u32], values: &mut [f64]) -> CallResult;

    /// `fmi2SetReal` in `phase` (Instantiated, InitializationMode or StepComplete): all values or,
    /// if any is refused, none.
    fn set_real(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult;

    /// `fmi3GetFloat64` at `time`: `values` holds the variables' values in turn, all the elements
    /// of an array variable (row-major) for it. The default serves scalar variables only, through
    /// [`Model::get_real`].
    fn get_float64(&self, time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        check_scalars(references.len(), values.len())?;
        self.get_real(time, references, values)
    }

    /// `fmi3SetFloat64`, all or none; the default serves scalar variables only, through
    /// [`Model::set_real`].
    fn set_float64(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        check_scalars(references.len(), values.len())?;
        self.set_real(phase, references, values)
    }

    /// `fmi2GetInteger`.
    fn get_integer(&self, references: &[u32], _values: &mut [i32]) -> CallResult {
        no_variables_of_type("Integer", references)
    }

    /// `fmi2SetInteger`, all or none, as [`Model::set_real`].
    fn set_integer(&mut self, _phase: Phase, references: &[u32], _values: &[i32]) -> CallResult {
        no_variables_of_type("Integer", references)
    }

    /// `fmi2GetBoolean`: fmi2True (1) or fmi2False (0) each.
    fn get_boolean(&self, references: &[u32], _values: &mut [i32]) -> CallResult {
        no_variables_of_type("Boolean", references)
    }

    /// `fmi2SetBoolean`, all or none, as [`Model::set_real`]; any value but 0 is true.
    fn set_boolean(&mut self, _phase: Phase, references: &[u32], _values: &[i32]) -> CallResult {
        no_variables_of_type("Boolean", references)
    }

    /// `fmi2SetRealInputDerivatives` (canInterpolateInputs).
    fn set_input_derivatives(&mut self, _references: &[u32], _orders: &[i32], _values: &[f64]) -> CallResult {
        fail!("this FMU does not interpolate inputs (canInterpolateInputs is false)")
    }

    /// `fmi2GetRealOutputDerivatives` at `time` (maxOutputDerivativeOrder).
    fn get_output_derivatives(
        &self,
        _time: f64,
        _references: &[u32],
        _orders: &[i32],
        _values: &mut [f64],
    ) -> CallResult {
        fail!("this FMU provides no output derivatives (maxOutputDerivativeOrder is 0)")
    }

    /// `fmi2GetDirectionalDerivative` at `time` (providesDirectionalDerivative).
    fn get_directional_derivative(
        &self,
        _time: f64,
        _unknowns: &[u32],
        _knowns: &[u32],
        _seed: &[f64],
        _result: &mut [f64],
    ) -> CallResult {
        fail!("this FMU provides no directional derivatives (providesDirectionalDerivative is false)")
    }

    /// Whether the FMU offers Model Exchange (a `<ModelExchange>` in its modelDescription.xml):
    /// `fmi2Instantiate` refuses that fmuType otherwise.
    const MODEL_EXCHANGE: bool = false;
    /// The number of continuous states (ModelStructure/Derivatives): the layer refuses any other
    /// `nx`.
    const CONTINUOUS_STATES: usize = 0;
    /// The number of event indicators (numberOfEventIndicators): the layer refuses any other `ni`.
    const EVENT_INDICATORS: usize = 0;
    /// Whether the model logs events through [`Notes::event`]: its LogCategories then declare
    /// `logEvents`.
    const LOGS_EVENTS: bool = false;

    /// `fmi2GetContinuousStates` (Model Exchange): exactly [`Model::CONTINUOUS_STATES`] values, in
    /// the order of ModelStructure/Derivatives.
    fn continuous_states(&self, _states: &mut [f64]) -> CallResult {
        fail!("this FMU offers no Model Exchange")
    }

    /// `fmi2SetContinuousStates`: finite values, as many as [`Model::CONTINUOUS_STATES`].
    fn set_continuous_states(&mut self, _states: &[f64]) -> CallResult {
        fail!("this FMU offers no Model Exchange")
    }

    /// `fmi2GetDerivatives` at `time`: the states' time derivatives at the current states and inputs.
    fn derivatives(&self, _time: f64, _derivatives: &mut [f64]) -> CallResult {
        fail!("this FMU offers no Model Exchange")
    }

    /// `fmi2GetNominalsOfContinuousStates`: the states' nominal values (their `nominal` attributes).
    fn nominals_of_continuous_states(&self, _nominals: &mut [f64]) -> CallResult {
        fail!("this FMU offers no Model Exchange")
    }

    /// `fmi2GetEventIndicators` at `time`: exactly [`Model::EVENT_INDICATORS`] values.
    fn event_indicators(&self, _time: f64, _indicators: &mut [f64]) -> CallResult {
        fail!("this FMU has no event indicators")
    }

    /// `fmi2SetTime` (Model Exchange): the solver's time, for a model whose values depend on the
    /// time since the experiment's `start_time` (the layer has checked it: finite, not before it).
    fn set_time(&mut self, _time: f64, _start_time: f64) {}

    /// `fmi2CompletedIntegratorStep` at `time` (Model Exchange): the solver accepted its step to the
    /// current states, where a model may take what it keeps over accepted points (a maximum, say).
    /// It never asks for an event.
    fn completed_integrator_step(&mut self, _time: f64) -> CallResult {
        Ok(())
    }

    /// `fmi2NewDiscreteStates` at `time` (Model Exchange's event iteration): the model brings its
    /// discrete state up to date with the continuous states and inputs. One pass settles it: the
    /// layer reports no further iteration, no state jumps and no time events.
    fn update_discrete_states(&mut self, _time: f64, _notes: &mut Notes) -> CallResult {
        Ok(())
    }

    /// `fmi2ExitInitializationMode` at `time`: the model starts from its initial values (a
    /// piecewise model finds its first mode).
    fn exit_initialization_mode(&mut self, _time: f64, _notes: &mut Notes) -> CallResult {
        Ok(())
    }

    /// The inputs with intermediateUpdate="true" in the FMI 3.0 modelDescription.xml: those an
    /// importer may register and set in Intermediate Update Mode.
    const INTERMEDIATE_INPUTS: &'static [u32] = &[];

    /// FMI 3.0's intermediate update, before the importer is called back at the step's end: the
    /// inputs now are where the step's ramp starts.
    fn hold_inputs_for_ramp(&mut self) {}

    /// After the importer's intermediate update: the inputs it set (those at the step's end)
    /// become the end of a straight line from those held, over the step of `step_size`.
    fn ramp_to_set_inputs(&mut self, _step_size: f64) -> CallResult {
        Ok(())
    }

    /// FMI 3.0, after a ramped step or when a state is restored: no input slopes from here on
    /// (FMI 3.0 has no call that sets or clears them).
    fn end_ramp(&mut self) {}

    /// Advances the model from `time` by `step_size`, both already checked: finite, the step > 0,
    /// the time the instance's own, the end within the experiment's stop time.
    fn step(&mut self, time: f64, step_size: f64, notes: &mut Notes) -> CallResult;

    /// Appends exactly [`Model::STATE_LENGTH`] bytes that [`Model::decode`] reads back bit for bit.
    fn encode(&self, bytes: &mut Vec<u8>);

    /// Reads what [`Model::encode`] wrote (`bytes` has [`Model::STATE_LENGTH`] bytes whose checksum
    /// is good), refusing with a reason what would not make a valid model.
    fn decode(bytes: &[u8]) -> Result<Self, String>;
}

/// `nValues` of FMI 3.0's getters and setters, for variables that are all scalars.
pub fn check_scalars(variables: usize, values: usize) -> CallResult {
    if values != variables {
        fail!("nValues = {values}, but the {variables} variables are scalars: one value each");
    }
    Ok(())
}

/// Any value reference given to the getters and setters of a type the FMU has no variables of.
pub fn no_variables_of_type(type_name: &str, references: &[u32]) -> CallResult {
    match references.first() {
        None => Ok(()),
        Some(vr) => fail!("value reference {vr} is not a variable of type {type_name}: this FMU has none"),
    }
}

/// The variable a value reference names, through the FMU's generated `lookup`, or the error an
/// unknown value reference gets.
pub fn resolve<V>(vr: u32, lookup: fn(u32) -> Option<V>) -> CallResult<V> {
    lookup(vr).ok_or_else(|| CallError(format!("unknown value reference {vr}")))
}

/// `fmi2Set*` of a parameter in `phase` (FMI 2.0.4, the footnotes to the state tables): fixed
/// parameters only before `fmi2ExitInitializationMode`; tunable ones also in stepComplete and in
/// event mode, but not in continuous-time mode, where only continuous inputs may be set.
pub fn check_settable(name: &str, tunable: bool, phase: Phase) -> CallResult {
    match phase {
        Phase::ContinuousTimeMode => fail!(
            "{name} is a parameter: in continuous-time mode only continuous inputs can be set (fmi2EnterEventMode first)"
        ),
        Phase::StepComplete | Phase::EventMode if !tunable => {
            fail!("{name} is a fixed parameter: it can be set only before initialisation ends (fmi2ExitInitializationMode, fmi3ExitInitializationMode)")
        }
        _ => Ok(()),
    }
}

/// `fmi2SetReal` of `name` (value reference `vr`): a value that is not a finite number is refused.
pub fn check_finite_setting(name: &str, value: f64, vr: u32) -> CallResult {
    if !value.is_finite() {
        fail!("{name} = {value} is not a finite number (value reference {vr})");
    }
    Ok(())
}

/// A seed of `fmi2GetDirectionalDerivative` (`dvKnown`) for the known `vr`: one that is not a
/// finite number is refused.
pub fn check_finite_seed(vr: u32, delta: f64) -> CallResult {
    if !delta.is_finite() {
        fail!("dvKnown for value reference {vr} = {delta} is not a finite number");
    }
    Ok(())
}

/// `fmi2Set*` of an output: always refused.
pub fn output_not_settable(name: &str) -> CallError {
    CallError(format!("{name} is an output: it cannot be set"))
}

/// `fmi2GetRealOutputDerivatives` of an FMU with maxOutputDerivativeOrder 1: refuses any other order
/// for the output `name`.
pub fn first_output_derivative(order: i32, name: &str) -> CallResult {
    if order != 1 {
        fail!("order {order} for {name}: this FMU provides first derivatives (maxOutputDerivativeOrder 1)");
    }
    Ok(())
}
