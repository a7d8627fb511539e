//! Random call sequences on every packaged FMU of the workspace (tests/common/every_fmu.rs), judged
//! by what holds for any FMU: an illegal call in the FMI 2.0.4 state machine is fmi2Error, every
//! status is a valid one, every status other than fmi2OK comes with a logger message (an error
//! naming the function), no panic is ever caught, every value handed back with fmi2OK is finite,
//! and no call hangs. The vehicle's own oracle (oracle.rs) also knows which arguments it must
//! accept; this one only knows the standard, so a legal call may succeed or be refused.

use std::ptr::null_mut;

use fmi_sys::fmi2::*;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{TestCaseError, TestRunner};

use crate::common::every_fmu::{self, FmuUnderTest};
use crate::common::{self, take_messages_of, unique_name};
use crate::fmi2_standard::{Function, State};
use crate::*;

/// A call, with arguments drawn without knowing the FMU: value references are picked from its
/// Real variables by index (or are unknown), values from [`real`] limited to moderate magnitudes.
#[derive(Clone, Debug)]
enum AnyOp {
    SetupExperiment { start: f64, stop: Option<f64> },
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    SetReal { entries: Vec<(Pick, f64)> },
    GetReal { picks: Vec<Pick> },
    SetInteger { entries: Vec<(Index, i32)> },
    DoStep { h: f64, off: f64 },
    SetInputDerivatives { picks: Vec<Pick>, order: i32, value: f64 },
    GetOutputDerivatives { picks: Vec<Pick>, order: i32 },
    DirectionalDerivative { unknowns: Vec<Pick>, knowns: Vec<Pick>, seed: f64 },
    GetState,
    SetState(Index),
    RoundTrip(Index),
    SetDebugLogging(bool),
}

/// A value reference: one of the FMU's Real variables, or one it does not have.
#[derive(Clone, Copy, Debug)]
enum Pick {
    Variable(Index),
    Unknown(u32),
}

fn pick() -> BoxedStrategy<Pick> {
    prop_oneof![9 => any::<Index>().prop_map(Pick::Variable), 1 => any::<u32>().prop_map(Pick::Unknown)].boxed()
}

/// What a master passes: moderate values mostly, non-finite ones sometimes; with `Range::Full`
/// also huge and tiny ones (subnormals included).
fn value(range: Range) -> BoxedStrategy<f64> {
    match range {
        Range::Moderate => prop_oneof![8 => moderate(), 1 => non_finite()].boxed(),
        Range::Full => real(),
    }
}

/// An Integer: the small codes FMUs take (selections, classes, seeds), and the extremes.
fn integer() -> BoxedStrategy<i32> {
    prop_oneof![8 => -2..12i32, 1 => any::<i32>()].boxed()
}

fn any_op(range: Range) -> BoxedStrategy<AnyOp> {
    let value = move || value(range);
    let picks = || prop::collection::vec(pick(), 0..4);
    prop_oneof![
        2 => (value(), prop::option::of(value())).prop_map(|(start, stop)| AnyOp::SetupExperiment { start, stop }),
        2 => Just(AnyOp::EnterInitializationMode),
        2 => Just(AnyOp::ExitInitializationMode),
        1 => Just(AnyOp::Terminate),
        1 => Just(AnyOp::Reset),
        6 => prop::collection::vec((pick(), value()), 0..4).prop_map(|entries| AnyOp::SetReal { entries }),
        3 => picks().prop_map(|picks| AnyOp::GetReal { picks }),
        2 => prop::collection::vec((any::<Index>(), integer()), 0..3).prop_map(|entries| AnyOp::SetInteger { entries }),
        8 => (prop_oneof![4 => 1e-4..0.1f64, 1 => value()], prop_oneof![8 => Just(0.0), 1 => value()])
            .prop_map(|(h, off)| AnyOp::DoStep { h, off }),
        2 => (picks(), order(), value()).prop_map(|(picks, order, value)| AnyOp::SetInputDerivatives { picks, order, value }),
        2 => (picks(), order()).prop_map(|(picks, order)| AnyOp::GetOutputDerivatives { picks, order }),
        2 => (picks(), picks(), value())
            .prop_map(|(unknowns, knowns, seed)| AnyOp::DirectionalDerivative { unknowns, knowns, seed }),
        2 => Just(AnyOp::GetState),
        2 => any::<Index>().prop_map(AnyOp::SetState),
        1 => any::<Index>().prop_map(AnyOp::RoundTrip),
        1 => any::<bool>().prop_map(AnyOp::SetDebugLogging),
    ]
    .boxed()
}

