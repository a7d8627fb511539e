//! sweep.csv: a header, then one line per run in the order of the grid.

use std::fmt::Write;

use iso2631::ComfortBands;

use crate::study::{Characteristics, CHARACTERISTICS};

/// Columns: `run` (the grid index), each varied parameter by name, the characteristics (see
/// [`CHARACTERISTICS`]), `comfort_band` (ISO 2631-1 Annex C's for a_w, in its words), then
/// `pareto`, 1 for a run on the front of the figure's trade-off. Every number in its shortest form
/// that reads back to the same f64 (`{:e}`): lossless, and the same runs give the same bytes.
pub fn render(parameters: &[&str], points: &[Vec<f64>], runs: &[Characteristics], on_front: &[bool]) -> Vec<u8> {
    let mut text = header(parameters);
    text.push_str(",comfort_band,pareto\n");
    for (index, ((point, run), &front)) in points.iter().zip(runs).zip(on_front).enumerate() {
        row(&mut text, index, point, run);
        let band = if run.aw_z().is_nan() { NOT_COMPUTED.into() } else { ComfortBands::describe(run.aw_z()) };
        writeln!(text, ",{band},{}", u8::from(front)).expect("writing to a String cannot fail");
    }
    text.into_bytes()
}

/// The comfort band of a run without ISO 2631-1's outputs.
const NOT_COMPUTED: &str = "not computed (comfort = false)";

/// The header up to the characteristics, without `comfort_band` and `pareto`: the shards' too
/// (crate::shard), whose rows are numbers alone.
pub fn header(parameters: &[&str]) -> String {
    let mut text = String::from("run");
    for name in parameters.iter().copied().chain(CHARACTERISTICS.iter().map(|c| c.column)) {
        text.push(',');
        text.push_str(name);
    }
    text
}

/// Run `index`'s line up to the characteristics, without `comfort_band`, `pareto` or the line's end;
/// a characteristic not computed (NaN) is an empty field.
pub fn row(text: &mut String, index: usize, point: &[f64], run: &Characteristics) {
    write!(text, "{index}").expect("writing to a String cannot fail");
    for value in point.iter().chain(&run.0) {
        if value.is_nan() {
            text.push(',');
        } else {
            write!(text, ",{value:e}").expect("writing to a String cannot fail");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_run_in_shortest_round_trip_form() {
        let runs = [
            Characteristics([6.5, 0.08, 0.06, 0.1, 0.09, 2.0, 0.55, 0.7, 1.5]),
            Characteristics([1.0, 2.0, 3.0, 4.0, 5.0, 0.1, 0.2, 0.25, 0.3]),
        ];
        let points = [vec![40000.0, 0.5], vec![45000.0, 1e-7]];
        let text = String::from_utf8(render(&["k", "d"], &points, &runs, &[true, false])).unwrap();
        // ISO 2631-1 Annex C: 0.55 m/s² is in 0.315–0.63 and in 0.5–1; 0.2 below 0.315.
        assert_eq!(
            text,
            "run,k,d,max_f1,max_f2l,max_f2r,max_f3,max_f4,rms_zv_ddot,aw_z_rms,aw_z_mtvv,vdv_z,comfort_band,pareto\n\
             0,4e4,5e-1,6.5e0,8e-2,6e-2,1e-1,9e-2,2e0,5.5e-1,7e-1,1.5e0,a little uncomfortable / fairly uncomfortable,1\n\
             1,4.5e4,1e-7,1e0,2e0,3e0,4e0,5e0,1e-1,2e-1,2.5e-1,3e-1,not uncomfortable,0\n"
        );
    }
}
