//! Property tests of the C boundary, called as a C master calls it.
//!
//! - Random call sequences with random arguments (NaN, infinities, huge and tiny values, unknown
//!   and valid value references, NULL arrays with zero and non-zero counts, zero, negative and NaN
//!   step sizes, wrong communication points, any derivative order) against a live instance. A
//!   model of the instance (its state in the FMI 2.0.4 state machine, its parameters, its
//!   experiment) says, for every call, which status is due: an illegal call or invalid argument
//!   must give fmi2Error (a NaN set always does; after fmi2Error only what the error column of the
//!   standard's table allows succeeds), a valid call must succeed. Every status is a valid
//!   fmi2Status, every non-OK status comes with a logger message, and no panic is ever caught.
//! - Random bytes and damaged serialized states for fmi2DeSerializeFMUstate: always fmi2Error, or
//!   a state that then works.
//!
//! `PROPTEST_CASES` and `PROPTEST_RNG_SEED` override the case count and seed.

mod common;
mod fmi2_standard;

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::model::{HalfVehicle, Parameters, MAX_STIFFNESS_TIMES_STEP};
use halfvehicleroll::variables::{Input, Output, Parameter, GUID, LOG_CATEGORIES};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

use common::{all_real_vrs, take_messages_of, unique_name};
use fmi2_standard::{Function, State};

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// `cases` cases, unless PROPTEST_CASES says otherwise.
/// In CI (`CI` set) the seed is fixed, so that a submission's result does not depend on the draw;
/// elsewhere each run explores new cases (PROPTEST_RNG_SEED pins one to replay a failure).
fn config(cases: u32) -> Config {
    let default = Config::default();
    let cases = if std::env::var_os("PROPTEST_CASES").is_some() { default.cases } else { cases };
    let rng_seed = match default.rng_seed {
        RngSeed::Random if std::env::var_os("CI").is_some() => RngSeed::Fixed(0x4856_5232),
        seed => seed,
    };
    Config { cases, failure_persistence: None, max_shrink_iters: 2048, rng_seed, ..default }
}

// ---------------------------------------------------------------------------------------------
// The FMU's variables, as the model description declares them
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Input,
    Output,
    Parameter(usize),
    Unknown,
}

fn kind(vr: u32) -> Kind {
    if Input::ALL.iter().any(|v| v.value_reference() == vr) {
        Kind::Input
    } else if Output::ALL.iter().any(|v| v.value_reference() == vr) {
        Kind::Output
    } else if let Some(i) = Parameter::ALL.iter().position(|p| p.value_reference() == vr) {
        Kind::Parameter(i)
    } else {
        Kind::Unknown
    }
}

/// The outputs that are states: allowed as knowns of fmi2GetDirectionalDerivative.
fn is_state_output(vr: u32) -> bool {
    use Output::*;
    [zv, zv_dot, theta_v, theta_v_dot, za, za_dot, theta_a, theta_a_dot].iter().any(|o| o.value_reference() == vr)
}

/// README: masses, inertias, stiffnesses, d and b must be > 0, dampings >= 0; the initial state
/// may be any finite value.
fn parameters_valid(values: &[f64; Parameter::COUNT]) -> bool {
    let each_valid = Parameter::ALL.iter().zip(values).all(|(p, &v)| match p.name() {
        "c" | "c_t" => v >= 0.0,
        name if name.ends_with("_start") => true,
        _ => v > 0.0,
    });
    // Valid one by one, a set is still refused when it makes the system's rates absurd (beyond
    // model::MAX_RATE); the model's own check is the oracle for that rule.
    each_valid && HalfVehicle::new(model_parameters(values)).is_ok()
}

/// The model's parameters among the FMU's (which also hold the initial state).
fn model_parameters(values: &[f64; Parameter::COUNT]) -> Parameters {
    let value = |name: &str| Parameter::ALL.iter().position(|p| p.name() == name).map_or(f64::NAN, |i| values[i]);
    Parameters {
        m_v: value("m_v"),
        i_vx: value("I_vx"),
        m_a: value("m_a"),
        i_ax: value("I_ax"),
        k: value("k"),
        c: value("c"),
        k_t: value("k_t"),
        c_t: value("c_t"),
        d: value("d"),
        b: value("b"),
    }
}

/// The longest step the FMU takes with these parameters (model::MAX_STIFFNESS_TIMES_STEP over the
/// fastest rate), from the model as the oracle.
fn longest_step(values: &[f64; Parameter::COUNT]) -> f64 {
    HalfVehicle::new(model_parameters(values))
        .map_or(f64::INFINITY, |model| MAX_STIFFNESS_TIMES_STEP / model.system().largest_rate())
}

/// Values this FMU accepts but that drive its state out of the finite numbers (see the ignored
/// tests at the end): kept apart so that the main property checks everything else.
fn extreme_parameter(p: Parameter, v: f64) -> bool {
    if p.name().ends_with("_start") {
        v.abs() > 1e6
    } else {
        v != 0.0 && !(1e-3..=1e9).contains(&v.abs())
    }
}

fn extreme_input(v: f64) -> bool {
    v.abs() > 1e6
}

// ---------------------------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------------------------

fn moderate() -> BoxedStrategy<f64> {
    prop_oneof![-1.0..1.0f64, -1e6..1e6f64, Just(0.0), Just(-0.0), 1e-6..1e-3f64, 1e3..1e6f64].boxed()
}

fn non_finite() -> BoxedStrategy<f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-f64::NAN),
        Just(f64::from_bits(0x7ff0_0000_0000_0001))
    ]
    .boxed()
}

fn huge_or_tiny() -> BoxedStrategy<f64> {
    let edges = select(vec![f64::MAX, -f64::MAX, 1e300, -1e300, 1e100, f64::MIN_POSITIVE, 5e-324, -5e-324, 1e-300]);
    // Every magnitude from 1e-300 to 1e300, either sign (log-uniform).
    let magnitudes =
        (-300.0..300.0f64, any::<bool>())
            .prop_map(|(e, negative)| if negative { -(10f64.powf(e)) } else { 10f64.powf(e) });
    prop_oneof![edges, magnitudes].boxed()
}

/// Any real a master might pass.
fn real() -> BoxedStrategy<f64> {
    prop_oneof![8 => moderate(), 2 => non_finite(), 2 => huge_or_tiny(), 1 => any::<f64>()].boxed()
}

fn vr() -> BoxedStrategy<u32> {
    let odd = vec![0, 7, 100, 124, 200, 211, 300, 309, 1000, u32::MAX];
    prop_oneof![8 => select(all_real_vrs()), 1 => select(odd), 1 => any::<u32>()].boxed()
}

/// Which arrays of a call are NULL (bit i: the i-th array argument).
#[derive(Clone, Copy, Debug)]
struct Nulls(u8);

impl Nulls {
    fn is(self, i: u8) -> bool {
        self.0 & (1 << i) != 0
    }
}

fn nulls() -> BoxedStrategy<Nulls> {
    prop_oneof![8 => Just(Nulls(0)), 2 => any::<u8>().prop_map(Nulls)].boxed()
}

fn order() -> BoxedStrategy<i32> {
    prop_oneof![6 => Just(1), 1 => Just(0), 1 => Just(2), 1 => Just(-1), 1 => any::<i32>()].boxed()
}

