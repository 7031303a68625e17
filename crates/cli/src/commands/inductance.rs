//! `hevis inductance --coil SPEC [--coil SPEC ...]`: every coil's self-inductance and every
//! pair's mutual inductance and coupling coefficient, as CSV `i,j,inductance_H,coupling`
//! (`i = j` rows are self-inductances, coupling 1; pairs are listed once, `i < j`).

use crate::args::InductanceArgs;
use crate::error::geometry;
use crate::spec::parse_coil;
use anyhow::Result;
use hevis_magnetics::inductance::{coupling, mutual_inductance_with, self_inductance};
use hevis_sweep::sink::series::{Field, Table};
use std::io::Write;

/// Parses the coils, computes the matrix and prints it.
pub fn run(args: &InductanceArgs, out: &mut impl Write) -> Result<()> {
    let coils = args
        .coil
        .iter()
        .map(|spec| parse_coil("--coil", spec))
        .collect::<Result<Vec<_>, _>>()?;
    if args.order == 0 || args.order > hevis_magnetics::quadrature::MAX_ORDER {
        return Err(crate::UsageError(format!(
            "--order {}: must be between 1 and {}",
            args.order,
            hevis_magnetics::quadrature::MAX_ORDER
        ))
        .into());
    }
    let selfs = coils
        .iter()
        .enumerate()
        .map(|(i, c)| self_inductance(c).map_err(|e| geometry(&format!("--coil #{}", i + 1), e)))
        .collect::<Result<Vec<_>>>()?;
    let mut rows = Vec::new();
    for i in 0..coils.len() {
        rows.push((i, i, selfs[i], 1.0));
        for j in i + 1..coils.len() {
            let m = mutual_inductance_with(&coils[i], &coils[j], args.order)
                .map_err(|e| geometry("--coil", e))?;
            rows.push((i, j, m, coupling(m, selfs[i], selfs[j])));
        }
    }
    let mut table = Table::new(out, &["i", "j", "inductance_H", "coupling"])?;
    for (i, j, l, k) in rows {
        table.row(&[
            Field::Text(i.to_string()),
            Field::Text(j.to_string()),
            Field::Number(l),
            Field::Number(k),
        ])?;
    }
    table.finish()?;
    Ok(())
}
