//! The FMI 2.0 Co-Simulation boundary that every FMU of this workspace shares: the exported `fmi2*`
//! functions, the state machine, the logger, FMU states and their serialization. An FMU is a type
//! implementing [`Model`] (safe Rust over its generated variable table) plus one line,
//! `fmi2_layer::export_fmi2!(TheModel, log_categories = crate::variables::LOG_CATEGORIES);`, which
//! defines the 34 C functions for it.
//!
//! - [`exports`]: generic bodies of the exported functions, the only place with `unsafe` and C types.
//! - [`instance`]: one instance: the state machine's phase, the experiment, the time, the model.
//! - [`state_machine`]: the one table of which call is legal in which state.
//! - [`logger`]: messages to the importer, always behind a `"%s"` format.
//! - [`state_codec`]: serialized FMU states, versioned and checksummed, never a memory image.

#![deny(unsafe_op_in_unsafe_fn)]

pub mod exports;
pub mod instance;
pub mod logger;
pub mod state_codec;
pub mod state_machine;

pub use instance::{Experiment, Instance, Simulation};
pub use state_machine::Phase;

/// Why a call failed; the exports log it and return `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError(pub String);

pub type CallResult<T = ()> = Result<T, CallError>;

/// Returns a [`CallError`] built with `format!` from the enclosing function.
#[macro_export]
macro_rules! fail {
    ($($arg:tt)*) => {
        return Err($crate::CallError(format!($($arg)*)))
    };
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

    /// `fmi2GetInteger`.
    fn get_integer(&self, references: &[u32], _values: &mut [i32]) -> CallResult {
        no_variables_of_type("Integer", references)
    }

    /// `fmi2SetInteger`, all or none, as [`Model::set_real`].
    fn set_integer(&mut self, _phase: Phase, references: &[u32], _values: &[i32]) -> CallResult {
        no_variables_of_type("Integer", references)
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

    /// Advances the model from `time` by `step_size`, both already checked: finite, the step > 0,
    /// the time the instance's own, the end within the experiment's stop time.
    fn step(&mut self, time: f64, step_size: f64) -> CallResult;

    /// Appends exactly [`Model::STATE_LENGTH`] bytes that [`Model::decode`] reads back bit for bit.
    fn encode(&self, bytes: &mut Vec<u8>);

    /// Reads what [`Model::encode`] wrote (`bytes` has [`Model::STATE_LENGTH`] bytes whose checksum
    /// is good), refusing with a reason what would not make a valid model.
    fn decode(bytes: &[u8]) -> Result<Self, String>;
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

/// `fmi2Set*` of a parameter in `phase`: tunable parameters can be set at any time, fixed ones only
/// before `fmi2ExitInitializationMode`.
pub fn check_settable(name: &str, tunable: bool, phase: Phase) -> CallResult {
    if phase == Phase::StepComplete && !tunable {
        fail!("{name} is a fixed parameter: it can be set only before fmi2ExitInitializationMode");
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

/// Whether `declared` (the generated LOG_CATEGORIES of an FMU) are exactly the layer's categories,
/// in order: [`export_fmi2!`] checks it at compile time.
pub const fn declares_log_categories(declared: &[&str]) -> bool {
    let ours = logger::CATEGORY_NAMES;
    if declared.len() != ours.len() {
        return false;
    }
    let mut i = 0;
    while i < ours.len() {
        let (a, b) = (declared[i].as_bytes(), ours[i].as_bytes());
        if a.len() != b.len() {
            return false;
        }
        let mut j = 0;
        while j < a.len() {
            if a[j] != b[j] {
                return false;
            }
            j += 1;
        }
        i += 1;
    }
    true
}

/// Defines every `fmi2*` function of FMI 2.0 Co-Simulation for the [`Model`] `$model`, each a thin
/// `extern "C"` shim over [`exports`], with its signature checked against the standard's header at
/// compile time. Invoke it once per FMU library, in the module its tests import the functions from,
/// with the FMU's generated `LOG_CATEGORIES` (the LogCategories of its modelDescription.xml, which
/// must be the layer's three, checked at compile time):
///
/// ```ignore
/// fmi2_layer::export_fmi2!(HalfVehicleFmu, log_categories = crate::variables::LOG_CATEGORIES);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty, log_categories = $categories:expr) => {
        const _: () = assert!(
            $crate::declares_log_categories($categories),
            "LogCategories in modelDescription.xml must be the FMI layer's: logStatusError, logStatusWarning, logCalls"
        );
        #[allow(unused_imports)]
        use $crate::exports::fmi2::*;
        $crate::export_fmi2!(@functions $model;
            fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status => set_debug_logging, fmi2SetDebugLoggingTYPE;
            fmi2Instantiate(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String, fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component => instantiate, fmi2InstantiateTYPE;
            fmi2FreeInstance(c: fmi2Component) -> () => free_instance, fmi2FreeInstanceTYPE;
            fmi2SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status => setup_experiment, fmi2SetupExperimentTYPE;
            fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status => enter_initialization_mode, fmi2EnterInitializationModeTYPE;
            fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status => exit_initialization_mode, fmi2ExitInitializationModeTYPE;
            fmi2Terminate(c: fmi2Component) -> fmi2Status => terminate, fmi2TerminateTYPE;
            fmi2Reset(c: fmi2Component) -> fmi2Status => reset, fmi2ResetTYPE;
            fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status => get_real, fmi2GetRealTYPE;
            fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status => get_integer, fmi2GetIntegerTYPE;
            fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status => get_boolean, fmi2GetBooleanTYPE;
            fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status => get_string, fmi2GetStringTYPE;
            fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status => set_real, fmi2SetRealTYPE;
            fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status => set_integer, fmi2SetIntegerTYPE;
            fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status => set_boolean, fmi2SetBooleanTYPE;
            fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status => set_string, fmi2SetStringTYPE;
            fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => get_fmu_state, fmi2GetFMUstateTYPE;
            fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status => set_fmu_state, fmi2SetFMUstateTYPE;
            fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => free_fmu_state, fmi2FreeFMUstateTYPE;
            fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status => serialized_fmu_state_size, fmi2SerializedFMUstateSizeTYPE;
            fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status => serialize_fmu_state, fmi2SerializeFMUstateTYPE;
            fmi2DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status => deserialize_fmu_state, fmi2DeSerializeFMUstateTYPE;
            fmi2GetDirectionalDerivative(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status => get_directional_derivative, fmi2GetDirectionalDerivativeTYPE;
            fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status => set_real_input_derivatives, fmi2SetRealInputDerivativesTYPE;
            fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status => get_real_output_derivatives, fmi2GetRealOutputDerivativesTYPE;
            fmi2DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status => do_step, fmi2DoStepTYPE;
            fmi2CancelStep(c: fmi2Component) -> fmi2Status => cancel_step, fmi2CancelStepTYPE;
            fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status => get_status, fmi2GetStatusTYPE;
            fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status => get_real_status, fmi2GetRealStatusTYPE;
            fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status => get_integer_status, fmi2GetIntegerStatusTYPE;
            fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status => get_boolean_status, fmi2GetBooleanStatusTYPE;
            fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status => get_string_status, fmi2GetStringStatusTYPE;
        );
        /// `fmi2GetTypesPlatform`: the standard's default types.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::exports::TYPES_PLATFORM.as_ptr()
        }
        const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
        /// `fmi2GetVersion`: "2.0".
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::exports::VERSION.as_ptr()
        }
        const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    };
    (@functions $model:ty; $($name:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $check:ident;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: see [`", stringify!($crate), "::exports::", stringify!($body), "`].")]
            ///
            /// # Safety
            /// The FMI 2.0 standard's contract for this function.
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn $name($($arg: $type),*) -> $ret {
                // SAFETY: the caller keeps the standard's contract, which is the body's.
                unsafe { $crate::exports::$body::<$model>($($arg),*) }
            }
            const _: $check = Some($name);
        )*
    };
}
