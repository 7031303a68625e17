//! hevis's tables read into typed columns, sliced with `--where`, and their column names turned
//! into axis labels with units.

use crate::Error;
use std::path::Path;

/// One column of a table: numbers when every cell parses as one (an empty cell is NaN), else text.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Every cell a number (`inf`, `nan` and empty cells included).
    Numeric(Vec<f64>),
    /// At least one cell is not a number.
    Text(Vec<String>),
}

impl Column {
    /// Number of cells.
    pub fn len(&self) -> usize {
        match self {
            Column::Numeric(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// Whether the column has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `row` as it would be written.
    pub fn cell(&self, row: usize) -> String {
        match self {
            Column::Numeric(v) => format_value(v[row]),
            Column::Text(v) => v[row].clone(),
        }
    }

    fn take(&self, rows: &[usize]) -> Column {
        match self {
            Column::Numeric(v) => Column::Numeric(rows.iter().map(|&r| v[r]).collect()),
            Column::Text(v) => Column::Text(rows.iter().map(|&r| v[r].clone()).collect()),
        }
    }
}

/// A table of named columns of equal length, with each row's index in the file it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
    rows: Vec<usize>,
    /// A title from the file's metadata, when the file carries one.
    pub title: Option<String>,
}

impl Table {
    /// A table from named columns; every column must have the same length.
    pub fn new(names: Vec<String>, columns: Vec<Column>) -> Result<Table, Error> {
        let n = columns.first().map_or(0, Column::len);
        if names.len() != columns.len() || columns.iter().any(|c| c.len() != n) {
            return Err(Error::Read(
                "columns of unequal length or names not matching the columns".into(),
            ));
        }
        Ok(Table {
            names,
            columns,
            rows: (0..n).collect(),
            title: None,
        })
    }

    /// Read a CSV file written by hevis (a header line, then one row per design).
    pub fn read_csv(path: &Path) -> Result<Table, Error> {
        let file = std::fs::File::open(path)
            .map_err(|e| Error::Read(format!("cannot read {}: {e}", path.display())))?;
        let bad = |e: csv::Error| Error::Read(format!("{}: {e}", path.display()));
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(file);
        let names: Vec<String> = reader
            .headers()
            .map_err(bad)?
            .iter()
            .map(str::to_string)
            .collect();
        if names.is_empty() || names.iter().all(String::is_empty) {
            return Err(Error::Read(format!("{}: no header line", path.display())));
        }
        let mut cells: Vec<Vec<String>> = vec![Vec::new(); names.len()];
        let mut record = csv::StringRecord::new();
        while reader.read_record(&mut record).map_err(bad)? {
            for (col, cell) in cells.iter_mut().zip(record.iter()) {
                col.push(cell.to_string());
            }
        }
        let columns = cells.into_iter().map(typed).collect();
        Table::new(names, columns)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Column names in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Index in the original file (0 = first data row) of each row.
    pub fn source_rows(&self) -> &[usize] {
        &self.rows
    }

    /// The column called `name`; an error lists the columns present.
    pub fn column(&self, name: &str) -> Result<&Column, Error> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => Err(Error::MissingColumn {
                column: name.to_string(),
                present: self.names.join(","),
            }),
        }
    }

    /// The numeric column called `name`; a text column is an error naming its first non-number.
    pub fn numeric(&self, name: &str) -> Result<&[f64], Error> {
        match self.column(name)? {
            Column::Numeric(v) => Ok(v),
            Column::Text(v) => Err(Error::NotNumeric {
                column: name.to_string(),
                value: v
                    .iter()
                    .find(|s| parse_number(s).is_none())
                    .cloned()
                    .unwrap_or_default(),
            }),
        }
    }

    /// The rows whose column `name` equals `value` (numbers within a relative 1e-9).
    /// No row left is an error listing the values present.
    pub fn slice(&self, name: &str, value: &str) -> Result<Table, Error> {
        let col = self.column(name)?;
        let keep: Vec<usize> = match (col, parse_number(value)) {
            (Column::Numeric(v), Some(x)) => (0..v.len()).filter(|&r| close(v[r], x)).collect(),
            (Column::Numeric(_), None) => Vec::new(),
            (Column::Text(v), _) => (0..v.len()).filter(|&r| v[r] == value).collect(),
        };
        if keep.is_empty() {
            return Err(Error::EmptySlice {
                column: name.to_string(),
                value: value.to_string(),
                present: self.distinct(name)?.join(", "),
            });
        }
        Ok(Table {
            names: self.names.clone(),
            columns: self.columns.iter().map(|c| c.take(&keep)).collect(),
            rows: keep.iter().map(|&r| self.rows[r]).collect(),
            title: self.title.clone(),
        })
    }

    /// The distinct values of column `name` in order of first appearance, as written.
    pub fn distinct(&self, name: &str) -> Result<Vec<String>, Error> {
        let col = self.column(name)?;
        let mut seen: Vec<String> = Vec::new();
        for r in 0..col.len() {
            let c = col.cell(r);
            if !seen.contains(&c) {
                seen.push(c);
            }
        }
        Ok(seen)
    }

    /// Columns other than `except` holding more than one value, each with its values: what a
    /// `--where` must hold to make an ambiguous slice single-valued.
    pub fn varying(&self, except: &[&str]) -> Vec<(String, Vec<String>)> {
        self.names
            .iter()
            .filter(|n| !except.contains(&n.as_str()))
            .filter_map(|n| {
                let d = self.distinct(n).ok()?;
                (d.len() > 1).then(|| (n.clone(), d))
            })
            .collect()
    }
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// A cell as a number: empty is NaN; `inf`, `-inf`, `nan` parse.
pub fn parse_number(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() || t == "null" {
        return Some(f64::NAN);
    }
    t.parse::<f64>().ok()
}

fn typed(cells: Vec<String>) -> Column {
    let nums: Option<Vec<f64>> = cells.iter().map(|s| parse_number(s)).collect();
    match nums {
        Some(v) if cells.iter().any(|s| !s.trim().is_empty()) || cells.is_empty() => {
            Column::Numeric(v)
        }
        // A column of only empty cells is text (nothing to plot), not NaNs.
        _ => Column::Text(cells),
    }
}

/// A number as the plots write it: four significant digits, exponent outside 1e-3..1e5.
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.3e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

const UNITS: &[(&str, &str)] = &[
    ("N", "N"),
    ("mm", "mm"),
    ("m", "m"),
    ("cm", "cm"),
    ("km", "km"),
    ("kg", "kg"),
    ("g", "g"),
    ("A", "A"),
    ("A2", "A²"),
    ("W", "W"),
    ("T", "T"),
    ("Hz", "Hz"),
    ("hz", "Hz"),
    ("s", "s"),
    ("ms", "ms"),
    ("V", "V"),
    ("ohm", "Ω"),
    ("H", "H"),
    ("J", "J"),
    ("Pa", "Pa"),
    ("kPa", "kPa"),
    ("psi", "psi"),
    ("l", "l"),
    ("rad", "rad"),
    ("deg", "deg"),
    ("pct", "%"),
    ("mm2", "mm²"),
    ("cm2", "cm²"),
    ("m2", "m²"),
    ("m3", "m³"),
    ("K", "K"),
    ("S", "S"),
];

fn unit(t: &str) -> Option<&'static str> {
    UNITS.iter().find(|(k, _)| *k == t).map(|(_, v)| *v)
}

/// Parse `tokens` as a unit: `U+ (per U+)?`; `None` when they are not one.
fn parse_unit(tokens: &[&str]) -> Option<String> {
    let split = tokens.iter().position(|t| *t == "per");
    let (num, den) = match split {
        Some(p) => (&tokens[..p], Some(&tokens[p + 1..])),
        None => (tokens, None),
    };
    let run = |ts: &[&str]| -> Option<Vec<&'static str>> {
        if ts.is_empty() {
            return None;
        }
        ts.iter().map(|t| unit(t)).collect()
    };
    let n = run(num)?.join(" ");
    match den {
        None => Some(n),
        Some(d) => {
            let d = run(d)?;
            if d.len() == 1 {
                Some(format!("{n}/{}", d[0]))
            } else {
                Some(format!("{n}/({})", d.join(" ")))
            }
        }
    }
}

