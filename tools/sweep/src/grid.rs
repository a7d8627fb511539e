//! The design of experiments as written on the command line: `--vary NAME=LOW:HIGH:COUNT` (COUNT
//! evenly spaced values from LOW to HIGH, both included) or `--vary NAME=V1,V2,...` (the values
//! listed) for a sweep, `--vary NAME=LOW:HIGH` (the bounds) for an optimisation. Everything that
//! the text alone can tell is wrong is refused here; the FMU judges the values afterwards.

/// More runs than this is a typing slip, not a study (it would take hours at 1000 runs/s).
pub const MAX_RUNS: usize = 10_000_000;

/// The values of one varied parameter, in the order they are run.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<f64>,
    /// The `--vary` argument as given, for messages.
    pub text: String,
}

/// The bounds of one parameter of an optimisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    pub name: String,
    pub low: f64,
    pub high: f64,
    pub text: String,
}

const SWEEP_FORMS: &str = "NAME=LOW:HIGH:COUNT (e.g. k=40000:80000:9) or NAME=V1,V2,... (e.g. c=2000,5700,10000)";

/// Splits `NAME=REST`, with a name that is not empty.
fn name_and_rest<'a>(text: &'a str, forms: &str) -> Result<(&'a str, &'a str), String> {
    match text.split_once('=') {
        Some((name, rest)) if !name.trim().is_empty() => Ok((name.trim(), rest.trim())),
        _ => Err(format!("--vary {text}: expected {forms}")),
    }
}

fn number(text: &str, field: &str) -> Result<f64, String> {
    let field = field.trim();
    match field.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(value) => Err(format!("--vary {text}: {value} is not a finite number")),
        Err(_) => Err(format!("--vary {text}: \"{field}\" is not a number")),
    }
}

/// LOW and HIGH of a range, HIGH not below LOW; `tail` is what follows them (":COUNT" or nothing),
/// for the corrected range in the message.
fn low_high(text: &str, name: &str, (low, high): (&str, &str), tail: &str) -> Result<(f64, f64), String> {
    let (low_value, high_value) = (number(text, low)?, number(text, high)?);
    if low_value > high_value {
        let (low, high) = (low.trim(), high.trim());
        return Err(format!(
            "--vary {text}: the range is reversed (LOW {low_value} > HIGH {high_value}); write {name}={high}:{low}{tail}"
        ));
    }
    Ok((low_value, high_value))
}

/// `--vary` for a sweep.
pub fn parse_axis(text: &str) -> Result<Axis, String> {
    let (name, rest) = name_and_rest(text, SWEEP_FORMS)?;
    let fields: Vec<&str> = rest.split(':').collect();
    let values = match fields[..] {
        [list] => {
            let values = list.split(',').map(|v| number(text, v)).collect::<Result<Vec<f64>, String>>()?;
            for (i, value) in values.iter().enumerate() {
                if values[..i].contains(value) {
                    return Err(format!("--vary {text}: the value {value} is listed twice"));
                }
            }
            values
        }
        [_, _] => {
            return Err(format!(
                "--vary {text}: a sweep needs the number of values too: {name}={rest}:COUNT (bounds alone are for \
                 `optimize`)"
            ))
        }
        [low, high, count] => {
            let (low, high) = low_high(text, name, (low, high), &format!(":{}", count.trim()))?;
            let count = match count.trim().parse::<usize>() {
                Ok(count) if (1..=MAX_RUNS).contains(&count) => count,
                Ok(count) if count > MAX_RUNS => {
                    return Err(format!(
                        "--vary {text}: {count} values are more than the {MAX_RUNS} runs a sweep may have"
                    ))
                }
                _ => return Err(format!("--vary {text}: COUNT must be a whole number >= 1, not \"{}\"", count.trim())),
            };
            match (count, low == high) {
                (1, true) => vec![low],
                (1, false) => {
                    return Err(format!(
                        "--vary {text}: one value cannot span {low} to {high}: give COUNT >= 2, or a single value \
                         {name}={low}"
                    ))
                }
                (_, true) => {
                    return Err(format!(
                        "--vary {text}: the range is empty (LOW = HIGH = {low}), so its {count} values would all be \
                         the same: widen it, or give the single value {name}={low}"
                    ))
                }
                (_, false) => evenly_spaced(low, high, count),
            }
        }
        _ => return Err(format!("--vary {text}: expected {SWEEP_FORMS}")),
    };
    Ok(Axis { name: name.to_string(), values, text: text.to_string() })
}

