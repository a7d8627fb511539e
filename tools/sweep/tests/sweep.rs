//! The sweep tool on short runs of the packaged FMU: what it writes, the same bytes whatever the
//! number of threads, and bad grids refused before any run with nothing written.

mod common;

use std::collections::BTreeSet;

use common::{files_in, run, run_ok, SWEEP, TINY};
use fmu_driver::testing::Table as Csv;

#[test]
fn the_same_grid_gives_the_same_bytes_whatever_the_threads() {
    let outs: Vec<tempfile::TempDir> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    for (out, threads) in outs.iter().zip(["1", "2", "5"]) {
        run_ok(SWEEP, &[&TINY[..], &["--threads", threads, "--out", out.path().to_str().unwrap()]].concat());
    }
    for file in ["sweep.csv", "sweep.png"] {
        let first = std::fs::read(outs[0].path().join(file)).unwrap();
        for out in &outs[1..] {
            assert!(std::fs::read(out.path().join(file)).unwrap() == first, "{file} depends on the thread count");
        }
    }
}

#[test]
fn the_csv_has_a_row_per_run_in_grid_order_and_a_pareto_front() {
    let out = tempfile::tempdir().unwrap();
    let stats = out.path().join("stats.json");
    let stdout = run_ok(
        SWEEP,
        &[&TINY[..], &["--out", out.path().to_str().unwrap(), "--stats", stats.to_str().unwrap()]].concat(),
    );
    assert!(stdout.contains("6 runs of 0.6 s on the obstacle road"), "{stdout}");
    assert!(stdout.contains("study's default design (k = 55000, c = 5700): max_f1 "), "{stdout}");
    let expected: BTreeSet<String> = ["sweep.csv", "sweep.png", "stats.json"].map(String::from).into();
    assert_eq!(files_in(out.path()), expected, "exactly these files, no temporary left behind");

    let csv = Csv::read(&out.path().join("sweep.csv"));
    let header =
        "run,k,c,max_f1,max_f2l,max_f2r,max_f3,max_f4,rms_zv_ddot,aw_z_rms,aw_z_mtvv,vdv_z,comfort_band,pareto";
    assert_eq!(csv.columns.join(","), header);
    assert_eq!(csv.column("run"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(csv.column("k"), [40000.0, 40000.0, 60000.0, 60000.0, 80000.0, 80000.0]);
    assert_eq!(csv.column("c"), [2000.0, 8000.0, 2000.0, 8000.0, 2000.0, 8000.0]);
    for row in &csv.rows {
        assert!(row[3..12].iter().all(|&v| v.is_finite() && v > 0.0), "positive characteristics: {row:?}");
        // The RMS of |z̈_v| cannot exceed its maximum; nor can a_w the running r.m.s.'s largest
        // (a_w² is the mean of a² over the run, the running mean square's average over it but for
        // its 1 s memory), which is below max |z̈_v| times Wk's largest gain (1.06 near 6 Hz).
        assert!(row[8] <= row[3] && row[9] <= row[10] * 1.5 && row[10] <= 1.06 * row[3], "{row:?}");
    }
    // ISO 2631-1 Annex C's overlapping ranges of a_w (m/s²), written out from the standard.
    let ranges = [
        (0.0, 0.315, "not uncomfortable"),
        (0.315, 0.63, "a little uncomfortable"),
        (0.5, 1.0, "fairly uncomfortable"),
        (0.8, 1.6, "uncomfortable"),
        (1.25, 2.5, "very uncomfortable"),
        (2.0, f64::INFINITY, "extremely uncomfortable"),
    ];
    for (band, aw) in csv.text("comfort_band").into_iter().zip(csv.column("aw_z_rms")) {
        let inside: Vec<&str> = ranges.iter().filter(|(low, high, _)| *low <= aw && aw < *high).map(|r| r.2).collect();
        let expected = inside.join(" / ");
        assert_eq!(band, expected, "a_w = {aw}");
    }
    // The pareto column is the front of (RMS z̈_v, max f2) over these rows.
    let points: Vec<(f64, f64)> = csv.rows.iter().map(|r| (r[8], r[4].max(r[5]))).collect();
    for (row, &(x, y)) in csv.rows.iter().zip(&points) {
        let dominated = points.iter().any(|&(a, b)| a <= x && b <= y && (a < x || b < y));
        assert_eq!(row[13], if dominated { 0.0 } else { 1.0 }, "{row:?}");
    }
    // More damping, less working space on the bump: a physical sanity check of the columns.
    let f3 = csv.column("max_f3");
    assert!(f3[1] < f3[0] && f3[3] < f3[2] && f3[5] < f3[4], "{f3:?}");

    let png = std::fs::read(out.path().join("sweep.png")).unwrap();
    assert_eq!(png[..8], *b"\x89PNG\r\n\x1a\n");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1600);

    let stats = std::fs::read_to_string(&stats).unwrap();
    assert!(stats.contains("\"runs\": 6") && stats.contains("\"runs_per_second\": "), "{stats}");
}

#[test]
fn a_boolean_parameter_set_with_set_reaches_the_fmu() {
    // Both wheels leave the road on the double bump (docs/model.md, "Tyre lift-off"), which lets
    // the suspension extend further: f3 grows from 0.02724 m to 0.02865 m.
    let max_f3 = |set: &[&str]| {
        let out = tempfile::tempdir().unwrap();
        let road = ["--road", "double_bump", "--vary", "c=5700", "--set", "duration=1.5"];
        run_ok(SWEEP, &[&road[..], set, &["--out", out.path().to_str().unwrap()]].concat());
        Csv::read(&out.path().join("sweep.csv")).column("max_f3")[0]
    };
    let (linear, lift_off) = (max_f3(&[]), max_f3(&["--set", "tyre_lift_off=true"]));
    assert!((linear - 0.02724).abs() < 5e-6 && (lift_off - 0.02865).abs() < 5e-6, "{linear} {lift_off}");
    assert_eq!(max_f3(&["--set", "tyre_lift_off=0"]), linear);
}

#[test]
fn with_comfort_switched_off_the_iso_columns_are_empty_and_the_others_unchanged() {
    let sweep = |extra: &[&str]| {
        let out = tempfile::tempdir().unwrap();
        run_ok(SWEEP, &[&TINY[..], extra, &["--out", out.path().to_str().unwrap()]].concat());
        Csv::read(&out.path().join("sweep.csv"))
    };
    let (on, off) = (sweep(&[]), sweep(&["--set", "comfort=false"]));
    assert_eq!(on.columns, off.columns, "the same columns, so that scripts read both");
    for column in ["max_f1", "max_f2l", "max_f2r", "max_f3", "max_f4", "rms_zv_ddot", "pareto"] {
        assert_eq!(on.column(column), off.column(column), "{column} does not depend on the switch");
    }
    assert!(on.column("aw_z_rms").iter().all(|&aw| aw > 0.0));
    for column in ["aw_z_rms", "aw_z_mtvv", "vdv_z"] {
        assert_eq!(off.text(column), vec![""; 6], "{column}: not computed, so empty (not 0)");
    }
    assert_eq!(off.text("comfort_band"), vec!["not computed (comfort = false)"; 6]);
    let output = run(SWEEP, &[&TINY[..], &["--set", "comfort=false", "--comfort", "aw"]].concat());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success() && stderr.contains("--comfort aw uses aw"), "{stderr}");
    assert!(stderr.contains("drop --set comfort=false"), "{stderr}");
}

