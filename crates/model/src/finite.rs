//! Finite or said: what a row may carry, whatever a model computed.
//!
//! A model's output table says which outputs it promises ([`Output::finite`]): a plain `f64`
//! (or whole-number) field is promised finite on every `ok` row of a method that gives it; an
//! `Option` field may be empty. [`finite_or_said`] holds every row to that promise and to one
//! rule for every output: no row that is not failed carries an infinite value. A row that
//! breaks either becomes a failed row whose status names the outputs and their values, with
//! its infinite values emptied, so a table never holds `inf` in an output column and never
//! says `ok` beside an empty or non-finite promised result.
//!
//! Edge cases: a failed row is left as it is (its outputs are whatever the model managed); a
//! note (`no_equilibrium`) may leave promised outputs empty, as notes exist to say, but may
//! not carry an infinity either; an output that the row's method does not give is not
//! checked.

use crate::status::Status;
use crate::table::Output;

/// Checks one evaluated row (`outputs` in the columns' units, NaN for empty) against the output
/// table; `method` is the name of the row's method (`None` for a model without methods).
/// Returns the status to write: `status` itself, or a failure naming the outputs that break
/// the promise.
pub fn finite_or_said(
    table: &[Output],
    method: Option<&str>,
    outputs: &mut [f64],
    status: Status,
) -> Status {
    if matches!(status, Status::Failed(_)) {
        return status;
    }
    let ok = status == Status::Ok;
    let mut broken: Vec<String> = Vec::new();
    for (output, value) in table.iter().zip(outputs.iter_mut()) {
        if method.is_some_and(|m| !output.given_by(m)) {
            continue;
        }
        if value.is_infinite() {
            broken.push(format!("{} = {}", output.name, value));
            *value = f64::NAN;
        } else if value.is_nan() && ok && output.finite {
            broken.push(format!("{} empty", output.name));
        }
    }
    if broken.is_empty() {
        status
    } else {
        Status::Failed(format!("non-finite result: {}", broken.join(", ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::NONE;

    const fn output(name: &'static str, methods: &'static [&'static str], finite: bool) -> Output {
        Output {
            name,
            help: "",
            unit: NONE,
            methods,
            finite,
        }
    }

    const TABLE: &[Output] = &[
        output("a", &[], true),
        output("b", &[], false),
        output("c", &["fem"], true),
    ];

    #[test]
    fn promised_outputs_are_finite_on_ok_rows() {
        let mut row = [1.0, f64::NAN, 2.0];
        assert_eq!(
            finite_or_said(TABLE, Some("fem"), &mut row, Status::Ok),
            Status::Ok
        );
        let mut row = [f64::NAN, 1.0, 2.0];
        assert_eq!(
            finite_or_said(TABLE, Some("fem"), &mut row, Status::Ok),
            Status::Failed("non-finite result: a empty".to_string())
        );
        // A note may leave a promised output empty, but not infinite.
        let mut row = [f64::NAN, f64::NEG_INFINITY, 2.0];
        assert_eq!(
            finite_or_said(TABLE, None, &mut row, Status::Note("no_equilibrium")),
            Status::Failed("non-finite result: b = -inf".to_string())
        );
        assert!(row[1].is_nan(), "the infinity is emptied");
        let mut row = [f64::NAN, 0.0, 2.0];
        assert_eq!(
            finite_or_said(TABLE, None, &mut row, Status::Note("no_equilibrium")),
            Status::Note("no_equilibrium")
        );
    }

    #[test]
    fn other_methods_and_failures_are_not_checked() {
        // c belongs to fem: an analytic row leaves it empty.
        let mut row = [1.0, f64::NAN, f64::NAN];
        assert_eq!(
            finite_or_said(TABLE, Some("analytic"), &mut row, Status::Ok),
            Status::Ok
        );
        let mut row = [f64::INFINITY, f64::NAN, f64::INFINITY];
        let failed = Status::Failed("mesh".to_string());
        assert_eq!(
            finite_or_said(TABLE, Some("fem"), &mut row, failed.clone()),
            failed
        );
        let mut row = [f64::INFINITY, f64::NAN, f64::INFINITY];
        assert_eq!(
            finite_or_said(TABLE, Some("fem"), &mut row, Status::Ok),
            Status::Failed("non-finite result: a = inf, c = inf".to_string())
        );
    }
}