#[derive(Clone, Debug)]
enum Category {
    Known(usize),
    Unknown(&'static str),
    Null,
}

fn category() -> BoxedStrategy<Category> {
    prop_oneof![
        4 => (0..LOG_CATEGORIES.len()).prop_map(Category::Known),
        1 => select(vec!["", "logAll", "log%s%n%d", "LOGCALLS", "logCalls "]).prop_map(Category::Unknown),
        1 => Just(Category::Null),
    ]
    .boxed()
}

/// Where fmi2DoStep's currentCommunicationPoint comes from.
#[derive(Clone, Copy, Debug)]
enum At {
    /// The time the FMU is at (fmi2LastSuccessfulTime).
    Current,
    /// That time with a master's rounding (relative error below 1e-12).
    Rounded(f64),
    /// That time plus an offset.
    Off(f64),
    /// Any value.
    Raw(f64),
}

fn at() -> BoxedStrategy<At> {
    prop_oneof![
        8 => Just(At::Current),
        2 => (-1e-13..1e-13f64).prop_map(At::Rounded),
        2 => prop_oneof![select(vec![1e-3, -1e-3, 1.0, -1.0, 1e-6, -1e-6, 100.0]), real()].prop_map(At::Off),
        1 => real().prop_map(At::Raw),
    ]
    .boxed()
}

/// Which finite values may reach the model's matrices (parameters, step sizes, decoded states).
/// `Full` includes huge and tiny ones, which the FMU must refuse or compute with (its bounds on the
/// system's rates, on ‖A‖·h and on overflow): the strict tests at the end use it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Range {
    Moderate,
    Full,
}

/// A value for a parameter: valid, invalid (zero, negative, non-finite), and in `Full` huge or tiny.
fn parameter_value(range: Range) -> BoxedStrategy<f64> {
    let invalid = select(vec![0.0, -0.0, -1.0, -1e300, -f64::MAX, -5e-324]);
    match range {
        Range::Moderate => prop_oneof![8 => moderate(), 2 => non_finite(), 1 => invalid].boxed(),
        Range::Full => {
            prop_oneof![6 => moderate(), 2 => non_finite(), 1 => invalid, 2 => huge_or_tiny(), 1 => any::<f64>()]
                .boxed()
        }
    }
}

/// An entry of fmi2SetReal: parameters get [`parameter_value`], everything else any real.
fn set_entry(range: Range) -> BoxedStrategy<(u32, f64)> {
    vr().prop_flat_map(move |vr| {
        let value = if matches!(kind(vr), Kind::Parameter(_)) { parameter_value(range) } else { real() };
        (Just(vr), value)
    })
    .boxed()
}

fn step_size(range: Range) -> BoxedStrategy<f64> {
    let valid = prop_oneof![8 => 1e-4..0.1f64, 1 => 0.1..100.0f64];
    let invalid = prop_oneof![Just(0.0), Just(-0.0), -1.0..0.0f64, non_finite()];
    match range {
        Range::Moderate => prop_oneof![8 => valid, 3 => invalid, 1 => Just(5e-324)].boxed(),
        Range::Full => {
            prop_oneof![8 => valid, 3 => invalid, 1 => Just(5e-324), 1 => huge_or_tiny().prop_map(f64::abs)].boxed()
        }
    }
}

/// An FMU state for a call: a new one, one of the live ones, or a NULL pointer.
#[derive(Clone, Copy, Debug)]
enum Slot {
    New,
    Existing(usize),
    Null,
}

fn slot() -> BoxedStrategy<Slot> {
    prop_oneof![4 => Just(Slot::New), 3 => any::<usize>().prop_map(Slot::Existing), 1 => Just(Slot::Null)].boxed()
}

/// The buffer given to fmi2SerializeFMUstate.
#[derive(Clone, Copy, Debug)]
enum Room {
    Exact,
    Larger(usize),
    Smaller(usize),
    Zero,
    NullBuffer,
}

fn room() -> BoxedStrategy<Room> {
    prop_oneof![
        4 => Just(Room::Exact),
        2 => (1..64usize).prop_map(Room::Larger),
        2 => (1..400usize).prop_map(Room::Smaller),
        1 => Just(Room::Zero),
        1 => Just(Room::NullBuffer),
    ]
    .boxed()
}

#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    Flip(usize, u8),
    Set(usize, u8),
    Insert(usize, u8),
    Append(Vec<u8>),
    /// An f64 field of the payload (counted in 8-byte words from the end) replaced.
    Word(usize, f64),
}

fn mutation(range: Range) -> BoxedStrategy<Mutation> {
    let word = match range {
        Range::Moderate => moderate(),
        Range::Full => real(),
    };
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 0..8u8).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        prop::collection::vec(any::<u8>(), 1..16).prop_map(Mutation::Append),
        (1..48usize, word).prop_map(|(i, v)| Mutation::Word(i, v)),
    ]
    .boxed()
}

fn mutate(bytes: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = bytes.to_vec();
    for m in mutations {
        let n = bytes.len();
        match *m {
            Mutation::Truncate(i) => bytes.truncate(i % (n + 1)),
            Mutation::Flip(i, bit) if n > 0 => bytes[i % n] ^= 1 << bit,
            Mutation::Set(i, b) if n > 0 => bytes[i % n] = b,
            Mutation::Insert(i, b) => bytes.insert(i % (n + 1), b),
            Mutation::Append(ref extra) => bytes.extend_from_slice(extra),
            // Words counted back from the checksum: the last ones are the state, before them the
            // parameters, inputs and times (crates/fmi2-layer/src/state_codec.rs documents the layout).
            Mutation::Word(i, v) if n >= 8 * (i + 1) => {
                let at = n - 8 * (i + 1);
                bytes[at..at + 8].copy_from_slice(&v.to_le_bytes());
            }
            _ => {}
        }
    }
    bytes
}

/// Recomputes the trailing checksum, so that damage reaches the decoder's checks behind it.
fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    halfvehicleroll::fmi2::state_codec::reseal(&mut bytes);
    bytes
}

/// The bytes given to fmi2DeSerializeFMUstate.
#[derive(Clone, Debug)]
enum Bytes {
    /// A live FMU state, serialized.
    Valid(usize),
    /// ... then damaged.
    Damaged(usize, Vec<Mutation>),
    /// ... damaged and given a matching checksum.
    Resealed(usize, Vec<Mutation>),
    Random(Vec<u8>),
    /// A NULL buffer with this size.
    Null(usize),
}

fn bytes(range: Range) -> BoxedStrategy<Bytes> {
    let mutations = move || prop::collection::vec(mutation(range), 1..4);
    prop_oneof![
        3 => any::<usize>().prop_map(Bytes::Valid),
        3 => (any::<usize>(), mutations()).prop_map(|(i, m)| Bytes::Damaged(i, m)),
        2 => (any::<usize>(), mutations()).prop_map(|(i, m)| Bytes::Resealed(i, m)),
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(Bytes::Random),
        1 => prop_oneof![Just(0usize), 1..500usize].prop_map(Bytes::Null),
    ]
    .boxed()
}

