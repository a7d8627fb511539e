//! The FMI 2.0 Model Exchange state machine, cell by cell, for every packaged FMU that offers it (a
//! `<ModelExchange>` in its model description): every function that takes an instance (Model
//! Exchange's ten, the ones both interfaces share, and Co-Simulation's own), called with valid
//! arguments in every state a Model Exchange instance can be in, must return the status FMI 2.0.4
//! section 3.2.3 prescribes, leave the instance where the standard says, explain every refusal
//! through the logger (a function of the other interface with a message naming that interface)
//! and be traced by logCalls when legal. Every FMU, with or without Model Exchange, also refuses
//! Model Exchange's functions on a Co-Simulation instance in every Co-Simulation state, naming
//! Model Exchange, and an FMU without `<ModelExchange>` refuses fmuType fmi2ModelExchange at
//! fmi2Instantiate with a message.
//!
//! The expectations are tests/fmi2_standard/model_exchange.rs, written from the standard; as for
//! Co-Simulation, each FMU's matrix runs in a child process, so that a crash fails a test, and
//! each cell is checked by the same code (state_machine/matrix.rs).

use super::*;
pub use fmi2_standard::model_exchange::MeFunction;
use fmi2_standard::model_exchange::{self as me, Call as MeCall, State as MeState, ME_FUNCTIONS};

/// The same function in the FMU's own table.
fn own_me_function(function: MeFunction) -> Call {
    let own = match function {
        MeFunction::EnterEventMode => Call::EnterEventMode,
        MeFunction::NewDiscreteStates => Call::NewDiscreteStates,
        MeFunction::EnterContinuousTimeMode => Call::EnterContinuousTimeMode,
        MeFunction::CompletedIntegratorStep => Call::CompletedIntegratorStep,
        MeFunction::SetTime => Call::SetTime,
        MeFunction::SetContinuousStates => Call::SetContinuousStates,
        MeFunction::GetDerivatives => Call::GetDerivatives,
        MeFunction::GetEventIndicators => Call::GetEventIndicators,
        MeFunction::GetContinuousStates => Call::GetContinuousStates,
        MeFunction::GetNominalsOfContinuousStates => Call::GetNominalsOfContinuousStates,
    };
    assert_eq!(own.name(), function.name());
    own
}

/// Where the layer's table (crates/fmi-layer/src/state_machine.rs) allows a call in a phase of
/// the other interface (stepComplete for Model Exchange; event and continuous-time mode for
/// Co-Simulation), or a Model Exchange function in Co-Simulation (cell by cell, each interface's
/// table is compared with the standard's by `matrix::own_table_differences`).
pub fn differences_across_interfaces() -> Vec<String> {
    let mut differences = Vec::new();
    for call in me::all_calls() {
        let (own, name) = (ModelExchange::own(call), call.name());
        if own.is_allowed_in(Phase::StepComplete, Interface::ModelExchange) {
            differences.push(format!("{name} is allowed in stepComplete, a Co-Simulation state, for Model Exchange"));
        }
        for phase in [Phase::EventMode, Phase::ContinuousTimeMode] {
            if own.is_allowed_in(phase, Interface::CoSimulation) {
                differences.push(format!("{name} is allowed in {phase:?}, a Model Exchange state, for Co-Simulation"));
            }
        }
        if matches!(call, MeCall::Me(_)) && Phase::ALL.iter().any(|p| own.is_allowed_in(*p, Interface::CoSimulation)) {
            differences.push(format!("{name}, a Model Exchange function, is allowed in a Co-Simulation state"));
        }
    }
    differences
}

// SAFETY (every unsafe block in this file): a live component from fmi2Instantiate, arrays of the
// announced lengths and writable out-pointers, as the standard requires of a master.

