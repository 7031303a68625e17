//! One cell of a small table, as the table writers of every format take it.

/// A field of a table row.
pub enum Field {
    /// A float, written shortest-round-trip (`inf`, `-inf` and `NaN` as such).
    Number(f64),
    /// Text, written as is (quoted if needed).
    Text(String),
    /// An empty field, for a value that does not apply.
    Empty,
}