/// `count` >= 2 values from `low` to `high`: low + (high − low)·i/(count − 1), the last exactly
/// `high`.
pub fn evenly_spaced(low: f64, high: f64, count: usize) -> Vec<f64> {
    let last = count - 1;
    (0..count).map(|i| if i == last { high } else { low + (high - low) * i as f64 / last as f64 }).collect()
}

/// Every `--vary` of an optimisation: at least one, each parameter once.
pub fn parse_all_bounds(varies: &[String]) -> Result<Vec<Bounds>, String> {
    let bounds = varies.iter().map(|text| parse_bounds(text)).collect::<Result<Vec<_>, _>>()?;
    if bounds.is_empty() {
        return Err("nothing to optimise: give at least one --vary NAME=LOW:HIGH".into());
    }
    for (i, b) in bounds.iter().enumerate() {
        if let Some(earlier) = bounds[..i].iter().find(|e| e.name == b.name) {
            return Err(format!("{} is varied twice (--vary {} and --vary {})", b.name, earlier.text, b.text));
        }
    }
    Ok(bounds)
}

/// The box's corners, every combination of the bounds (of the first 16), to try before anything
/// is optimised.
pub fn corners(bounds: &[Bounds]) -> impl Iterator<Item = Vec<f64>> + '_ {
    (0..1usize << bounds.len().min(16))
        .map(|mask| bounds.iter().enumerate().map(|(i, b)| if mask >> i & 1 == 1 { b.high } else { b.low }).collect())
}

/// `--vary` for an optimisation.
pub fn parse_bounds(text: &str) -> Result<Bounds, String> {
    let forms = "NAME=LOW:HIGH (e.g. k=40000:80000)";
    let (name, rest) = name_and_rest(text, forms)?;
    match rest.split(':').collect::<Vec<_>>()[..] {
        [low, high] => {
            let (low, high) = low_high(text, name, (low, high), "")?;
            if low == high {
                return Err(format!(
                    "--vary {text}: the range is empty (LOW = HIGH = {low}): nothing to optimise; fix the value \
                     with --set {name}={low} instead"
                ));
            }
            Ok(Bounds { name: name.to_string(), low, high, text: text.to_string() })
        }
        _ => Err(format!("--vary {text}: expected {forms}")),
    }
}

/// The full-factorial grid: every combination of the axes' values. Run n is the n-th combination
/// in the order of nested loops over the axes as given, the last axis innermost.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub axes: Vec<Axis>,
    len: usize,
}