/// Calls one of Model Exchange's functions with valid arguments (states a little off zero, the
/// arrays as long as the model description's counts); the status and what a getter wrote into its
/// array (nothing for the others).
fn invoke_me_function_with_values(function: MeFunction, fmu: &Fmu, time: f64) -> (fmi2Status, Vec<f64>) {
    let (c, lib) = (fmu.c, fmu.lib());
    let (nx, ni) = (fmu.under.continuous_states, fmu.under.event_indicators);
    // The getters' arrays; nothing for the others.
    let mut values = vec![
        f64::NAN;
        match function {
            MeFunction::GetEventIndicators => ni,
            MeFunction::GetDerivatives
            | MeFunction::GetContinuousStates
            | MeFunction::GetNominalsOfContinuousStates => nx,
            _ => 0,
        }
    ];
    let status = unsafe {
        match function {
            MeFunction::EnterEventMode => lib.fmi2EnterEventMode(c),
            MeFunction::NewDiscreteStates => {
                let mut info = fmi2EventInfo::default();
                lib.fmi2NewDiscreteStates(c, &mut info)
            }
            MeFunction::EnterContinuousTimeMode => lib.fmi2EnterContinuousTimeMode(c),
            MeFunction::CompletedIntegratorStep => {
                let (mut enter_event_mode, mut terminate) = (7, 7);
                lib.fmi2CompletedIntegratorStep(c, 1, &mut enter_event_mode, &mut terminate)
            }
            MeFunction::SetTime => lib.fmi2SetTime(c, time),
            MeFunction::SetContinuousStates => {
                let states: Vec<f64> = (0..nx).map(|i| 1e-3 * (i + 1) as f64).collect();
                lib.fmi2SetContinuousStates(c, states.as_ptr(), nx)
            }
            MeFunction::GetDerivatives => lib.fmi2GetDerivatives(c, values.as_mut_ptr(), nx),
            MeFunction::GetEventIndicators => lib.fmi2GetEventIndicators(c, values.as_mut_ptr(), ni),
            MeFunction::GetContinuousStates => lib.fmi2GetContinuousStates(c, values.as_mut_ptr(), nx),
            MeFunction::GetNominalsOfContinuousStates => {
                lib.fmi2GetNominalsOfContinuousStates(c, values.as_mut_ptr(), nx)
            }
        }
    };
    (status, values)
}

/// [`invoke_me_function_with_values`], the status only.
pub fn invoke_me_function(function: MeFunction, fmu: &Fmu, time: f64) -> fmi2Status {
    invoke_me_function_with_values(function, fmu, time).0
}

/// The classes of states the probes tell apart. Model Exchange's table allows the same calls in
/// terminated and in error (the child checks that), so those two are one class here; that a
/// refused call returns fmi2Error, and that every legal one does not, each cell checks itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProbedState {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    TerminatedOrError,
}

/// The Model Exchange matrix: the rows `Setup::rows(Interface::ModelExchange)`, the 41 calls, the
/// standard's table of tests/fmi2_standard/model_exchange.rs.
pub struct ModelExchange;

impl Matrix for ModelExchange {
    const INTERFACE: Interface = Interface::ModelExchange;

    type State = MeState;
    type Probed = ProbedState;
    type Call = MeCall;
    type Written = Vec<f64>;