/// One instance of one FMU and what the standard lets the test know of it.
struct AnyRun<'a> {
    under: &'a FmuUnderTest,
    c: fmi2Component,
    name: String,
    _callbacks: Box<fmi2CallbackFunctions>,
    state: State,
    time: f64,
    /// The FMU states handed out, with the state-machine state each holds.
    saved: Vec<(fmi2FMUstate, State, f64)>,
    /// The last round trip serialized a state of this instance and could not deserialize it.
    own_state_refused: bool,
    log: Vec<String>,
}

impl<'a> AnyRun<'a> {
    fn new(under: &'a FmuUnderTest) -> Self {
        let name = unique_name(&format!("any-{}", under.model_identifier), '%');
        let callbacks = common::recording_callbacks();
        let c = under.instantiate(&name, &callbacks, false);
        assert!(!c.is_null(), "fmi2Instantiate {name}");
        Self {
            under,
            c,
            name,
            _callbacks: callbacks,
            state: State::Instantiated,
            time: 0.0,
            saved: vec![],
            own_state_refused: false,
            log: vec![],
        }
    }

    fn vr(&self, pick: Pick) -> u32 {
        let vrs = self.under.real_vrs();
        match pick {
            Pick::Variable(index) => vrs[index.index(vrs.len())],
            Pick::Unknown(vr) => vr,
        }
    }

    fn vrs(&self, picks: &[Pick]) -> Vec<u32> {
        picks.iter().map(|&p| self.vr(p)).collect()
    }