/// An axis label from a column name: words from the underscores, `x_over_y` as `x/y`, and the
/// trailing unit in brackets (`force_variation_N` is "force variation (N)", `k1_N_per_A` is
/// "k1 (N/A)", `force_variation_per_kg_N_per_kg` is "force variation per kg (N/kg)").
pub fn axis_label(name: &str) -> String {
    let tokens: Vec<&str> = name.split('_').collect();
    let mut unit_at = None;
    for i in 1..tokens.len() {
        if tokens[i] == "per" || tokens[i - 1] == "per" || tokens[i - 1] == "over" {
            continue;
        }
        if let Some(u) = parse_unit(&tokens[i..]) {
            unit_at = Some((i, u));
            break;
        }
    }
    let (words, unit) = match unit_at {
        Some((i, u)) => (&tokens[..i], Some(u)),
        None => (&tokens[..], None),
    };
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < words.len() {
        if words[i] == "over" && i > 0 && i + 1 < words.len() {
            let prev = out.pop().unwrap_or_default();
            out.push(format!("{prev}/{}", words[i + 1]));
            i += 2;
        } else {
            out.push(words[i].to_string());
            i += 1;
        }
    }
    let text = out.join(" ");
    match unit {
        Some(u) => format!("{text} ({u})"),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_carry_units() {
        assert_eq!(axis_label("force_variation_N"), "force variation (N)");
        assert_eq!(axis_label("k1_N_per_A"), "k1 (N/A)");
        assert_eq!(axis_label("k2_N_per_A2"), "k2 (N/A²)");
        assert_eq!(
            axis_label("force_variation_per_kg_N_per_kg"),
            "force variation per kg (N/kg)"
        );
        assert_eq!(axis_label("ce_N_s_per_m"), "ce (N s/m)");
        assert_eq!(axis_label("b_over_a"), "b/a");
        assert_eq!(axis_label("e_mm"), "e (mm)");
        assert_eq!(axis_label("freq_hz"), "freq (Hz)");
        assert_eq!(axis_label("reduction_pct"), "reduction (%)");
        assert_eq!(axis_label("ride_comfort"), "ride comfort");
        assert_eq!(
            axis_label("heat_transfer_W_per_m2_K"),
            "heat transfer (W/(m² K))"
        );
        assert_eq!(axis_label("coil_resistance_ohm"), "coil resistance (Ω)");
    }

    #[test]
    fn values_formatted_to_four_digits() {
        assert_eq!(format_value(749.4312), "749.4");
        assert_eq!(format_value(0.5), "0.5");
        assert_eq!(format_value(1.5e6), "1.5e6");
        assert_eq!(format_value(-2.0), "-2");
    }
}
