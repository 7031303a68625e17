//! `hevis fit stack-force`: eqs 5.21-5.23 fitted to hevis's stack model.

use crate::args::StackForceArgs;
use crate::UsageError;
use anyhow::Result;
use hevis_dynamics::stack_force::{fit_stack, linspace};
use hevis_magnetics::quadrature::GaussLegendre;
use hevis_magnetics::stack::{
    StackGeometry, StackMaterials, StackPair, MAX_COIL_TOLERANCE, MIN_COIL_TOLERANCE,
};
use hevis_sweep::sink::series::{Field, Table};
use hevis_sweep::sink::AtomicFile;
use std::io::Write;

const MM: f64 = 1e-3;

/// Prints the coefficients (thesis units: z in mm) and the residual statistics; `-o` writes
/// `gap_mm,current_A,force_N,fitted_N,residual_N`. A hint on stderr gives the flags that pass
/// the fit to `hevis sweep isolator`.
pub fn stack_force(a: &StackForceArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    if !(a.gap_min_mm > 0.0 && a.gap_max_mm > a.gap_min_mm && a.gap_max_mm.is_finite()) {
        return Err(UsageError(format!(
            "--gap-min-mm {} --gap-max-mm {}: need 0 < min < max",
            a.gap_min_mm, a.gap_max_mm
        ))
        .into());
    }
    if a.gaps < 3 {
        return Err(UsageError(format!(
            "--gaps {}: eq 5.22 is quadratic in the gap, use at least 3",
            a.gaps
        ))
        .into());
    }
    if a.currents < 2 {
        return Err(UsageError(format!(
            "--currents {}: eq 5.21 is linear in the current, use at least 2",
            a.currents
        ))
        .into());
    }
    if !(a.current_max_a > 0.0 && a.current_max_a.is_finite()) {
        return Err(UsageError(format!(
            "--current-max-A {}: must be positive",
            a.current_max_a
        ))
        .into());
    }
    let rule = a
        .coil_order
        .map(|order| {
            GaussLegendre::new(order).map_err(|e| UsageError(format!("--coil-order {order}: {e}")))
        })
        .transpose()?;
    let geometry = StackGeometry {
        outer_radius: a.c_mm * MM,
        bore_ratio: a.d_over_c,
        magnet_ratio: a.b_over_a,
        height: a.e_mm * MM,
        iron_ratio: 0.0,
    };
    let materials = StackMaterials {
        remanence: a.brem_t,
        awg: a.awg,
        fill_factor: a.fill_factor,
        ..StackMaterials::default()
    };
    let tolerances = MIN_COIL_TOLERANCE..=MAX_COIL_TOLERANCE;
    if rule.is_none() && !tolerances.contains(&a.coil_tolerance) {
        return Err(UsageError(format!(
            "--coil-tolerance {}: must be in [{MIN_COIL_TOLERANCE}, {MAX_COIL_TOLERANCE}]",
            a.coil_tolerance
        ))
        .into());
    }
    let pair = match &rule {
        Some(rule) => StackPair::new(geometry, materials, rule),
        None => StackPair::with_tolerance(geometry, materials, a.coil_tolerance),
    }
    .map_err(|e| {
        UsageError(format!(
            "--b-over-a {} --d-over-c {} --e-mm {} --c-mm {} --brem-T {} --awg {} --fill-factor {}: {e}",
            a.b_over_a, a.d_over_c, a.e_mm, a.c_mm, a.brem_t, a.awg, a.fill_factor
        ))
    })?;
    let gaps: Vec<f64> = linspace(a.gap_min_mm * MM, a.gap_max_mm * MM, a.gaps);
    let currents = linspace(-a.current_max_a, a.current_max_a, a.currents);
    let fit = fit_stack(&pair, &gaps, &currents).map_err(|e| UsageError(e.to_string()))?;
    if let Some(path) = &a.output {
        if path.extension().and_then(|e| e.to_str()) != Some("csv") {
            return Err(UsageError(format!(
                "-o {}: the residual table is written as .csv",
                path.display()
            ))
            .into());
        }
        let mut file = AtomicFile::create(path)?;
        {
            let mut table = Table::new(
                file.file(),
                &["gap_mm", "current_A", "force_N", "fitted_N", "residual_N"],
            )?;
            for p in &fit.points {
                table.row(&[
                    Field::Number(p.gap / MM),
                    Field::Number(p.current),
                    Field::Number(p.force),
                    Field::Number(p.fitted),
                    Field::Number(p.residual()),
                ])?;
            }
            table.finish()?;
        }
        file.commit()?;
    }
    let [ca, cb, cc, cd, ce] = fit.fit.thesis_units();
    let mut table = Table::new(
        out,
        &[
            "a_N_per_mm2",
            "b_N_per_mm",
            "c_N",
            "d_N_per_A_mm",
            "e_N_per_A",
            "rms_residual_N",
            "max_abs_residual_N",
            "max_relative_residual",
            "r_squared",
            "points",
        ],
    )?;
    table.row(&[
        Field::Number(ca),
        Field::Number(cb),
        Field::Number(cc),
        Field::Number(cd),
        Field::Number(ce),
        Field::Number(fit.rms_residual()),
        Field::Number(fit.max_abs_residual()),
        Field::Number(fit.max_relative_residual()),
        Field::Number(fit.r_squared()),
        Field::Number(fit.points.len() as f64),
    ])?;
    table.finish()?;
    writeln!(
        err,
        "to use this fit: hevis sweep isolator --fit-a-N-per-mm2 {ca} --fit-b-N-per-mm {cb} --fit-c-N {cc} --fit-d-N-per-A-mm {cd} --fit-e-N-per-A {ce}"
    )?;
    Ok(())
}
