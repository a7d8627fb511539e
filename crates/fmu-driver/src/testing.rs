//! For the tools' tests: a CSV they wrote, read back as numbers.

use std::path::Path;

/// A CSV as written: its header and its rows of numbers.
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let columns: Vec<String> = lines.next().expect("a header").split(',').map(String::from).collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|line| line.split(',').map(|v| v.parse().unwrap_or_else(|_| panic!("{v:?} in {line}"))).collect())
            .collect();
        assert!(rows.iter().all(|row: &Vec<f64>| row.len() == columns.len()), "{}: ragged rows", path.display());
        Self { columns, rows }
    }

    pub fn column(&self, name: &str) -> Vec<f64> {
        let index = self.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|row| row[index]).collect()
    }
}
