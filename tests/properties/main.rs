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

#[path = "../common/mod.rs"]
mod common;
#[path = "../fmi2_standard/mod.rs"]
mod fmi2_standard;

mod call_sequences;
mod every_fmu;
mod extreme_values;
mod oracle;
mod robustness;
mod serialized_states;
mod strategies;
mod variables;

use fmi_sys::fmi2::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

pub use oracle::*;
pub use strategies::*;
pub use variables::*;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// The rules every call's outcome obeys, whatever it was: a status the FMU may return, no caught
/// panic, a logger message with any status but OK, and with fmi2Error an Error-level message that
/// names the function.
pub fn check_outcome(
    function: fmi2_standard::Function,
    status: fmi2Status,
    messages: &[(log::Level, String)],
    context: impl Fn() -> String,
) -> Result<(), proptest::test_runner::TestCaseError> {
    use proptest::prop_assert;
    prop_assert!((OK..=ERROR).contains(&status), "not a status this FMU may return: {status}; {}", context());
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
    }
    Ok(())
}

/// `cases` cases, unless PROPTEST_CASES says otherwise.
/// In CI (`CI` set) the seed is fixed, so that a submission's result does not depend on the draw;
/// elsewhere each run explores new cases (PROPTEST_RNG_SEED pins one to replay a failure).
pub fn config(cases: u32) -> Config {
    let default = Config::default();
    let cases = if std::env::var_os("PROPTEST_CASES").is_some() { default.cases } else { cases };
    let rng_seed = match default.rng_seed {
        RngSeed::Random if std::env::var_os("CI").is_some() => RngSeed::Fixed(0x4856_5232),
        seed => seed,
    };
    Config { cases, failure_persistence: None, max_shrink_iters: 2048, rng_seed, ..default }
}

/// Ends the test process if a test is still running after `limit`: a call that never returns
/// fails the run instead of hanging it.
pub struct Watchdog(pub std::sync::Arc<std::sync::atomic::AtomicBool>);

pub fn watchdog(test: &'static str, limit: std::time::Duration) -> Watchdog {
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

pub const LIMIT: std::time::Duration = std::time::Duration::from_secs(240);

/// What every property test starts with: a watchdog of [`LIMIT`] for `test`, and a runner of 256
/// cases (see [`config`]).
pub fn watched_runner(test: &'static str) -> (Watchdog, TestRunner) {
    (watchdog(test, LIMIT), TestRunner::new(config(256)))
}

/// Random call sequences with values of `range`, each on a fresh instance, `strict` as in [`Run`].
pub fn sequence_property(test: &'static str, range: Range, strict: bool) {
    let (_watchdog, mut runner) = watched_runner(test);
    runner.run(&sequences(range), |ops| run_sequence(&ops, strict)).unwrap();
}

/// How long a property test in a child process may take before it counts as hung.
pub const CHILD_LIMIT: std::time::Duration = std::time::Duration::from_secs(300);

/// Runs the ignored test `child` (its path in this binary, `module::name`) in a child process, given
/// `limit`: a crash, or a
/// call that never returns, fails the test that asked (the child is killed) instead of the whole
/// suite. The child's output goes to files, so a full pipe cannot stall it.
pub fn in_child_process(child: &str, limit: std::time::Duration) {
    let folder =
        std::env::temp_dir().join(format!("hvr-properties-{}-{}", std::process::id(), child.replace(':', "-")));
    std::fs::create_dir_all(&folder).unwrap();
    let (out_path, err_path) = (folder.join("stdout"), folder.join("stderr"));
    let mut process = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--ignored", "--exact", child, "--test-threads=1", "--nocapture"])
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = process.try_wait().unwrap() {
            break Some(status);
        }
        if started.elapsed() > limit {
            let _ = process.kill();
            let _ = process.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let (stdout, stderr) = (
        std::fs::read_to_string(&out_path).unwrap_or_default(),
        std::fs::read_to_string(&err_path).unwrap_or_default(),
    );
    let _ = std::fs::remove_dir_all(&folder);
    let report = format!("--- stdout\n{stdout}\n--- stderr\n{stderr}");
    let status = status
        .unwrap_or_else(|| panic!("{child}: still running after {limit:?}: an FMU call does not return\n{report}"));
    assert!(status.success(), "{child} failed ({status}):\n{report}");
    assert!(stdout.contains("1 passed"), "{child} ran no test:\n{report}");
}
