//! The FMI 2.0 Co-Simulation state machine, cell by cell, for every packaged FMU of the workspace:
//! every exported function, called as a C master calls it with valid arguments, in every state an
//! FMU can be in, must return the status that FMI 2.0.4 section 4.2.4 prescribes (an error naming
//! the capability where the FMU's model description does not declare the one the call needs),
//! leave the instance in the state the standard prescribes, explain every illegal call through the
//! logger, and be traced by logCalls.
//!
//! The expectations are written here from the standard's table, independently of
//! crates/fmi-layer/src/state_machine.rs; `the_fmus_own_table_is_the_standards` compares the two
//! tables, and the matrix checks what each FMU's exported functions actually do. Each FMU's matrix
//! runs in a child process (this test binary again), so that a crash fails a test instead of
//! killing the test runner. The FMUs are loaded from their packages as a master loads them
//! (tests/common/every_fmu.rs), so a new FMU is checked without a line here. Model Exchange's
//! state machine is checked the same way in state_machine/model_exchange.rs, by the same code
//! (state_machine/matrix.rs, generic over the interface).

mod common;
mod fmi2_standard;
/// A cell, a matrix and the own table's comparison, for either interface.
#[path = "state_machine/matrix.rs"]
mod matrix;
/// The same for Model Exchange, and the calls of each interface on an instance of the other.
#[path = "state_machine/model_exchange.rs"]
mod model_exchange;
/// The rows of both matrices: how a fresh instance is brought to a state.
#[path = "state_machine/setups.rs"]
mod setups;

use std::ffi::CStr;
use std::path::Path;
use std::ptr::{null, null_mut};

use fmi_layer::fmi2::Call;
use fmi_layer::state_machine::{CallTable, Interface, Phase};
use fmi_sys::fmi2::*;

use common::every_fmu::{self, FmuUnderTest};
use common::{errors_of, messages_of, unique_name};
use fmi2_standard::*;
use matrix::*;
use model_exchange::ModelExchange;
use setups::Setup;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

// SAFETY (every unsafe block in this file): a live component from fmi2Instantiate, arrays of the
// announced lengths and writable out-pointers, as the standard requires of a master.

/// The same function in the FMU's own table.
fn own(function: Function) -> Call {
    let own = match function {
        SetDebugLogging => Call::SetDebugLogging,
        FreeInstance => Call::FreeInstance,
        SetupExperiment => Call::SetupExperiment,
        EnterInitializationMode => Call::EnterInitializationMode,
        ExitInitializationMode => Call::ExitInitializationMode,
        Terminate => Call::Terminate,
        Reset => Call::Reset,
        GetReal => Call::GetReal,
        GetInteger => Call::GetInteger,
        GetBoolean => Call::GetBoolean,
        GetString => Call::GetString,
        SetReal => Call::SetReal,
        SetInteger => Call::SetInteger,
        SetBoolean => Call::SetBoolean,
        SetString => Call::SetString,
        GetFMUstate => Call::GetFMUstate,
        SetFMUstate => Call::SetFMUstate,
        FreeFMUstate => Call::FreeFMUstate,
        SerializedFMUstateSize => Call::SerializedFMUstateSize,
        SerializeFMUstate => Call::SerializeFMUstate,
        DeSerializeFMUstate => Call::DeSerializeFMUstate,
        GetDirectionalDerivative => Call::GetDirectionalDerivative,
        SetRealInputDerivatives => Call::SetRealInputDerivatives,
        GetRealOutputDerivatives => Call::GetRealOutputDerivatives,
        DoStep => Call::DoStep,
        CancelStep => Call::CancelStep,
        GetStatus => Call::GetStatus,
        GetRealStatus => Call::GetRealStatus,
        GetIntegerStatus => Call::GetIntegerStatus,
        GetBooleanStatus => Call::GetBooleanStatus,
        GetStringStatus => Call::GetStringStatus,
    };
    assert_eq!(own.name(), function.name());
    own
}