impl Grid {
    pub fn new(axes: Vec<Axis>) -> Result<Self, String> {
        if axes.is_empty() {
            return Err(format!("nothing to sweep: give at least one --vary {SWEEP_FORMS}"));
        }
        for (i, axis) in axes.iter().enumerate() {
            if let Some(earlier) = axes[..i].iter().find(|a| a.name == axis.name) {
                return Err(format!(
                    "{} is varied twice (--vary {} and --vary {}): give it one --vary",
                    axis.name, earlier.text, axis.text
                ));
            }
        }
        let len = axes.iter().try_fold(1usize, |n, axis| n.checked_mul(axis.values.len())).filter(|&n| n <= MAX_RUNS);
        let len = len.ok_or_else(|| {
            let counts: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
            format!("the grid has {} runs, more than {MAX_RUNS}: use fewer values", counts.join(" × "))
        })?;
        Ok(Self { axes, len })
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The parameter values of run `index`, in the order of the axes.
    pub fn point(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut point = vec![0.0; self.axes.len()];
        for (axis, value) in self.axes.iter().zip(&mut point).rev() {
            *value = axis.values[rest % axis.values.len()];
            rest /= axis.values.len();
        }
        point
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(text: &str) -> Axis {
        parse_axis(text).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn refused(text: &str) -> String {
        parse_axis(text).expect_err(text)
    }

    #[test]
    fn a_range_gives_evenly_spaced_values_with_both_ends() {
        assert_eq!(axis("k=40000:80000:5").values, [40000.0, 50000.0, 60000.0, 70000.0, 80000.0]);
        assert_eq!(axis(" c = 2e3 : 1e4 : 2 ").values, [2000.0, 10000.0]);
        // The last value is HIGH itself, not LOW plus a rounded span.
        let values = axis("d=0.1:0.3:3").values;
        assert_eq!((values[0], values[2]), (0.1, 0.3));
        assert_eq!(axis("k=5:5:1").values, [5.0]);
        assert_eq!(axis("c=2000,5700,10000").values, [2000.0, 5700.0, 10000.0]);
        assert_eq!(axis("c=5700").values, [5700.0]);
        assert_eq!(axis("k=-1:5:3").values, [-1.0, 2.0, 5.0], "the FMU, not the grammar, refuses k = -1");
        assert_eq!(axis("k=1:2:3").name, "k");
    }

    #[test]
    fn every_malformed_axis_is_refused_with_what_is_wrong() {
        let cases = [
            ("k", "expected NAME=LOW:HIGH:COUNT"),
            ("=1:2:3", "expected NAME=LOW:HIGH:COUNT"),
            ("k=1:2:3:4", "expected NAME=LOW:HIGH:COUNT"),
            ("k=", "\"\" is not a number"),
            ("k=4e4:x:9", "\"x\" is not a number"),
            ("k=a:2:3", "\"a\" is not a number"),
            ("k=1:inf:3", "inf is not a finite number"),
            ("k=NaN:2:3", "NaN is not a finite number"),
            ("k=1:2:0", "COUNT must be a whole number >= 1, not \"0\""),
            ("k=1:2:-3", "COUNT must be a whole number >= 1, not \"-3\""),
            ("k=1:2:2.5", "COUNT must be a whole number >= 1, not \"2.5\""),
            ("k=1:2:many", "COUNT must be a whole number >= 1, not \"many\""),
            ("k=80000:40000:9", "the range is reversed (LOW 80000 > HIGH 40000); write k=40000:80000:9"),
            ("k=5:5:3", "the range is empty (LOW = HIGH = 5)"),
            ("k=1:2:1", "one value cannot span 1 to 2"),
            ("k=1:2", "a sweep needs the number of values too: k=1:2:COUNT"),
            ("c=1,2,1", "the value 1 is listed twice"),
            ("c=1,,2", "\"\" is not a number"),
            ("k=1:2:20000000", "20000000 values are more than the 10000000 runs"),
        ];
        for (text, message) in cases {
            let error = refused(text);
            assert!(error.starts_with(&format!("--vary {text}: ")), "{text}: {error}");
            assert!(error.contains(message), "{text}: expected {message:?} in {error:?}");
        }
    }

    #[test]
    fn bounds_are_a_nonempty_increasing_pair() {
        let bounds = parse_bounds("k=40000:80000").unwrap();
        assert_eq!((bounds.name.as_str(), bounds.low, bounds.high), ("k", 40000.0, 80000.0));
        let cases = [
            ("k=40000", "expected NAME=LOW:HIGH"),
            ("k=1:2:3", "expected NAME=LOW:HIGH"),
            ("k", "expected NAME=LOW:HIGH"),
            ("k=2:1", "the range is reversed (LOW 2 > HIGH 1); write k=1:2"),
            ("k=3:3", "the range is empty (LOW = HIGH = 3)"),
            ("k=1:x", "\"x\" is not a number"),
            ("k=-inf:1", "-inf is not a finite number"),
        ];
        for (text, message) in cases {
            let error = parse_bounds(text).expect_err(text);
            assert!(error.contains(message), "{text}: expected {message:?} in {error:?}");
        }
    }

    #[test]
    fn the_grid_runs_every_combination_last_axis_innermost() {
        let grid = Grid::new(vec![axis("k=1:3:3"), axis("c=10,20")]).unwrap();
        assert_eq!(grid.len(), 6);
        let points: Vec<Vec<f64>> = (0..grid.len()).map(|i| grid.point(i)).collect();
        assert_eq!(
            points,
            [[1.0, 10.0], [1.0, 20.0], [2.0, 10.0], [2.0, 20.0], [3.0, 10.0], [3.0, 20.0]].map(Vec::from)
        );
    }

    #[test]
    fn a_grid_without_axes_with_a_twice_varied_parameter_or_too_large_is_refused() {
        assert!(Grid::new(vec![]).unwrap_err().contains("give at least one --vary"));
        let twice = Grid::new(vec![axis("k=1:2:2"), axis("c=1"), axis("k=3,4")]).unwrap_err();
        assert_eq!(twice, "k is varied twice (--vary k=1:2:2 and --vary k=3,4): give it one --vary");
        let huge = Grid::new(vec![axis("k=1:2:10000"), axis("c=1:2:10000")]).unwrap_err();
        assert!(huge.contains("10000 × 10000 runs, more than 10000000"), "{huge}");
        // 10^20 runs: more than a usize holds.
        let overflowing: Vec<Axis> = ["a", "b", "c", "d"].iter().map(|n| axis(&format!("{n}=1:2:100000"))).collect();
        assert!(Grid::new(overflowing).unwrap_err().contains("more than"));
    }
}
