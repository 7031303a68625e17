//! Parameter specs: what one flag of a sweep says about its input.
//!
//! ```text
//! 0.6            a constant
//! lin:A:B:N      N values from A to B inclusive, evenly spaced (N = 1 gives A)
//! log:A:B:N      N values from A to B inclusive, evenly spaced in log (A, B > 0)
//! list:A,B,C     the values given, in order
//! ```
//!
//! An input whose domain admits infinity (a band's open upper edge) also takes `inf` as a
//! constant or list value, never as a range's end.
//!
//! Choice inputs take a name or `list:name1,name2`. Under a sampled design (`--sample`) a range's
//! `A..B` is the interval the sampler draws from and `N` is ignored.

use crate::error::SweepError;
use hevis_model::{format_float, Input, InputKind};

/// A parsed spec.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamSpec {
    /// One value.
    Constant(f64),
    /// `lin:A:B:N`.
    Linear {
        /// First value.
        start: f64,
        /// Last value.
        end: f64,
        /// Number of values.
        count: usize,
    },
    /// `log:A:B:N`.
    Log {
        /// First value (positive).
        start: f64,
        /// Last value (positive).
        end: f64,
        /// Number of values.
        count: usize,
    },
    /// `list:...`: explicit values (choice inputs store indices).
    List(Vec<f64>),
}

