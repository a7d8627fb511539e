//! One FMU instance: the state machine's phase, the experiment, the time and the model behind
//! them. Safe Rust: the exports hand it checked slices and strings, and it answers with `Result`.

use crate::error::{CallError, CallResult};
use crate::fail;
use crate::logger::{Category, Logger, Status};
use crate::model::{Model, Notes};
use crate::state_machine::{CallTable, Interface, Phase};

mod fmi3;
mod model_exchange;

pub use fmi3::IntermediateUpdate;

/// A master's rounding of its time points, in units of the last place: FMPy sums t + h or
/// computes n·h, libcosim converts integer nanoseconds; each is off by an ulp or two.
const ROUNDING_ULPS: f64 = 16.0;

/// A master's rounding as a fraction of the step it asks for (a master that computes its time from
/// a coarser clock, or in single steps of a different size).
const ROUNDING_OF_STEP: f64 = 1e-9;

/// How far a master's time point may lie from the FMU's by rounding alone, for times of the
/// magnitudes given (the point, the FMU's time, the start: a master that counts from a start of
/// -10 is off by ulps of 10 near t = 0).
fn rounding(magnitudes: [f64; 3]) -> f64 {
    ROUNDING_ULPS * f64::EPSILON * magnitudes.iter().fold(0.0f64, |largest, m| largest.max(m.abs()))
}

/// How far past the stop time a step may end: a master's rounding, and FMPy's own (it treats a
/// point within 1e-9 relative of the stop time as the stop time).
pub fn stop_slack(end: f64, stop: f64, start: f64) -> f64 {
    rounding([end, stop, start]).max(ROUNDING_OF_STEP * stop.abs().max(1.0))
}

/// An experiment's time frame, from `fmi2SetupExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Everything that determines the instance's future: what `fmi2GetFMUstate` captures and
/// `fmi2SerializeFMUstate` writes. The logger and the current call's status are not part of it.
#[derive(Clone, Debug)]
pub struct Simulation<M> {
    pub interface: Interface,
    pub phase: Phase,
    pub experiment: Experiment,
    pub time: f64,
    /// Where the last step started (the FMU's time then); equal to `time` before the first step.
    /// A step may not start as far back as this: the rounding a master is allowed stays below
    /// half of the last step.
    pub step_start: f64,
    pub model: M,
}

impl<M> Simulation<M> {
    /// Whether a step from `t` (not the FMU's time) continues it within a master's rounding: 16
    /// ulps or 1e-9 of the step, whichever is larger, but less than half of the last step, so a
    /// step never starts where the last one started. Out of line: the usual step starts exactly.
    #[cold]
    #[inline(never)]
    fn continues_within_rounding(&self, t: f64, step_size: f64) -> bool {
        let since_last_step = self.time - self.step_start;
        let mut tolerance = rounding([t, self.time, self.experiment.start_time]).max(ROUNDING_OF_STEP * step_size);
        if since_last_step > 0.0 {
            tolerance = tolerance.min(0.5 * since_last_step);
        }
        t.is_finite() && (t - self.time).abs() <= tolerance
    }
}

impl<M: Model> Simulation<M> {
    /// Just instantiated for `interface`, with the start values of modelDescription.xml.
    pub fn new(interface: Interface) -> CallResult<Self> {
        Ok(Self {
            interface,
            phase: Phase::Instantiated,
            experiment: Experiment { start_time: 0.0, stop_time: None },
            time: 0.0,
            step_start: 0.0,
            model: M::instantiate()?,
        })
    }
}

/// An `fmi2FMUstate` as the master holds it: the address of one of the instance's saved states.
pub type StateHandle = *mut std::ffi::c_void;

pub struct Instance<M: Model> {
    logger: Logger,
    /// The worst status reported during the current call.
    status: Status,
    simulation: Simulation<M>,
    /// The FMU states handed out, owned here: `fmi2FreeInstance` frees what the master left, and a
    /// handle is only ever compared with these addresses, never followed, so a foreign or freed
    /// one is refused safely. (Boxed, so an address stays put while the list grows.)
    saved_states: Vec<Box<Simulation<M>>>,
    /// FMI 3.0 Co-Simulation's intermediate update, as instantiated: not part of an FMU state.
    intermediate_update: Option<IntermediateUpdate>,
    /// Whether FMI 3.0's Step Mode has seen a set since the last step: a get must not follow it.
    set_since_step: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(logger: Logger, interface: Interface) -> CallResult<Self> {
        let simulation = Simulation::new(interface)?;
        Ok(Self {
            logger,
            status: Status::Ok,
            simulation,
            saved_states: Vec::new(),
            intermediate_update: None,
            set_since_step: false,
        })
    }

