//! A sweep in shards: run elsewhere a part at a time (examples/sweep_dask.py runs them on a Dask
//! cluster), then finished here with the bytes of a sweep run in one piece.
//! - `--check` checks every value as a sweep does, prints `{"runs": N}` and runs nothing;
//! - `--runs FIRST:COUNT` runs only those runs of the grid and prints their rows (sweep.csv's,
//!   header first, without the pareto column, which needs every run) to standard output;
//! - `--merge FILE` (repeated) reads such rows back, checks that they are this grid's runs, each
//!   once, and finishes the sweep from them: pareto column, sweep.png and summary.
//!
//! The rows' numbers are in their shortest round-trip form, so they read back to the very doubles
//! the shards computed, and the merged sweep.csv is the one `sweep` writes without shards.

use std::ops::Range;
use std::path::PathBuf;

use crate::csv;
use crate::grid::Grid;
use crate::study::{Characteristics, CHARACTERISTICS};

/// The options, in the help's words.
pub const OPTIONS: &str =
    "  --check               check every value against the FMU, print {\"runs\": N} and run nothing
  --runs FIRST:COUNT    run only runs FIRST to FIRST+COUNT-1 of the grid and print their rows (sweep.csv's
                        without pareto) to standard output, writing no file: a shard of the sweep
  --merge FILE          finish the sweep from rows printed by --runs, instead of running it; repeat for
                        every shard: together they must hold each run of the grid once";

/// What a `sweep` command does.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Mode {
    /// Runs the whole grid and writes sweep.csv and sweep.png.
    #[default]
    Whole,
    Check,
    /// `--runs FIRST:COUNT`, with its text for messages.
    Runs(Range<usize>, String),
    Merge(Vec<PathBuf>),
}

impl Mode {
    /// Reads `--check`, `--runs` and `--merge` (false for another flag); `value` gives the flag's.
    pub fn option(
        &mut self,
        flag: &str,
        value: &mut dyn FnMut(&str) -> Result<String, String>,
    ) -> Result<bool, String> {
        let next = match flag {
            "--check" => Self::Check,
            "--runs" => {
                let text = value("FIRST:COUNT")?;
                Self::Runs(parse_runs(&text)?, text)
            }
            "--merge" => {
                let file = PathBuf::from(value("a file of rows printed by --runs")?);
                if let Self::Merge(files) = self {
                    files.push(file);
                    return Ok(true);
                }
                Self::Merge(vec![file])
            }
            _ => return Ok(false),
        };
        if *self != Self::Whole {
            return Err(format!("{} and {flag}: give one of --check, --runs and --merge, once", self.flag()));
        }
        *self = next;
        Ok(true)
    }

    fn flag(&self) -> &'static str {
        match self {
            Self::Whole => "",
            Self::Check => "--check",
            Self::Runs(..) => "--runs",
            Self::Merge(_) => "--merge",
        }
    }

    /// The runs of a grid of `len` runs that this mode runs, and so checks against the FMU point by
    /// point: all for a sweep or a check, the shard's, none for a merge (its shards were checked).
    pub fn runs(&self, len: usize) -> Result<Range<usize>, String> {
        match self {
            Self::Whole | Self::Check => Ok(0..len),
            Self::Runs(range, _) if range.end <= len => Ok(range.clone()),
            Self::Runs(_, text) => Err(format!("--runs {text}: the grid has {len} runs, 0 to {}", len - 1)),
            Self::Merge(_) => Ok(0..0),
        }
    }

    /// Refuses `--stats` where it would time nothing: the runs of a check or a merge.
    pub fn allows_stats(&self) -> Result<(), String> {
        match self {
            Self::Check | Self::Merge(_) => Err(format!("--stats times the runs, and {} runs none", self.flag())),
            Self::Whole | Self::Runs(..) => Ok(()),
        }
    }
}

fn parse_runs(text: &str) -> Result<Range<usize>, String> {
    let whole = |field: &str| field.trim().parse::<usize>().ok();
    match text.split_once(':').map(|(first, count)| (whole(first), whole(count))) {
        Some((Some(first), Some(count))) if count >= 1 => first
            .checked_add(count)
            .map(|end| first..end)
            .ok_or_else(|| format!("--runs {text}: FIRST + COUNT is beyond any grid")),
        _ => Err(format!("--runs {text}: expected FIRST:COUNT, whole numbers with COUNT >= 1 (e.g. 0:100)")),
    }
}

/// A shard's rows: the header, then run `first + i`'s line for each `runs[i]` at `points[i]`.
pub fn render(parameters: &[&str], first: usize, points: &[Vec<f64>], runs: &[Characteristics]) -> String {
    let mut text = csv::header(parameters);
    text.push('\n');
    for (i, (point, run)) in points.iter().zip(runs).enumerate() {
        csv::row(&mut text, first + i, point, run);
        text.push('\n');
    }
    text
}

