//! FMI 2.0's table of calls: every exported function that takes an instance, with the phases in
//! which the standard allows it for each interface.

use crate::state_machine::{CallTable, Interface, Phase, Version, CS_ANY, ME_ANY, NEVER, UNREACHED};
use Phase::{ContinuousTimeMode, Error, EventMode, InitializationMode, Instantiated, StepComplete, Terminated};

/// After initialisation began, whatever happened since (FMI 2.0.4's tables: the getters, the
/// directional derivatives).
const CS_READABLE: u16 = InitializationMode.bit() | StepComplete.bit() | Terminated.bit() | Error.bit();
const ME_READABLE: u16 =
    InitializationMode.bit() | EventMode.bit() | ContinuousTimeMode.bit() | Terminated.bit() | Error.bit();
const CS_SETTABLE: u16 = Instantiated.bit() | InitializationMode.bit() | StepComplete.bit();
/// fmi2SetReal: in ContinuousTimeMode too, for continuous inputs; the other types not there.
const ME_SET_REAL: u16 = Instantiated.bit() | InitializationMode.bit() | EventMode.bit() | ContinuousTimeMode.bit();
const ME_SETTABLE: u16 = Instantiated.bit() | InitializationMode.bit() | EventMode.bit();
const STEPPED: u16 = StepComplete.bit() | Terminated.bit();
const SOLVING: u16 = EventMode.bit() | ContinuousTimeMode.bit();
/// Every exported function of FMI 2.0 that takes an instance, written down once: its name without
/// `fmi2`, its parameters and result as in the standard's header, its body (in `crate::exports`
/// if both versions share it, else in this module's files), and
/// the phases in which the standard allows it for Co-Simulation (FMI 2.0.4, section 4.2.4) and for
/// Model Exchange (section 3.2.3); `NEVER` for a call of the other interface. The [`Call`] enum, its
/// names and its state table are made from it here, the exported shims in
/// [`crate::export_fmi2!`]: `fmi2_instance_calls!(MACRO ARGS)` hands the list to `$crate::MACRO!`
/// after `[ARGS]`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_instance_calls {
    ($then:ident $($args:tt)*) => {
        $crate::$then! { [$($args)*]
            SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status => set_debug_logging, CS_ANY, ME_ANY;
            FreeInstance(c: fmi2Component) -> () => free_instance, CS_ANY, ME_ANY;
            SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status => setup_experiment, Instantiated.bit(), Instantiated.bit();
            EnterInitializationMode(c: fmi2Component) -> fmi2Status => enter_initialization_mode, Instantiated.bit(), Instantiated.bit();
            ExitInitializationMode(c: fmi2Component) -> fmi2Status => exit_initialization_mode, InitializationMode.bit(), InitializationMode.bit();
            Terminate(c: fmi2Component) -> fmi2Status => terminate, StepComplete.bit(), SOLVING;
            Reset(c: fmi2Component) -> fmi2Status => reset, CS_ANY, ME_ANY;
            GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status => get_real, CS_READABLE, ME_READABLE;
            GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status => get_integer, CS_READABLE, ME_READABLE;
            GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status => get_boolean, CS_READABLE, ME_READABLE;
            GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status => get_string, CS_READABLE, ME_READABLE;
            SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status => set_real, CS_SETTABLE, ME_SET_REAL;
            SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status => set_integer, CS_SETTABLE, ME_SETTABLE;
            SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status => set_boolean, CS_SETTABLE, ME_SETTABLE;
            SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status => set_string, CS_SETTABLE, ME_SETTABLE;
            GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => get_fmu_state, CS_ANY, ME_ANY;
            SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status => set_fmu_state, CS_ANY, ME_ANY;
            FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => free_fmu_state, CS_ANY, ME_ANY;
            SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status => serialized_fmu_state_size, CS_ANY, ME_ANY;
            SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status => serialize_fmu_state, CS_ANY, ME_ANY;
            DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status => deserialize_fmu_state, CS_ANY, ME_ANY;
            GetDirectionalDerivative(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status => get_directional_derivative, CS_READABLE, ME_READABLE;
            SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status => set_real_input_derivatives, CS_SETTABLE, NEVER;
            GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status => get_real_output_derivatives, STEPPED | Error.bit(), NEVER;
            DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status => do_step, StepComplete.bit(), NEVER;
            CancelStep(c: fmi2Component) -> fmi2Status => cancel_step, UNREACHED, NEVER;
            GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status => get_status, STEPPED, NEVER;
            GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status => get_real_status, STEPPED, NEVER;
            GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status => get_integer_status, STEPPED, NEVER;
            GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status => get_boolean_status, STEPPED, NEVER;
            GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status => get_string_status, STEPPED, NEVER;
            EnterEventMode(c: fmi2Component) -> fmi2Status => enter_event_mode, NEVER, SOLVING;
            NewDiscreteStates(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status => new_discrete_states, NEVER, EventMode.bit();
            EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status => enter_continuous_time_mode, NEVER, EventMode.bit();
            CompletedIntegratorStep(c: fmi2Component, noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean) -> fmi2Status => completed_integrator_step, NEVER, ContinuousTimeMode.bit();
            SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status => set_time, NEVER, SOLVING;
            SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status => set_continuous_states, NEVER, ContinuousTimeMode.bit();
            GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status => get_derivatives, NEVER, SOLVING | Terminated.bit() | Error.bit();
            GetEventIndicators(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status => get_event_indicators, NEVER, ME_READABLE;
            GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status => get_continuous_states, NEVER, ME_READABLE;
            GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status => get_nominals_of_continuous_states, NEVER, Instantiated.bit() | SOLVING | Terminated.bit() | Error.bit();
        }
    };
}

crate::fmi2_instance_calls!(call_table "fmi2", Version::Fmi2, after_error = Phase::Error, step_complete = "StepComplete");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_machine::{CallTable, Phase};
    use Interface::{CoSimulation, ModelExchange};
    use Phase::{ContinuousTimeMode, Error, EventMode, InitializationMode, Instantiated, StepComplete, Terminated};

    #[test]
    fn the_main_paths_are_legal_and_each_interface_refuses_the_others_calls() {
        use Call::*;
        let co_simulation = [
            (Instantiated, SetupExperiment),
            (Instantiated, EnterInitializationMode),
            (InitializationMode, ExitInitializationMode),
            (StepComplete, DoStep),
            (StepComplete, Terminate),
            (Terminated, FreeInstance),
        ];
        for (phase, call) in co_simulation {
            assert!(call.is_allowed_in(phase, CoSimulation), "{call:?} in {phase:?}");
        }
        let model_exchange = [
            (Instantiated, EnterInitializationMode),
            (InitializationMode, ExitInitializationMode),
            (EventMode, NewDiscreteStates),
            (EventMode, EnterContinuousTimeMode),
            (ContinuousTimeMode, SetTime),
            (ContinuousTimeMode, SetContinuousStates),
            (ContinuousTimeMode, GetDerivatives),
            (ContinuousTimeMode, CompletedIntegratorStep),
            (ContinuousTimeMode, EnterEventMode),
            (EventMode, Terminate),
        ];
        for (phase, call) in model_exchange {
            assert!(call.is_allowed_in(phase, ModelExchange), "{call:?} in {phase:?}");
        }
        for phase in Phase::ALL {
            assert!(!DoStep.is_allowed_in(phase, ModelExchange), "DoStep in {phase:?}");
            assert!(!GetDerivatives.is_allowed_in(phase, CoSimulation), "GetDerivatives in {phase:?}");
        }
        assert!(SetRealInputDerivatives.is_allowed_in(Instantiated, CoSimulation));
        assert!(!SetRealInputDerivatives.is_allowed_in(Instantiated, ModelExchange));
        assert!(!GetReal.is_allowed_in(Instantiated, CoSimulation));
        assert!(GetReal.is_allowed_in(Error, ModelExchange) && Reset.is_allowed_in(Error, CoSimulation));
        assert!(!SetReal.is_allowed_in(Terminated, CoSimulation) && !SetReal.is_allowed_in(Error, ModelExchange));
        assert!(SetReal.is_allowed_in(ContinuousTimeMode, ModelExchange));
        assert!(!SetInteger.is_allowed_in(ContinuousTimeMode, ModelExchange));
        assert!(DoStep.belongs_to(CoSimulation) && !DoStep.belongs_to(ModelExchange));
        assert!(CancelStep.belongs_to(CoSimulation) && !CancelStep.belongs_to(ModelExchange));
    }
}