fn phase(state: State) -> Phase {
    match state {
        I => Phase::Instantiated,
        N => Phase::InitializationMode,
        S => Phase::StepComplete,
        T => Phase::Terminated,
        E => Phase::Error,
    }
}

/// The start time of every experiment here and the step that brings an instance to stepComplete.
const START: f64 = 0.25;
const H: f64 = 0.01;

/// Co-Simulation's rows (state_machine/setups.rs).
fn setups() -> Vec<Setup> {
    Setup::rows(Interface::CoSimulation)
}

/// Whether the FMU declares the capability `function` needs (every other function it must serve).
fn supported(function: Function, under: &FmuUnderTest) -> bool {
    match function {
        SetRealInputDerivatives => under.interpolates_inputs,
        GetRealOutputDerivatives => under.output_derivatives,
        GetDirectionalDerivative => under.directional_derivatives,
        GetFMUstate | SetFMUstate | FreeFMUstate => under.fmu_states,
        SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate => under.serializes,
        _ => true,
    }
}

/// An instance of one FMU with a logger (fmi-sys' C handler, recorded by tests/common) under a
/// unique name.
struct Fmu<'a> {
    under: &'a FmuUnderTest,
    interface: Interface,
    c: fmi2Component,
    name: String,
    _callbacks: Box<fmi2CallbackFunctions>,
    freed: bool,
}

impl<'a> Fmu<'a> {
    /// A Co-Simulation instance.
    fn new(under: &'a FmuUnderTest, prefix: &str) -> Self {
        Self::of(under, Interface::CoSimulation, prefix)
    }

    /// An instance for `interface`'s fmuType.
    fn of(under: &'a FmuUnderTest, interface: Interface, prefix: &str) -> Self {
        let fmu_type = match interface {
            Interface::CoSimulation => fmi2Type_fmi2CoSimulation,
            Interface::ModelExchange => fmi2Type_fmi2ModelExchange,
        };
        let name = unique_name(&format!("{}-{prefix}", under.model_identifier), '#');
        let callbacks = common::recording_callbacks();
        let c = under.instantiate_as(fmu_type, &name, &callbacks, false);
        assert!(!c.is_null(), "fmi2Instantiate {name}");
        Self { under, interface, c, name, _callbacks: callbacks, freed: false }
    }

    /// A Co-Simulation instance in `setup`'s state.
    fn at(under: &'a FmuUnderTest, setup: Setup, prefix: &str) -> Self {
        Self::at_of(under, Interface::CoSimulation, setup, prefix)
    }

    /// An instance for `interface` in `setup`'s state.
    fn at_of(under: &'a FmuUnderTest, interface: Interface, setup: Setup, prefix: &str) -> Self {
        let fmu = Self::of(under, interface, prefix);
        setup.reach(&fmu);
        fmu
    }

    fn lib(&self) -> &'a Fmi2Binding {
        &self.under.library
    }

    fn message_count(&self) -> usize {
        messages_of(&self.name).len()
    }

    fn messages_since(&self, count: usize) -> Vec<(log::Level, String)> {
        messages_of(&self.name).split_off(count)
    }

    /// Every Real variable's value, as bits, or the status of a failed fmi2GetReal.
    fn all_values(&self) -> Result<Vec<u64>, fmi2Status> {
        let vrs = self.under.real_vrs();
        let mut values = vec![0.0; vrs.len()];
        match unsafe { self.lib().fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) } {
            OK => Ok(values.iter().map(|v| v.to_bits()).collect()),
            status => Err(status),
        }
    }

    fn free(&mut self) {
        if !self.freed {
            self.freed = true;
            unsafe { self.lib().fmi2FreeInstance(self.c) }
        }
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        self.free();
    }
}

/// What some calls need beforehand, obtained by calls that are legal in every state.
struct Prepared {
    state: fmi2FMUstate,
    bytes: Vec<u8>,
    deserialized: fmi2FMUstate,
}

