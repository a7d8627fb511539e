//! The optimize tool on short runs of the packaged FMU: it improves on the study's default design,
//! keeps its constraints, finds the same optimum whatever the threads, and refuses bad problems.

mod common;

use common::{run, run_ok};

const OPTIMIZE: &str = env!("CARGO_BIN_EXE_optimize");

/// 1.5 s of the obstacle road, a small swarm: quick, and a real trade-off (softer is more
/// comfortable but uses more working space).
const PROBLEM: [&str; 16] = [
    "--road",
    "obstacle",
    "--set",
    "duration=1.5",
    "--vary",
    "k=40000:80000",
    "--vary",
    "c=2000:10000",
    "--objective",
    "f1",
    "--constraint",
    "f3<=0.025",
    "--particles",
    "8",
    "--iterations",
    "6",
];

/// A row of the printed table: the optimum's and the default's cells.
fn row(report: &str, label: &str) -> (String, String) {
    let line =
        report.lines().find(|l| l.starts_with(&format!("| {label}"))).unwrap_or_else(|| panic!("{label}:\n{report}"));
    let cells: Vec<&str> = line.trim_matches('|').split(" | ").map(str::trim).collect();
    (cells[1].to_string(), cells[2].to_string())
}

#[test]
fn improves_on_the_default_keeps_the_constraint_and_does_not_depend_on_the_threads() {
    let one = run_ok(OPTIMIZE, &[&PROBLEM[..], &["--threads", "1"]].concat());
    let two = run_ok(OPTIMIZE, &[&PROBLEM[..], &["--threads", "2"]].concat());
    let table = |text: &str| text.lines().filter(|l| l.starts_with('|')).collect::<Vec<_>>().join("\n");
    assert_eq!(table(&one), table(&two), "the same optimum whatever the threads");
    assert!(one.contains("minimise f1 subject to f3<=0.025, with duration = 1.5 s"), "{one}");

    let (optimum, default) = row(&one, "objective f1");
    let (optimum, default): (f64, f64) = (optimum.parse().unwrap(), default.parse().unwrap());
    assert!(optimum < default, "the optimum {optimum} improves on the default {default}");
    let (f3, _) = row(&one, "f3 = ");
    assert!(f3.parse::<f64>().unwrap() <= 0.025, "the constraint holds: f3 = {f3}");
    assert_eq!(row(&one, "constraints"), ("all kept".into(), "all kept".into()));
    // A constraint the default breaks: the optimum keeps it, at a cost in comfort.
    let strict = [&PROBLEM[..10], &["--constraint", "f3<=0.018", "--particles", "8", "--iterations", "6"]].concat();
    let strict = run_ok(OPTIMIZE, &strict);
    assert_eq!(row(&strict, "constraints"), ("all kept".into(), "breaks f3<=0.018".into()), "{strict}");
    assert!(row(&strict, "f3 = ").0.parse::<f64>().unwrap() <= 0.018, "{strict}");
    let (k, _) = row(&one, "k [N/m]");
    let k: f64 = k.parse().unwrap();
    assert!((40000.0..=80000.0).contains(&k), "k = {k} within its bounds");
}

#[test]
fn bad_problems_are_refused_before_any_run() {
    let cases: [(&[&str], &str); 9] = [
        (&["--vary", "k=4e4:8e4"], "give --objective EXPRESSION"),
        (&["--vary", "k=4e4:8e4", "--objective", "f1+"], "--objective \"f1+\": it ends where"),
        (&["--vary", "k=4e4:8e4", "--objective", "f1", "--constraint", "f9<1"], "unknown characteristic \"f9\""),
        (&["--vary", "k=8e4:4e4", "--objective", "f1"], "the range is reversed"),
        (&["--vary", "k=4e4:8e4:9", "--objective", "f1"], "expected NAME=LOW:HIGH"),
        (&["--vary", "k=-1:8e4", "--objective", "f1"], "the FMU refuses k = -1"),
        (&["--objective", "f1"], "nothing to optimise"),
        (
            &["--vary", "k=4e4:8e4", "--objective", "f1", "--constraint", "vdv<=1", "--set", "comfort=false"],
            "the objective or a constraint uses vdv (VDV of aw_z), which the FMU computes only with comfort = true",
        ),
        (
            &["--vary", "k=4e4:8e4", "--objective", "f1", "--particles", "1"],
            "--particles 1: expected a whole number >= 2",
        ),
    ];
    for (args, message) in cases {
        let output = run(OPTIMIZE, &[&["--road", "obstacle"], args].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(message), "{args:?}: expected {message:?} in:\n{stderr}");
        assert!(output.stdout.is_empty(), "{args:?} ran");
    }
}

#[test]
fn help_documents_the_method_and_the_constraints() {
    let help = run_ok(OPTIMIZE, &["--help"]);
    for word in ["ParticleSwarm", "NelderMead", "feasibility rules", "--constraint", "f2r", "--seed"] {
        assert!(help.contains(word), "{word} in:\n{help}");
    }
}
