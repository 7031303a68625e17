//! The flags of `hevis simulate bump`'s car, turned into the suspension library's parameter
//! structs. Every bad value is a [`UsageError`] naming its flag.

use crate::args::WholeCar;
use crate::flags::Numbers;
use crate::UsageError;
use hevis_suspension::QuarterCar;

/// Requires a finite, strictly positive flag value.
pub(crate) fn positive(flag: &str, value: f64) -> Result<f64, UsageError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(UsageError(format!(
            "{flag} {value}: must be positive and finite"
        )))
    }
}

/// The whole car of a design, validated (including its stability).
pub(crate) fn design_car(car: &Numbers<WholeCar>) -> Result<QuarterCar, UsageError> {
    let (ks, cs, rc, kv) = (
        car.get("ks")?,
        car.get("cs")?,
        car.get("rc")?,
        car.get("kv")?,
    );
    let whole = QuarterCar {
        spring_stiffness: ks,
        hydraulic_damping: cs,
        coil_resistance: rc,
        machine_constant: kv,
        sprung_mass: car.get("ms")?,
        unsprung_mass: car.get("mu")?,
        tyre_stiffness: car.get("kt")?,
        load_ratio: car.get("rl_ratio")?,
        coil_time_constant: car.get("alpha")?,
        ..QuarterCar::default()
    };
    whole
        .validate()
        .map_err(|e| UsageError(format!("--ks {ks} --cs {cs} --rc {rc} --kv {kv}: {e}")))?;
    Ok(whole)
}

/// A library error on user-given parameters, as a usage error with some context.
pub(crate) fn usage(context: &str, err: impl std::fmt::Display) -> anyhow::Error {
    UsageError(format!("{context}: {err}")).into()
}