impl Prepared {
    fn for_call(function: Function, fmu: &Fmu) -> Self {
        let mut prepared = Self { state: null_mut(), bytes: Vec::new(), deserialized: null_mut() };
        let needs_state = matches!(
            function,
            SetFMUstate | FreeFMUstate | SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate
        );
        if needs_state && supported(function, fmu.under) {
            let lib = fmu.lib();
            unsafe {
                assert_eq!(lib.fmi2GetFMUstate(fmu.c, &mut prepared.state), OK, "preparing {function:?}");
                if function == DeSerializeFMUstate {
                    let mut size = 0;
                    assert_eq!(lib.fmi2SerializedFMUstateSize(fmu.c, prepared.state, &mut size), OK);
                    prepared.bytes = vec![0; size];
                    let buffer = prepared.bytes.as_mut_ptr().cast();
                    assert_eq!(lib.fmi2SerializeFMUstate(fmu.c, prepared.state, buffer, size), OK);
                }
            }
        }
        prepared
    }

    fn release(&mut self, fmu: &Fmu) {
        if fmu.freed {
            return;
        }
        for state in [&mut self.state, &mut self.deserialized] {
            if !state.is_null() {
                unsafe { fmu.lib().fmi2FreeFMUstate(fmu.c, state) };
            }
        }
    }
}

/// A value a status inquiry wrote.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Written {
    Nothing,
    Real(f64),
    Boolean(fmi2Boolean),
}

/// Calls `function` with valid arguments; `None` for fmi2FreeInstance, which returns nothing.
fn invoke(function: Function, fmu: &mut Fmu, prepared: &mut Prepared, time: f64) -> (Option<fmi2Status>, Written) {
    let (c, lib, under) = (fmu.c, fmu.lib(), fmu.under);
    // A legal fmi2SetReal in instantiated, initializationMode and stepComplete alike: an input, a
    // tunable parameter, or (an FMU with neither) no value at all.
    let settable: Vec<(u32, f64)> = match (under.inputs.first(), under.tunable.first()) {
        (Some(input), _) => vec![(input.vr, 0.03)],
        (None, Some(parameter)) => vec![(parameter.vr, parameter.start.unwrap_or(0.0))],
        (None, None) => vec![],
    };
    let (set_vrs, set_values): (Vec<u32>, Vec<f64>) = settable.into_iter().unzip();
    let first_input: Vec<u32> = under.inputs.iter().take(1).map(|v| v.vr).collect();
    let first_output: Vec<u32> = under.outputs.iter().take(1).map(|v| v.vr).collect();
    let no_vr: [u32; 0] = [];
    let no_string: [fmi2String; 0] = [];
    let mut written = Written::Nothing;
    let status = unsafe {
        match function {
            SetDebugLogging => {
                let categories = [c"logCalls".as_ptr(), c"logStatusError".as_ptr()];
                lib.fmi2SetDebugLogging(c, 1, categories.len(), categories.as_ptr())
            }
            FreeInstance => {
                fmu.free();
                return (None, written);
            }
            SetupExperiment => lib.fmi2SetupExperiment(c, 1, 1e-6, START, 1, 10.0),
            EnterInitializationMode => lib.fmi2EnterInitializationMode(c),
            ExitInitializationMode => lib.fmi2ExitInitializationMode(c),
            Terminate => lib.fmi2Terminate(c),
            Reset => lib.fmi2Reset(c),
            GetReal => {
                let vrs = under.real_vrs();
                let mut values = vec![0.0; vrs.len()];
                lib.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
            }
            GetInteger => lib.fmi2GetInteger(c, no_vr.as_ptr(), 0, [0; 0].as_mut_ptr()),
            GetBoolean => lib.fmi2GetBoolean(c, no_vr.as_ptr(), 0, [0; 0].as_mut_ptr()),
            GetString => lib.fmi2GetString(c, no_vr.as_ptr(), 0, no_string.as_ptr().cast_mut()),
            SetReal => lib.fmi2SetReal(c, set_vrs.as_ptr(), set_vrs.len(), set_values.as_ptr()),
            SetInteger => lib.fmi2SetInteger(c, no_vr.as_ptr(), 0, [0; 0].as_ptr()),
            SetBoolean => lib.fmi2SetBoolean(c, no_vr.as_ptr(), 0, [0; 0].as_ptr()),
            SetString => lib.fmi2SetString(c, no_vr.as_ptr(), 0, no_string.as_ptr()),
            GetFMUstate => lib.fmi2GetFMUstate(c, &mut prepared.state),
            SetFMUstate => lib.fmi2SetFMUstate(c, prepared.state),
            FreeFMUstate => lib.fmi2FreeFMUstate(c, &mut prepared.state),
            SerializedFMUstateSize => {
                let mut size = 0;
                lib.fmi2SerializedFMUstateSize(c, prepared.state, &mut size)
            }
            SerializeFMUstate => {
                let mut buffer = vec![0u8; 4096];
                lib.fmi2SerializeFMUstate(c, prepared.state, buffer.as_mut_ptr().cast(), buffer.len())
            }
            DeSerializeFMUstate => lib.fmi2DeSerializeFMUstate(
                c,
                prepared.bytes.as_ptr().cast(),
                prepared.bytes.len(),
                &mut prepared.deserialized,
            ),
            GetDirectionalDerivative => {
                let mut result = [0.0];
                lib.fmi2GetDirectionalDerivative(
                    c,
                    first_output.as_ptr(),
                    first_output.len(),
                    first_input.as_ptr(),
                    first_input.len(),
                    [1.0].as_ptr(),
                    result.as_mut_ptr(),
                )
            }
            SetRealInputDerivatives => lib.fmi2SetRealInputDerivatives(
                c,
                first_input.as_ptr(),
                first_input.len(),
                [1].as_ptr(),
                [0.5].as_ptr(),
            ),
            GetRealOutputDerivatives => {
                let mut result = [0.0];
                lib.fmi2GetRealOutputDerivatives(
                    c,
                    first_output.as_ptr(),
                    first_output.len(),
                    [1].as_ptr(),
                    result.as_mut_ptr(),
                )
            }
            DoStep => lib.fmi2DoStep(c, time, H, 1),
            CancelStep => lib.fmi2CancelStep(c),
            GetStatus => {
                let mut value = OK;
                lib.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut value)
            }
            GetRealStatus => {
                let mut value = f64::NAN;
                let status = lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut value);
                written = Written::Real(value);
                status
            }
            GetIntegerStatus => {
                let mut value = 0;
                lib.fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut value)
            }
            GetBooleanStatus => {
                let mut value = 42;
                let status = lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut value);
                written = Written::Boolean(value);
                status
            }
            GetStringStatus => {
                let mut value: fmi2String = null();
                lib.fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut value)
            }
        }
    };
    (Some(status), written)
}

