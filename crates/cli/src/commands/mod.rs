//! One module per command; each maps parsed flags onto library calls and writes a table.

pub mod columns;
pub mod fem;
pub mod field;
pub mod fit;
pub mod force;
pub mod inductance;
pub mod kernel;
pub mod optimize;
pub mod plot;
pub mod sensitivity;
pub mod simulate;
pub mod study;
pub mod suspension;
pub mod sweep;
pub mod tolerance;

/// The whole command tree: the derived commands, and `hevis sweep|optimize|sensitivity|tolerance
/// MODEL` for every model (for `--help`, completions and the man page).
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    crate::args::Cli::command()
        .subcommand(sweep::command())
        .subcommand(optimize::command())
        .subcommand(sensitivity::command())
        .subcommand(tolerance::command())
}

use crate::UsageError;

/// Rejects a non-finite flag value, naming the flag.
pub(crate) fn finite(flag: &str, value: f64) -> Result<f64, UsageError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UsageError(format!("{flag} {value} is not a finite number")))
    }
}

/// A Gauss-Legendre rule of the requested order, or a usage error naming `--order`.
pub(crate) fn rule(order: usize) -> Result<hevis_magnetics::quadrature::GaussLegendre, UsageError> {
    hevis_magnetics::quadrature::GaussLegendre::new(order)
        .map_err(|e| UsageError(format!("--order {order}: {e}")))
}
