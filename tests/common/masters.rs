//! The C masters that run one FMU's binaries on every platform (tests/windows/master.c for FMI
//! 2.0, tests/fmi3/master.c for FMI 3.0) and the scripts they read, built here once so that every
//! binary reads the same bits: each master compiled for a platform, run (natively, under wine or
//! under qemu) on a library, and the comparisons the cross-platform tests make between two runs.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use roads::Road;

/// The communication step of every script.
pub const STEP: f64 = 1e-3;

/// Which FMI the master speaks.
#[derive(Clone, Copy, PartialEq)]
pub enum Version {
    Fmi2,
    /// Its step lines start with lastSuccessfulTime.
    Fmi3,
}

impl Version {
    fn source(self) -> &'static str {
        match self {
            Version::Fmi2 => "tests/windows/master.c",
            Version::Fmi3 => "tests/fmi3/master.c",
        }
    }
}

/// The folder of this test binary's masters, scripts and state files (each test binary its own:
/// they share CARGO_TARGET_TMPDIR, and use the same names).
pub fn folder() -> PathBuf {
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("masters").join(env!("CARGO_CRATE_NAME"));
    std::fs::create_dir_all(&folder).unwrap();
    folder
}

/// A C compiler for one platform, with what the masters link there.
pub struct Compiler {
    pub program: &'static str,
    /// `-ldl` where dlopen needs it.
    pub libraries: &'static [&'static str],
    pub suffix: &'static str,
}

pub const GCC: Compiler = Compiler { program: "gcc", libraries: &["-ldl"], suffix: "" };
pub const MINGW: Compiler = Compiler { program: "x86_64-w64-mingw32-gcc", libraries: &[], suffix: ".exe" };
pub const AARCH64_GCC: Compiler = Compiler { program: "aarch64-linux-gnu-gcc", libraries: &["-ldl"], suffix: "" };

/// Where Debian's cross packages put the aarch64 C library, which qemu loads the programs with.
pub const AARCH64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// The master of `version` compiled by `compiler` (which `cargo xtask test` installs), once per
/// test binary.
pub fn compiled(version: Version, compiler: &Compiler) -> PathBuf {
    static COMPILED: Mutex<BTreeMap<(&str, &str), PathBuf>> = Mutex::new(BTreeMap::new());
    let mut compiled = COMPILED.lock().unwrap_or_else(|e| e.into_inner());
    let source = version.source();
    if let Some(master) = compiled.get(&(source, compiler.program)) {
        return master.clone();
    }
    let stem = Path::new(source).parent().unwrap().file_name().unwrap().to_string_lossy().into_owned();
    let output = folder().join(format!("{stem}-master-{}{}", compiler.program, compiler.suffix));
    let status = Command::new(compiler.program)
        .args(["-O2", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&output)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join(source))
        .args(compiler.libraries)
        .status()
        .unwrap_or_else(|e| panic!("cannot run {} (cargo xtask test installs it): {e}", compiler.program));
    assert!(status.success(), "{} could not build {source}", compiler.program);
    compiled.insert((source, compiler.program), output.clone());
    output
}

/// A master built for one platform, with the library it runs and how it is started there.
pub struct Master {
    /// The platform, for the messages and file names.
    pub platform: &'static str,
    pub version: Version,
    /// The program and its first arguments (the master itself, or wine or qemu with it); the
    /// library and the script follow.
    command: Vec<OsString>,
    library: PathBuf,
}

impl Master {
    /// The master built with gcc, on `library` of this machine.
    pub fn linux(version: Version, library: &Path) -> Self {
        let master = compiled(version, &GCC);
        Self { platform: "linux", version, command: vec![master.into()], library: library.to_path_buf() }
    }

    /// The master built with MinGW, on the DLL `library`, under wine.
    pub fn windows(version: Version, library: &Path) -> Self {
        assert!(
            std::env::var_os("WINEPREFIX").is_some(),
            "WINEPREFIX is not set: run the tests through `cargo xtask test`, which makes the wine prefix"
        );
        let master = compiled(version, &MINGW);
        Self {
            platform: "windows",
            version,
            command: vec!["wine".into(), master.into()],
            library: library.to_path_buf(),
        }
    }

    /// The master built with the aarch64 cross gcc, on the aarch64 `library`, under qemu's user-mode
    /// emulator with the target's C library.
    pub fn aarch64(version: Version, library: &Path) -> Self {
        let master = compiled(version, &AARCH64_GCC);
        let command = vec!["qemu-aarch64".into(), "-L".into(), AARCH64_SYSROOT.into(), master.into()];
        Self { platform: "aarch64", version, command, library: library.to_path_buf() }
    }

    /// Runs `script` (written to `<name>.script`): the output lines, one per step, checked (FMI 3.0's
    /// lastSuccessfulTime against the step's end, then left off): the outputs' bits.
    pub fn run(&self, script: &Script, name: &str) -> Vec<String> {
        let file = folder().join(format!("{name}.script"));
        std::fs::write(&file, &script.text).unwrap();
        let mut command = Command::new(&self.command[0]);
        command.args(&self.command[1..]).arg(&self.library).arg(&file);
        let output = command.output().unwrap_or_else(|e| panic!("cannot run {:?}: {e}", self.command));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            output.status.success(),
            "{name} on {}: the master failed ({}):\n{stderr}",
            self.platform,
            output.status
        );
        let stdout = String::from_utf8(output.stdout).unwrap();
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), script.steps.len(), "{name} on {}: one line per step", self.platform);
        let outputs = lines.iter().zip(&script.steps).map(|(line, (t, h))| match self.version {
            Version::Fmi2 => line.to_string(),
            Version::Fmi3 => {
                let (time, outputs) = line.split_once(' ').unwrap_or((line, ""));
                // The step computes t + h in one addition (the standard's fmi3DoStep), as here.
                assert_eq!(time, bits(t + h), "{name} on {}: lastSuccessfulTime of the step from {t}", self.platform);
                outputs.to_string()
            }
        });
        outputs.collect()
    }
}