/// The Co-Simulation matrix: the rows of `setups()`, the 31 functions, the standard's table of
/// tests/fmi2_standard/mod.rs.
struct CoSimulation;

impl Matrix for CoSimulation {
    const INTERFACE: Interface = Interface::CoSimulation;

    type State = State;
    type Probed = State;
    type Call = Function;
    type Written = Written;

    const STATES: &'static [State] = ANY;
    // Each legal in exactly one of the five states, or in turn once the others are ruled out.
    const PROBES: &'static [(Function, State)] =
        &[(SetupExperiment, I), (ExitInitializationMode, N), (Terminate, S), (GetBooleanStatus, T), (GetReal, E)];

    const NAME: fn(Function) -> String = Function::name;
    const LEGAL_IN: fn(Function) -> &'static [State] = Function::legal_in;
    const NEXT: fn(Function, State) -> Option<State> = Function::next;

    fn calls() -> Vec<Function> {
        FUNCTIONS.to_vec()
    }

    fn table_function(function: Function) -> Function {
        function
    }

    fn own(function: Function) -> Call {
        own(function)
    }

    fn phase(state: State) -> Phase {
        phase(state)
    }

    fn probed(state: State) -> State {
        state
    }

    fn supported(function: Function, under: &FmuUnderTest) -> bool {
        supported(function, under)
    }

    fn legal_status(function: Function) -> fmi2Status {
        function.legal_status()
    }

