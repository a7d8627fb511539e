//! Helpers shared by the Rust integration tests: the packaged vehicle FMU's path, every packaged
//! FMU loaded (`every_fmu`), the C masters that run the binaries of every platform (`masters`) on
//! what the packages hold (`packages`), the vehicle's equations written from docs/model.md (`physics`), a
//! logger that keeps messages per instance, instances of the linked library with that logger, the
//! variables' value references, and the sinusoidal test road.

#![allow(dead_code)] // each test binary uses its own part of this module

pub mod every_fmu;
pub mod masters;
pub mod packages;
pub mod physics;

use std::collections::HashMap;
use std::ffi::CString;
use std::path::PathBuf;
use std::ptr::{null, null_mut};
use std::sync::{Mutex, Once};

use fmi_sys::fmi2::{fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2OK, fmi2Type};
use halfvehicleroll::fmi2::exports::{fmi2GetReal, fmi2Instantiate, fmi2SerializeFMUstate, fmi2SerializedFMUstateSize};
use halfvehicleroll::model::ComfortQuantity;
use halfvehicleroll::variables::{Input, Output, Parameter};

const OK: fmi2Status = fmi2Status_fmi2OK;

/// The 12 outputs that are the four degrees of freedom with their rates and accelerations: what a
/// master reads every step in the benchmarks.
pub const MOTION_OUTPUTS: [Output; 12] = [
    Output::zv,
    Output::zv_dot,
    Output::zv_ddot,
    Output::theta_v,
    Output::theta_v_dot,
    Output::theta_v_ddot,
    Output::za,
    Output::za_dot,
    Output::za_ddot,
    Output::theta_a,
    Output::theta_a_dot,
    Output::theta_a_ddot,
];

/// The FMU that `cargo xtask test` just packaged (or `target/fmu` after `cargo xtask fmu`).
pub fn packaged_fmu() -> PathBuf {
    let path = std::env::var_os("HALFVEHICLEROLL_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fmu/HalfVehicleRoll.fmu"));
    assert!(path.exists(), "{} is missing: run `cargo xtask test` (or `cargo xtask fmu` first)", path.display());
    path
}

/// ISO 2631-1's nine comfort outputs, in the model description's order, with the model's quantity
/// behind each (docs/model.md, "ISO 2631-1 comfort").
pub const COMFORT: [(Output, ComfortQuantity); 9] = [
    (Output::aw_z, ComfortQuantity::AwZ),
    (Output::aw_seat, ComfortQuantity::AwSeat),
    (Output::aw_roll, ComfortQuantity::AwRoll),
    (Output::aw_z_rms, ComfortQuantity::AwZRms),
    (Output::aw_seat_rms, ComfortQuantity::AwSeatRms),
    (Output::aw_roll_rms, ComfortQuantity::AwRollRms),
    (Output::aw_z_running_rms, ComfortQuantity::AwZRunningRms),
    (Output::aw_z_mtvv, ComfortQuantity::AwZMtvv),
    (Output::vdv_z, ComfortQuantity::VdvZ),
];

/// Their names.
pub const COMFORT_NAMES: [&str; COMFORT.len()] = {
    let mut names = [""; COMFORT.len()];
    let mut i = 0;
    while i < COMFORT.len() {
        names[i] = COMFORT[i].0.name();
        i += 1;
    }
    names
};

/// The packaged FMU ([`packaged_fmu`]) extracted and read with the `fmi` crate, as a Rust master
/// loads it.
pub fn import_packaged() -> fmi::fmi2::import::Fmi2Import {
    fmi::import::from_path(packaged_fmu()).expect("the packaged FMU loads")
}

/// Every Real output (not the contact Booleans), in declaration order.
pub fn real_outputs() -> Vec<Output> {
    Output::ALL.into_iter().filter(|o| !o.is_boolean()).collect()
}

/// The value references of every Real output, in declaration order.
pub fn output_vrs() -> Vec<u32> {
    real_outputs().iter().map(|o| o.value_reference()).collect()
}

/// The value references of every Real variable: inputs, outputs, then parameters.
pub fn all_real_vrs() -> Vec<u32> {
    let inputs = Input::ALL.iter().map(|v| v.value_reference());
    let parameters = Parameter::ALL.into_iter().filter(|p| !p.is_boolean()).map(|v| v.value_reference());
    inputs.chain(output_vrs()).chain(parameters).collect()
}

/// One message that reached the FMI logger: (level, text).
pub type Message = (log::Level, String);

/// Messages per instance name: property tests make thousands of instances, so a flat list would
/// be slow to search and would only grow.
static MESSAGES: Mutex<Option<HashMap<String, Vec<Message>>>> = Mutex::new(None);

