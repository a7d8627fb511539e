//! The FMI 2.0 Co-Simulation state machine: one table of which call is legal in which state.
//!
//! States the standard defines but this FMU never enters (stepInProgress, stepFailed, stepCanceled:
//! a step never pends or fails half-way; fatal: nothing is shared between instances) are left out.

/// Where an instance is in its life.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// After any `fmi2Error`: only reads, reset and free remain.
    Error,
}

impl Phase {
    #[inline]
    const fn bit(self) -> u8 {
        1 << self as u8
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "InitializationMode",
            Self::StepComplete => "StepComplete",
            Self::Terminated => "Terminated",
            Self::Error => "Error",
        }
    }
}

const ANY: u8 = Phase::Instantiated.bit()
    | Phase::InitializationMode.bit()
    | Phase::StepComplete.bit()
    | Phase::Terminated.bit()
    | Phase::Error.bit();
const READABLE: u8 =
    Phase::InitializationMode.bit() | Phase::StepComplete.bit() | Phase::Terminated.bit() | Phase::Error.bit();
const SETTABLE: u8 = Phase::Instantiated.bit() | Phase::InitializationMode.bit() | Phase::StepComplete.bit();
const STEPPED: u8 = Phase::StepComplete.bit() | Phase::Terminated.bit();
/// Only legal while a step is pending, which never happens here (fmi2CancelStep).
const NEVER: u8 = 0;

/// Every exported function that takes an instance, written down once: its name without `fmi2`, its
/// parameters and result as in the standard's header, its generic body in [`crate::exports`], and
/// the phases in which the standard allows it (FMI 2.0.4, section 4.2.4). The [`Call`] enum, its
/// names and its state table are made from it here, the exported shims in
/// [`crate::export_fmi2!`]: `fmi2_instance_calls!(MACRO ARGS)` hands the list to `$crate::MACRO!`
/// after `[ARGS]`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_instance_calls {
    ($then:ident $($args:tt)*) => {
        $crate::$then! { [$($args)*]
            SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status => set_debug_logging, ANY;
            FreeInstance(c: fmi2Component) -> () => free_instance, ANY;
            SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status => setup_experiment, Phase::Instantiated.bit();
            EnterInitializationMode(c: fmi2Component) -> fmi2Status => enter_initialization_mode, Phase::Instantiated.bit();
            ExitInitializationMode(c: fmi2Component) -> fmi2Status => exit_initialization_mode, Phase::InitializationMode.bit();
            Terminate(c: fmi2Component) -> fmi2Status => terminate, Phase::StepComplete.bit();
            Reset(c: fmi2Component) -> fmi2Status => reset, ANY;
            GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status => get_real, READABLE;
            GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status => get_integer, READABLE;
            GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status => get_boolean, READABLE;
            GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status => get_string, READABLE;
            SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status => set_real, SETTABLE;
            SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status => set_integer, SETTABLE;
            SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status => set_boolean, SETTABLE;
            SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status => set_string, SETTABLE;
            GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => get_fmu_state, ANY;
            SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status => set_fmu_state, ANY;
            FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => free_fmu_state, ANY;
            SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status => serialized_fmu_state_size, ANY;
            SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status => serialize_fmu_state, ANY;
            DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status => deserialize_fmu_state, ANY;
            GetDirectionalDerivative(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status => get_directional_derivative, READABLE;
            SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status => set_real_input_derivatives, SETTABLE;
            GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status => get_real_output_derivatives, STEPPED | Phase::Error.bit();
            DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status => do_step, Phase::StepComplete.bit();
            CancelStep(c: fmi2Component) -> fmi2Status => cancel_step, NEVER;
            GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status => get_status, STEPPED;
            GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status => get_real_status, STEPPED;
            GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status => get_integer_status, STEPPED;
            GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status => get_boolean_status, STEPPED;
            GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status => get_string_status, STEPPED;
        }
    };
}

/// The [`Call`] enum from the list: its variants, names and legal phases.
#[doc(hidden)]
#[macro_export]
macro_rules! call_table {
    ([] $($call:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $allowed:expr;)*) => {
        /// Every exported function that takes an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $($call),*
        }

        impl Call {
            /// The phases in which the standard allows the call, one bit per [`Phase`].
            #[inline]
            const fn allowed(self) -> u8 {
                match self {
                    $(Call::$call => $allowed),*
                }
            }

            /// The exported function's name, for messages and traces. Inline, so that a trace's
            /// name is a constant in the exports, not a call on every call.
            #[inline]
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => concat!("fmi2", stringify!($call))),*
                }
            }
        }
    };
}

crate::fmi2_instance_calls!(call_table);

impl Call {
    #[inline]
    pub fn is_allowed_in(self, phase: Phase) -> bool {
        self.allowed() & phase.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_main_path_is_legal_and_stepping_outside_it_is_not() {
        use Call::*;
        use Phase::*;
        let path = [
            (Instantiated, SetupExperiment),
            (Instantiated, EnterInitializationMode),
            (InitializationMode, ExitInitializationMode),
            (StepComplete, DoStep),
            (StepComplete, Terminate),
            (Terminated, FreeInstance),
        ];
        for (phase, call) in path {
            assert!(call.is_allowed_in(phase), "{call:?} in {phase:?}");
        }
        for phase in [Instantiated, InitializationMode, Terminated, Error] {
            assert!(!DoStep.is_allowed_in(phase), "DoStep in {phase:?}");
        }
        assert!(!GetReal.is_allowed_in(Instantiated));
        assert!(GetReal.is_allowed_in(Error) && Reset.is_allowed_in(Error));
        assert!(!SetReal.is_allowed_in(Terminated) && !SetReal.is_allowed_in(Error));
    }
}