/// One call, with its arguments.
#[derive(Clone, Debug)]
enum Op {
    SetDebugLogging {
        on: bool,
        categories: Vec<Category>,
        null_array: bool,
    },
    SetupExperiment {
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal {
        vrs: Vec<u32>,
        null: Nulls,
    },
    SetReal {
        entries: Vec<(u32, f64)>,
        null: Nulls,
    },
    /// fmi2Get/SetInteger, Boolean, String: the FMU has no such variables.
    NoSuchVariables {
        function: Function,
        vrs: Vec<u32>,
        null: Nulls,
    },
    SetInputDerivatives {
        entries: Vec<(u32, i32, f64)>,
        null: Nulls,
    },
    GetOutputDerivatives {
        entries: Vec<(u32, i32)>,
        null: Nulls,
    },
    DirectionalDerivative {
        unknowns: Vec<u32>,
        knowns: Vec<(u32, f64)>,
        null: Nulls,
    },
    DoStep {
        at: At,
        h: f64,
        no_set_prior: bool,
    },
    CancelStep,
    Inquire {
        function: Function,
        kind: i32,
        null_value: bool,
    },
    GetState {
        slot: Slot,
    },
    SetState {
        state: Option<usize>,
    },
    FreeState {
        state: Option<usize>,
    },
    FreeStateNullPointer,
    StateSize {
        state: usize,
        null_size: bool,
    },
    Serialize {
        state: usize,
        room: Room,
    },
    Deserialize {
        bytes: Bytes,
        into: Slot,
    },
}

fn op(range: Range) -> BoxedStrategy<Op> {
    let few = |s: BoxedStrategy<u32>| prop::collection::vec(s, 0..5);
    let no_such = select(vec![
        Function::GetInteger,
        Function::GetBoolean,
        Function::GetString,
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
    ]);
    let inquiries = select(vec![
        Function::GetStatus,
        Function::GetRealStatus,
        Function::GetIntegerStatus,
        Function::GetBooleanStatus,
        Function::GetStringStatus,
    ]);
    let kinds = prop_oneof![6 => 0..4i32, 1 => any::<i32>()];
    prop_oneof![
        1 => (any::<bool>(), prop::collection::vec(category(), 0..4), prop::bool::weighted(0.1))
            .prop_map(|(on, categories, null_array)| Op::SetDebugLogging { on, categories, null_array }),
        3 => (prop::option::of(real()), prop_oneof![4 => moderate(), 1 => real()], prop::option::of(prop_oneof![4 => 1.0..1e3f64, 1 => real()]))
            .prop_map(|(tolerance, start, stop)| Op::SetupExperiment { tolerance, start, stop }),
        4 => Just(Op::EnterInitializationMode),
        4 => Just(Op::ExitInitializationMode),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        3 => (few(vr()), nulls()).prop_map(|(vrs, null)| Op::GetReal { vrs, null }),
        6 => (prop::collection::vec(set_entry(range), 0..5), nulls()).prop_map(|(entries, null)| Op::SetReal { entries, null }),
        1 => (no_such, few(vr()), nulls()).prop_map(|(function, vrs, null)| Op::NoSuchVariables { function, vrs, null }),
        2 => (prop::collection::vec((vr(), order(), real()), 0..4), nulls())
            .prop_map(|(entries, null)| Op::SetInputDerivatives { entries, null }),
        2 => (prop::collection::vec((vr(), order()), 0..4), nulls()).prop_map(|(entries, null)| Op::GetOutputDerivatives { entries, null }),
        2 => (few(vr()), prop::collection::vec((vr(), real()), 0..4), nulls())
            .prop_map(|(unknowns, knowns, null)| Op::DirectionalDerivative { unknowns, knowns, null }),
        8 => (at(), step_size(range), any::<bool>()).prop_map(|(at, h, no_set_prior)| Op::DoStep { at, h, no_set_prior }),
        1 => Just(Op::CancelStep),
        2 => (inquiries, kinds, prop::bool::weighted(0.1)).prop_map(|(function, kind, null_value)| Op::Inquire { function, kind, null_value }),
        2 => slot().prop_map(|slot| Op::GetState { slot }),
        2 => prop::option::weighted(0.9, any::<usize>()).prop_map(|state| Op::SetState { state }),
        1 => prop::option::weighted(0.8, any::<usize>()).prop_map(|state| Op::FreeState { state }),
        1 => Just(Op::FreeStateNullPointer),
        1 => (any::<usize>(), prop::bool::weighted(0.2)).prop_map(|(state, null_size)| Op::StateSize { state, null_size }),
        1 => (any::<usize>(), room()).prop_map(|(state, room)| Op::Serialize { state, room }),
        3 => (bytes(range), slot()).prop_map(|(bytes, into)| Op::Deserialize { bytes, into }),
    ]
    .boxed()
}

// ---------------------------------------------------------------------------------------------
// The model of the instance, and what it says each call must return
// ---------------------------------------------------------------------------------------------

/// What the instance is known to be; `None` in [`Run::model`] once it runs from a state the test
/// cannot know (one deserialized from damaged bytes the FMU accepted), until fmi2Reset or a known
/// state is set.
#[derive(Clone, Debug)]
struct Model {
    state: State,
    parameters: [f64; Parameter::COUNT],
    stop: Option<f64>,
    /// A value outside the moderate range was accepted: later calls may then be refused by the
    /// FMU's bounds (a step too long for the rates, an overflow).
    extreme: bool,
}

impl Model {
    fn new() -> Self {
        Self {
            state: State::Instantiated,
            parameters: Parameter::ALL.map(Parameter::start),
            stop: None,
            extreme: false,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Status(fmi2Status),
    OkOrWarning,
    OkOrError,
    DiscardOrError,
    Any,
}

impl Expect {
    fn admits(self, status: fmi2Status) -> bool {
        match self {
            Expect::Status(s) => status == s,
            Expect::OkOrWarning => status == OK || status == WARNING,
            Expect::OkOrError => status == OK || status == ERROR,
            Expect::DiscardOrError => status == DISCARD || status == ERROR,
            Expect::Any => true,
        }
    }
}

fn ok_unless(error: bool) -> Expect {
    Expect::Status(if error { ERROR } else { OK })
}

/// A live FMU state with what the model says it holds.
struct Saved {
    state: fmi2FMUstate,
    model: Option<Model>,
}

/// One instance and everything the test knows about it.
struct Run {
    c: fmi2Component,
    name: String,
    _callbacks: Box<fmi2CallbackFunctions>,
    model: Option<Model>,
    saved: Vec<Saved>,
    /// Also demand that every value reported with fmi2OK is finite and every serialized state
    /// deserializes, whatever values were accepted before.
    strict: bool,
    log: Vec<String>,
}

// SAFETY (every unsafe block below): a live component from fmi2Instantiate, FMU states it handed
// out and has not freed, arrays of the announced lengths (or NULL) and writable out-pointers (or
// NULL), as the standard's contract lets a master pass.
impl Run {
    fn new(prefix: &str, strict: bool) -> Self {
        let name = unique_name(prefix, '%');
        let (c, callbacks) = common::instantiate(&name, GUID, fmi2Type_fmi2CoSimulation);
        assert!(!c.is_null());
        let mut run = Self {
            c,
            name,
            _callbacks: callbacks,
            model: Some(Model::new()),
            saved: Vec::new(),
            strict,
            log: Vec::new(),
        };
        // One state to start with, so that the state functions have something to work on.
        let mut state = null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(c, &mut state) }, OK);
        run.saved.push(Saved { state, model: run.model.clone() });
        run
    }

    fn pick(&self, i: usize) -> Option<usize> {
        (!self.saved.is_empty()).then(|| i % self.saved.len())
    }

    fn legal(&self, function: Function) -> bool {
        self.model.as_ref().is_none_or(|m| function.legal_in().contains(&m.state))
    }

    /// The serialized bytes of a live state (calls legal in every state).
    fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, TestCaseError> {
        common::serialize_state(self.c, state)
            .map_err(|(function, status)| TestCaseError::fail(format!("{function} returned {status}, not {OK}")))
    }