/// fmi-sys' C logger formats the FMU's message and hands it to the `log` crate with the instance
/// name as target; this keeps them so tests can assert on what the FMU said.
struct Recorder;

impl log::Log for Recorder {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        if record.module_path() == Some("logger") {
            let mut all = MESSAGES.lock().unwrap_or_else(|e| e.into_inner());
            let messages = all.get_or_insert_with(HashMap::new).entry(record.target().to_string()).or_default();
            messages.push((record.level(), record.args().to_string()));
        }
    }
    fn flush(&self) {}
}

pub fn record_log_messages() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        log::set_boxed_logger(Box::new(Recorder)).expect("no other logger");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// The messages logged so far by the instance called `instance_name`.
pub fn messages_of(instance_name: &str) -> Vec<Message> {
    let all = MESSAGES.lock().unwrap_or_else(|e| e.into_inner());
    all.as_ref().and_then(|m| m.get(instance_name)).cloned().unwrap_or_default()
}

/// The text of the error messages logged so far by the instance called `instance_name`.
pub fn errors_of(instance_name: &str) -> Vec<String> {
    messages_of(instance_name).into_iter().filter(|(level, _)| *level == log::Level::Error).map(|(_, m)| m).collect()
}

/// The messages logged by `instance_name` since the last call, which forgets them.
pub fn take_messages_of(instance_name: &str) -> Vec<Message> {
    let mut all = MESSAGES.lock().unwrap_or_else(|e| e.into_inner());
    all.as_mut().and_then(|m| m.remove(instance_name)).unwrap_or_default()
}

/// Callbacks whose logger is fmi-sys' C handler, so that the recorder above sees the messages.
pub fn recording_callbacks() -> Box<fmi_sys::fmi2::fmi2CallbackFunctions> {
    record_log_messages();
    Box::new(fmi_sys::fmi2::fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    })
}

/// `prefix`, `separator` and a number no other call in this process gave.
pub fn unique_name(prefix: &str, separator: char) -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    format!("{prefix}{separator}{}", COUNTER.fetch_add(1, Ordering::Relaxed))
}

/// fmi2Instantiate of the linked library, visible and without logging on, with the recording
/// logger above: the component (NULL if refused) and the callbacks, which must outlive it.
pub fn instantiate(name: &str, guid: &str, kind: fmi2Type) -> (fmi2Component, Box<fmi2CallbackFunctions>) {
    let callbacks = recording_callbacks();
    let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
    // SAFETY: valid strings and callbacks that outlive the instance (the caller keeps them).
    let component = unsafe { fmi2Instantiate(name.as_ptr(), kind, guid.as_ptr(), null(), &*callbacks, 0, 0) };
    (component, callbacks)
}

/// Every Real variable's value ([`all_real_vrs`]) as bits, or the status of a failed fmi2GetReal.
pub fn all_real_bits(c: fmi2Component) -> Result<Vec<u64>, fmi2Status> {
    let vrs = all_real_vrs();
    let mut values = vec![0.0; vrs.len()];
    // SAFETY: the caller's live component; arrays of the announced length.
    match unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) } {
        OK => Ok(values.iter().map(|v| v.to_bits()).collect()),
        status => Err(status),
    }
}

/// The bytes of a live FMU state: fmi2SerializedFMUstateSize, then fmi2SerializeFMUstate into a
/// buffer of that size. On failure, the function that failed and its status.
pub fn serialize_state(c: fmi2Component, state: fmi2FMUstate) -> Result<Vec<u8>, (&'static str, fmi2Status)> {
    let mut size = 0;
    // SAFETY: the caller's live component and a state it handed out; a buffer of `size` bytes.
    match unsafe { fmi2SerializedFMUstateSize(c, state, &mut size) } {
        OK => {}
        status => return Err(("fmi2SerializedFMUstateSize", status)),
    }
    let mut bytes = vec![0u8; size];
    match unsafe { fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size) } {
        OK => Ok(bytes),
        status => Err(("fmi2SerializeFMUstate", status)),
    }
}

/// The study's sinusoidal road at time t: (z0l, z0r, dz0l, dz0r).
pub fn sinusoidal_road(t: f64) -> [f64; 4] {
    let (h, omega) = (0.102, 2.0 * std::f64::consts::PI * 24.4 / 24.4);
    let (c, s) = ((omega * t).cos(), (omega * t).sin());
    [h / 2.0 * (c - 1.0), h * (c - 1.0), -h / 2.0 * omega * s, -h * omega * s]
}
