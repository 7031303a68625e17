//! Units of flags and columns, and their conversion to SI.
//!
//! Inside the libraries every quantity is SI. A flag or column in another unit says so in its
//! name (`gap_mm`, `area_cm2`, `pressure_psi`); its [`Unit`] converts the flag's value to SI when
//! a design point is read and back when a result is written. The conversions are written as the
//! arithmetic the models have always used (`x * 1e-3` from millimetres, `x / 1e-3` back), so a
//! table reproduces the bytes of a hand-written adapter exactly.
//!
//! The derive macros name a unit by its label (`unit = "mm"`): the labels listed in
//! [`CONVERTED`] convert; every other label is an SI unit and passes the value through
//! unchanged.

/// A flag's or column's unit: how it reads and how it converts to SI.
#[derive(Clone, Copy)]
pub struct Unit {
    /// The unit as a user writes it (`mm`, `S/m`), empty for a dimensionless number.
    pub label: &'static str,
    /// The SI unit the libraries see (`m`).
    pub si: &'static str,
    /// Flag (or column) value to SI.
    pub to_si: fn(f64) -> f64,
    /// SI to flag (or column) value.
    pub from_si: fn(f64) -> f64,
}

impl core::fmt::Debug for Unit {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.label == self.si {
            write!(f, "Unit({:?})", self.label)
        } else {
            write!(f, "Unit({:?} -> {:?})", self.label, self.si)
        }
    }
}

impl PartialEq for Unit {
    fn eq(&self, other: &Self) -> bool {
        self.label == other.label && self.si == other.si
    }
}

impl Unit {
    /// An SI unit (or a dimensionless number, `""`): no conversion.
    pub const fn si(label: &'static str) -> Unit {
        Unit {
            label,
            si: label,
            to_si: identity,
            from_si: identity,
        }
    }

    /// Whether the value changes on its way to SI.
    pub fn converts(&self) -> bool {
        self.label != self.si
    }

    /// The flag's value in SI.
    #[inline]
    pub fn to_si(&self, x: f64) -> f64 {
        (self.to_si)(x)
    }

    /// An SI value in the flag's unit.
    #[inline]
    pub fn from_si(&self, x: f64) -> f64 {
        (self.from_si)(x)
    }
}

fn identity(x: f64) -> f64 {
    x
}

/// A dimensionless number.
pub const NONE: Unit = Unit::si("");

/// One millimetre in metres.
pub const MM_IN_M: f64 = 1e-3;

/// Standard gravity (m/s²), to turn a load into a mass.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// One pound per square inch in pascals.
pub const PSI_IN_PA: f64 = 6_894.757_293_168_361;

/// Millimetres.
pub const MM: Unit = Unit {
    label: "mm",
    si: "m",
    to_si: |x| x * MM_IN_M,
    from_si: |x| x / MM_IN_M,
};

/// Square millimetres.
pub const MM2: Unit = Unit {
    label: "mm2",
    si: "m2",
    to_si: |x| x * 1e-6,
    from_si: |x| x / 1e-6,
};

/// Square centimetres.
pub const CM2: Unit = Unit {
    label: "cm2",
    si: "m2",
    to_si: |x| x * 1e-4,
    from_si: |x| x / 1e-4,
};

/// Cubic centimetres.
pub const CM3: Unit = Unit {
    label: "cm3",
    si: "m3",
    to_si: |x| x * 1e-6,
    from_si: |x| x / 1e-6,
};

/// Litres.
pub const LITRE: Unit = Unit {
    label: "l",
    si: "m3",
    to_si: |x| x * 1e-3,
    from_si: |x| x / 1e-3,
};

/// Milliseconds.
pub const MS: Unit = Unit {
    label: "ms",
    si: "s",
    to_si: |x| x * 1e-3,
    from_si: |x| x / 1e-3,
};

/// Millimetres per second.
pub const MM_PER_S: Unit = Unit {
    label: "mm/s",
    si: "m/s",
    to_si: |x| x * MM_IN_M,
    from_si: |x| x / MM_IN_M,
};

/// Volts per millimetre.
pub const V_PER_MM: Unit = Unit {
    label: "V/mm",
    si: "V/m",
    to_si: |x| x / MM_IN_M,
    from_si: |x| x * MM_IN_M,
};

/// Square centimetres per millimetre.
pub const CM2_PER_MM: Unit = Unit {
    label: "cm2/mm",
    si: "m",
    to_si: |x| x * 1e-4 / MM_IN_M,
    from_si: |x| x * MM_IN_M / 1e-4,
};

/// Pounds per square inch (a gauge pressure stays a gauge pressure).
pub const PSI: Unit = Unit {
    label: "psi",
    si: "Pa",
    to_si: |x| x * PSI_IN_PA,
    from_si: |x| x / PSI_IN_PA,
};

/// Newtons per square millimetre (a force law's curvature in the gap, z in mm).
pub const N_PER_MM2: Unit = Unit {
    label: "N/mm2",
    si: "N/m2",
    to_si: |x| x / (MM_IN_M * MM_IN_M),
    from_si: |x| x * (MM_IN_M * MM_IN_M),
};

/// Amperes per square millimetre (a winding's current density).
pub const A_PER_MM2: Unit = Unit {
    label: "A/mm2",
    si: "A/m2",
    to_si: |x| x / (MM_IN_M * MM_IN_M),
    from_si: |x| x * (MM_IN_M * MM_IN_M),
};

/// Newtons per millimetre.
pub const N_PER_MM: Unit = Unit {
    label: "N/mm",
    si: "N/m",
    to_si: |x| x / MM_IN_M,
    from_si: |x| x * MM_IN_M,
};

/// Newtons per ampere and millimetre.
pub const N_PER_A_MM: Unit = Unit {
    label: "N/(A mm)",
    si: "N/(A m)",
    to_si: |x| x / MM_IN_M,
    from_si: |x| x * MM_IN_M,
};

/// Every unit that converts, by label: what `unit = "LABEL"` in a table means.
pub const CONVERTED: &[Unit] = &[
    MM, MM2, CM2, CM3, LITRE, MS, MM_PER_S, V_PER_MM, CM2_PER_MM, PSI, N_PER_MM2, N_PER_MM,
    N_PER_A_MM, A_PER_MM2,
];

/// The unit with this label: a converting one from [`CONVERTED`], otherwise an SI unit.
pub fn by_label(label: &'static str) -> Unit {
    CONVERTED
        .iter()
        .copied()
        .find(|u| u.label == label)
        .unwrap_or(Unit::si(label))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_the_adapters_arithmetic() {
        assert_eq!(MM.to_si(20.4), 20.4 * 1e-3);
        assert_eq!(MM.from_si(0.0254), 0.0254 / 1e-3);
        assert_eq!(V_PER_MM.to_si(0.5), 0.5 / 1e-3);
        assert_eq!(CM2_PER_MM.to_si(2.0), 2.0 * 1e-4 / 1e-3);
        assert_eq!(PSI.to_si(1.0), PSI_IN_PA);
        assert_eq!(N_PER_MM2.to_si(1.942), 1.942 / (1e-3 * 1e-3));
        assert_eq!(A_PER_MM2.from_si(3.5e6), 3.5e6 * (1e-3 * 1e-3));
        assert_eq!(by_label("mm"), MM);
        assert!(!by_label("S/m").converts());
        for unit in CONVERTED {
            assert!(unit.converts(), "{unit:?}");
            let x = 3.0;
            assert!(
                (unit.from_si(unit.to_si(x)) - x).abs() < 1e-14 * x,
                "{unit:?}"
            );
        }
    }
}