#[test]
fn bad_grids_are_refused_before_any_run_and_nothing_is_written() {
    let cases: [(&[&str], &str); 18] = [
        (&["--vary", "k=-1:5:3"], "--vary k=-1:5:3: the FMU refuses k = -1"),
        (&["--vary", "m_v=0:2000:3", "--vary", "c=-5,100"], "the FMU refuses m_v = 0"),
        (&["--vary", "c=-5,100"], "the FMU refuses c = -5"),
        (&["--vary", "k=80000:40000:9"], "the range is reversed"),
        (&["--vary", "k=5:5:3"], "the range is empty"),
        (&["--vary", "k=1:2:0"], "COUNT must be a whole number >= 1"),
        (&["--vary", "k=1:x:3"], "\"x\" is not a number"),
        (
            &["--vary", "stiffness=1:2:3"],
            "--vary stiffness=1:2:3: the FMU has no parameter stiffness; its parameters are m_v",
        ),
        (&["--vary", "zv=1:2:3"], "zv is not a parameter of the FMU (its causality is output)"),
        (&["--vary", "V=5:10:3"], "V is a setting of the obstacle road, and --vary takes FMU parameters"),
        (&["--vary", "k=1:2:2", "--vary", "k=3,4"], "k is varied twice"),
        (&["--vary", "c=1:2:2", "--set", "c=3"], "c is also fixed with --set c=3"),
        (&["--vary", "c=1:2:2", "--set", "k=-3"], "the FMU refuses the parameters given with --set (k = -3)"),
        (&["--set", "k=1"], "nothing to sweep"),
        (&["--vary", "tyre_lift_off=0:1:2"], "tyre_lift_off is not a Real parameter; set it with --set"),
        (&["--vary", "c=1:2:2", "--set", "tyre_lift_off=on"], "tyre_lift_off is a Boolean parameter: give true, false"),
        (&["--vary", "c=1:2:2", "--comfort", "best"], "--comfort best: expected rms"),
        (&["--vary", "c=1:2:2", "--bogus"], "unknown option --bogus"),
    ];
    for (args, message) in cases {
        let out = tempfile::tempdir().unwrap();
        let earlier = out.path().join("earlier.txt");
        std::fs::write(&earlier, "from before").unwrap();
        let stats = out.path().join("stats.json");
        let common = ["--road", "obstacle", "--out", out.path().to_str().unwrap(), "--stats", stats.to_str().unwrap()];
        let output = run(SWEEP, &[&common[..], args].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(message), "{args:?}: expected {message:?} in:\n{stderr}");
        assert_eq!(files_in(out.path()), BTreeSet::from(["earlier.txt".to_string()]), "{args:?} wrote something");
        assert!(output.stdout.is_empty(), "{args:?} ran: {}", String::from_utf8_lossy(&output.stdout));
    }
    // Every refused value at once, each with the FMU's reason.
    let output =
        run(SWEEP, &["--road", "obstacle", "--vary", "k=-1:1:3", "--vary", "c=-2,-1,0", "--out", "/nonexistent"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    for refused in ["k = -1", "k = 0", "c = -2", "c = -1", "the FMU says", "nothing was run"] {
        assert!(stderr.contains(refused), "{refused} in:\n{stderr}");
    }
    assert!(!stderr.contains("k = 1:") && !stderr.contains("c = 0:"), "valid values are not refused:\n{stderr}");
    assert!(!run(SWEEP, &["--vary", "k=1:2:2"]).status.success(), "no --road");
}

#[test]
fn help_documents_the_columns() {
    let help = run_ok(SWEEP, &["--help"]);
    for word in ["--vary NAME=LOW:HIGH:COUNT", "max_f2l", "rms_zv_ddot", "pareto", "--threads", "fmi2Reset"] {
        assert!(help.contains(word), "{word} in:\n{help}");
    }
}