/// A master script (see tests/windows/master.c): every Float64 as its bit pattern, and the steps it
/// makes.
pub struct Script {
    text: String,
    steps: Vec<(f64, f64)>,
}

pub fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

impl Script {
    /// Instantiates with `token` (FMI 2.0's GUID, FMI 3.0's instantiationToken), initialises with
    /// `integers` set (FMI 2.0 only), and records `outputs` after each step, which sets `inputs`.
    pub fn new(token: &str, integers: &[(u32, i32)], inputs: &[u32], outputs: &[u32]) -> Self {
        let mut text = format!("instantiate {token}\n");
        for (vr, value) in integers {
            text += &format!("integer {vr} {value}\n");
        }
        text += "initialize\n";
        let list = |vrs: &[u32]| vrs.iter().map(|vr| format!(" {vr}")).collect::<String>();
        text += &format!("inputs {}{}\n", inputs.len(), list(inputs));
        text += &format!("outputs {}{}\n", outputs.len(), list(outputs));
        Self { text, steps: Vec::new() }
    }

    /// Steps `n` from `t = first·STEP` with the inputs `inputs(t)`.
    pub fn steps(mut self, first: usize, n: usize, inputs: impl Fn(f64) -> Vec<f64>) -> Self {
        for i in first..first + n {
            let t = i as f64 * STEP;
            let values: String = inputs(t).into_iter().map(|x| format!(" {}", bits(x))).collect();
            self.text += &format!("step {} {}{values}\n", bits(t), bits(STEP));
            self.steps.push((t, STEP));
        }
        self
    }

    pub fn line(mut self, line: &str) -> Self {
        self.text += line;
        self.text += "\n";
        self
    }
}

/// The study's `road` through an FMU instantiated with `token` for the road's duration: its
/// `inputs` (name, value reference) each wheel's height and rate (z0l, z0r, dz0l, dz0r; 0 for any
/// other input), `outputs` recorded. The road's values are computed here, once: every master reads
/// the same bits.
pub fn road_script(token: &str, inputs: &[(&str, u32)], outputs: &[u32], road: &Road) -> Script {
    let steps = (road.duration() / STEP).round() as usize;
    let vrs: Vec<u32> = inputs.iter().map(|(_, vr)| *vr).collect();
    let values = |t: f64| {
        let sample = road.at(t);
        let (l, r) = (sample.left, sample.right);
        let value = |name: &str| match name {
            "z0l" => l.height,
            "z0r" => r.height,
            "dz0l" => l.rate,
            "dz0r" => r.rate,
            _ => 0.0,
        };
        inputs.iter().map(|(name, _)| value(name)).collect()
    };
    Script::new(token, &[], &vrs, outputs).steps(0, steps, values)
}

/// Every input a slow sine of its own frequency: what the state tests drive with.
pub fn slow_sines(n_inputs: usize) -> impl Fn(f64) -> Vec<f64> + Copy {
    move |t| (0..n_inputs).map(|i| 0.01 * (t * (i + 1) as f64).sin()).collect()
}

/// Runs `script` through both masters: the same output bits, not all zero (so that equality means
/// something).
pub fn assert_same_bits(a: &Master, b: &Master, script: &Script, name: &str) {
    let first = a.run(script, &format!("{name}_{}", a.platform));
    let second = b.run(script, &format!("{name}_{}", b.platform));
    assert!(
        first.iter().any(|l| l.split(' ').any(|x| x != bits(0.0))),
        "{name} on {}: every output stayed zero",
        a.platform
    );
    assert!(first == second, "{name}: the outputs on {} differ from those on {}", b.platform, a.platform);
}

/// A state saved by either master after `before` steps (of `start()` then `inputs`) resumes in the
/// other for `after` steps with the bits of the whole run on `a`.
pub fn assert_states_resume_across(
    a: &Master,
    b: &Master,
    start: impl Fn() -> Script,
    inputs: impl Fn(f64) -> Vec<f64> + Copy,
    (before, after): (usize, usize),
    name: &str,
) {
    let reference = a.run(&start().steps(0, before + after, inputs), &format!("{name}_whole"));
    for (saver, restorer) in [(a, b), (b, a)] {
        let direction = format!("{}_to_{}", saver.platform, restorer.platform);
        let state = folder().join(format!("{name}_{direction}.state"));
        let _ = std::fs::remove_file(&state);
        let save = start().steps(0, before, inputs).line(&format!("save {}", state.display()));
        saver.run(&save, &format!("{name}_{direction}_save"));
        assert!(state.is_file(), "{name}: the master on {} wrote no state", saver.platform);
        let resume = start().line(&format!("restore {}", state.display())).steps(before, after, inputs);
        let resumed = restorer.run(&resume, &format!("{name}_{direction}_resume"));
        assert!(resumed == reference[before..], "{name}: {direction}: the resumed run differs from the whole run");
    }
}
