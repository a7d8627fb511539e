//! What the property tests draw: values (moderate, non-finite, huge and tiny), value references,
//! NULL arrays, derivative orders, log categories, communication points, FMU-state slots, buffer
//! sizes, damaged bytes, and whole calls ([`Op`]).

use halfvehicleroll::variables::LOG_CATEGORIES;
use proptest::prelude::*;
use proptest::sample::select;

use crate::common::all_real_vrs;
use crate::fmi2_standard::Function;
use crate::*;

pub fn moderate() -> BoxedStrategy<f64> {
    prop_oneof![-1.0..1.0f64, -1e6..1e6f64, Just(0.0), Just(-0.0), 1e-6..1e-3f64, 1e3..1e6f64].boxed()
}

pub fn non_finite() -> BoxedStrategy<f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-f64::NAN),
        Just(f64::from_bits(0x7ff0_0000_0000_0001))
    ]
    .boxed()
}

pub fn huge_or_tiny() -> BoxedStrategy<f64> {
    let edges = select(vec![
        f64::MAX,
        -f64::MAX,
        1e308,
        1e300,
        -1e300,
        1e100,
        f64::MIN_POSITIVE,
        1e-310,
        1e-320,
        5e-324,
        -5e-324,
        1e-300,
    ]);
    // Every magnitude from 1e-320 (subnormal) to 1e308, either sign (log-uniform).
    let magnitudes =
        (-320.0..308.0f64, any::<bool>())
            .prop_map(|(e, negative)| if negative { -(10f64.powf(e)) } else { 10f64.powf(e) });
    prop_oneof![edges, magnitudes].boxed()
}

/// Any real a master might pass.
pub fn real() -> BoxedStrategy<f64> {
    prop_oneof![8 => moderate(), 2 => non_finite(), 2 => huge_or_tiny(), 1 => any::<f64>()].boxed()
}

pub fn vr() -> BoxedStrategy<u32> {
    let odd = vec![0, 7, 100, 124, 200, 211, 300, 309, 1000, u32::MAX];
    prop_oneof![8 => select(all_real_vrs()), 1 => select(odd), 1 => any::<u32>()].boxed()
}

/// Which arrays of a call are NULL (bit i: the i-th array argument).
#[derive(Clone, Copy, Debug)]
pub struct Nulls(pub u8);

impl Nulls {
    pub fn is(self, i: u8) -> bool {
        self.0 & (1 << i) != 0
    }
}

pub fn nulls() -> BoxedStrategy<Nulls> {
    prop_oneof![8 => Just(Nulls(0)), 2 => any::<u8>().prop_map(Nulls)].boxed()
}

pub fn order() -> BoxedStrategy<i32> {
    prop_oneof![6 => Just(1), 1 => Just(0), 1 => Just(2), 1 => Just(-1), 1 => any::<i32>()].boxed()
}

#[derive(Clone, Debug)]
pub enum Category {
    Known(usize),
    Unknown(&'static str),
    Null,
}

pub fn category() -> BoxedStrategy<Category> {
    prop_oneof![
        4 => (0..LOG_CATEGORIES.len()).prop_map(Category::Known),
        1 => select(vec!["", "logAll", "log%s%n%d", "LOGCALLS", "logCalls "]).prop_map(Category::Unknown),
        1 => Just(Category::Null),
    ]
    .boxed()
}

/// Where fmi2DoStep's currentCommunicationPoint comes from.
#[derive(Clone, Copy, Debug)]
pub enum At {
    /// The time the FMU is at (fmi2LastSuccessfulTime).
    Current,
    /// That time with a master's rounding, in units of its last place (up to 8).
    Rounded(f64),
    /// That time plus an offset.
    Off(f64),
    /// Any value.
    Raw(f64),
}

pub fn at() -> BoxedStrategy<At> {
    prop_oneof![
        8 => Just(At::Current),
        2 => (-8.0..8.0f64).prop_map(At::Rounded),
        2 => prop_oneof![select(vec![1e-3, -1e-3, 1.0, -1.0, 1e-6, -1e-6, 100.0]), real()].prop_map(At::Off),
        1 => real().prop_map(At::Raw),
    ]
    .boxed()
}

/// Which finite values may reach the model's matrices (parameters, step sizes, decoded states).
/// `Full` includes huge and tiny ones, which the FMU must refuse or compute with (its bounds on the
/// system's rates, on ‖A‖·h and on overflow): the strict tests at the end use it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Range {
    Moderate,
    Full,
}

/// A value for a parameter: valid, invalid (zero, negative, non-finite), and in `Full` huge or tiny.
pub fn parameter_value(range: Range) -> BoxedStrategy<f64> {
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
pub fn set_entry(range: Range) -> BoxedStrategy<(u32, f64)> {
    vr().prop_flat_map(move |vr| {
        let value = if matches!(kind(vr), Kind::Parameter(_)) { parameter_value(range) } else { real() };
        (Just(vr), value)
    })
    .boxed()
}

pub fn step_size(range: Range) -> BoxedStrategy<f64> {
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
pub enum Slot {
    New,
    Existing(usize),
    Null,
}

pub fn slot() -> BoxedStrategy<Slot> {
    prop_oneof![4 => Just(Slot::New), 3 => any::<usize>().prop_map(Slot::Existing), 1 => Just(Slot::Null)].boxed()
}

/// The buffer given to fmi2SerializeFMUstate.
#[derive(Clone, Copy, Debug)]
pub enum Room {
    Exact,
    Larger(usize),
    Smaller(usize),
    Zero,
    NullBuffer,
}

pub fn room() -> BoxedStrategy<Room> {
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
pub enum Mutation {
    Truncate(usize),
    Flip(usize, u8),
    Set(usize, u8),
    Insert(usize, u8),
    Append(Vec<u8>),
    /// An f64 field of the payload (counted in 8-byte words from the end) replaced.
    Word(usize, f64),
}

pub fn mutation(range: Range) -> BoxedStrategy<Mutation> {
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

pub fn mutate(bytes: &[u8], mutations: &[Mutation]) -> Vec<u8> {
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
            // parameters, inputs and times (crates/fmi-layer/src/state_codec.rs documents the layout).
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
pub fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    halfvehicleroll::fmi2::state_codec::reseal(&mut bytes);
    bytes
}

/// The bytes given to fmi2DeSerializeFMUstate.
#[derive(Clone, Debug)]
pub enum Bytes {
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

pub fn bytes(range: Range) -> BoxedStrategy<Bytes> {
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
pub enum Op {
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

pub fn op(range: Range) -> BoxedStrategy<Op> {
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