    /// The current state through its bytes and back (calls legal in every state): fmi2GetFMUstate,
    /// serialized, deserialized, both states freed again. The status of fmi2DeSerializeFMUstate.
    fn round_trip(&self) -> Result<fmi2Status, TestCaseError> {
        let mut state = null_mut();
        prop_assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut state) }, OK);
        let bytes = self.serialize(state)?;
        let mut back = null_mut();
        let status = unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut back) };
        for mut s in [state, back] {
            prop_assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, OK);
        }
        Ok(status)
    }

    /// fmi2LastSuccessfulTime, where it can be asked without changing anything.
    fn time(&self) -> Result<f64, TestCaseError> {
        match &self.model {
            Some(m) if matches!(m.state, State::StepComplete | State::Terminated) => {
                let mut t = f64::NAN;
                prop_assert_eq!(
                    unsafe { fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) },
                    OK
                );
                Ok(t)
            }
            _ => Ok(0.0),
        }
    }

    /// Makes the call, checks its status against the model and the rules every call obeys, and
    /// moves the model on.
    fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
        take_messages_of(&self.name);
        let Some((function, status, expect, effect)) = self.call(op)? else { return Ok(()) };
        self.log.push(format!("{op:?} -> {status}"));
        let messages = take_messages_of(&self.name);
        let context = || format!("after\n  {}\nlog: {messages:?}", self.log.join("\n  "));

        prop_assert!((OK..=ERROR).contains(&status), "not a status this FMU may return: {status}; {}", context());
        prop_assert!(
            expect.admits(status),
            "{} returned {status}, expected {expect:?}; {}",
            function.name(),
            context()
        );
        prop_assert!(!messages.iter().any(|(_, m)| m.contains("panic")), "a panic was caught; {}", context());
        if status != OK {
            prop_assert!(!messages.is_empty(), "status {status} without a logger message; {}", context());
        }
        if status == ERROR {
            prop_assert!(
                messages.iter().any(|(level, m)| *level == log::Level::Error && m.contains(&function.name())),
                "fmi2Error without an error message naming {}; {}",
                function.name(),
                context()
            );
            if let Some(model) = &mut self.model {
                model.state = State::Error;
            }
        } else {
            effect(self);
            if let Some(model) = &mut self.model {
                if let Some(next) = function.next(model.state) {
                    if !matches!(function, Function::SetFMUstate | Function::Reset) {
                        model.state = next;
                    }
                }
            }
        }
        Ok(())
    }

    /// Calls the function of `op`: (function, status, what is due, what a success changes).
    #[allow(clippy::type_complexity)]
    fn call(
        &mut self,
        op: &Op,
    ) -> Result<Option<(Function, fmi2Status, Expect, Box<dyn FnOnce(&mut Run)>)>, TestCaseError> {
        let c = self.c;
        let model = self.model.clone();
        let known = model.is_some();
        let state = model.as_ref().map(|m| m.state);
        let nothing: Box<dyn FnOnce(&mut Run)> = Box::new(|_| {});
        let (function, status, mut expect, effect): (Function, fmi2Status, Expect, Box<dyn FnOnce(&mut Run)>) = match op
        {
            Op::SetDebugLogging { on, categories, null_array } => {
                let names: Vec<Option<CString>> = categories
                    .iter()
                    .map(|c| match c {
                        Category::Known(i) => Some(CString::new(LOG_CATEGORIES[*i]).unwrap()),
                        Category::Unknown(s) => Some(CString::new(*s).unwrap()),
                        Category::Null => None,
                    })
                    .collect();
                let pointers: Vec<*const c_char> =
                    names.iter().map(|n| n.as_ref().map_or(null(), |n| n.as_ptr())).collect();
                let array = if *null_array { null() } else { pointers.as_ptr() };
                let status = unsafe { fmi2SetDebugLogging(c, fmi2Boolean::from(*on), pointers.len(), array) };
                let expect = if (*null_array && !pointers.is_empty())
                    || categories.iter().any(|c| matches!(c, Category::Null))
                {
                    Expect::Status(ERROR)
                } else if categories.iter().any(|c| matches!(c, Category::Unknown(_))) {
                    Expect::OkOrWarning
                } else {
                    Expect::Status(OK)
                };
                (Function::SetDebugLogging, status, expect, nothing)
            }
            Op::SetupExperiment { tolerance, start, stop } => {
                let status = unsafe {
                    fmi2SetupExperiment(
                        c,
                        fmi2Boolean::from(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        *start,
                        fmi2Boolean::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                };
                let invalid = !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= *start));
                let mut expect = ok_unless(invalid);
                if !invalid && tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
                    // The standard says nothing of a meaningless tolerance; it is only a hint.
                    expect = Expect::OkOrError;
                }
                let stop = *stop;
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.stop = stop;
                    }
                });
                (Function::SetupExperiment, status, expect, effect)
            }
            Op::EnterInitializationMode => (
                Function::EnterInitializationMode,
                unsafe { fmi2EnterInitializationMode(c) },
                Expect::Status(OK),
                nothing,
            ),
            Op::ExitInitializationMode => (
                Function::ExitInitializationMode,
                unsafe { fmi2ExitInitializationMode(c) },
                Expect::Status(OK),
                nothing,
            ),
            Op::Terminate => (Function::Terminate, unsafe { fmi2Terminate(c) }, Expect::Status(OK), nothing),
            Op::Reset => {
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(|run| run.model = Some(Model::new()));
                (Function::Reset, unsafe { fmi2Reset(c) }, Expect::Status(OK), effect)
            }
            Op::GetReal { vrs, null } => {
                let mut values = vec![f64::NAN; vrs.len()];
                let (vr_ptr, value_ptr) = (array(vrs, null.is(0)), array_mut(&mut values, null.is(1)));
                let status = unsafe { fmi2GetReal(c, vr_ptr, vrs.len(), value_ptr) };
                let nulls = !vrs.is_empty() && (null.is(0) || null.is(1));
                let expect = ok_unless(nulls || vrs.iter().any(|&v| kind(v) == Kind::Unknown));
                if self.strict && status == OK {
                    prop_assert!(
                        values.iter().all(|v| v.is_finite()),
                        "fmi2GetReal({vrs:?}) = {values:?} with fmi2OK; after\n  {}",
                        self.log.join("\n  ")
                    );
                }
                (Function::GetReal, status, expect, nothing)
            }
            Op::SetReal { entries, null } => {
                let (vrs, values): (Vec<u32>, Vec<f64>) = entries.iter().copied().unzip();
                let status = unsafe { fmi2SetReal(c, array(&vrs, null.is(0)), vrs.len(), array(&values, null.is(1))) };
                let mut parameters = model.as_ref().map_or(Model::new().parameters, |m| m.parameters);
                let (mut error, mut extreme) = (!vrs.is_empty() && (null.is(0) || null.is(1)), false);
                for &(vr, v) in entries {
                    match kind(vr) {
                        Kind::Unknown | Kind::Output => error = true,
                        _ if !v.is_finite() => error = true,
                        Kind::Input => extreme |= extreme_input(v),
                        Kind::Parameter(i) => {
                            let p = Parameter::ALL[i];
                            error |= state == Some(State::StepComplete) && !p.is_tunable();
                            extreme |= extreme_parameter(p, v);
                            parameters[i] = v;
                        }
                    }
                }
                error |= !parameters_valid(&parameters);
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.parameters = parameters;
                        m.extreme |= extreme;
                    }
                });
                (Function::SetReal, status, ok_unless(error), effect)
            }
            Op::NoSuchVariables { function, vrs, null } => {
                let n = vrs.len();
                let vr_ptr = array(vrs, null.is(0));
                let value_null = null.is(1);
                let status = unsafe {
                    let (mut integers, mut strings) = (vec![0 as fmi2Integer; n], vec![std::ptr::null::<c_char>(); n]);
                    let (ints, strs) = (array_mut(&mut integers, value_null), array_mut(&mut strings, value_null));
                    match function {
                        Function::GetInteger => fmi2GetInteger(c, vr_ptr, n, ints),
                        Function::GetBoolean => fmi2GetBoolean(c, vr_ptr, n, ints),
                        Function::GetString => fmi2GetString(c, vr_ptr, n, strs),
                        Function::SetInteger => fmi2SetInteger(c, vr_ptr, n, ints.cast_const()),
                        Function::SetBoolean => fmi2SetBoolean(c, vr_ptr, n, ints.cast_const()),
                        _ => fmi2SetString(c, vr_ptr, n, strs.cast_const()),
                    }
                };
                (*function, status, ok_unless(n > 0), nothing)
            }
            Op::SetInputDerivatives { entries, null } => {
                let vrs: Vec<u32> = entries.iter().map(|e| e.0).collect();
                let orders: Vec<i32> = entries.iter().map(|e| e.1).collect();
                let values: Vec<f64> = entries.iter().map(|e| e.2).collect();
                let status = unsafe {
                    fmi2SetRealInputDerivatives(
                        c,
                        array(&vrs, null.is(0)),
                        vrs.len(),
                        array(&orders, null.is(1)),
                        array(&values, null.is(2)),
                    )
                };
                let nulls = !vrs.is_empty() && (null.is(0) || null.is(1) || null.is(2));
                let error = nulls
                    || entries.iter().any(|&(vr, order, v)| kind(vr) != Kind::Input || order != 1 || !v.is_finite());
                let extreme = values.iter().any(|&v| extreme_input(v));
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.extreme |= extreme;
                    }
                });
                (Function::SetRealInputDerivatives, status, ok_unless(error), effect)
            }
            Op::GetOutputDerivatives { entries, null } => {
                let (vrs, orders): (Vec<u32>, Vec<i32>) = entries.iter().copied().unzip();
                let mut values = vec![f64::NAN; vrs.len()];
                let status = unsafe {
                    fmi2GetRealOutputDerivatives(
                        c,
                        array(&vrs, null.is(0)),
                        vrs.len(),
                        array(&orders, null.is(1)),
                        array_mut(&mut values, null.is(2)),
                    )
                };
                let nulls = !vrs.is_empty() && (null.is(0) || null.is(1) || null.is(2));
                let error = nulls || entries.iter().any(|&(vr, order)| kind(vr) != Kind::Output || order != 1);
                if self.strict && status == OK {
                    prop_assert!(
                        values.iter().all(|v| v.is_finite()),
                        "output derivatives {values:?} with fmi2OK; after\n  {}",
                        self.log.join("\n  ")
                    );
                }
                (Function::GetRealOutputDerivatives, status, ok_unless(error), nothing)
            }
            Op::DirectionalDerivative { unknowns, knowns, null } => {
                let (known_vrs, seeds): (Vec<u32>, Vec<f64>) = knowns.iter().copied().unzip();
                let mut result = vec![f64::NAN; unknowns.len()];
                let status = unsafe {
                    fmi2GetDirectionalDerivative(
                        c,
                        array(unknowns, null.is(0)),
                        unknowns.len(),
                        array(&known_vrs, null.is(1)),
                        known_vrs.len(),
                        array(&seeds, null.is(2)),
                        array_mut(&mut result, null.is(3)),
                    )
                };
                let nulls = (!unknowns.is_empty() && (null.is(0) || null.is(3)))
                    || (!knowns.is_empty() && (null.is(1) || null.is(2)));
                let bad_known = knowns
                    .iter()
                    .any(|&(vr, seed)| !seed.is_finite() || !(kind(vr) == Kind::Input || is_state_output(vr)));
                let bad_unknown = unknowns.iter().any(|&vr| kind(vr) != Kind::Output);
                if self.strict && status == OK && seeds.iter().all(|s| s.abs() <= 1e6) {
                    prop_assert!(
                        result.iter().all(|v| v.is_finite()),
                        "directional derivatives {result:?} with fmi2OK; after\n  {}",
                        self.log.join("\n  ")
                    );
                }
                let expect = ok_unless(nulls || bad_known || bad_unknown);
                (Function::GetDirectionalDerivative, status, expect, nothing)
            }
            Op::DoStep { at, h, no_set_prior } => {
                let time = self.time()?;
                let t = match *at {
                    At::Current => time,
                    At::Rounded(r) => time + r * time.abs().max(1.0),
                    At::Off(delta) => time + delta,
                    At::Raw(v) => v,
                };
                let status = unsafe { fmi2DoStep(c, t, *h, fmi2Boolean::from(*no_set_prior)) };
                let expect = match &model {
                    Some(m) if m.state == State::StepComplete => {
                        step_expectation(time, t, *h, m.stop, longest_step(&m.parameters))
                    }
                    _ => Expect::Status(ERROR),
                };
                let extreme = *h > 1e3;
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.extreme |= extreme;
                    }
                });
                (Function::DoStep, status, expect, effect)
            }
            Op::CancelStep => (Function::CancelStep, unsafe { fmi2CancelStep(c) }, Expect::Status(ERROR), nothing),
            Op::Inquire { function, kind: status_kind, null_value } => {
                let k = *status_kind as fmi2StatusKind;
                let (mut status_value, mut real, mut integer, mut boolean, mut string) =
                    (OK, f64::NAN, 0, 42, null::<c_char>());
                let status = unsafe {
                    match function {
                        Function::GetStatus => {
                            fmi2GetStatus(c, k, if *null_value { null_mut() } else { &mut status_value })
                        }
                        Function::GetRealStatus => {
                            fmi2GetRealStatus(c, k, if *null_value { null_mut() } else { &mut real })
                        }
                        Function::GetIntegerStatus => {
                            fmi2GetIntegerStatus(c, k, if *null_value { null_mut() } else { &mut integer })
                        }
                        Function::GetBooleanStatus => {
                            fmi2GetBooleanStatus(c, k, if *null_value { null_mut() } else { &mut boolean })
                        }
                        _ => fmi2GetStringStatus(c, k, if *null_value { null_mut() } else { &mut string }),
                    }
                };
                let answered = (*function == Function::GetRealStatus && k == fmi2StatusKind_fmi2LastSuccessfulTime)
                    || (*function == Function::GetBooleanStatus && k == fmi2StatusKind_fmi2Terminated);
                let expect = if answered {
                    ok_unless(*null_value)
                } else if *null_value || !(0..=3).contains(status_kind) {
                    Expect::DiscardOrError
                } else {
                    Expect::Status(DISCARD)
                };
                if status == OK && *function == Function::GetBooleanStatus {
                    prop_assert_eq!(boolean, 0, "fmi2Terminated: the FMU never asks to stop");
                }
                if status == OK && *function == Function::GetRealStatus {
                    prop_assert!(real.is_finite(), "fmi2LastSuccessfulTime = {}", real);
                }
                (*function, status, expect, nothing)
            }
            Op::GetState { slot } => {
                let target = match *slot {
                    Slot::Existing(i) => self.pick(i),
                    _ => None,
                };
                let mut state = target.map_or(null_mut(), |i| self.saved[i].state);
                let pointer: *mut fmi2FMUstate = if matches!(slot, Slot::Null) { null_mut() } else { &mut state };
                let status = unsafe { fmi2GetFMUstate(c, pointer) };
                if let (Some(i), OK) = (target, status) {
                    prop_assert_eq!(state, self.saved[i].state, "a state updated in place keeps its pointer");
                }
                let captured = model.clone();
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| match target {
                    Some(i) => run.saved[i].model = captured,
                    None => run.saved.push(Saved { state, model: captured }),
                });
                (Function::GetFMUstate, status, ok_unless(matches!(slot, Slot::Null)), effect)
            }
            Op::SetState { state: which } => {
                let target = match which {
                    Some(i) => match self.pick(*i) {
                        Some(i) => Some(i),
                        None => return Ok(None),
                    },
                    None => None,
                };
                let state = target.map_or(null_mut(), |i| self.saved[i].state);
                let status = unsafe { fmi2SetFMUstate(c, state) };
                let restored = target.and_then(|i| self.saved[i].model.clone());
                // The FMU state includes where the instance was in the state machine: restoring a
                // state saved in stepComplete is how a master recovers from fmi2Error.
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| run.model = restored);
                (Function::SetFMUstate, status, ok_unless(target.is_none()), effect)
            }
            Op::FreeState { state: which } => {
                let target = match which {
                    Some(i) => match self.pick(*i) {
                        Some(i) => Some(i),
                        None => return Ok(None),
                    },
                    None => None,
                };
                let mut state = target.map_or(null_mut(), |i| self.saved[i].state);
                let status = unsafe { fmi2FreeFMUstate(c, &mut state) };
                if status == OK {
                    prop_assert!(state.is_null(), "fmi2FreeFMUstate returns a NULL pointer");
                }
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(i) = target {
                        run.saved.remove(i);
                    }
                });
                (Function::FreeFMUstate, status, Expect::Status(OK), effect)
            }
            Op::FreeStateNullPointer => {
                (Function::FreeFMUstate, unsafe { fmi2FreeFMUstate(c, null_mut()) }, Expect::OkOrError, nothing)
            }
            Op::StateSize { state: i, null_size } => {
                let Some(i) = self.pick(*i) else { return Ok(None) };
                let mut size = 0;
                let pointer: *mut usize = if *null_size { null_mut() } else { &mut size };
                let status = unsafe { fmi2SerializedFMUstateSize(c, self.saved[i].state, pointer) };
                if status == OK {
                    prop_assert!(size > 0);
                }
                (Function::SerializedFMUstateSize, status, ok_unless(*null_size), nothing)
            }
            Op::Serialize { state: i, room } => {
                let Some(i) = self.pick(*i) else { return Ok(None) };
                let state = self.saved[i].state;
                let mut exact = 0;
                prop_assert_eq!(unsafe { fmi2SerializedFMUstateSize(c, state, &mut exact) }, OK);
                let size = match *room {
                    Room::Exact | Room::NullBuffer => exact,
                    Room::Larger(n) => exact + n,
                    Room::Smaller(n) => exact - n.min(exact),
                    Room::Zero => 0,
                };
                let mut buffer = vec![0u8; size];
                let pointer: *mut fmi2Byte =
                    if matches!(room, Room::NullBuffer) { null_mut() } else { buffer.as_mut_ptr().cast() };
                let status = unsafe { fmi2SerializeFMUstate(c, state, pointer, size) };
                let error = matches!(room, Room::NullBuffer) || size < exact;
                (Function::SerializeFMUstate, status, ok_unless(error), nothing)
            }
            Op::Deserialize { bytes, into } => {
                let source =
                    |i: usize| self.pick(i).map(|i| (self.serialize(self.saved[i].state), self.saved[i].model.clone()));
                // (bytes, NULL buffer, what the model then holds, what is due)
                let (data, null_buffer, holds, mut expect) = match bytes {
                    Bytes::Valid(i) | Bytes::Damaged(i, _) | Bytes::Resealed(i, _) => {
                        let Some((original, holds)) = source(*i) else { return Ok(None) };
                        let original = original?;
                        let valid = if self.strict {
                            Expect::Status(OK)
                        } else {
                            // After extreme values a state may be refused by the FMU's bounds.
                            match &holds {
                                Some(m) if !m.extreme => Expect::Status(OK),
                                _ => Expect::OkOrError,
                            }
                        };
                        let data = match bytes {
                            Bytes::Damaged(_, m) => mutate(&original, m),
                            Bytes::Resealed(_, m) => reseal(mutate(&original, m)),
                            _ => original.clone(),
                        };
                        if data == original {
                            (data, false, holds, valid)
                        } else if matches!(bytes, Bytes::Resealed(..)) {
                            (data, false, None, Expect::Any)
                        } else {
                            (data, false, None, Expect::Status(ERROR))
                        }
                    }
                    Bytes::Random(data) => (data.clone(), false, None, Expect::Status(ERROR)),
                    Bytes::Null(size) => (vec![0; *size], true, None, Expect::Status(ERROR)),
                };
                let target = match *into {
                    Slot::Existing(j) => self.pick(j),
                    _ => None,
                };
                let mut state = target.map_or(null_mut(), |j| self.saved[j].state);
                let pointer: *mut fmi2FMUstate = if matches!(into, Slot::Null) { null_mut() } else { &mut state };
                let buffer: *const fmi2Byte = if null_buffer { null() } else { data.as_ptr().cast() };
                let status = unsafe { fmi2DeSerializeFMUstate(c, buffer, data.len(), pointer) };
                if matches!(into, Slot::Null) {
                    expect = Expect::Status(ERROR);
                }
                if let (Some(j), OK) = (target, status) {
                    prop_assert_eq!(state, self.saved[j].state, "a state deserialized in place keeps its pointer");
                }
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| match target {
                    Some(j) => run.saved[j].model = holds,
                    None => run.saved.push(Saved { state, model: holds }),
                });
                (Function::DeSerializeFMUstate, status, expect, effect)
            }
        };
        if !self.legal(function) {
            expect = Expect::Status(ERROR);
        }
        if !known {
            expect = Expect::Any;
        }
        Ok(Some((function, status, expect, effect)))
    }

    /// Frees everything; the instance last.
    fn finish(mut self) -> Result<(), TestCaseError> {
        for mut saved in std::mem::take(&mut self.saved) {
            prop_assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut saved.state) }, OK);
        }
        unsafe { fmi2FreeInstance(self.c) };
        take_messages_of(&self.name);
        Ok(())
    }
}

