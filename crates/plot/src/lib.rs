//! hevis-plot: the views a designer looks at, drawn from hevis's own tables.
//!
//! A [`Table`] read from a CSV, Parquet or MCAP file written by hevis ([`Table::read`], by the
//! file's extension) is drawn by [`render`] following a
//! [`PlotSpec`]: line plots (one line per `group` value, log axes), heat maps of grid sweeps
//! (cells from the grid, a colour bar, contour lines, the best cell marked), scatter plots of
//! sampled designs and fronts of `optimize` files (dominated rows, `rank > 0`, drawn faint).
//! Axis labels come from the column names with their units ([`axis_label`]). Output is SVG or
//! PNG, by the file's extension ([`write_plot`], written to a temporary file and renamed); the
//! font (DejaVu Sans) is built into the library, so rendering needs nothing installed.
#![deny(missing_docs)]

mod draw;
mod grid;
mod read;
mod table;

pub use draw::{render, write_plot, Format, Image};
pub use grid::{contour_segments, Grid};
pub use read::Source;
pub use table::{axis_label, format_value, parse_number, Column, Table};

/// Errors of reading, slicing and drawing a table.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read or parsed.
    #[error("{0}")]
    Read(String),
    /// A column named on the command line is not in the table.
    #[error("no column '{column}' in the table (columns: {present})")]
    MissingColumn {
        /// The column asked for.
        column: String,
        /// The columns present, comma-separated.
        present: String,
    },
    /// A column that must hold numbers holds text.
    #[error("column '{column}' is not numeric (it holds '{value}')")]
    NotNumeric {
        /// The column.
        column: String,
        /// Its first cell that is not a number.
        value: String,
    },
    /// A `--where` slice left no row.
    #[error("--where {column}={value} leaves no rows ({column} holds {present})")]
    EmptySlice {
        /// The column sliced.
        column: String,
        /// The value asked for.
        value: String,
        /// The values present.
        present: String,
    },
    /// Several rows share one point of the plot: other inputs vary and must be held.
    #[error("ambiguous slice: several rows share one {what}; hold the other inputs with --where ({varying})")]
    Ambiguous {
        /// What is shared (e.g. "(b_over_a, d_over_c)").
        what: String,
        /// The varying columns with their values.
        varying: String,
    },
    /// A flag's value is out of place (a bad `--contour`, `--highlight`, size or extension).
    #[error("{0}")]
    Usage(String),
    /// Nothing to plot: no finite value on an axis.
    #[error("nothing to plot: {0}")]
    Empty(String),
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Render(String),
    /// The output file could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The output path.
        path: String,
        /// The reason.
        message: String,
    },
}

/// Which view to draw; [`Kind::Auto`] picks it from the columns (see [`PlotSpec::kind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kind {
    /// Heat map when `color` is set and the rows fill a grid, a front when the table has a
    /// `rank` column, a scatter otherwise; without `color`, a front for `optimize` files
    /// (a `rank` column, one `y`) and a line plot otherwise.
    #[default]
    Auto,
    /// Lines of `y` over `x`, sorted by `x`; rows sharing an `x` are an ambiguous slice.
    Line,
    /// Lines through the rows in file order (force loops, time series): `x` may repeat.
    Path,
    /// Cells of a grid sweep coloured by `color`.
    Heatmap,
    /// Points, coloured by `color` when it is set.
    Scatter,
    /// Points of an `optimize` file, dominated rows (`rank > 0`) faint.
    Front,
}

/// Which cell of a heat map is the best one, marked on the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Best {
    /// The largest colour value (force variation, power).
    #[default]
    Max,
    /// The smallest colour value (loss, mass).
    Min,
    /// No mark.
    None,
}

/// What to draw. Defaults: 800 x 600 pixels at 100 dpi, automatic kind, best cell = maximum.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// The view; automatic by default.
    pub kind: Kind,
    /// Horizontal axis column.
    pub x: String,
    /// Vertical axis columns (one line each on a line plot; the first elsewhere).
    pub y: Vec<String>,
    /// Colour column (heat map, scatter, front).
    pub color: Option<String>,
    /// One line per value of this column (line plots).
    pub group: Option<String>,
    /// Logarithmic horizontal axis.
    pub logx: bool,
    /// Logarithmic vertical axis.
    pub logy: bool,
    /// Contour lines `(column, level)` on a heat map.
    pub contours: Vec<(String, f64)>,
    /// `--where` slices `(column, value)`, applied in order.
    pub wheres: Vec<(String, String)>,
    /// Rows (0 = first data row of the file) to mark on a scatter or front.
    pub highlight: Vec<usize>,
    /// Which heat-map cell to mark as the best.
    pub best: Best,
    /// Title; the table's own title when `None`.
    pub title: Option<String>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Dots per inch: text and lines scale with `dpi / 100`.
    pub dpi: f64,
}

impl Default for PlotSpec {
    fn default() -> Self {
        PlotSpec {
            kind: Kind::Auto,
            x: String::new(),
            y: Vec::new(),
            color: None,
            group: None,
            logx: false,
            logy: false,
            contours: Vec::new(),
            wheres: Vec::new(),
            highlight: Vec::new(),
            best: Best::Max,
            title: None,
            width: 800,
            height: 600,
            dpi: 100.0,
        }
    }
}