    const STATES: &'static [MeState] = me::ANY;
    const PROBES: &'static [(MeCall, ProbedState)] = &[
        (MeCall::CoSimulationTable(SetupExperiment), ProbedState::Instantiated),
        (MeCall::CoSimulationTable(ExitInitializationMode), ProbedState::InitializationMode),
        (MeCall::Me(MeFunction::NewDiscreteStates), ProbedState::EventMode),
        (MeCall::Me(MeFunction::CompletedIntegratorStep), ProbedState::ContinuousTimeMode),
        (MeCall::CoSimulationTable(GetReal), ProbedState::TerminatedOrError),
    ];

    const NAME: fn(MeCall) -> String = MeCall::name;
    const LEGAL_IN: fn(MeCall) -> &'static [MeState] = MeCall::legal_in;
    const NEXT: fn(MeCall, MeState) -> Option<MeState> = MeCall::next;

    fn calls() -> Vec<MeCall> {
        me::all_calls()
    }

    fn table_function(function: Function) -> MeCall {
        MeCall::CoSimulationTable(function)
    }

    fn own(call: MeCall) -> Call {
        match call {
            MeCall::CoSimulationTable(function) => own(function),
            MeCall::Me(function) => own_me_function(function),
        }
    }

    fn phase(state: MeState) -> Phase {
        match state {
            MeState::Instantiated => Phase::Instantiated,
            MeState::InitializationMode => Phase::InitializationMode,
            MeState::EventMode => Phase::EventMode,
            MeState::ContinuousTimeMode => Phase::ContinuousTimeMode,
            MeState::Terminated => Phase::Terminated,
            MeState::Error => Phase::Error,
        }
    }

    fn probed(state: MeState) -> ProbedState {
        match state {
            MeState::Instantiated => ProbedState::Instantiated,
            MeState::InitializationMode => ProbedState::InitializationMode,
            MeState::EventMode => ProbedState::EventMode,
            MeState::ContinuousTimeMode => ProbedState::ContinuousTimeMode,
            MeState::Terminated | MeState::Error => ProbedState::TerminatedOrError,
        }
    }

    fn supported(call: MeCall, under: &FmuUnderTest) -> bool {
        match call {
            MeCall::CoSimulationTable(function) => supported(function, under),
            MeCall::Me(_) => true,
        }
    }

    /// Every legal call with valid arguments succeeds (the status inquiries, whose fmi2Discard
    /// Co-Simulation prescribes, are not Model Exchange's).
    fn legal_status(_: MeCall) -> fmi2Status {
        OK
    }

    fn of_other_interface(call: MeCall) -> bool {
        call.co_simulation_only()
    }

    fn prepare(call: MeCall, fmu: &Fmu) -> Prepared {
        match call {
            MeCall::CoSimulationTable(function) => Prepared::for_call(function, fmu),
            MeCall::Me(_) => Prepared { state: null_mut(), bytes: Vec::new(), deserialized: null_mut() },
        }
    }

    /// The values a Model Exchange getter wrote, besides the status.
    fn invoke(call: MeCall, fmu: &mut Fmu, prepared: &mut Prepared, time: f64) -> (Option<fmi2Status>, Vec<f64>) {
        match call {
            // Continuous-time mode takes continuous inputs only: an FMU without inputs sets nothing.
            MeCall::CoSimulationTable(SetReal) if fmu.under.inputs.is_empty() => {
                let (no_vr, no_value): ([u32; 0], [f64; 0]) = ([], []);
                (Some(unsafe { fmu.lib().fmi2SetReal(fmu.c, no_vr.as_ptr(), 0, no_value.as_ptr()) }), Vec::new())
            }
            MeCall::CoSimulationTable(function) => (invoke(function, fmu, prepared, time).0, Vec::new()),
            MeCall::Me(function) => {
                let (status, values) = invoke_me_function_with_values(function, fmu, time);
                (Some(status), values)
            }
        }
    }

    /// What the getters wrote: finite numbers; nominals also > 0 (1.0 where the FMU knows none,
    /// section 3.2.2).
    fn wrong_written(call: MeCall, _: Setup, written: &Vec<f64>) -> Option<String> {
        let nominals = call == MeCall::Me(MeFunction::GetNominalsOfContinuousStates);
        written.iter().any(|v| !v.is_finite() || (nominals && *v <= 0.0)).then(|| format!("wrote {written:?}"))
    }
}