    /// Every function here is Co-Simulation's: a refusal must not send the master to the other
    /// interface.
    fn of_other_interface(_: Function) -> bool {
        false
    }

    fn prepare(function: Function, fmu: &Fmu) -> Prepared {
        Prepared::for_call(function, fmu)
    }

    fn invoke(function: Function, fmu: &mut Fmu, prepared: &mut Prepared, time: f64) -> (Option<fmi2Status>, Written) {
        invoke(function, fmu, prepared, time)
    }

    fn wrong_written(function: Function, setup: Setup, written: &Written) -> Option<String> {
        match (function, *written) {
            (GetRealStatus, Written::Real(t)) if t != setup.time() => {
                Some(format!("fmi2LastSuccessfulTime = {t}, the instance is at {}", setup.time()))
            }
            (GetBooleanStatus, Written::Boolean(b)) if b != 0 => {
                Some(format!("fmi2Terminated = {b}, but the FMU never asked to terminate"))
            }
            _ => None,
        }
    }
}

/// The variable that tells the matrix's child process which packaged FMU to check.
const MATRIX_FMU: &str = "HVR_STATE_MACHINE_FMU";

#[test]
#[ignore = "run in a child process per FMU by every_function_in_every_state_follows_the_standard"]
fn child_state_machine_matrix() {
    let under = fmu_named_by(MATRIX_FMU);
    let mut failures = Vec::new();
    let cells = check_matrix::<CoSimulation>(&under, &mut failures);
    // fmi2CancelStep has no legal state here, with or without an instance.
    if unsafe { under.library.fmi2CancelStep(null_mut()) } != ERROR {
        failures.push("fmi2CancelStep(NULL) is not fmi2Error".into());
    }
    assert_no_deviations("state machine matrix", "4.2.4", cells, &failures);
}

#[test]
fn every_function_in_every_state_follows_the_standard() {
    run_child_per_fmu("child_state_machine_matrix", MATRIX_FMU, |_| setups().len() * (FUNCTIONS.len() + 1));
}

/// The FMU's own table (crates/fmi-layer/src/state_machine.rs) says the same as the standard's above,
/// for Co-Simulation and for Model Exchange (tests/fmi2_standard/model_exchange.rs).
#[test]
fn the_fmus_own_table_is_the_standards() {
    let mut differences = own_table_differences::<CoSimulation>();
    differences.extend(own_table_differences::<ModelExchange>());
    differences.extend(model_exchange::differences_across_interfaces());
    assert!(differences.is_empty(), "{differences:#?}");
}

// ---------------------------------------------------------------------------------------------
// Reset, terminate and free wherever they are legal; the status inquiries
// ---------------------------------------------------------------------------------------------

/// A complete run from a just-instantiated instance, with a parameter changed before
/// initialisation and inputs that vary: all outputs after each step, as bits.
fn reference_run(fmu: &Fmu) -> Vec<u64> {
    let (c, lib, under) = (fmu.c, fmu.lib(), fmu.under);
    let (outputs, inputs) = (under.output_vrs(), under.input_vrs());
    let mut bits = Vec::new();
    unsafe {
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), OK);
        if let Some((vr, value)) = under.changed_parameter() {
            assert_eq!(lib.fmi2SetReal(c, &vr, 1, &value), OK);
        }
        assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
        for n in 0..20 {
            let t = n as f64 * 0.05;
            let values = under.input_values(t);
            assert_eq!(lib.fmi2SetReal(c, inputs.as_ptr(), inputs.len(), values.as_ptr()), OK);
            assert_eq!(lib.fmi2DoStep(c, t, 0.05, 1), OK);
            let mut values = vec![0.0; outputs.len()];
            assert_eq!(lib.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), OK);
            bits.extend(values.iter().map(|v| v.to_bits()));
        }
    }
    bits
}

