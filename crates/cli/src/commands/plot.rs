//! `hevis plot FILE`: the flags mapped onto a `hevis_plot::PlotSpec`, the table (CSV, Parquet or MCAP, by
//! extension) read and drawn.

use crate::args::{PlotArgs, PlotBest, PlotKind};
use crate::UsageError;
use hevis_plot::{Best, Error, Kind, PlotSpec, Table};
use std::io::Write;

fn pair(flag: &str, s: &str) -> Result<(String, String), UsageError> {
    match s.split_once('=') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok((c.to_string(), v.to_string())),
        _ => Err(UsageError(format!("{flag} {s}: expected COL=VALUE"))),
    }
}

/// Everything but a failure to write or draw is the user's to fix (exit status 2).
fn classify(e: Error) -> anyhow::Error {
    match e {
        Error::Write { .. } | Error::Render(_) => anyhow::Error::new(e),
        e => UsageError(e.to_string()).into(),
    }
}

/// Runs `hevis plot`; a line on `err` names the picture written.
pub fn run(a: &PlotArgs, err: &mut impl Write) -> anyhow::Result<()> {
    let wheres = a
        .wheres
        .iter()
        .map(|s| pair("--where", s))
        .collect::<Result<Vec<_>, _>>()?;
    let contours = a
        .contour
        .iter()
        .map(|s| {
            let (c, v) = pair("--contour", s)?;
            match hevis_plot::parse_number(&v) {
                Some(x) if x.is_finite() => Ok((c, x)),
                _ => Err(UsageError(format!("--contour {s}: '{v}' is not a number"))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let spec = PlotSpec {
        kind: match a.kind {
            PlotKind::Auto => Kind::Auto,
            PlotKind::Line => Kind::Line,
            PlotKind::Path => Kind::Path,
            PlotKind::Heatmap => Kind::Heatmap,
            PlotKind::Scatter => Kind::Scatter,
            PlotKind::Front => Kind::Front,
        },
        x: a.x.clone(),
        y: a.y.clone(),
        color: a.color.clone(),
        group: a.group.clone(),
        logx: a.logx,
        logy: a.logy,
        contours,
        wheres,
        highlight: a.highlight.clone(),
        best: match a.best {
            PlotBest::Max => Best::Max,
            PlotBest::Min => Best::Min,
            PlotBest::None => Best::None,
        },
        title: a.title.clone(),
        width: a.width,
        height: a.height,
        dpi: a.dpi,
    };
    // The format is checked before the table is read: a wrong extension costs nothing.
    hevis_plot::Format::from_path(&a.output).map_err(classify)?;
    let table = Table::read(&a.file).map_err(classify)?;
    hevis_plot::write_plot(&table, &spec, &a.output).map_err(classify)?;
    writeln!(err, "wrote {}", a.output.display())?;
    Ok(())
}