impl ParamSpec {
    /// Parses `text` for `input`, naming the flag in any error.
    pub fn parse(input: &Input, text: &str) -> Result<ParamSpec, SweepError> {
        let bad = |why: String| SweepError::Spec {
            flag: input.flag(),
            text: text.to_string(),
            why,
        };
        let text = text.trim();
        if let InputKind::Choice(names) = input.kind {
            let index_of = |name: &str| {
                names
                    .iter()
                    .position(|n| *n == name)
                    .map(|i| i as f64)
                    .ok_or_else(|| {
                        bad(format!(
                            "unknown value '{name}' (expected one of {})",
                            names.join(", ")
                        ))
                    })
            };
            return match text.strip_prefix("list:") {
                Some(rest) => {
                    let values: Result<Vec<f64>, SweepError> =
                        rest.split(',').map(|s| index_of(s.trim())).collect();
                    let values = values?;
                    if values.is_empty() {
                        return Err(bad("empty list".into()));
                    }
                    Ok(ParamSpec::List(values))
                }
                None => Ok(ParamSpec::Constant(index_of(text)?)),
            };
        }
        // `inf` is a value only where the domain admits it, and never the end of a range.
        let admits_infinity = matches!(input.kind, InputKind::Number(d) if d.admits_infinity());
        let parse_number = |s: &str, what: &str, infinity: bool| -> Result<f64, SweepError> {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| bad(format!("{what} '{s}' is not a number")))?;
            if v.is_finite() || (infinity && v == f64::INFINITY) {
                Ok(v)
            } else if admits_infinity && v == f64::INFINITY {
                Err(bad(format!("{what} {s}: a range needs finite ends")))
            } else {
                Err(bad(format!("{what} {s} is not finite")))
            }
        };
        let number = |s: &str, what: &str| parse_number(s, what, false);
        let value = |s: &str, what: &str| parse_number(s, what, admits_infinity);
        let count = |s: &str| -> Result<usize, SweepError> {
            let n: i64 = s
                .trim()
                .parse()
                .map_err(|_| bad(format!("N '{s}' is not a whole number")))?;
            if n < 1 {
                return Err(bad(format!("N = {n} must be at least 1")));
            }
            if n > 100_000_000 {
                return Err(bad(format!(
                    "N = {n} is above the limit of 100000000 values per input"
                )));
            }
            usize::try_from(n).map_err(|_| bad(format!("N = {n} is too large")))
        };
        let spec = if let Some(rest) = text.strip_prefix("lin:") {
            let parts: Vec<&str> = rest.split(':').collect();
            if parts.len() != 3 {
                return Err(bad("expected lin:A:B:N".into()));
            }
            ParamSpec::Linear {
                start: number(parts[0], "A")?,
                end: number(parts[1], "B")?,
                count: count(parts[2])?,
            }
        } else if let Some(rest) = text.strip_prefix("log:") {
            let parts: Vec<&str> = rest.split(':').collect();
            if parts.len() != 3 {
                return Err(bad("expected log:A:B:N".into()));
            }
            let (start, end) = (number(parts[0], "A")?, number(parts[1], "B")?);
            if start <= 0.0 || end <= 0.0 {
                return Err(bad("log ranges need A > 0 and B > 0".into()));
            }
            ParamSpec::Log {
                start,
                end,
                count: count(parts[2])?,
            }
        } else if let Some(rest) = text.strip_prefix("list:") {
            let values: Result<Vec<f64>, SweepError> =
                rest.split(',').map(|s| value(s, "value")).collect();
            ParamSpec::List(values?)
        } else if text.contains(':') {
            return Err(bad(
                "expected a number, lin:A:B:N, log:A:B:N or list:A,B,C".into()
            ));
        } else {
            ParamSpec::Constant(value(text, "value")?)
        };
        if let InputKind::Number(domain) = input.kind {
            for value in spec.extremes() {
                if !domain.contains(value) {
                    return Err(bad(format!(
                        "{} is out of range: {} must be {}",
                        hevis_model::format_message(value),
                        input.name,
                        domain.describe()
                    )));
                }
            }
            if let ParamSpec::List(values) = &spec {
                for &value in values {
                    if !domain.contains(value) {
                        return Err(bad(format!(
                            "{} is out of range: {} must be {}",
                            hevis_model::format_message(value),
                            input.name,
                            domain.describe()
                        )));
                    }
                }
            }
        }
        Ok(spec)
    }

    /// Number of values in a factorial design.
    pub fn count(&self) -> usize {
        match self {
            ParamSpec::Constant(_) => 1,
            ParamSpec::Linear { count, .. } | ParamSpec::Log { count, .. } => *count,
            ParamSpec::List(values) => values.len(),
        }
    }

    /// Whether the spec names more than one value.
    pub fn is_swept(&self) -> bool {
        self.count() > 1
    }

    /// The `i`-th value, `i < count()`. Ends are exact (`lin:A:B:N` gives exactly `A` and `B`),
    /// and grid values are snapped to 15 significant digits, so `lin:0.05:0.9:18` holds `0.4`
    /// rather than `0.39999999999999997`: a table can then be filtered on the values its user
    /// typed.
    pub fn value(&self, i: usize) -> f64 {
        match self {
            ParamSpec::Constant(v) => *v,
            ParamSpec::Linear { start, end, count } => snap(interpolate(*start, *end, i, *count)),
            ParamSpec::Log { start, end, count } => {
                if i + 1 == *count {
                    *end
                } else if i == 0 {
                    *start
                } else {
                    snap(interpolate(start.ln(), end.ln(), i, *count).exp())
                }
            }
            ParamSpec::List(values) => values[i],
        }
    }

    /// The interval a sampler draws from: `[min, max]` of the values the spec names.
    pub fn range(&self) -> (f64, f64) {
        let [a, b] = self.extremes();
        (a.min(b), a.max(b))
    }

    /// The first and last value named (for lists, the smallest and largest).
    fn extremes(&self) -> [f64; 2] {
        match self {
            ParamSpec::Constant(v) => [*v, *v],
            ParamSpec::Linear { start, end, .. } | ParamSpec::Log { start, end, .. } => {
                [*start, *end]
            }
            ParamSpec::List(values) => {
                let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                [lo, hi]
            }
        }
    }

    /// The canonical text of the spec (shortest round-trip numbers; choices by name).
    pub fn canonical(&self, input: &Input) -> String {
        let num = format_float;
        let name = |v: f64| match input.kind {
            InputKind::Choice(names) => names[v as usize].to_string(),
            InputKind::Number(_) => num(v),
        };
        match self {
            ParamSpec::Constant(v) => name(*v),
            ParamSpec::Linear { start, end, count } => {
                format!("lin:{}:{}:{count}", num(*start), num(*end))
            }
            ParamSpec::Log { start, end, count } => {
                format!("log:{}:{}:{count}", num(*start), num(*end))
            }
            ParamSpec::List(values) => {
                format!(
                    "list:{}",
                    values
                        .iter()
                        .map(|&v| name(v))
                        .collect::<Vec<_>>()
                        .join(",")
                )
            }
        }
    }
}

