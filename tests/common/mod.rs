//! Helpers shared by the Rust integration tests: the packaged FMU's path, a logger that keeps
//! messages per instance, and the sinusoidal test road.

#![allow(dead_code)] // each test binary uses its own part of this module

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, Once};

use halfvehicleroll::variables::Output;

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
        componentEnvironment: std::ptr::null_mut(),
    })
}

/// The study's sinusoidal road at time t: (z0l, z0r, dz0l, dz0r).
pub fn sinusoidal_road(t: f64) -> [f64; 4] {
    let (h, omega) = (0.102, 2.0 * std::f64::consts::PI * 24.4 / 24.4);
    let (c, s) = ((omega * t).cos(), (omega * t).sin());
    [h / 2.0 * (c - 1.0), h * (c - 1.0), -h / 2.0 * omega * s, -h * omega * s]
}
