//! The state machines of FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange: the phases an
//! instance goes through, and what a table of calls must tell ([`CallTable`]). Each version writes
//! its table down once, as a list of its calls with the phases in which each is legal for each
//! interface: FMI 2.0's in `fmi2/calls.rs`, FMI 3.0's in `fmi3/calls.rs`; [`call_table!`] makes a
//! `Call` enum of each list.
//!
//! States the standards define but this layer never enters are left out: FMI 2.0's stepInProgress,
//! stepFailed and stepCanceled (a step never pends or fails half-way); FMI 3.0's Configuration,
//! Reconfiguration and Co-Simulation's Event Mode (no structural parameters, no event mode in
//! Co-Simulation); fatal (nothing is shared between
//! instances). A call that only such a state allows is legal in none of ours.

/// Which interface an instance was instantiated for (FMI 2.0's `fmuType`, FMI 3.0's
/// `fmi3Instantiate…`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn other(self) -> Self {
        match self {
            Self::CoSimulation => Self::ModelExchange,
            Self::ModelExchange => Self::CoSimulation,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::CoSimulation => "Co-Simulation",
            Self::ModelExchange => "Model Exchange",
        }
    }

    /// The phases an instance of this interface can be in, one bit per [`Phase`].
    const fn phases(self) -> u16 {
        match self {
            Self::CoSimulation => CS_ANY | Phase::IntermediateUpdateMode.bit(),
            Self::ModelExchange => ME_ANY,
        }
    }
}

/// Where an instance is in its life. StepComplete (FMI 3.0's Step Mode) is Co-Simulation's;
/// EventMode and ContinuousTimeMode are Model Exchange's; the others are both interfaces'.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
    /// FMI 3.0 Co-Simulation's, entered by the FMU itself within `fmi3DoStep` while it calls the
    /// importer's intermediate update, which may set the registered inputs there.
    IntermediateUpdateMode,
    Terminated,
    /// After any `fmi2Error` (FMI 2.0 only: FMI 3.0 goes to Terminated): only reads, reset and free
    /// remain.
    Error,
}

impl Phase {
    pub const ALL: [Phase; 8] = [
        Self::Instantiated,
        Self::InitializationMode,
        Self::StepComplete,
        Self::EventMode,
        Self::ContinuousTimeMode,
        Self::IntermediateUpdateMode,
        Self::Terminated,
        Self::Error,
    ];

    #[inline]
    pub(crate) const fn bit(self) -> u16 {
        1 << self as u8
    }

    /// Whether an instance of `interface` can be in this phase (StepComplete is Co-Simulation's
    /// alone, EventMode and ContinuousTimeMode Model Exchange's).
    pub fn is_of(self, interface: Interface) -> bool {
        interface.phases() & self.bit() != 0
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "InitializationMode",
            Self::StepComplete => "StepComplete",
            Self::EventMode => "EventMode",
            Self::ContinuousTimeMode => "ContinuousTimeMode",
            Self::IntermediateUpdateMode => "IntermediateUpdateMode",
            Self::Terminated => "Terminated",
            Self::Error => "Error",
        }
    }
}

use Phase::{ContinuousTimeMode, Error, EventMode, InitializationMode, Instantiated, StepComplete, Terminated};

/// Every phase of Co-Simulation, and of Model Exchange.
pub(crate) const CS_ANY: u16 =
    Instantiated.bit() | InitializationMode.bit() | StepComplete.bit() | Terminated.bit() | Error.bit();
pub(crate) const ME_ANY: u16 = Instantiated.bit()
    | InitializationMode.bit()
    | EventMode.bit()
    | ContinuousTimeMode.bit()
    | Terminated.bit()
    | Error.bit();
/// A call of the other interface: legal in none of this one's phases.
pub(crate) const NEVER: u16 = 0;
/// Only legal in a state this layer never enters (FMI 2.0's stepInProgress, FMI 3.0's
/// Configuration Mode): the bit after the phases', which no phase matches, so the call is the
/// interface's but illegal now.
pub(crate) const UNREACHED: u16 = 1 << Phase::ALL.len();
const _: () = assert!(Phase::ALL.len() < u16::BITS as usize, "a phase bit and UNREACHED fit in a u16");

/// The versions of the standard the layer serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

/// What the layer needs of a version's table of calls (the `Call` enum [`call_table!`] makes).
pub trait CallTable: Copy + std::fmt::Debug + 'static {
    const VERSION: Version;
    /// The phases in which the standard allows the call in `interface`, one bit per [`Phase`].
    fn allowed(self, interface: Interface) -> u16;
    /// The exported function's name, for messages and traces.
    fn name(self) -> &'static str;
    /// Where an instance goes when a call fails: FMI 2.0's error state, FMI 3.0's Terminated.
    const AFTER_ERROR: Phase;
    /// The version's name of [`Phase::StepComplete`] (FMI 3.0's Step Mode).
    const STEP_COMPLETE_NAME: &'static str;

    /// The version's name of a phase.
    fn phase_name(phase: Phase) -> &'static str {
        match phase {
            Phase::StepComplete => Self::STEP_COMPLETE_NAME,
            other => other.name(),
        }
    }

    #[inline]
    fn is_allowed_in(self, phase: Phase, interface: Interface) -> bool {
        self.allowed(interface) & phase.bit() != 0
    }

    /// Whether the call belongs to `interface` at all: legal in some of its states, entered or
    /// not (fmi2CancelStep is Co-Simulation's, although no step here ever pends).
    fn belongs_to(self, interface: Interface) -> bool {
        self.allowed(interface) != NEVER
    }
}

/// A `Call` enum from a version's list of calls (`fmi2_instance_calls!`, `fmi3_instance_calls!`):
/// its variants, names (`$prefix` + the variant) and legal phases, as the version's [`CallTable`].
#[doc(hidden)]
#[macro_export]
macro_rules! call_table {
    ([$prefix:literal, $version:expr, after_error = $after_error:expr, step_complete = $step:literal]
     $($call:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $cs:expr, $me:expr;)*) => {
        /// Every exported function that takes an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $($call),*
        }

        impl Call {
            /// The exported function's name. Inline and const, so that a trace's name is a
            /// constant in the exports, not a call on every call.
            #[inline]
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => concat!($prefix, stringify!($call))),*
                }
            }

        }

        impl CallTable for Call {
            const VERSION: Version = $version;
            const AFTER_ERROR: Phase = $after_error;
            const STEP_COMPLETE_NAME: &'static str = $step;

            #[inline]
            fn allowed(self, interface: Interface) -> u16 {
                match (interface, self) {
                    $((Interface::CoSimulation, Call::$call) => $cs,)*
                    $((Interface::ModelExchange, Call::$call) => $me,)*
                }
            }

            #[inline]
            fn name(self) -> &'static str {
                Call::name(self)
            }
        }
    };
}
