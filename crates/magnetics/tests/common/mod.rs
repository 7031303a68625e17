//! Shared helpers of the tubular-damper tests: reading the reference CSVs under `tests/data`.
#![allow(dead_code)]

use std::collections::HashMap;

/// One CSV table: header names to column index, rows of raw fields.
pub struct Table {
    pub columns: HashMap<String, usize>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Read `tests/data/<name>` of the workspace (no quoting in these files).
    pub fn read(name: &str) -> Table {
        let path = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut lines = text.lines();
        let header = lines.next().expect("header row");
        let columns = header
            .split(',')
            .enumerate()
            .map(|(k, c)| (c.to_string(), k))
            .collect();
        let rows = lines
            .filter(|l| !l.is_empty())
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect();
        Table { columns, rows }
    }

    /// Field `column` of `row` as a float.
    pub fn f(&self, row: &[String], column: &str) -> f64 {
        let k = self.columns[column];
        row[k]
            .parse()
            .unwrap_or_else(|e| panic!("{column} = {:?}: {e}", row[k]))
    }

    /// Field `column` of `row` as text.
    pub fn s<'a>(&self, row: &'a [String], column: &str) -> &'a str {
        &row[self.columns[column]]
    }
}

/// Relative difference `|a - b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