    pub fn phase(&self) -> Phase {
        self.simulation.phase
    }

    pub fn interface(&self) -> Interface {
        self.simulation.interface
    }

    /// Starts a call: checks that it is legal now and resets the call's status.
    #[inline]
    pub fn begin<C: CallTable>(&mut self, call: C) -> CallResult {
        self.status = Status::Ok;
        if !call.is_allowed_in(self.phase(), self.interface()) {
            return Err(self.illegal(call));
        }
        Ok(())
    }

    #[cold]
    fn illegal<C: CallTable>(&self, call: C) -> CallError {
        let interface = self.interface();
        if call.belongs_to(interface) {
            CallError(format!("illegal call sequence: not allowed in state {}", C::phase_name(self.phase())))
        } else if call.belongs_to(interface.other()) {
            let only = interface.other().name();
            CallError(format!(
                "illegal call sequence: a {only} function only: this instance was instantiated for {}",
                interface.name()
            ))
        } else {
            CallError(format!("illegal call sequence: not a function of {}", interface.name()))
        }
    }

    /// Resumes a call after a callback into the importer, whose own calls reset the status.
    pub fn resume(&mut self) -> CallResult {
        self.status = Status::Ok;
        Ok(())
    }

    /// Ends a call: the worst status it reported, or `fmi2Error` (and the error state) if it failed.
    #[inline]
    pub fn finish<C: CallTable>(&mut self, call: C, result: CallResult) -> Status {
        match result {
            Ok(()) => self.status,
            Err(error) => self.fail(call, error),
        }
    }

    #[cold]
    fn fail<C: CallTable>(&mut self, call: C, CallError(message): CallError) -> Status {
        self.logger.log(Status::Error, Category::StatusError, &format!("{}: {message}", call.name()));
        self.simulation.phase = C::AFTER_ERROR;
        Status::Error
    }

    /// Reports a warning or discard: the call goes on, and returns at least this status.
    pub fn report(&mut self, status: Status, message: &str) {
        Notes::new(&self.logger, &mut self.status).report(status, message);
    }

    /// Logs a call, `function(arguments)`, when `logCalls` is on; the text is built only then.
    #[inline]
    pub fn trace(&self, function: &str, arguments: impl FnOnce() -> String) {
        if self.logger.is_enabled(Category::Calls) {
            self.log_call(function, arguments);
        }
    }

