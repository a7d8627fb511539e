//! FMI 3.0's table of calls: every exported function that takes an instance, with the states in
//! which the standard allows it for each interface (FMI 3.0.2, sections 2.3 "Common States", 3.2
//! and 4.2: each state's "Allowed Function Calls"). A failed call leaves the instance in
//! Terminated (section 2.3.1), so FMI 3.0 has no error state of its own.

use crate::state_machine::{CallTable, Interface, Phase, Version, CS_ANY, ME_ANY, NEVER, UNREACHED};
use Phase::{
    ContinuousTimeMode, EventMode, InitializationMode, Instantiated, IntermediateUpdateMode, StepComplete, Terminated,
};

/// The derivatives: from initialisation on.
const CS_READABLE: u16 = InitializationMode.bit() | StepComplete.bit() | Terminated.bit();
const ME_READABLE: u16 = InitializationMode.bit() | EventMode.bit() | ContinuousTimeMode.bit() | Terminated.bit();
/// The getters: in Instantiated too, for the start values (FMI 3.0.2's table of that state).
const CS_GETTABLE: u16 = Instantiated.bit() | CS_READABLE;
const ME_GETTABLE: u16 = Instantiated.bit() | ME_READABLE;
/// The setters: until terminated; in Continuous-Time Mode for continuous inputs only (the model
/// refuses the rest); in Intermediate Update Mode for the registered inputs only (the instance
/// refuses the rest). The getters are not allowed there: the FMU calls back with
/// intermediateVariableGetAllowed = false.
const CS_SETTABLE: u16 =
    Instantiated.bit() | InitializationMode.bit() | StepComplete.bit() | IntermediateUpdateMode.bit();
const ME_SETTABLE: u16 = Instantiated.bit() | InitializationMode.bit() | EventMode.bit() | ContinuousTimeMode.bit();
/// Event Mode's own calls (and fmi3SetInterval*'s there: section 2.2.8, tunable clocks); in
/// Co-Simulation only with event mode, which this layer never enters.
const EVENT: u16 = EventMode.bit();
const INITIALIZING: u16 = InitializationMode.bit();
const SOLVING: u16 = EventMode.bit() | ContinuousTimeMode.bit();