    /// Makes the call; (the function, its status, the values it handed back).
    fn call(&mut self, op: &AnyOp) -> (Function, fmi2Status, Vec<f64>) {
        let (c, lib) = (self.c, &self.under.library);
        let mut out = Vec::new();
        // SAFETY (the whole match): a live instance, arrays of the announced lengths, writable
        // out-pointers, FMU states this instance handed out and has not freed.
        let (function, status) = unsafe {
            match op {
                AnyOp::SetupExperiment { start, stop } => {
                    let status =
                        lib.fmi2SetupExperiment(c, 0, 0.0, *start, i32::from(stop.is_some()), stop.unwrap_or(0.0));
                    if status == fmi2Status_fmi2OK {
                        self.time = *start;
                    }
                    (Function::SetupExperiment, status)
                }
                AnyOp::EnterInitializationMode => {
                    (Function::EnterInitializationMode, lib.fmi2EnterInitializationMode(c))
                }
                AnyOp::ExitInitializationMode => (Function::ExitInitializationMode, lib.fmi2ExitInitializationMode(c)),
                AnyOp::Terminate => (Function::Terminate, lib.fmi2Terminate(c)),
                AnyOp::Reset => {
                    self.time = 0.0;
                    (Function::Reset, lib.fmi2Reset(c))
                }
                AnyOp::SetReal { entries } => {
                    let vrs: Vec<u32> = entries.iter().map(|&(p, _)| self.vr(p)).collect();
                    let values: Vec<f64> = entries.iter().map(|&(_, v)| v).collect();
                    (Function::SetReal, lib.fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()))
                }
                AnyOp::SetInteger { entries } => {
                    let integers = &self.under.integers;
                    let entries: Vec<(u32, i32)> = if integers.is_empty() {
                        vec![]
                    } else {
                        entries.iter().map(|(i, v)| (integers[i.index(integers.len())], *v)).collect()
                    };
                    let (vrs, values): (Vec<u32>, Vec<i32>) = entries.into_iter().unzip();
                    (Function::SetInteger, lib.fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), values.as_ptr()))
                }
                AnyOp::GetReal { picks } => {
                    let vrs = self.vrs(picks);
                    out = vec![0.0; vrs.len()];
                    (Function::GetReal, lib.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()))
                }
                AnyOp::DoStep { h, off } => {
                    let status = lib.fmi2DoStep(c, self.time + off, *h, 1);
                    // A warning is a step taken (the vehicle's linear tyre warns of a negative load).
                    if status == fmi2Status_fmi2OK || status == fmi2Status_fmi2Warning {
                        let mut t = 0.0;
                        let answered = lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
                        assert_eq!(answered, fmi2Status_fmi2OK, "fmi2LastSuccessfulTime after a step");
                        self.time = t;
                    }
                    (Function::DoStep, status)
                }
                AnyOp::SetInputDerivatives { picks, order, value } => {
                    let vrs = self.vrs(picks);
                    let (orders, values) = (vec![*order; vrs.len()], vec![*value; vrs.len()]);
                    let status =
                        lib.fmi2SetRealInputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr());
                    (Function::SetRealInputDerivatives, status)
                }
                AnyOp::GetOutputDerivatives { picks, order } => {
                    let vrs = self.vrs(picks);
                    let orders = vec![*order; vrs.len()];
                    out = vec![0.0; vrs.len()];
                    let status =
                        lib.fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr());
                    (Function::GetRealOutputDerivatives, status)
                }
                AnyOp::DirectionalDerivative { unknowns, knowns, seed } => {
                    let (unknowns, knowns) = (self.vrs(unknowns), self.vrs(knowns));
                    let seeds = vec![*seed; knowns.len()];
                    out = vec![0.0; unknowns.len()];
                    let status = lib.fmi2GetDirectionalDerivative(
                        c,
                        unknowns.as_ptr(),
                        unknowns.len(),
                        knowns.as_ptr(),
                        knowns.len(),
                        seeds.as_ptr(),
                        out.as_mut_ptr(),
                    );
                    (Function::GetDirectionalDerivative, status)
                }
                AnyOp::SetState(index) if !self.saved.is_empty() => {
                    let (state, phase, time) = self.saved[index.index(self.saved.len())];
                    let status = lib.fmi2SetFMUstate(c, state);
                    if status == fmi2Status_fmi2OK {
                        // The state machine's state comes back with the FMU state: the next calls
                        // are judged in it. The time does too, where it can be asked.
                        self.state = phase;
                        self.time = time;
                        if matches!(phase, State::StepComplete | State::Terminated) {
                            let mut restored = f64::NAN;
                            let answered =
                                lib.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut restored);
                            assert_eq!((answered, restored), (fmi2Status_fmi2OK, time), "the time comes back");
                        }
                    }
                    (Function::SetFMUstate, status)
                }
                AnyOp::RoundTrip(index) if !self.saved.is_empty() => {
                    let (state, phase, time) = self.saved[index.index(self.saved.len())];
                    let mut size = 0;
                    let status = lib.fmi2SerializedFMUstateSize(c, state, &mut size);
                    let mut bytes = vec![0u8; size];
                    let serialized = status == fmi2Status_fmi2OK
                        && lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size) == fmi2Status_fmi2OK;
                    let mut back = null_mut();
                    let status = lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), size, &mut back);
                    if serialized && status == fmi2Status_fmi2OK {
                        self.saved.push((back, phase, time));
                    }
                    // The FMU's own bytes of a state it reached must come back.
                    self.own_state_refused = serialized && status != fmi2Status_fmi2OK;
                    (Function::DeSerializeFMUstate, status)
                }
                // Without a state to use, the state calls get one.
                AnyOp::GetState | AnyOp::SetState(_) | AnyOp::RoundTrip(_) => {
                    let mut state = null_mut();
                    let status = lib.fmi2GetFMUstate(c, &mut state);
                    if status == fmi2Status_fmi2OK {
                        self.saved.push((state, self.state, self.time));
                    }
                    (Function::GetFMUstate, status)
                }
                AnyOp::SetDebugLogging(on) => {
                    let categories = [c"logCalls".as_ptr()];
                    (Function::SetDebugLogging, lib.fmi2SetDebugLogging(c, i32::from(*on), 1, categories.as_ptr()))
                }
            }
        };
        (function, status, out)
    }

    fn apply(&mut self, op: &AnyOp) -> Result<(), TestCaseError> {
        take_messages_of(&self.name);
        let before = self.state;
        let (function, status, values) = self.call(op);
        let legal = function.legal_in().contains(&before);
        let messages = take_messages_of(&self.name);
        self.log.push(format!("{op:?} in {:?} -> {status}", self.state));
        let context =
            || format!("{}, after\n  {}\nlog: {messages:?}", self.under.model_identifier, self.log.join("\n  "));
        check_outcome(function, status, &messages, context)?;
        prop_assert!(
            !std::mem::take(&mut self.own_state_refused),
            "its own serialized state was refused; {}",
            context()
        );
        if !legal {
            prop_assert_eq!(
                status,
                fmi2Status_fmi2Error,
                "{} is illegal in {:?}; {}",
                function.name(),
                self.state,
                context()
            );
        }
        if status == fmi2Status_fmi2Error {
            self.state = State::Error;
        } else {
            prop_assert!(
                values.iter().all(|v| v.is_finite()),
                "{} handed back {values:?}; {}",
                function.name(),
                context()
            );
            if !matches!(function, Function::SetFMUstate) {
                self.state = function.next(self.state).expect("the instance lives on");
            }
        }
        Ok(())
    }

    /// Sets each value on its own before initialisation (one the FMU refuses is dropped: a reset,
    /// then the accepted ones again), then initialises: the run goes on from values the FMU took.
    fn start(&mut self, integers: Vec<(Index, i32)>, reals: Vec<(Pick, f64)>) -> Result<(), TestCaseError> {
        let singles = integers
            .into_iter()
            .map(|entry| AnyOp::SetInteger { entries: vec![entry] })
            .chain(reals.into_iter().map(|entry| AnyOp::SetReal { entries: vec![entry] }));
        let mut accepted: Vec<AnyOp> = Vec::new();
        for op in singles {
            self.apply(&op)?;
            if self.state == State::Error {
                self.apply(&AnyOp::Reset)?;
                for earlier in &accepted {
                    self.apply(earlier)?;
                }
            } else {
                accepted.push(op);
            }
        }
        let initialise = [
            AnyOp::SetupExperiment { start: 0.0, stop: None },
            AnyOp::EnterInitializationMode,
            AnyOp::ExitInitializationMode,
        ];
        initialise.iter().try_for_each(|op| self.apply(op))
    }

    /// Frees what is left; fmi2FreeInstance frees the FMU states too.
    fn finish(self) {
        unsafe { self.under.library.fmi2FreeInstance(self.c) };
    }
}