#[test]
fn reset_in_every_state_gives_an_instance_that_runs_like_a_new_one() {
    for under in every_fmu::every_fmu() {
        let fresh = reference_run(&Fmu::new(&under, "reset-reference"));
        let lib = &under.library;
        for setup in setups() {
            let fmu = Fmu::new(&under, "reset");
            // Values a reset must undo, set where the state machine allows.
            unsafe {
                if let Some((vr, value)) = under.changed_parameter() {
                    assert_eq!(lib.fmi2SetReal(fmu.c, &vr, 1, &(value * 1.1)), OK);
                }
                if let (true, Some(input)) = (under.interpolates_inputs, under.inputs.first()) {
                    assert_eq!(lib.fmi2SetRealInputDerivatives(fmu.c, &input.vr, 1, &1, &3e-3), OK);
                }
            }
            setup.reach(&fmu);
            let at = format!("{} in {setup:?}", under.model_identifier);
            assert_eq!(unsafe { lib.fmi2Reset(fmu.c) }, OK, "fmi2Reset, {at}");
            // The same instance, set up anew, runs as a new one: nothing it was given survived.
            // (reference_run starts with fmi2SetupExperiment, legal only when Instantiated.)
            assert_eq!(reference_run(&fmu), fresh, "a run after fmi2Reset, {at}");
        }
    }
}

#[test]
fn terminate_keeps_the_final_values_and_time() {
    for under in every_fmu::every_fmu() {
        let (lib, inputs) = (&under.library, under.input_vrs());
        // stepComplete reached right after initialisation and after steps; also after a rollback.
        for steps in [0, 1, 7] {
            let fmu = Fmu::new(&under, "terminate");
            let at = format!("{} after {steps} steps", under.model_identifier);
            unsafe {
                assert_eq!(lib.fmi2SetupExperiment(fmu.c, 0, 0.0, START, 0, 0.0), OK);
                assert_eq!(lib.fmi2EnterInitializationMode(fmu.c), OK);
                let values = under.input_values(0.3);
                assert_eq!(lib.fmi2SetReal(fmu.c, inputs.as_ptr(), inputs.len(), values.as_ptr()), OK);
                assert_eq!(lib.fmi2ExitInitializationMode(fmu.c), OK);
                let mut saved = null_mut();
                for n in 0..steps {
                    if n == 3 && under.fmu_states {
                        assert_eq!(lib.fmi2GetFMUstate(fmu.c, &mut saved), OK);
                    }
                    assert_eq!(lib.fmi2DoStep(fmu.c, START + n as f64 * H, H, 1), OK);
                }
                let mut t_end = START + steps as f64 * H;
                if !saved.is_null() {
                    assert_eq!(lib.fmi2SetFMUstate(fmu.c, saved), OK);
                    assert_eq!(lib.fmi2FreeFMUstate(fmu.c, &mut saved), OK);
                    t_end = START + 3.0 * H;
                }
                let final_values = fmu.all_values().unwrap();
                assert_eq!(lib.fmi2Terminate(fmu.c), OK, "fmi2Terminate, {at}");
                assert_eq!(fmu.all_values().unwrap(), final_values, "final values readable after fmi2Terminate, {at}");
                let mut t = f64::NAN;
                assert_eq!(lib.fmi2GetRealStatus(fmu.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t), OK);
                assert!((t - t_end).abs() < 1e-12, "{at}: fmi2LastSuccessfulTime {t}, expected {t_end}");
                assert_eq!(lib.fmi2Terminate(fmu.c), ERROR, "a second fmi2Terminate, {at}");
            }
        }
    }
}

#[test]
fn free_instance_in_every_state_even_with_live_fmu_states() {
    for under in every_fmu::every_fmu() {
        for setup in setups() {
            for keep_states in [false, true] {
                let mut fmu = Fmu::at(&under, setup, "free");
                if keep_states && under.fmu_states {
                    // FMU states the master never frees: fmi2FreeInstance owns the cleanup (the
                    // leak check of tests/leaks.rs looks at the memory).
                    let (mut a, mut b) = (null_mut(), null_mut());
                    unsafe {
                        assert_eq!(fmu.lib().fmi2GetFMUstate(fmu.c, &mut a), OK);
                        assert_eq!(fmu.lib().fmi2GetFMUstate(fmu.c, &mut b), OK);
                    }
                }
                fmu.free();
            }
        }
        // A null instance is ignored.
        unsafe { under.library.fmi2FreeInstance(null_mut()) };
    }
}

