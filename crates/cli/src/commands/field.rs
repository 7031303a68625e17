//! `hevis field --source SPEC (--r-mm R --z-mm Z | --points FILE)`.

use super::fem::{check_analytic, regions, solve, study};
use super::{finite, rule};
use crate::args::{FieldArgs, FieldModel};
use crate::spec::parse_body;
use crate::UsageError;
use anyhow::Result;
use hevis_magnetics::field::body_field;
use hevis_sweep::sink::series::{Field, Table};
use std::io::Write;

/// Prints `r_mm,z_mm,br_T,bz_T`, one row per point. Points on a source's edge circle, where the
/// field is infinite, are printed with `inf` and reported on stderr.
///
/// With `--model fem` the field of the source and every `--body` together (iron included), by
/// finite elements, recovered from the potential at each point (see
/// [`hevis_magnetics::fem::FemModel::field_recovered`]); points outside the domain are refused.
pub fn run(args: &FieldArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    let points = match (&args.points, args.r_mm, args.z_mm) {
        (Some(path), _, _) => read_points(path)?,
        (None, Some(r), Some(z)) => vec![(finite("--r-mm", r)?, finite("--z-mm", z)?)],
        _ => return Err(UsageError::new("give --r-mm and --z-mm, or --points FILE").into()),
    };
    if args.fem.model == FieldModel::Fem {
        return run_fem(args, &points, out);
    }
    check_analytic(&args.fem)?;
    let source = parse_body("--source", &args.source)?;
    let rule = rule(args.order)?;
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

fn run_fem(args: &FieldArgs, points: &[(f64, f64)], out: &mut impl Write) -> Result<()> {
    let regions = regions(&[("--source", &args.source, "source")], &args.fem)?;
    let (problem, options) = study(regions, &args.fem)?;
    let solved = solve(problem, &options)?;
    let domain = solved.domain();
    for &(r_mm, z_mm) in points {
        let (r, z) = (r_mm * 1e-3, z_mm * 1e-3);
        if r < 0.0 || r > domain.r_max || z < domain.z_min || z > domain.z_max {
            return Err(UsageError(format!(
                "the point r_mm={r_mm}, z_mm={z_mm} lies outside the domain (r 0..{} mm, z {}..{} mm)",
                domain.r_max * 1e3,
                domain.z_min * 1e3,
                domain.z_max * 1e3
            ))
            .into());
        }
    }
    let mut table = Table::new(out, &["r_mm", "z_mm", "br_T", "bz_T"])?;
    for &(r_mm, z_mm) in points {
        let b = solved.field(r_mm * 1e-3, z_mm * 1e-3);
        table.row(&[
            Field::Number(r_mm),
            Field::Number(z_mm),
            Field::Number(b[0]),
            Field::Number(b[1]),
        ])?;
    }
    table.finish()?;
    Ok(())
}

/// Reads the `r_mm` and `z_mm` columns of a CSV file (other columns are ignored).
fn read_points(path: &std::path::Path) -> Result<Vec<(f64, f64)>, UsageError> {
    let shown = path.display();
    let file = std::fs::File::open(path)
        .map_err(|e| UsageError(format!("--points {shown}: cannot read: {e}")))?;
    parse_points(&shown.to_string(), file)
}

/// The `r_mm` and `z_mm` columns of a CSV table read from `input` (named `shown` in messages),
/// every value a finite number; other columns are ignored.
pub fn parse_points(shown: &str, input: impl std::io::Read) -> Result<Vec<(f64, f64)>, UsageError> {
    let mut reader = csv::Reader::from_reader(input);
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
