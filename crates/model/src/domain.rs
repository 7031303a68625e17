//! The admissible interval of a numeric input, in the flag's unit.

/// The admissible interval of a numeric input, checked on every value before a run starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// Lower bound.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_inclusive: bool,
    /// Upper bound.
    pub max: f64,
    /// Whether `max` itself is allowed.
    pub max_inclusive: bool,
    /// Whether only whole numbers are allowed.
    pub integer: bool,
}

impl Domain {
    /// Any finite number.
    pub const ANY: Domain = Domain::closed(f64::MIN, f64::MAX);
    /// Strictly positive numbers.
    pub const POSITIVE: Domain = Domain {
        min: 0.0,
        min_inclusive: false,
        max: f64::MAX,
        max_inclusive: true,
        integer: false,
    };
    /// Non-negative numbers.
    pub const NON_NEGATIVE: Domain = Domain::closed(0.0, f64::MAX);
    /// `[1, inf)`: relative permeabilities.
    pub const AT_LEAST_ONE: Domain = Domain::closed(1.0, f64::MAX);
    /// The open unit interval `(0, 1)`.
    pub const OPEN_UNIT: Domain = Domain::open(0.0, 1.0);

    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Domain {
        Domain {
            min,
            min_inclusive: true,
            max,
            max_inclusive: true,
            integer: false,
        }
    }

    /// `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Domain {
        Domain {
            min,
            min_inclusive: false,
            max,
            max_inclusive: false,
            integer: false,
        }
    }

    /// `[min, max)`.
    pub const fn half_open(min: f64, max: f64) -> Domain {
        Domain {
            min,
            min_inclusive: true,
            max,
            max_inclusive: false,
            integer: false,
        }
    }

    /// `(min, max]`.
    pub const fn open_closed(min: f64, max: f64) -> Domain {
        Domain {
            min,
            min_inclusive: false,
            max,
            max_inclusive: true,
            integer: false,
        }
    }

    /// `(0, max]`: a positive quantity with an upper bound (for one with no physical bound,
    /// a bound that keeps a model's arithmetic finite).
    pub const fn positive_up_to(max: f64) -> Domain {
        Domain::open_closed(0.0, max)
    }

    /// `[0, max]`.
    pub const fn non_negative_up_to(max: f64) -> Domain {
        Domain::closed(0.0, max)
    }

    /// The same interval restricted to whole numbers.
    pub const fn integers(self) -> Domain {
        Domain {
            integer: true,
            ..self
        }
    }

    /// Whether the domain holds `+inf` (its upper bound is `f64::INFINITY`, inclusive): an
    /// input meaning "no limit", such as a frequency band's upper edge. `f64::MAX` bounds, as
    /// in [`Domain::POSITIVE`], keep infinity out.
    pub fn admits_infinity(&self) -> bool {
        self.max == f64::INFINITY && self.max_inclusive
    }

    /// Whether `x` lies in the domain (never NaN; `+inf` only if [`Domain::admits_infinity`]).
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.min_inclusive {
            x >= self.min
        } else {
            x > self.min
        };
        let below = if self.max_inclusive {
            x <= self.max
        } else {
            x < self.max
        };
        let finite_or_admitted = x.is_finite() || (x == f64::INFINITY && self.admits_infinity());
        finite_or_admitted && above && below && (!self.integer || x.fract() == 0.0)
    }

    /// A short description for error messages, e.g. `in (0, 1)`.
    pub fn describe(&self) -> String {
        let whole = if self.integer { "a whole number " } else { "" };
        match (self.min == f64::MIN, self.max == f64::MAX) {
            (false, false) if self.admits_infinity() => format!(
                "{whole}{} {} (inf allowed)",
                if self.min_inclusive { ">=" } else { ">" },
                self.min
            ),
            (true, true) => format!("{whole}finite"),
            (false, true) => format!(
                "{whole}{} {}",
                if self.min_inclusive { ">=" } else { ">" },
                self.min
            ),
            (true, false) => format!(
                "{whole}{} {}",
                if self.max_inclusive { "<=" } else { "<" },
                self.max
            ),
            (false, false) => format!(
                "{whole}in {}{}, {}{}",
                if self.min_inclusive { "[" } else { "(" },
                self.min,
                self.max,
                if self.max_inclusive { "]" } else { ")" }
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_descriptions() {
        assert!(Domain::OPEN_UNIT.contains(0.5));
        assert!(!Domain::OPEN_UNIT.contains(0.0) && !Domain::OPEN_UNIT.contains(1.0));
        assert_eq!(Domain::OPEN_UNIT.describe(), "in (0, 1)");
        assert_eq!(Domain::POSITIVE.describe(), "> 0");
        assert!(!Domain::POSITIVE.contains(f64::INFINITY));
        assert!(Domain::closed(0.0, f64::INFINITY).contains(f64::INFINITY));
        assert!(!Domain::closed(0.0, f64::INFINITY).contains(f64::NAN));
        let whole = Domain::closed(1.0, 8.0).integers();
        assert!(whole.contains(3.0) && !whole.contains(3.5));
        assert_eq!(whole.describe(), "a whole number in [1, 8]");
    }
}
