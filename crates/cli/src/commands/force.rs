//! `hevis force --lower SPEC --upper SPEC`.

use super::rule;
use crate::args::ForceArgs;
use crate::error::geometry;
use crate::output::{Field, Table};
use crate::spec::parse_body;
use anyhow::Result;
use std::io::Write;

/// Prints `force_N` and the z force on the upper body.
pub fn run(args: &ForceArgs, out: &mut impl Write) -> Result<()> {
    let lower = parse_body("--lower", &args.lower)?;
    let upper = parse_body("--upper", &args.upper)?;
    let rule = rule(args.order)?;
    let force = hevis_magnetics::force::axial_force(&lower, &upper, &rule)
        .map_err(|e| geometry("--lower and --upper", e))?;
    let mut table = Table::new(out, &["force_N"])?;
    table.row(&[Field::Number(force)])?;
    table.finish()?;
    Ok(())
}