/// Every run of `grid`, from the shards' rows in `files`: each run must be there once, at its
/// grid point, under this sweep's header.
pub fn read(files: &[PathBuf], grid: &Grid) -> Result<Vec<Characteristics>, String> {
    let mut runs = vec![None; grid.len()];
    for file in files {
        let text =
            std::fs::read_to_string(file).map_err(|e| format!("--merge {}: cannot read it: {e}", file.display()))?;
        read_rows(&text, grid, &mut runs).map_err(|e| format!("--merge {}: {e}", file.display()))?;
    }
    let missing: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].is_none()).collect();
    if let Some(first) = missing.first() {
        return Err(format!(
            "{} of the {} runs are missing (the first: run {first}): merge the rows of every shard",
            missing.len(),
            runs.len()
        ));
    }
    Ok(runs.into_iter().flatten().collect())
}

/// The rows of one shard, `text`, into `runs`.
fn read_rows(text: &str, grid: &Grid, runs: &mut [Option<Characteristics>]) -> Result<(), String> {
    let parameters: Vec<&str> = grid.axes.iter().map(|a| a.name.as_str()).collect();
    let header = csv::header(&parameters);
    let mut lines = text.lines();
    match lines.next() {
        Some(line) if line == header => {}
        Some(line) => {
            return Err(format!(
                "its header is \"{line}\", this sweep's is \"{header}\": rows of another grid, or of another \
                 version of sweep"
            ))
        }
        None => return Err("it is empty, not rows printed by sweep --runs".into()),
    }
    let fields = 1 + parameters.len() + CHARACTERISTICS.len();
    for (n, line) in lines.enumerate() {
        let at = format!("line {}", n + 2);
        let values: Vec<&str> = line.split(',').collect();
        if values.len() != fields {
            return Err(format!("{at} has {} fields, not the header's {fields}", values.len()));
        }
        let run =
            values[0].parse::<usize>().ok().filter(|&run| run < runs.len()).ok_or_else(|| {
                format!("{at}: \"{}\" is not a run of this grid (0 to {})", values[0], runs.len() - 1)
            })?;
        let numbers = values[1..]
            .iter()
            // An empty field is a characteristic the run did not compute (crate::csv::row).
            .map(|v| {
                if v.is_empty() { Ok(f64::NAN) } else { v.parse::<f64>() }
                    .map_err(|_| format!("{at}: \"{v}\" is not a number"))
            })
            .collect::<Result<Vec<f64>, String>>()?;
        let (point, characteristics) = numbers.split_at(parameters.len());
        let expected = grid.point(run);
        if point.iter().zip(&expected).any(|(a, b)| a.to_bits() != b.to_bits()) {
            return Err(format!("{at}: run {run} is at {point:?}, but this grid's run {run} is at {expected:?}"));
        }
        if runs[run].is_some() {
            return Err(format!("{at}: run {run} is there twice"));
        }
        runs[run] = Some(Characteristics(characteristics.try_into().expect("counted with the header")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::parse_axis;

    fn grid() -> Grid {
        Grid::new(vec![parse_axis("k=1:3:3").unwrap(), parse_axis("c=10,20").unwrap()]).unwrap()
    }

    fn mode(words: &[&str]) -> Result<Mode, String> {
        let mut mode = Mode::Whole;
        let mut words = words.iter();
        while let Some(flag) = words.next() {
            let mut value = |_: &str| words.next().map(|w| w.to_string()).ok_or_else(|| "no value".to_string());
            assert!(mode.option(flag, &mut value)?, "{flag} is a mode's option");
        }
        Ok(mode)
    }

    /// Characteristics that tell the runs apart: run i has i + 0.1 … i + 0.9.
    fn characteristics(run: usize) -> Characteristics {
        Characteristics(std::array::from_fn(|j| run as f64 + 0.1 * (j + 1) as f64))
    }

    /// A shard of `grid()` as `--runs` prints it.
    fn shard(runs: Range<usize>) -> String {
        let points: Vec<Vec<f64>> = runs.clone().map(|i| grid().point(i)).collect();
        let computed: Vec<Characteristics> = runs.clone().map(characteristics).collect();
        render(&["k", "c"], runs.start, &points, &computed)
    }

    fn merged(shards: &[String]) -> Result<Vec<Characteristics>, String> {
        let mut runs = vec![None; grid().len()];
        for text in shards {
            read_rows(text, &grid(), &mut runs)?;
        }
        runs.into_iter().enumerate().map(|(i, r)| r.ok_or(format!("run {i} missing"))).collect()
    }

    #[test]
    fn the_modes_and_their_runs() {
        assert_eq!(mode(&[]).unwrap().runs(6), Ok(0..6));
        assert_eq!(mode(&["--check"]).unwrap().runs(6), Ok(0..6));
        assert_eq!(mode(&["--runs", "2:3"]).unwrap().runs(6), Ok(2..5));
        assert_eq!(mode(&["--runs", " 0 : 6 "]).unwrap().runs(6), Ok(0..6));
        let merge = mode(&["--merge", "a.csv", "--merge", "b.csv"]).unwrap();
        assert_eq!(merge, Mode::Merge(vec!["a.csv".into(), "b.csv".into()]));
        assert_eq!(merge.runs(6), Ok(0..0), "a merge runs nothing");
        assert!(mode(&["--runs", "1:1"]).unwrap().allows_stats().is_ok());
        assert_eq!(merge.allows_stats().unwrap_err(), "--stats times the runs, and --merge runs none");
    }

    #[test]
    fn bad_modes_are_refused() {
        let cases: [(&[&str], &str); 8] = [
            (&["--runs", "2:0"], "--runs 2:0: expected FIRST:COUNT, whole numbers with COUNT >= 1"),
            (&["--runs", "2"], "--runs 2: expected FIRST:COUNT"),
            (&["--runs", "-1:2"], "--runs -1:2: expected FIRST:COUNT"),
            (&["--runs", "a:2"], "--runs a:2: expected FIRST:COUNT"),
            (&["--runs", "18446744073709551615:1"], "FIRST + COUNT is beyond any grid"),
            (&["--runs", "0:1", "--runs", "1:1"], "--runs and --runs: give one of --check, --runs and --merge, once"),
            (&["--check", "--merge", "a"], "--check and --merge: give one of"),
            (&["--merge", "a", "--runs", "0:1"], "--merge and --runs: give one of"),
        ];
        for (words, message) in cases {
            let error = mode(words).expect_err(message);
            assert!(error.contains(message), "{words:?}: expected {message:?} in {error:?}");
        }
        assert_eq!(mode(&["--runs", "5:2"]).unwrap().runs(6), Err("--runs 5:2: the grid has 6 runs, 0 to 5".into()));
    }

    #[test]
    fn a_shard_prints_sweep_csvs_rows_without_pareto() {
        assert_eq!(
            shard(4..6),
            "run,k,c,max_f1,max_f2l,max_f2r,max_f3,max_f4,rms_zv_ddot,aw_z_rms,aw_z_mtvv,vdv_z\n\
             4,3e0,1e1,4.1e0,4.2e0,4.3e0,4.4e0,4.5e0,4.6e0,4.7e0,4.8e0,4.9e0\n\
             5,3e0,2e1,5.1e0,5.2e0,5.3e0,5.4e0,5.5e0,5.6e0,5.7e0,5.8e0,5.9e0\n"
        );
    }

    #[test]
    fn shards_in_any_order_merge_into_every_run_bit_for_bit() {
        let shards = [shard(3..6), shard(0..1), shard(1..3)];
        let expected: Vec<Characteristics> = (0..6).map(characteristics).collect();
        assert_eq!(merged(&shards), Ok(expected.clone()));
        let bits = |runs: &[Characteristics]| runs.iter().flat_map(|c| c.0.map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&merged(&shards).unwrap()), bits(&expected));
    }

    #[test]
    fn rows_that_are_not_this_grids_runs_once_are_refused() {
        let whole = shard(0..6);
        let replace = |from: &str, to: &str| whole.replacen(from, to, 1);
        let cases = [
            (String::new(), "it is empty"),
            (whole.replace("run,k,c", "run,k,d"), "its header is \"run,k,d,max_f1"),
            (
                replace("\n1,1e0,2e1,", "\n1,1e0,3e1,"),
                "line 3: run 1 is at [1.0, 30.0], but this grid's run 1 is at [1.0, 20.0]",
            ),
            (replace("\n1,", "\n6,"), "line 3: \"6\" is not a run of this grid (0 to 5)"),
            (replace("\n1,", "\nx,"), "line 3: \"x\" is not a run of this grid"),
            (replace("1.1e0", "1.1e0,7"), "line 3 has 13 fields, not the header's 12"),
            (replace("1.1e0", "one"), "line 3: \"one\" is not a number"),
            (format!("{whole}{}", shard(2..3).lines().nth(1).unwrap()), "line 8: run 2 is there twice"),
        ];
        for (text, message) in cases {
            let error = merged(&[text]).expect_err(message);
            assert!(error.contains(message), "expected {message:?} in {error:?}");
        }
        assert_eq!(merged(&[shard(0..3), shard(2..6)]).unwrap_err(), "line 2: run 2 is there twice");
        assert_eq!(merged(&[shard(0..2), shard(3..6)]).unwrap_err(), "run 2 missing");
    }
}