fn array<X>(values: &[X], null: bool) -> *const X {
    if null {
        std::ptr::null()
    } else {
        values.as_ptr()
    }
}

fn array_mut<X>(values: &mut [X], null: bool) -> *mut X {
    if null {
        std::ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

/// fmi2DoStep in stepComplete: the step size must be finite and > 0, the communication point the
/// FMU's time up to a master's rounding (README: 1e-9 relative), the step must end by stopTime.
/// Within a factor of ten of those tolerances either answer is fine.
fn step_expectation(time: f64, t: f64, h: f64, stop: Option<f64>, longest: f64) -> Expect {
    if !(h.is_finite() && h > 0.0 && t.is_finite()) || h > longest * (1.0 + 1e-12) {
        return Expect::Status(ERROR);
    }
    let tolerance = 1e-9 * time.abs().max(1.0);
    let offset = (t - time).abs();
    let mut expect = if offset <= tolerance / 10.0 {
        Expect::Status(OK)
    } else if offset > tolerance * 10.0 {
        return Expect::Status(ERROR);
    } else {
        Expect::OkOrError
    };
    if let Some(stop) = stop {
        let end = t + h;
        let slack = 1e-9 * stop.abs().max(1.0);
        if end > stop + slack * 10.0 {
            return Expect::Status(ERROR);
        } else if end > stop + slack / 10.0 {
            expect = Expect::OkOrError;
        }
    }
    expect
}

fn run_sequence(ops: &[Op], strict: bool) -> Result<(), TestCaseError> {
    let mut run = Run::new("sequence", strict);
    for op in ops {
        run.apply(op)?;
    }
    run.finish()
}

fn sequences(range: Range) -> impl Strategy<Value = Vec<Op>> {
    prop::collection::vec(op(range), 1..48)
}

/// Ends the test process if a test is still running after `limit`: a call that never returns
/// fails the run instead of hanging it.
struct Watchdog(std::sync::Arc<std::sync::atomic::AtomicBool>);

fn watchdog(test: &'static str, limit: std::time::Duration) -> Watchdog {
    use std::sync::atomic::Ordering;
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let finished = done.clone();
    std::thread::spawn(move || {
        let start = std::time::Instant::now();
        while start.elapsed() < limit {
            if finished.load(Ordering::Relaxed) {
                return;
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        eprintln!("{test}: still running after {limit:?}: an FMU call does not return");
        std::process::exit(3);
    });
    Watchdog(done)
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

const LIMIT: std::time::Duration = std::time::Duration::from_secs(240);

/// What every property test starts with: a watchdog of [`LIMIT`] for `test`, and a runner of 256
/// cases (see [`config`]).
fn watched_runner(test: &'static str) -> (Watchdog, TestRunner) {
    (watchdog(test, LIMIT), TestRunner::new(config(256)))
}

/// Random call sequences with values of `range`, each on a fresh instance, `strict` as in [`Run`].
fn sequence_property(test: &'static str, range: Range, strict: bool) {
    let (_watchdog, mut runner) = watched_runner(test);
    runner.run(&sequences(range), |ops| run_sequence(&ops, strict)).unwrap();
}

#[test]
fn random_call_sequences_get_the_statuses_that_are_due() {
    sequence_property("random_call_sequences_get_the_statuses_that_are_due", Range::Moderate, false);
}

/// A NaN (or infinity) among the values of a set is always fmi2Error, whatever the state, the other
/// values and references, and the call leaves every value as it was.
#[test]
fn a_non_finite_value_is_always_refused_and_changes_nothing() {
    let (_watchdog, mut runner) = watched_runner("a_non_finite_value_is_always_refused_and_changes_nothing");
    let setup = prop::collection::vec(op(Range::Moderate), 0..16);
    let bad = (prop::collection::vec((vr(), real()), 0..4), 0..5usize, select(all_real_vrs()), non_finite());
    runner
        .run(&(setup, bad), |(ops, (mut entries, at, vr, nan))| {
            let mut run = Run::new("nan", false);
            for op in &ops {
                run.apply(op)?;
            }
            let read = |run: &Run| common::all_real_bits(run.c).ok();
            let before = match &run.model {
                Some(m) if Function::GetReal.legal_in().contains(&m.state) => read(&run),
                _ => None,
            };
            entries.insert(at.min(entries.len()), (vr, nan));
            run.apply(&Op::SetReal { entries, null: Nulls(0) })?;
            let (vrs, values): (Vec<u32>, Vec<f64>) = (vec![vr], vec![nan]);
            prop_assert_eq!(unsafe { fmi2SetReal(run.c, vrs.as_ptr(), 1, values.as_ptr()) }, ERROR);
            if let Some(before) = before {
                prop_assert_eq!(read(&run), Some(before), "values changed by a refused fmi2SetReal");
            }
            run.finish()
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// fmi2DeSerializeFMUstate on damaged and random bytes
// ---------------------------------------------------------------------------------------------

/// A valid state from a short run with random (valid) parameters and inputs.
fn valid_state_bytes(parameters: &[(usize, f64)], inputs: &[f64; 6], steps: usize) -> Vec<u8> {
    let run = Run::new("source", false);
    let c = run.c;
    unsafe {
        // Moderate values only: the strict tests at the end take the extreme ones.
        let valid: Vec<(u32, f64)> = parameters
            .iter()
            .filter(|(i, v)| {
                let mut p = Parameter::ALL.map(Parameter::start);
                p[*i] = *v;
                parameters_valid(&p) && !extreme_parameter(Parameter::ALL[*i], *v)
            })
            .map(|&(i, v)| (Parameter::ALL[i].value_reference(), v))
            .collect();
        let (vrs, values): (Vec<u32>, Vec<f64>) = valid.into_iter().unzip();
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 100.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        let input_vrs: Vec<u32> = Input::ALL.iter().map(|i| i.value_reference()).collect();
        assert_eq!(fmi2SetReal(c, input_vrs.as_ptr(), 6, inputs.as_ptr()), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for n in 0..steps {
            assert_eq!(fmi2DoStep(c, n as f64 * 0.01, 0.01, 1), OK);
        }
    }
    let mut state = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(c, &mut state) }, OK);
    let bytes = run.serialize(state).unwrap();
    assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut state) }, OK);
    run.finish().unwrap();
    bytes
}

/// What a deserialized state must then allow: setting it, reading, stepping from it, and
/// serializing it again into bytes that deserialize.
fn check_accepted_state(run: &Run, state: fmi2FMUstate, step: bool) -> Result<(), TestCaseError> {
    let c = run.c;
    prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
    let vrs = all_real_vrs();
    let mut values = vec![0.0; vrs.len()];
    let read = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
    prop_assert!(read == OK || read == ERROR, "fmi2GetReal: {}", read);
    prop_assert_eq!(run.round_trip()?, OK, "an accepted state must serialize into bytes that deserialize");
    // Whatever it holds, the next calls answer with a status and never crash.
    prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
    let mut t = 0.0;
    let time = unsafe { fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
    prop_assert!(time == OK || time == ERROR);
    for h in if step { &[1e-3, 0.5][..] } else { &[] } {
        let status = unsafe { fmi2DoStep(c, t, *h, 0) };
        prop_assert!(status == OK || status == ERROR, "fmi2DoStep: {}", status);
        t += h;
        if run.strict && status == OK {
            // What the step computed is finite, and its state round-trips.
            // Outputs are finite, or (inputs near f64's limits overflow them) refused with a reason.
            let outputs = common::output_vrs();
            let mut y = vec![0.0; outputs.len()];
            let read = unsafe { fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()) };
            if read == ERROR {
                let messages = take_messages_of(&run.name);
                prop_assert!(messages.iter().any(|(_, m)| m.contains("too large to compute with")), "{:?}", messages);
                prop_assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, OK);
                continue;
            }
            prop_assert_eq!(read, OK);
            prop_assert!(y.iter().all(|v| v.is_finite()), "outputs {:?} after fmi2DoStep returned fmi2OK", y);
            prop_assert_eq!(run.round_trip()?, OK, "the state after an fmi2OK step does not deserialize");
        }
    }
    prop_assert_eq!(unsafe { fmi2Reset(c) }, OK);
    Ok(())
}

fn source_state() -> impl Strategy<Value = (Vec<(usize, f64)>, [f64; 6], usize)> {
    (prop::collection::vec((0..Parameter::COUNT, moderate()), 0..4), prop::array::uniform6(-0.1..0.1f64), 0..20usize)
}

#[test]
fn damaged_serialized_states_are_refused_or_work() {
    let (_watchdog, mut runner) = watched_runner("damaged_serialized_states_are_refused_or_work");
    let damage = prop::collection::vec(mutation(Range::Moderate), 1..5);
    runner
        .run(
            &(source_state(), damage, any::<bool>(), any::<bool>()),
            |((parameters, inputs, steps), damage, resealed, stepping)| {
                let original = valid_state_bytes(&parameters, &inputs, steps);
                let damaged = if resealed { reseal(mutate(&original, &damage)) } else { mutate(&original, &damage) };
                let run = Run::new("damaged", false);
                if stepping {
                    unsafe {
                        prop_assert_eq!(fmi2EnterInitializationMode(run.c), OK);
                        prop_assert_eq!(fmi2ExitInitializationMode(run.c), OK);
                    }
                }
                take_messages_of(&run.name);
                let mut state = null_mut();
                let status =
                    unsafe { fmi2DeSerializeFMUstate(run.c, damaged.as_ptr().cast(), damaged.len(), &mut state) };
                let messages = take_messages_of(&run.name);
                prop_assert!(!messages.iter().any(|(_, m)| m.contains("panic")), "{:?}", messages);
                if damaged == original {
                    prop_assert_eq!(status, OK);
                } else if !resealed {
                    prop_assert_eq!(status, ERROR, "damaged bytes accepted");
                }
                match status {
                    OK => {
                        prop_assert!(!state.is_null());
                        check_accepted_state(&run, state, true)?;
                        prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
                    }
                    ERROR => {
                        prop_assert!(state.is_null(), "a refused state is not handed out");
                        prop_assert!(
                            messages
                                .iter()
                                .any(|(l, m)| *l == log::Level::Error && m.contains("fmi2DeSerializeFMUstate")),
                            "{:?}",
                            messages
                        );
                    }
                    other => prop_assert!(false, "status {}", other),
                }
                run.finish()
            },
        )
        .unwrap();
}

#[test]
fn random_bytes_are_refused() {
    let (_watchdog, mut runner) = watched_runner("random_bytes_are_refused");
    // Random bytes, also behind the right header (magic, version, GUID) and with a right checksum.
    let original = valid_state_bytes(&[], &[0.0; 6], 1);
    let header = 8 + 2 + 2 + GUID.len() + 4;
    let random = prop::collection::vec(any::<u8>(), 0..800);
    let behind_header = prop::collection::vec(any::<u8>(), original.len() - header..=original.len() - header);
    runner
        .run(&(random, behind_header, 0..3u8), |(random, rest, how)| {
            let bytes = match how {
                0 => random,
                1 => [&original[..header], &rest[..]].concat(),
                _ => reseal([&original[..header], &rest[..]].concat()),
            };
            let run = Run::new("random", false);
            let mut state = null_mut();
            let status = unsafe { fmi2DeSerializeFMUstate(run.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
            if how < 2 {
                prop_assert_eq!(status, ERROR);
            }
            match status {
                OK => {
                    check_accepted_state(&run, state, true)?;
                    prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
                }
                ERROR => prop_assert!(state.is_null()),
                other => prop_assert!(false, "status {}", other),
            }
            let messages = take_messages_of(&run.name);
            prop_assert!(!messages.iter().any(|(_, m)| m.contains("panic")), "{:?}", messages);
            run.finish()
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// Huge and tiny values: refused, or computed with; never a non-finite value with fmi2OK, never a
// hang (regressions: these once made fmi2DoStep hang in the matrix exponential or return NaN)
// ---------------------------------------------------------------------------------------------

/// The random sequences again, now also demanding that every value returned with fmi2OK is finite
/// and that every state the FMU serialized deserializes, after any value it accepted.
#[test]
fn random_call_sequences_never_report_non_finite_values_as_ok() {
    sequence_property("random_call_sequences_never_report_non_finite_values_as_ok", Range::Full, true);
}

/// Damaged states with any values in their fields (huge and tiny ones too): refused, or they work,
/// stepping from them included.
#[test]
fn damaged_states_with_any_values_are_refused_or_work() {
    let (_watchdog, mut runner) = watched_runner("damaged_states_with_any_values_are_refused_or_work");
    let damage = prop::collection::vec(mutation(Range::Full), 1..5);
    runner
        .run(&(source_state(), damage), |((parameters, inputs, steps), damage)| {
            let damaged = reseal(mutate(&valid_state_bytes(&parameters, &inputs, steps), &damage));
            let run = Run::new("any-values", true);
            let mut state = null_mut();
            let status = unsafe { fmi2DeSerializeFMUstate(run.c, damaged.as_ptr().cast(), damaged.len(), &mut state) };
            if status == OK {
                check_accepted_state(&run, state, true)?;
                prop_assert_eq!(unsafe { fmi2FreeFMUstate(run.c, &mut state) }, OK);
            }
            run.finish()
        })
        .unwrap();
}

/// fmi2DoStep returns, whatever parameter values fmi2SetReal accepted: with c = 1e53 or k = 1e90
/// the step's matrix exponential (nalgebra's Matrix::exp) overflows its norm estimate to +inf and
/// squares 2^64 times. Each case runs in a thread of its own, given 10 s.
#[test]
fn a_step_returns_whatever_parameters_were_accepted() {
    let cases = [(Parameter::c, 1e53), (Parameter::c, 1e60), (Parameter::k, 1e90)];
    let mut hung = Vec::new();
    for (parameter, value) in cases {
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let run = Run::new("hang", false);
            let c = run.c;
            let vr = parameter.value_reference();
            let statuses = unsafe {
                let set = fmi2SetReal(c, &vr, 1, &value);
                fmi2EnterInitializationMode(c);
                fmi2ExitInitializationMode(c);
                (set, fmi2DoStep(c, 0.0, 1e-3, 0))
            };
            run.finish().unwrap();
            let _ = sender.send(statuses);
        });
        match receiver.recv_timeout(std::time::Duration::from_secs(10)) {
            Ok(statuses) => println!("{} = {value}: fmi2SetReal, fmi2DoStep {statuses:?}", parameter.name()),
            // The thread spins on; the test process ends it when it exits.
            Err(_) => hung.push(format!(
                "{} = {value}: fmi2SetReal accepted it, fmi2DoStep(0, 1e-3) did not return in 10 s",
                parameter.name()
            )),
        }
    }
    assert!(hung.is_empty(), "{}", hung.join("\n"));
}

/// The smallest cases: one accepted value or step, then a step, a read, and a serialized round trip.
#[test]
fn accepted_values_never_lead_to_non_finite_results_reported_as_ok() {
    type Case<'a> = (&'a str, &'a [(u32, f64)], f64);
    let cases: [Case; 5] = [
        ("communicationStepSize = 1e300", &[], 1e300),
        ("k = 1e308", &[(Parameter::k.value_reference(), 1e308)], 0.01),
        ("m_v = 5e-324", &[(Parameter::m_v.value_reference(), 5e-324)], 0.01),
        ("z0l = 1e308", &[(Input::z0l.value_reference(), 1e308)], 0.01),
        ("zv_start = 1e308", &[(Parameter::zv_start.value_reference(), 1e308)], 0.01),
    ];
    let mut failures = Vec::new();
    for (case, values, h) in cases {
        let run = Run::new("non-finite", true);
        let c = run.c;
        let outputs = common::output_vrs();
        let mut y = vec![0.0; outputs.len()];
        let (vrs, vs): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
        let (set, step, get) = unsafe {
            let set = fmi2SetReal(c, vrs.as_ptr(), vrs.len(), vs.as_ptr());
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            let step = fmi2DoStep(c, 0.0, h, 0);
            (set, step, fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()))
        };
        let deserialized = run.round_trip().unwrap();
        let non_finite = y.iter().filter(|v| !v.is_finite()).count();
        // Either the value (or step) is refused, or everything after it is finite and round-trips.
        let refused = set == ERROR || step == ERROR;
        if !refused && (get == OK && non_finite > 0 || deserialized != OK) {
            failures.push(format!(
                "{case}: fmi2SetReal {set}, fmi2DoStep {step}, fmi2GetReal {get} with {non_finite}/23 non-finite outputs, fmi2DeSerializeFMUstate of its own state {deserialized}"
            ));
        }
        run.finish().unwrap();
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// fmi2GetDirectionalDerivative takes as knowns the inputs and the outputs that are states
/// (README). f4 = |theta_v| is not a state, like f1 = |zv_ddot|, which is refused.
#[test]
fn a_magnitude_output_is_not_a_known_of_directional_derivatives() {
    let run = Run::new("f4-known", false);
    let c = run.c;
    let unknowns = [Output::zv_ddot.value_reference(), Output::theta_v_ddot.value_reference()];
    let mut statuses = Vec::new();
    unsafe {
        assert_eq!(fmi2SetReal(c, [Parameter::theta_v_start.value_reference()].as_ptr(), 1, [-0.01].as_ptr()), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        for known in [Output::f1, Output::f4] {
            let mut result = [0.0; 2];
            let status = fmi2GetDirectionalDerivative(
                c,
                unknowns.as_ptr(),
                2,
                &known.value_reference(),
                1,
                [1.0].as_ptr(),
                result.as_mut_ptr(),
            );
            statuses.push((known.name(), status, result));
            assert_eq!(fmi2Reset(c), OK);
            assert_eq!(fmi2SetReal(c, [Parameter::theta_v_start.value_reference()].as_ptr(), 1, [-0.01].as_ptr()), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
        }
    }
    run.finish().unwrap();
    assert!(statuses.iter().all(|(_, status, _)| *status == ERROR), "{statuses:?}");
}
