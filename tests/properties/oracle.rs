//! The model of an instance (its state in the FMI 2.0.4 state machine, its parameters, its
//! experiment) and [`Run`], which makes each call and checks its status against what the model
//! says is due, then moves the model on.

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Parameter, GUID, LOG_CATEGORIES};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::common::{self, take_messages_of, unique_name};
use crate::fmi2_standard::{Function, State};
use crate::*;

/// What the instance is known to be; `None` in [`Run::model`] once it runs from a state the test
/// cannot know (one deserialized from damaged bytes the FMU accepted), until fmi2Reset or a known
/// state is set.
#[derive(Clone, Debug)]
pub struct Model {
    pub state: State,
    pub parameters: [f64; Parameter::COUNT],
    pub stop: Option<f64>,
    /// A value outside the moderate range was accepted: later calls may then be refused by the
    /// FMU's bounds (a step too long for the rates, an overflow).
    pub extreme: bool,
    /// The time the last step started from, since initialisation (README: a step may not start
    /// as far back as that).
    pub step_start: Option<f64>,
    /// The experiment's start time (a master's rounding scales with it too).
    pub start: f64,
}

impl Model {
    /// A just-instantiated instance with the start values.
    pub fn instantiated() -> Self {
        Self {
            state: State::Instantiated,
            parameters: Parameter::ALL.map(Parameter::start),
            stop: None,
            extreme: false,
            step_start: None,
            start: 0.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    Status(fmi2Status),
    OkOrWarning,
    OkOrError,
    /// A step or the first mode: the linear tyre warns once per side when its load goes below
    /// zero (docs/model.md), which random states and inputs often make it do.
    NotDiscard,
    DiscardOrError,
    Any,
}

impl Expect {
    pub fn admits(self, status: fmi2Status) -> bool {
        match self {
            Expect::Status(s) => status == s,
            Expect::OkOrWarning => status == OK || status == WARNING,
            Expect::OkOrError => status == OK || status == ERROR,
            Expect::NotDiscard => status == OK || status == WARNING || status == ERROR,
            Expect::DiscardOrError => status == DISCARD || status == ERROR,
            Expect::Any => true,
        }
    }
}

pub fn ok_unless(error: bool) -> Expect {
    Expect::Status(if error { ERROR } else { OK })
}

/// A live FMU state with what the model says it holds.
pub struct Saved {
    pub state: fmi2FMUstate,
    pub model: Option<Model>,
}

/// One instance and everything the test knows about it.
pub struct Run {
    pub c: fmi2Component,
    pub name: String,
    pub _callbacks: Box<fmi2CallbackFunctions>,
    pub model: Option<Model>,
    pub saved: Vec<Saved>,
    /// Also demand that every value reported with fmi2OK is finite and every serialized state
    /// deserializes, whatever values were accepted before.
    pub strict: bool,
    pub log: Vec<String>,
}

// SAFETY (every unsafe block below): a live component from fmi2Instantiate, FMU states it handed
// out and has not freed, arrays of the announced lengths (or NULL) and writable out-pointers (or
// NULL), as the standard's contract lets a master pass.
impl Run {
    pub fn new(prefix: &str, strict: bool) -> Self {
        let name = unique_name(prefix, '%');
        let (c, callbacks) = common::instantiate(&name, GUID, fmi2Type_fmi2CoSimulation);
        assert!(!c.is_null());
        let mut run = Self {
            c,
            name,
            _callbacks: callbacks,
            model: Some(Model::instantiated()),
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

    pub fn pick(&self, i: usize) -> Option<usize> {
        (!self.saved.is_empty()).then(|| i % self.saved.len())
    }

    pub fn legal(&self, function: Function) -> bool {
        self.model.as_ref().is_none_or(|m| function.legal_in().contains(&m.state))
    }

    /// The serialized bytes of a live state (calls legal in every state).
    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, TestCaseError> {
        common::serialize_state(self.c, state)
            .map_err(|(function, status)| TestCaseError::fail(format!("{function} returned {status}, not {OK}")))
    }

    /// The current state through its bytes and back (calls legal in every state): fmi2GetFMUstate,
    /// serialized, deserialized, both states freed again. The status of fmi2DeSerializeFMUstate.
    pub fn round_trip(&self) -> Result<fmi2Status, TestCaseError> {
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
    pub fn time(&self) -> Result<f64, TestCaseError> {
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
    pub fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
        take_messages_of(&self.name);
        let Some((function, status, expect, effect)) = self.call(op)? else { return Ok(()) };
        self.log.push(format!("{op:?} -> {status}"));
        let messages = take_messages_of(&self.name);
        let context = || format!("after\n  {}\nlog: {messages:?}", self.log.join("\n  "));

        check_outcome(function, status, &messages, context)?;
        prop_assert!(
            expect.admits(status),
            "{} returned {status}, expected {expect:?}; {}",
            function.name(),
            context()
        );
        if status == ERROR {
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
    pub fn call(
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
                let (start, stop) = (*start, *stop);
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.stop = stop;
                        m.start = start;
                    }
                });
                (Function::SetupExperiment, status, expect, effect)
            }
            Op::EnterInitializationMode => (
                Function::EnterInitializationMode,
                unsafe { fmi2EnterInitializationMode(c) },
                Expect::Status(OK),
                Box::new(|run| {
                    if let Some(m) = &mut run.model {
                        m.step_start = None;
                    }
                }),
            ),
            Op::ExitInitializationMode => (
                Function::ExitInitializationMode,
                unsafe { fmi2ExitInitializationMode(c) },
                Expect::OkOrWarning,
                nothing,
            ),
            Op::Terminate => (Function::Terminate, unsafe { fmi2Terminate(c) }, Expect::Status(OK), nothing),
            Op::Reset => {
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(|run| run.model = Some(Model::instantiated()));
                (Function::Reset, unsafe { fmi2Reset(c) }, Expect::Status(OK), effect)
            }
            Op::GetReal { vrs, null } => {
                let mut values = vec![f64::NAN; vrs.len()];
                let (vr_ptr, value_ptr) = (array(vrs, null.is(0)), array_mut(&mut values, null.is(1)));
                let status = unsafe { fmi2GetReal(c, vr_ptr, vrs.len(), value_ptr) };
                let nulls = !vrs.is_empty() && (null.is(0) || null.is(1));
                let not_real = |v| matches!(kind(v), Kind::Unknown | Kind::BooleanOutput | Kind::BooleanParameter(_));
                let expect = ok_unless(nulls || vrs.iter().any(|&v| not_real(v)));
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
                let mut parameters = model.as_ref().map_or(Model::instantiated().parameters, |m| m.parameters);
                let (mut error, mut extreme) = (!vrs.is_empty() && (null.is(0) || null.is(1)), false);
                for &(vr, v) in entries {
                    match kind(vr) {
                        Kind::Unknown | Kind::Output | Kind::BooleanOutput | Kind::BooleanParameter(_) => error = true,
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
                // The vehicle's Booleans are the contact outputs and tyre_lift_off (a fixed
                // parameter): reading them is fine; setting tyre_lift_off, to fmi2False here, is
                // before the first step, and changes nothing.
                let booleans_ok = !(null.is(0) || value_null)
                    && match function {
                        Function::GetBoolean => {
                            vrs.iter().all(|&v| matches!(kind(v), Kind::BooleanOutput | Kind::BooleanParameter(_)))
                        }
                        Function::SetBoolean => {
                            let before_steps = matches!(state, Some(State::Instantiated | State::InitializationMode));
                            before_steps && vrs.iter().all(|&v| matches!(kind(v), Kind::BooleanParameter(_)))
                        }
                        _ => false,
                    };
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
                (*function, status, ok_unless(n > 0 && !booleans_ok), nothing)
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
                    At::Rounded(ulps) => time + ulps * f64::EPSILON * time.abs(),
                    At::Off(delta) => time + delta,
                    At::Raw(v) => v,
                };
                let status = unsafe { fmi2DoStep(c, t, *h, fmi2Boolean::from(*no_set_prior)) };
                let expect = match &model {
                    Some(m) if m.state == State::StepComplete => {
                        step_expectation(time, m.start, m.step_start, t, *h, m.stop, longest_step(&m.parameters))
                    }
                    _ => Expect::Status(ERROR),
                };
                let extreme = *h > 1e3;
                let effect: Box<dyn FnOnce(&mut Run)> = Box::new(move |run| {
                    if let Some(m) = &mut run.model {
                        m.extreme |= extreme;
                        m.step_start = Some(time);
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
    pub fn finish(mut self) -> Result<(), TestCaseError> {
        for mut saved in std::mem::take(&mut self.saved) {
            prop_assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut saved.state) }, OK);
        }
        unsafe { fmi2FreeInstance(self.c) };
        take_messages_of(&self.name);
        Ok(())
    }
}

pub fn array<X>(values: &[X], null: bool) -> *const X {
    if null {
        std::ptr::null()
    } else {
        values.as_ptr()
    }
}

pub fn array_mut<X>(values: &mut [X], null: bool) -> *mut X {
    if null {
        std::ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

/// fmi2DoStep in stepComplete: the step size must be finite and > 0, the communication point the
/// FMU's time up to a master's rounding (README: 16 units in the last place of the times involved,
/// the start's included, or 1e-9 of the step, and less than half the last step), the step must
/// advance the time to a finite end, by stopTime (up to the larger of the same ulps and 1e-9 of it).
/// Within a factor of two of those tolerances either answer is fine.
pub fn step_expectation(
    time: f64,
    start: f64,
    step_start: Option<f64>,
    t: f64,
    h: f64,
    stop: Option<f64>,
    longest: f64,
) -> Expect {
    if !(h.is_finite() && h > 0.0 && t.is_finite()) || h > longest * (1.0 + 1e-12) {
        return Expect::Status(ERROR);
    }
    let ulps = |values: [f64; 3]| 16.0 * f64::EPSILON * values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut tolerance = ulps([t, time, start]).max(1e-9 * h);
    if let Some(last) = step_start.filter(|last| time > *last) {
        tolerance = tolerance.min(0.5 * (time - last));
    }
    let offset = (t - time).abs();
    let end = t + h;
    if offset > tolerance * 2.0 || end <= time || !end.is_finite() {
        return Expect::Status(ERROR);
    }
    let mut expect = if offset <= tolerance / 2.0 { Expect::OkOrWarning } else { Expect::NotDiscard };
    if let Some(stop) = stop {
        let slack = ulps([end, stop, start]).max(1e-9 * stop.abs().max(1.0));
        if end > stop + slack * 2.0 {
            return Expect::Status(ERROR);
        } else if end > stop + slack / 2.0 {
            expect = Expect::NotDiscard;
        }
    }
    expect
}

pub fn run_sequence(ops: &[Op], strict: bool) -> Result<(), TestCaseError> {
    let mut run = Run::new("sequence", strict);
    for op in ops {
        run.apply(op)?;
    }
    run.finish()
}

pub fn sequences(range: Range) -> impl Strategy<Value = Vec<Op>> {
    prop::collection::vec(op(range), 1..48)
}
