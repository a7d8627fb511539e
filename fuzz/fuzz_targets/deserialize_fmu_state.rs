//! fmi2DeSerializeFMUstate on any bytes: fmi2Error, or a state that then works (it can be set,
//! read, stepped from, and serialized into bytes that deserialize again). Never a crash, a panic
//! (caught panics are reported through the logger as "internal error"), or another status.
//!
//! The first input byte chooses what the rest is: raw bytes for the decoder, or edits (offset,
//! byte) applied to a valid serialized state, with or without its FNV-1a checksum recomputed, so
//! that the fuzzer reaches the checks behind the checksum without a seed corpus.

#![no_main]

use std::ptr::{null, null_mut};
use std::sync::OnceLock;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{Input, Output, Parameter, GUID};
use libfuzzer_sys::fuzz_target;

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// One instance for the whole run, and a valid state's bytes (an instance stepped a little).
struct Fixture {
    c: usize,
    valid: Vec<u8>,
}

fn fixture() -> &'static Fixture {
    static FIXTURE: OnceLock<Fixture> = OnceLock::new();
    FIXTURE.get_or_init(|| unsafe {
        let guid = std::ffi::CString::new(GUID).unwrap();
        let c = fmi2Instantiate(c"fuzz".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), null(), 0, 0);
        assert!(!c.is_null());
        let k = Parameter::c.value_reference();
        assert_eq!(fmi2SetReal(c, &k, 1, &4000.0), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 10.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        let z0l = Input::z0l.value_reference();
        assert_eq!(fmi2SetReal(c, &z0l, 1, &0.02), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK);
        let valid = serialized(c);
        Fixture { c: c as usize, valid }
    })
}

/// The instance's current state, serialized (the state itself freed again).
unsafe fn serialized(c: fmi2Component) -> Vec<u8> {
    let (mut state, mut size) = (null_mut(), 0);
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        bytes
    }
}


fuzz_target!(|data: &[u8]| {
    let fixture = fixture();
    let c = fixture.c as fmi2Component;
    let bytes = match data.split_first() {
        Some((mode, rest)) if mode % 3 != 0 => {
            let mut bytes = fixture.valid.clone();
            for edit in rest.chunks(3) {
                if let [hi, lo, value] = *edit {
                    let at = usize::from(u16::from_le_bytes([lo, hi])) % bytes.len();
                    bytes[at] = value;
                }
            }
            if mode % 3 == 2 {
                halfvehicleroll::fmi2::state_codec::reseal(&mut bytes);
            }
            bytes
        }
        Some((_, rest)) => rest.to_vec(),
        None => Vec::new(),
    };
    unsafe {
        let mut state = null_mut();
        let status = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut state);
        assert!(status == OK || status == ERROR, "status {status}");
        if status == ERROR {
            assert!(state.is_null());
            assert_eq!(fmi2Reset(c), OK);
            return;
        }
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        // Whatever phase and values it holds: statuses only, no crash.
        let outputs: Vec<u32> = Output::ALL.iter().map(|o| o.value_reference()).collect();
        let mut y = vec![0.0; outputs.len()];
        let read = fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
        assert!(read == OK || read == ERROR);
        // Accepted states hold finite values, so they serialize into bytes that deserialize.
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        let again = serialized(c);
        let mut back = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c, again.as_ptr().cast(), again.len(), &mut back), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut back), OK);
        // A step costs a matrix exponential (a decoded state has no cached one), slow under
        // the sanitizers: one accepted state in eight is stepped from.
        if data.last().is_some_and(|b| b % 8 == 0) {
            let mut t = 0.0;
            let time = fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
            assert!(time == OK || time == ERROR);
            let step = fmi2DoStep(c, t, 1e-3, 0);
            assert!(step == OK || step == ERROR);
        }
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        assert_eq!(fmi2Reset(c), OK);
    }
});
