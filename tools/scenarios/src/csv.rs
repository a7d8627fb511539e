//! A run as CSV: a header of column names, then one line per communication point.

use std::fmt::Write;

use crate::simulate::Run;

/// Every number in its shortest form that reads back to the same f64 (`{:e}`): lossless, so that
/// what is recomputed from the file is what the report shows, and the same run gives the same bytes.
pub fn render(run: &Run) -> Vec<u8> {
    let mut text = run.columns.join(",");
    text.push('\n');
    for row in &run.rows {
        for (i, value) in row.iter().enumerate() {
            let separator = if i == 0 { "" } else { "," };
            write!(text, "{separator}{value:e}").expect("writing to a String cannot fail");
        }
        text.push('\n');
    }
    text.into_bytes()
}