#[test]
fn status_inquiries_answer_what_they_can_and_discard_the_rest() {
    for under in every_fmu::every_fmu() {
        let fmu = Fmu::at(&under, Setup::StepComplete, "status");
        let (c, lib) = (fmu.c, fmu.lib());
        unsafe {
            for n in 1..=3 {
                assert_eq!(lib.fmi2DoStep(c, START + n as f64 * H, H, 1), OK);
            }
            let at = START + 4.0 * H;
            let mut time = f64::NAN;
            assert_eq!(lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time), OK);
            assert!((time - at).abs() < 1e-12, "{time}");
            let mut terminated = 7;
            assert_eq!(lib.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut terminated), OK);
            assert_eq!(terminated, 0, "fmi2Terminated is fmi2False: the FMU never asks to stop");

            // Every other kind has no value without fmi2Pending: fmi2Discard, and no error state.
            let kinds = [
                fmi2StatusKind_fmi2DoStepStatus,
                fmi2StatusKind_fmi2PendingStatus,
                fmi2StatusKind_fmi2LastSuccessfulTime,
                fmi2StatusKind_fmi2Terminated,
            ];
            for kind in kinds {
                let mut status = OK;
                assert_eq!(lib.fmi2GetStatus(c, kind, &mut status), DISCARD, "fmi2GetStatus({kind})");
                let mut integer = 0;
                assert_eq!(lib.fmi2GetIntegerStatus(c, kind, &mut integer), DISCARD, "fmi2GetIntegerStatus({kind})");
                let mut string: fmi2String = null();
                assert_eq!(lib.fmi2GetStringStatus(c, kind, &mut string), DISCARD, "fmi2GetStringStatus({kind})");
                if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                    let mut real = 0.0;
                    assert_eq!(lib.fmi2GetRealStatus(c, kind, &mut real), DISCARD, "fmi2GetRealStatus({kind})");
                }
                if kind != fmi2StatusKind_fmi2Terminated {
                    let mut boolean = 0;
                    let status = lib.fmi2GetBooleanStatus(c, kind, &mut boolean);
                    assert_eq!(status, DISCARD, "fmi2GetBooleanStatus({kind})");
                }
            }
            assert_eq!(lib.fmi2DoStep(c, at, H, 1), OK, "fmi2Discard from an inquiry is no error state");

            // In terminated, the time of the last step.
            assert_eq!(lib.fmi2Terminate(c), OK);
            let mut time = f64::NAN;
            assert_eq!(lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time), OK);
            assert!((time - (at + H)).abs() < 1e-12, "{time}");
            // A null out-pointer for an answered kind is an argument error.
            assert_eq!(lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, null_mut()), ERROR);
        }
        let errors = errors_of(&fmu.name);
        assert!(errors.len() == 1 && errors[0].contains("fmi2GetRealStatus"), "{}: {errors:?}", under.model_identifier);
    }
}

#[test]
fn cancel_step_is_an_error_in_every_state() {
    for under in every_fmu::every_fmu() {
        for setup in setups() {
            let fmu = Fmu::at(&under, setup, "cancel");
            let count = fmu.message_count();
            assert_eq!(unsafe { fmu.lib().fmi2CancelStep(fmu.c) }, ERROR, "fmi2CancelStep in {setup:?}");
            let messages = fmu.messages_since(count);
            assert!(
                messages.iter().any(|(l, m)| *l == log::Level::Error && m.contains("fmi2CancelStep")),
                "{}, {setup:?}: {messages:?}",
                under.model_identifier
            );
            // ... and the instance is in the error state: reset and free still work.
            assert_eq!(unsafe { fmu.lib().fmi2Reset(fmu.c) }, OK);
        }
        assert_eq!(unsafe { under.library.fmi2CancelStep(null_mut()) }, ERROR);
    }
}