/// `cases` random sequences of values of `range` on each packaged FMU. Each starts as a master
/// does, with values set before initialisation (any parameters and inputs, Integers included),
/// then initialises, so that what the FMU accepted is then computed with; then any calls.
fn on_every_fmu(cases: u32, range: Range) {
    for under in every_fmu::every_fmu() {
        let mut runner = TestRunner::new(config(cases));
        let prologue = (
            prop::collection::vec((any::<Index>(), integer()), 0..3),
            prop::collection::vec((pick(), value(range)), 0..8),
        );
        let sequences = (prologue, prop::collection::vec(any_op(range), 1..40));
        runner
            .run(&sequences, |((integers, reals), ops)| {
                let mut run = AnyRun::new(&under);
                let result = run.start(integers, reals).and_then(|()| ops.iter().try_for_each(|op| run.apply(op)));
                run.finish();
                result
            })
            .unwrap_or_else(|e| panic!("{}: {e}", under.model_identifier));
    }
}

#[test]
fn random_call_sequences_on_every_fmu_follow_the_standard_and_explain_every_refusal() {
    let _watchdog = watchdog("random_call_sequences_on_every_fmu_follow_the_standard_and_explain_every_refusal", LIMIT);
    on_every_fmu(128, Range::Moderate);
}

/// The same with values of every magnitude, 1e-320 (subnormals) to 1e308: each FMU refuses what it
/// cannot compute with, and hands back nothing that is not finite. In a child process, so that a
/// call that never returns fails this test rather than the suite.
#[test]
fn any_values_on_every_fmu_are_refused_or_give_finite_results() {
    in_child_process("every_fmu::child_any_values_on_every_fmu", CHILD_LIMIT);
}

#[test]
#[ignore = "run in a child process by any_values_on_every_fmu_are_refused_or_give_finite_results"]
fn child_any_values_on_every_fmu() {
    on_every_fmu(256, Range::Full);
}

/// Times at the edges, on every FMU: a step whose end leaves f64 is refused (an FMU that takes any
/// step would otherwise reach an infinite time), and a state captured before initialisation after
/// an experiment below t = 0 (start −10, stop −5, the time still 0) deserializes.
#[test]
fn steps_to_infinity_are_refused_and_early_states_deserialize() {
    for under in every_fmu::every_fmu() {
        let lib = &under.library;
        let run = AnyRun::new(&under);
        let (c, who) = (run.c, under.model_identifier.clone());
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, -10.0, 1, -5.0), fmi2Status_fmi2OK, "{who}");
            let mut state = null_mut();
            assert_eq!(lib.fmi2GetFMUstate(c, &mut state), fmi2Status_fmi2OK, "{who}");
            let mut size = 0;
            assert_eq!(lib.fmi2SerializedFMUstateSize(c, state, &mut size), fmi2Status_fmi2OK, "{who}");
            let mut bytes = vec![0u8; size];
            assert_eq!(lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size), fmi2Status_fmi2OK);
            let mut back = null_mut();
            let status = lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), size, &mut back);
            assert_eq!(status, fmi2Status_fmi2OK, "{who}: a state before initialisation, start -10, stop -5");
            assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 1e308, 0, 0.0), fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(lib.fmi2DoStep(c, 1e308, 1e308, 1), fmi2Status_fmi2Error, "{who}: a step to beyond f64");
        }
        run.finish();
    }
}