/// Every exported function of FMI 3.0 that takes an instance, written down once, as
/// [`crate::fmi2_instance_calls!`] is for FMI 2.0: its name without `fmi3`, its parameters and
/// result as in the standard's header, its body (in `crate::exports` if both versions share it,
/// else in this module's files), and the states in which it is legal for Co-Simulation and for
/// Model Exchange. `fmi3ActivateModelPartition` is Scheduled Execution's, which no FMU here offers.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_instance_calls {
    ($then:ident $($args:tt)*) => {
        $crate::$then! { [$($args)*]
            SetDebugLogging(instance: fmi3Instance, loggingOn: fmi3Boolean, nCategories: usize, categories: *const fmi3String) -> fmi3Status => set_debug_logging, CS_ANY, ME_ANY;
            FreeInstance(instance: fmi3Instance) -> () => free_instance, CS_ANY, ME_ANY;
            EnterInitializationMode(instance: fmi3Instance, toleranceDefined: fmi3Boolean, tolerance: fmi3Float64, startTime: fmi3Float64, stopTimeDefined: fmi3Boolean, stopTime: fmi3Float64) -> fmi3Status => enter_initialization_mode, Instantiated.bit(), Instantiated.bit();
            ExitInitializationMode(instance: fmi3Instance) -> fmi3Status => exit_initialization_mode, InitializationMode.bit(), InitializationMode.bit();
            EnterEventMode(instance: fmi3Instance) -> fmi3Status => enter_event_mode, StepComplete.bit(), ContinuousTimeMode.bit();
            Terminate(instance: fmi3Instance) -> fmi3Status => terminate, StepComplete.bit(), SOLVING;
            Reset(instance: fmi3Instance) -> fmi3Status => reset, CS_ANY, ME_ANY;
            GetFloat32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Float32, nValues: usize) -> fmi3Status => get_float32, CS_GETTABLE, ME_GETTABLE;
            GetFloat64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Float64, nValues: usize) -> fmi3Status => get_float64, CS_GETTABLE, ME_GETTABLE;
            GetInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int8, nValues: usize) -> fmi3Status => get_int8, CS_GETTABLE, ME_GETTABLE;
            GetUInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt8, nValues: usize) -> fmi3Status => get_uint8, CS_GETTABLE, ME_GETTABLE;
            GetInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int16, nValues: usize) -> fmi3Status => get_int16, CS_GETTABLE, ME_GETTABLE;
            GetUInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt16, nValues: usize) -> fmi3Status => get_uint16, CS_GETTABLE, ME_GETTABLE;
            GetInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int32, nValues: usize) -> fmi3Status => get_int32, CS_GETTABLE, ME_GETTABLE;
            GetUInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt32, nValues: usize) -> fmi3Status => get_uint32, CS_GETTABLE, ME_GETTABLE;
            GetInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int64, nValues: usize) -> fmi3Status => get_int64, CS_GETTABLE, ME_GETTABLE;
            GetUInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt64, nValues: usize) -> fmi3Status => get_uint64, CS_GETTABLE, ME_GETTABLE;
            GetBoolean(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Boolean, nValues: usize) -> fmi3Status => get_boolean, CS_GETTABLE, ME_GETTABLE;
            GetString(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3String, nValues: usize) -> fmi3Status => get_string, CS_GETTABLE, ME_GETTABLE;
            GetBinary(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) -> fmi3Status => get_binary, CS_GETTABLE, ME_GETTABLE;
            GetClock(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Clock) -> fmi3Status => get_clock, EVENT, EVENT;
            SetFloat32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Float32, nValues: usize) -> fmi3Status => set_float32, CS_SETTABLE, ME_SETTABLE;
            SetFloat64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Float64, nValues: usize) -> fmi3Status => set_float64, CS_SETTABLE, ME_SETTABLE;
            SetInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int8, nValues: usize) -> fmi3Status => set_int8, CS_SETTABLE, ME_SETTABLE;
            SetUInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt8, nValues: usize) -> fmi3Status => set_uint8, CS_SETTABLE, ME_SETTABLE;
            SetInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int16, nValues: usize) -> fmi3Status => set_int16, CS_SETTABLE, ME_SETTABLE;
            SetUInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt16, nValues: usize) -> fmi3Status => set_uint16, CS_SETTABLE, ME_SETTABLE;
            SetInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int32, nValues: usize) -> fmi3Status => set_int32, CS_SETTABLE, ME_SETTABLE;
            SetUInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt32, nValues: usize) -> fmi3Status => set_uint32, CS_SETTABLE, ME_SETTABLE;
            SetInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int64, nValues: usize) -> fmi3Status => set_int64, CS_SETTABLE, ME_SETTABLE;
            SetUInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt64, nValues: usize) -> fmi3Status => set_uint64, CS_SETTABLE, ME_SETTABLE;
            SetBoolean(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Boolean, nValues: usize) -> fmi3Status => set_boolean, CS_SETTABLE, ME_SETTABLE;
            SetString(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3String, nValues: usize) -> fmi3Status => set_string, CS_SETTABLE, ME_SETTABLE;
            SetBinary(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) -> fmi3Status => set_binary, CS_SETTABLE, ME_SETTABLE;
            SetClock(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Clock) -> fmi3Status => set_clock, EVENT, EVENT;
            GetNumberOfVariableDependencies(instance: fmi3Instance, valueReference: fmi3ValueReference, nDependencies: *mut usize) -> fmi3Status => get_number_of_variable_dependencies, CS_READABLE | Instantiated.bit(), ME_READABLE | Instantiated.bit();
            GetVariableDependencies(instance: fmi3Instance, dependent: fmi3ValueReference, elementIndicesOfDependent: *mut usize, independents: *mut fmi3ValueReference, elementIndicesOfIndependents: *mut usize, dependencyKinds: *mut fmi3DependencyKind, nDependencies: usize) -> fmi3Status => get_variable_dependencies, CS_READABLE | Instantiated.bit(), ME_READABLE | Instantiated.bit();
            GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status => get_fmu_state, CS_ANY, ME_ANY;
            SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status => set_fmu_state, CS_ANY, ME_ANY;
            FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status => free_fmu_state, CS_ANY, ME_ANY;
            SerializedFMUStateSize(instance: fmi3Instance, FMUState: fmi3FMUState, size: *mut usize) -> fmi3Status => serialized_fmu_state_size, CS_ANY, ME_ANY;
            SerializeFMUState(instance: fmi3Instance, FMUState: fmi3FMUState, serializedState: *mut fmi3Byte, size: usize) -> fmi3Status => serialize_fmu_state, CS_ANY, ME_ANY;
            DeserializeFMUState(instance: fmi3Instance, serializedState: *const fmi3Byte, size: usize, FMUState: *mut fmi3FMUState) -> fmi3Status => deserialize_fmu_state, CS_ANY, ME_ANY;
            GetDirectionalDerivative(instance: fmi3Instance, unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64, nSensitivity: usize) -> fmi3Status => get_directional_derivative, CS_READABLE | EVENT, ME_READABLE;
            GetAdjointDerivative(instance: fmi3Instance, unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64, nSensitivity: usize) -> fmi3Status => get_adjoint_derivative, CS_READABLE | EVENT, ME_READABLE;
            EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status => enter_configuration_mode, Instantiated.bit() | StepComplete.bit() | EVENT, Instantiated.bit() | EVENT;
            ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status => exit_configuration_mode, UNREACHED, UNREACHED;
            GetIntervalDecimal(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status => get_interval_decimal, INITIALIZING | EVENT, INITIALIZING | EVENT;
            GetIntervalFraction(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status => get_interval_fraction, INITIALIZING | EVENT, INITIALIZING | EVENT;
            GetShiftDecimal(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, shifts: *mut fmi3Float64) -> fmi3Status => get_shift_decimal, INITIALIZING, INITIALIZING;
            GetShiftFraction(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status => get_shift_fraction, INITIALIZING, INITIALIZING;
            SetIntervalDecimal(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, intervals: *const fmi3Float64) -> fmi3Status => set_interval_decimal, INITIALIZING | EVENT, INITIALIZING | EVENT;
            SetIntervalFraction(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status => set_interval_fraction, INITIALIZING | EVENT, INITIALIZING | EVENT;
            SetShiftDecimal(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, shifts: *const fmi3Float64) -> fmi3Status => set_shift_decimal, INITIALIZING, INITIALIZING;
            SetShiftFraction(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status => set_shift_fraction, INITIALIZING, INITIALIZING;
            EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status => evaluate_discrete_states, EVENT, EVENT;
            UpdateDiscreteStates(instance: fmi3Instance, discreteStatesNeedUpdate: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean, nominalsOfContinuousStatesChanged: *mut fmi3Boolean, valuesOfContinuousStatesChanged: *mut fmi3Boolean, nextEventTimeDefined: *mut fmi3Boolean, nextEventTime: *mut fmi3Float64) -> fmi3Status => update_discrete_states, EVENT, EVENT;
            EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status => enter_continuous_time_mode, NEVER, EVENT;
            CompletedIntegratorStep(instance: fmi3Instance, noSetFMUStatePriorToCurrentPoint: fmi3Boolean, enterEventMode: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean) -> fmi3Status => completed_integrator_step, NEVER, ContinuousTimeMode.bit();
            SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status => set_time, NEVER, ContinuousTimeMode.bit();
            SetContinuousStates(instance: fmi3Instance, continuousStates: *const fmi3Float64, nContinuousStates: usize) -> fmi3Status => set_continuous_states, NEVER, ContinuousTimeMode.bit();
            GetContinuousStateDerivatives(instance: fmi3Instance, derivatives: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status => get_derivatives, NEVER, ME_READABLE;
            GetEventIndicators(instance: fmi3Instance, eventIndicators: *mut fmi3Float64, nEventIndicators: usize) -> fmi3Status => get_event_indicators, NEVER, ME_READABLE;
            GetContinuousStates(instance: fmi3Instance, continuousStates: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status => get_continuous_states, NEVER, ME_READABLE;
            GetNominalsOfContinuousStates(instance: fmi3Instance, nominals: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status => get_nominals_of_continuous_states, NEVER, ME_READABLE;
            GetNumberOfEventIndicators(instance: fmi3Instance, nEventIndicators: *mut usize) -> fmi3Status => get_number_of_event_indicators, NEVER, Instantiated.bit() | EVENT;
            GetNumberOfContinuousStates(instance: fmi3Instance, nContinuousStates: *mut usize) -> fmi3Status => get_number_of_continuous_states, NEVER, Instantiated.bit() | EVENT;
            EnterStepMode(instance: fmi3Instance) -> fmi3Status => enter_step_mode, EVENT, NEVER;
            GetOutputDerivatives(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, orders: *const fmi3Int32, values: *mut fmi3Float64, nValues: usize) -> fmi3Status => get_output_derivatives, StepComplete.bit() | Terminated.bit(), NEVER;
            DoStep(instance: fmi3Instance, currentCommunicationPoint: fmi3Float64, communicationStepSize: fmi3Float64, noSetFMUStatePriorToCurrentPoint: fmi3Boolean, eventHandlingNeeded: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean, earlyReturn: *mut fmi3Boolean, lastSuccessfulTime: *mut fmi3Float64) -> fmi3Status => do_step, StepComplete.bit(), NEVER;
            ActivateModelPartition(instance: fmi3Instance, clockReference: fmi3ValueReference, activationTime: fmi3Float64) -> fmi3Status => activate_model_partition, NEVER, NEVER;
        }
    };
}

crate::fmi3_instance_calls!(call_table "fmi3", Version::Fmi3, after_error = Phase::Terminated, step_complete = "StepMode");

#[cfg(test)]
mod tests {
    use super::*;
    use Interface::{CoSimulation, ModelExchange};

    #[test]
    fn the_main_paths_are_legal_and_the_interfaces_keep_their_own_calls() {
        use Call::*;
        for (phase, call) in [
            (Instantiated, EnterInitializationMode),
            (InitializationMode, ExitInitializationMode),
            (StepComplete, DoStep),
            (StepComplete, GetOutputDerivatives),
            (StepComplete, Terminate),
            (Terminated, GetFloat64),
            (Terminated, Reset),
        ] {
            assert!(call.is_allowed_in(phase, CoSimulation), "{call:?} in {phase:?}");
        }
        for (phase, call) in [
            (EventMode, UpdateDiscreteStates),
            (EventMode, EnterContinuousTimeMode),
            (ContinuousTimeMode, SetTime),
            (ContinuousTimeMode, GetContinuousStateDerivatives),
            (ContinuousTimeMode, CompletedIntegratorStep),
            (ContinuousTimeMode, EnterEventMode),
        ] {
            assert!(call.is_allowed_in(phase, ModelExchange), "{call:?} in {phase:?}");
        }
        assert!(GetFloat64.is_allowed_in(Instantiated, CoSimulation), "the start values");
        assert!(
            !GetDirectionalDerivative.is_allowed_in(Instantiated, CoSimulation),
            "no derivatives before initialisation"
        );
        assert!(!SetFloat64.is_allowed_in(Terminated, ModelExchange));
        assert!(!DoStep.belongs_to(ModelExchange) && !SetTime.belongs_to(CoSimulation));
        assert!(ExitConfigurationMode.belongs_to(CoSimulation), "legal only in a state never entered");
        assert!(!ActivateModelPartition.belongs_to(CoSimulation) && !ActivateModelPartition.belongs_to(ModelExchange));
        assert_eq!(<Call as CallTable>::phase_name(StepComplete), "StepMode");
    }
}
