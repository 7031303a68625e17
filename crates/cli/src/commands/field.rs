//! `hevis field --source SPEC (--r-mm R --z-mm Z | --points FILE)`.

use super::{finite, rule};
use crate::args::FieldArgs;
use crate::output::{Field, Table};
use crate::spec::parse_body;
use crate::UsageError;
use anyhow::Result;
use hevis_magnetics::field::body_field;
use std::io::Write;

/// Prints `r_mm,z_mm,br_T,bz_T`, one row per point. Points on a source's edge circle, where the
/// field is infinite, are printed with `inf` and reported on stderr.
pub fn run(args: &FieldArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    let source = parse_body("--source", &args.source)?;
    let rule = rule(args.order)?;
    let points = match (&args.points, args.r_mm, args.z_mm) {
        (Some(path), _, _) => read_points(path)?,
        (None, Some(r), Some(z)) => vec![(finite("--r-mm", r)?, finite("--z-mm", z)?)],
        _ => return Err(UsageError::new("give --r-mm and --z-mm, or --points FILE").into()),
    };
    let mut table = Table::new(out, &["r_mm", "z_mm", "br_T", "bz_T"])?;
    for (r_mm, z_mm) in points {
        let (br, bz) = body_field(&source, r_mm * 1e-3, z_mm * 1e-3, &rule);
        if !(br.is_finite() && bz.is_finite()) {
            writeln!(err, "warning: the point r_mm={r_mm}, z_mm={z_mm} lies on an edge of the source, where the field is singular")?;
        }
        table.row(&[
            Field::Number(r_mm),
            Field::Number(z_mm),
            Field::Number(br),
            Field::Number(bz),
        ])?;
    }
    table.finish()?;
    Ok(())
}

/// Reads the `r_mm` and `z_mm` columns of a CSV file (other columns are ignored).
fn read_points(path: &std::path::Path) -> Result<Vec<(f64, f64)>, UsageError> {
    let shown = path.display();
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| UsageError(format!("--points {shown}: cannot read: {e}")))?;
    let headers = reader
        .headers()
        .map_err(|e| UsageError(format!("--points {shown}: cannot read the header: {e}")))?
        .clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| {
                UsageError(format!(
                    "--points {shown}: no column '{name}' in the header"
                ))
            })
    };
    let (ir, iz) = (column("r_mm")?, column("z_mm")?);
    let mut points = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record =
            record.map_err(|e| UsageError(format!("--points {shown}: line {line}: {e}")))?;
        let value = |idx: usize, name: &str| -> Result<f64, UsageError> {
            let text = record.get(idx).unwrap_or("").trim();
            let v: f64 = text.parse().map_err(|_| {
                UsageError(format!(
                    "--points {shown}: line {line}: {name}='{text}' is not a number"
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(UsageError(format!(
                    "--points {shown}: line {line}: {name}={text} is not finite"
                )))
            }
        };
        points.push((value(ir, "r_mm")?, value(iz, "z_mm")?));
    }
    Ok(points)
}