/// Model Exchange's functions on a Co-Simulation instance in `setup`: each refused with a message
/// naming it and Model Exchange, and the instance then in the error state.
fn check_me_function_on_co_simulation(
    under: &FmuUnderTest,
    setup: Setup,
    function: MeFunction,
    failures: &mut Vec<String>,
) {
    let cell = format!("{} (Co-Simulation): {} in {setup:?}", under.model_identifier, function.name());
    let fmu = Fmu::at(under, setup, &format!("cs-{function:?}-{setup:?}"));
    let count = fmu.message_count();
    let status = invoke_me_function(function, &fmu, setup.time());
    let messages = fmu.messages_since(count);
    if status != ERROR {
        failures.push(format!("{cell}: status {status}, not fmi2Error: Co-Simulation has no such function"));
    }
    let named = |m: &String| m.contains(&function.name()) && m.contains("Model Exchange");
    if !messages.iter().any(|(level, m)| *level == log::Level::Error && named(m)) {
        failures.push(format!("{cell}: no error naming the function and Model Exchange: {messages:?}"));
    }
    drop(fmu);
    let state = state_after::<CoSimulation>(under, setup, &|fmu| Some(invoke_me_function(function, fmu, START)));
    if state != Some(E) {
        failures.push(format!("{cell}: leaves the instance in {state:?}, not in the error state"));
    }
}

/// An FMU without `<ModelExchange>` refuses fmi2ModelExchange: NULL, and a message that says so.
fn check_refused_instantiation(under: &FmuUnderTest, failures: &mut Vec<String>) {
    let name = unique_name(&format!("{}-me-refused", under.model_identifier), '#');
    let callbacks = common::recording_callbacks();
    let c = under.instantiate_model_exchange(&name, &callbacks, false);
    if !c.is_null() {
        unsafe { under.library.fmi2FreeInstance(c) };
        failures
            .push(format!("{}: no <ModelExchange>, but fmi2ModelExchange was instantiated", under.model_identifier));
    }
    let errors = errors_of(&name);
    if !errors.iter().any(|m| m.contains("fmi2Instantiate") && m.contains("fmi2ModelExchange")) {
        failures.push(format!(
            "{}: fmi2ModelExchange refused without a message saying so: {errors:?}",
            under.model_identifier
        ));
    }
}

/// The variable that tells the Model Exchange matrix's child process which packaged FMU to check.
const ME_MATRIX_FMU: &str = "HVR_ME_STATE_MACHINE_FMU";

/// The cells the child checks for `under`.
fn cells_for(under: &FmuUnderTest) -> usize {
    let other_interface = setups().len() * ME_FUNCTIONS.len();
    if under.model_exchange {
        other_interface + Setup::rows(Interface::ModelExchange).len() * (me::all_calls().len() + 1)
    } else {
        other_interface + 1
    }
}

#[test]
#[ignore = "run in a child process per FMU by model_exchange_follows_the_standard_in_every_state"]
fn child_model_exchange_matrix() {
    let under = fmu_named_by(ME_MATRIX_FMU);
    let mut failures = Vec::new();
    let mut cells = 0;
    for setup in setups() {
        for function in ME_FUNCTIONS {
            check_me_function_on_co_simulation(&under, setup, function, &mut failures);
            cells += 1;
        }
    }
    if !under.model_exchange {
        check_refused_instantiation(&under, &mut failures);
        cells += 1;
    } else {
        // The probes rely on it: the standard's terminated and error columns are the same.
        let (terminated, error) = (MeState::Terminated, MeState::Error);
        for call in me::all_calls() {
            assert_eq!(call.legal_in().contains(&terminated), call.legal_in().contains(&error), "{call:?}");
        }
        cells += check_matrix::<ModelExchange>(&under, &mut failures);
    }
    assert_no_deviations("model exchange matrix", "3.2.3", cells, &failures);
}

#[test]
fn model_exchange_follows_the_standard_in_every_state() {
    let child = "model_exchange::child_model_exchange_matrix";
    run_child_per_fmu(child, ME_MATRIX_FMU, |path| cells_for(&every_fmu::load(path)));
}