/// The double nearest to `x` rounded to 15 significant digits (the digits a double always
/// holds), removing interpolation noise in the last bits.
fn snap(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// `start + (end - start) i / (count - 1)`, exact at both ends.
fn interpolate(start: f64, end: f64, i: usize, count: usize) -> f64 {
    if count <= 1 || i == 0 {
        return start;
    }
    if i + 1 == count {
        return end;
    }
    let t = i as f64 / (count - 1) as f64;
    start + (end - start) * t
}

#[cfg(test)]
mod tests {
    use super::*;
    use hevis_model::Domain;

    const RATIO: Input = Input::number("b_over_a", "0.6", Domain::OPEN_UNIT);
    const CHOICE: Input = Input::choice("connection", "standard", &["standard", "star", "delta"]);

    #[test]
    fn parses_every_form() {
        assert_eq!(
            ParamSpec::parse(&RATIO, "0.6").unwrap(),
            ParamSpec::Constant(0.6)
        );
        let lin = ParamSpec::parse(&RATIO, "lin:0.1:0.9:5").unwrap();
        assert_eq!((lin.count(), lin.value(0), lin.value(4)), (5, 0.1, 0.9));
        assert!((lin.value(2) - 0.5).abs() < 1e-16);
        let log = ParamSpec::parse(&RATIO, "log:0.01:0.1:3").unwrap();
        assert!(
            (log.value(1) - 0.1f64.sqrt() * 0.1f64.sqrt() * 0.316_227_766_016_837_94).abs() < 1e-12
                || (log.value(1) - 0.031_622_776_601_683_79).abs() < 1e-15
        );
        assert_eq!(log.value(2), 0.1);
        assert_eq!(
            ParamSpec::parse(&RATIO, "list:0.2,0.4").unwrap(),
            ParamSpec::List(vec![0.2, 0.4])
        );
        assert_eq!(
            ParamSpec::parse(&CHOICE, "list:star,delta").unwrap(),
            ParamSpec::List(vec![1.0, 2.0])
        );
        assert_eq!(
            ParamSpec::parse(&CHOICE, "delta")
                .unwrap()
                .canonical(&CHOICE),
            "delta"
        );
    }

    #[test]
    fn infinity_only_where_the_domain_admits_it() {
        const EDGE: Input =
            Input::number("band_hi_rad_s", "inf", Domain::closed(0.0, f64::INFINITY));
        let inf = ParamSpec::parse(&EDGE, "inf").unwrap();
        assert_eq!(inf, ParamSpec::Constant(f64::INFINITY));
        assert_eq!(inf.canonical(&EDGE), "inf");
        assert_eq!(ParamSpec::parse(&EDGE, &inf.canonical(&EDGE)).unwrap(), inf);
        assert_eq!(
            ParamSpec::parse(&EDGE, "list:200,inf").unwrap(),
            ParamSpec::List(vec![200.0, f64::INFINITY])
        );
        for (text, needle) in [
            ("lin:0:inf:3", "a range needs finite ends"),
            ("-inf", "not finite"),
            ("nan", "not finite"),
        ] {
            let err = ParamSpec::parse(&EDGE, text).expect_err(text).to_string();
            assert!(err.contains(needle), "{text}: {err}");
        }
        let err = ParamSpec::parse(&RATIO, "inf").unwrap_err().to_string();
        assert!(err.contains("not finite"), "{err}");
        let positive = Input {
            kind: InputKind::Number(Domain::POSITIVE),
            ..RATIO
        };
        assert!(ParamSpec::parse(&positive, "inf").is_err());
        assert!(!Domain::POSITIVE.contains(f64::INFINITY));
        assert!(Domain::closed(0.0, f64::INFINITY).contains(f64::INFINITY));
        assert!(!Domain::closed(0.0, f64::INFINITY).contains(f64::NAN));
    }

    #[test]
    fn rejects_bad_specs_naming_the_flag() {
        for (text, needle) in [
            ("1.5", "out of range: b_over_a must be in (0, 1)"),
            ("lin:0:0.5:3", "0 is out of range"),
            ("lin:0.1:0.5:0", "N = 0 must be at least 1"),
            ("lin:0.1:0.5", "expected lin:A:B:N"),
            ("log:-1:0.5:3", "A > 0"),
            ("abc", "'abc' is not a number"),
            ("range:1:2", "expected a number"),
            ("list:0.1,x", "'x' is not a number"),
        ] {
            let err = ParamSpec::parse(&RATIO, text).expect_err(text).to_string();
            assert!(err.starts_with("--b-over-a"), "{err}");
            assert!(err.contains(needle), "{text}: {err}");
        }
        assert!(ParamSpec::parse(&CHOICE, "triangle")
            .unwrap_err()
            .to_string()
            .contains("expected one of standard, star, delta"));
    }
}