    /// The formatting and logging of [`Self::trace`], out of the callers' hot paths (whose closures
    /// are `move`, so that they do not spill their locals for it either).
    #[cold]
    #[inline(never)]
    fn log_call(&self, function: &str, arguments: impl FnOnce() -> String) {
        self.logger.log(Status::Ok, Category::Calls, &format!("{function}({})", arguments()));
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) {
        let unknown = self.logger.set_debug_logging(on, categories);
        if !unknown.is_empty() {
            self.report(Status::Warning, &format!("SetDebugLogging: unknown log categories {unknown:?} ignored"));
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
        self.simulation.step_start = self.simulation.time;
        self.simulation.phase = Phase::InitializationMode;
    }

    /// Co-Simulation steps from here; Model Exchange starts with an event.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        let time = self.simulation.time;
        self.simulation.model.exit_initialization_mode(time, &mut Notes::new(&self.logger, &mut self.status))?;
        self.simulation.phase = match self.interface() {
            Interface::CoSimulation => Phase::StepComplete,
            Interface::ModelExchange => Phase::EventMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.simulation.phase = Phase::Terminated;
    }

    /// Back to the just-instantiated state with the start values; debug-logging settings and the
    /// interface stay.
    pub fn reset(&mut self) -> CallResult {
        self.simulation = Simulation::new(self.interface())?;
        self.set_since_step = false;
        Ok(())
    }

    pub fn simulation(&self) -> &Simulation<M> {
        &self.simulation
    }

    fn saved_state_index(&self, handle: StateHandle) -> CallResult<usize> {
        let found = self.saved_states.iter().position(|saved| std::ptr::eq(&**saved, handle.cast::<Simulation<M>>()));
        found.ok_or_else(|| CallError(format!("FMUstate {handle:?} is not a state of this instance (or was freed)")))
    }

    /// The saved state behind a handle.
    pub fn saved_state(&self, handle: StateHandle) -> CallResult<&Simulation<M>> {
        Ok(&self.saved_states[self.saved_state_index(handle)?])
    }

    /// Keeps `simulation` in the saved state behind `handle`, or in a new one if `handle` is null;
    /// returns the state's handle.
    pub fn keep_state(&mut self, handle: StateHandle, simulation: Simulation<M>) -> CallResult<StateHandle> {
        if handle.is_null() {
            self.saved_states.push(Box::new(simulation));
            let kept = self.saved_states.last().map(|saved| &**saved as *const Simulation<M>);
            return Ok(kept.unwrap_or(std::ptr::null()).cast_mut().cast());
        }
        let index = self.saved_state_index(handle)?;
        *self.saved_states[index] = simulation;
        Ok(handle)
    }

    /// `fmi2SetFMUstate`, `fmi3SetFMUState`: everything that determines the future, as it was captured, by an
    /// instance of the same interface.
    pub fn restore_state(&mut self, handle: StateHandle) -> CallResult {
        let index = self.saved_state_index(handle)?;
        let saved = self.saved_states[index].interface;
        if saved != self.interface() {
            fail!("the FMUstate is a {} state; this instance is for {}", saved.name(), self.interface().name());
        }
        self.simulation.clone_from(&self.saved_states[index]);
        self.set_since_step = false;
        Ok(())
    }

    pub fn free_state(&mut self, handle: StateHandle) -> CallResult {
        let index = self.saved_state_index(handle)?;
        self.saved_states.swap_remove(index);
        Ok(())
    }

    #[inline]
    pub fn get_real(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        self.simulation.model.get_real(self.simulation.time, references, values)
    }

    #[inline]
    pub fn set_real(&mut self, references: &[u32], values: &[f64]) -> CallResult {
        self.simulation.model.set_real(self.simulation.phase, references, values)
    }

    pub fn get_integer(&self, references: &[u32], values: &mut [i32]) -> CallResult {
        self.simulation.model.get_integer(references, values)
    }

    pub fn set_integer(&mut self, references: &[u32], values: &[i32]) -> CallResult {
        self.simulation.model.set_integer(self.simulation.phase, references, values)
    }

    pub fn get_boolean(&self, references: &[u32], values: &mut [i32]) -> CallResult {
        self.simulation.model.get_boolean(references, values)
    }

    pub fn set_boolean(&mut self, references: &[u32], values: &[i32]) -> CallResult {
        self.simulation.model.set_boolean(self.simulation.phase, references, values)
    }

    pub fn set_input_derivatives(&mut self, references: &[u32], orders: &[i32], values: &[f64]) -> CallResult {
        self.simulation.model.set_input_derivatives(references, orders, values)
    }

    pub fn get_output_derivatives(&self, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        self.simulation.model.get_output_derivatives(self.simulation.time, references, orders, values)
    }

    pub fn get_directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> CallResult {
        self.simulation.model.get_directional_derivative(self.simulation.time, unknowns, knowns, seed, result)
    }

    /// One step of the model, from the instance's time only (up to a master's rounding, and never
    /// from where the last step started), that advances the time and ends within the stop time.
    #[inline]
    pub fn do_step(&mut self, current_communication_point: f64, step_size: f64) -> CallResult {
        let end = self.check_step(current_communication_point, step_size)?;
        let sim = &mut self.simulation;
        sim.model.step(sim.time, step_size, &mut Notes::new(&self.logger, &mut self.status))?;
        sim.step_start = sim.time;
        sim.time = end;
        self.set_since_step = false;
        Ok(())
    }

    /// Where a step of `step_size` from `current_communication_point` ends, if [`Self::do_step`]
    /// may take it.
    #[inline]
    pub fn check_step(&self, current_communication_point: f64, step_size: f64) -> CallResult<f64> {
        let sim = &self.simulation;
        let t = current_communication_point;
        if !(step_size.is_finite() && step_size > 0.0) {
            fail!("communicationStepSize = {step_size} must be finite and > 0");
        }
        // A master that passes the FMU's own time needs no tolerance worked out.
        if t != sim.time && !sim.continues_within_rounding(t, step_size) {
            fail!("currentCommunicationPoint = {t} but the FMU is at time {}: steps must follow each other", sim.time);
        }
        let end = t + step_size;
        if end <= sim.time {
            fail!(
                "a step of {step_size} from {t} ends at {end}, not after the FMU's time {}: too short to advance it",
                sim.time
            );
        }
        if !end.is_finite() {
            fail!("a step of {step_size} from {t} ends beyond the range of f64");
        }
        if let Some(stop) = sim.experiment.stop_time {
            // The slack (never negative) is worked out only for a step that ends past the stop.
            if end > stop && end > stop + stop_slack(end, stop, sim.experiment.start_time) {
                fail!("a step to {end} passes the stopTime {stop} given when the experiment was set up");
            }
        }
        Ok(end)
    }

    pub fn time(&self) -> f64 {
        self.simulation.time
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The least model: no variables, and a count of its steps.
    #[derive(Clone, Debug)]
    struct Steps(u32);

    impl Model for Steps {
        const MODEL_IDENTIFIER: &'static str = "Steps";
        const GUID: &'static str = "{steps}";
        const STATE_MAGIC: [u8; 8] = *b"STEPSTEP";
        const STATE_LENGTH: usize = 4;

        fn instantiate() -> CallResult<Self> {
            Ok(Self(0))
        }

        fn get_real(&self, _: f64, references: &[u32], _: &mut [f64]) -> CallResult {
            crate::model::no_variables_of_type("Real", references)
        }

        fn set_real(&mut self, _: Phase, references: &[u32], _: &[f64]) -> CallResult {
            crate::model::no_variables_of_type("Real", references)
        }

        fn step(&mut self, _: f64, _: f64, _: &mut Notes) -> CallResult {
            self.0 += 1;
            Ok(())
        }

        fn encode(&self, bytes: &mut Vec<u8>) {
            bytes.extend_from_slice(&self.0.to_le_bytes());
        }

        fn decode(bytes: &[u8]) -> Result<Self, String> {
            Ok(Self(crate::state_codec::Reader::new(bytes).u32()?))
        }
    }

    fn stepping() -> Instance<Steps> {
        let logger = Logger::silent();
        let mut instance = Instance::<Steps>::new(logger, Interface::CoSimulation).unwrap();
        instance.setup_experiment(0.0, Some(2.0)).unwrap();
        instance.enter_initialization_mode();
        instance.exit_initialization_mode().unwrap();
        instance
    }

    #[test]
    fn communication_points_allow_rounding_but_not_gaps() {
        let mut instance = stepping();
        for i in 0..1000 {
            // Accumulated 1e-3 drifts away from i * 1e-3 by rounding: accepted.
            let t = (0..i).map(|_| 1e-3).sum::<f64>();
            instance.do_step(t, 1e-3).unwrap();
        }
        assert_eq!(instance.simulation().model.0, 1000);
        assert!(instance.do_step(1.5, 1e-3).is_err());
        assert!(instance.do_step(instance.time(), 0.0).is_err());
        assert!(instance.do_step(instance.time(), f64::NAN).is_err());
        assert!(instance.do_step(instance.time(), 1.5).unwrap_err().0.contains("stopTime"));
        assert_eq!(instance.simulation().model.0, 1000, "a refused step does not reach the model");
    }

    #[test]
    fn a_state_round_trips_through_its_bytes_and_damage_is_refused() {
        let mut instance = stepping();
        instance.do_step(0.0, 0.25).unwrap();
        let bytes = crate::state_codec::encode(instance.simulation());
        let back = crate::state_codec::decode::<Steps>(&bytes).unwrap();
        assert_eq!((back.model.0, back.time, back.phase), (1, 0.25, Phase::StepComplete));
        assert_eq!(back.experiment, Experiment { start_time: 0.0, stop_time: Some(2.0) });
        let mut damaged = bytes.clone();
        damaged[bytes.len() - 9] ^= 1;
        assert!(crate::state_codec::decode::<Steps>(&damaged).unwrap_err().contains("checksum"));
        crate::state_codec::reseal(&mut damaged);
        assert_eq!(crate::state_codec::decode::<Steps>(&damaged).unwrap().model.0, 1 + (1 << 24));
    }
}
