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

/// Every exported function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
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

impl Call {
    /// The phases in which the standard allows the call (FMI 2.0.4, section 4.2.4).
    const fn allowed(self) -> u8 {
        use Call::*;
        match self {
            SetDebugLogging
            | FreeInstance
            | Reset
            | GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => ANY,
            SetupExperiment | EnterInitializationMode => Phase::Instantiated.bit(),
            ExitInitializationMode => Phase::InitializationMode.bit(),
            Terminate | DoStep => Phase::StepComplete.bit(),
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => READABLE,
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => SETTABLE,
            GetRealOutputDerivatives => STEPPED | Phase::Error.bit(),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STEPPED,
            // Only legal while a step is pending, which never happens here.
            CancelStep => 0,
        }
    }

    pub fn is_allowed_in(self, phase: Phase) -> bool {
        self.allowed() & phase.bit() != 0
    }

    /// The exported function's name, for messages.
    pub fn name(self) -> &'static str {
        use Call::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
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
