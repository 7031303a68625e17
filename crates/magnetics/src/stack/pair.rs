//! The analytic stack pair: geometry, materials, the force coefficients by the exact kernels,
//! the equilibrium search and every design figure (the module documentation of [`super`] gives
//! the geometry, the equations and the defaults).

use super::quadrature::{CoilOrders, MAX_COIL_TOLERANCE, MIN_COIL_TOLERANCE};
use crate::body::{Body, Coil, Magnet};
use crate::force::{body_force, magnet_pair_force_and_slope};
use crate::quadrature::{shared_rule, GaussLegendre};
use crate::winding::{self, Winding, WindingError};
use thiserror::Error;

/// A stack geometry that cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StackError {
    /// A ratio outside `(0, 1)`.
    #[error("{name} = {value} must be in (0, 1)")]
    BadRatio {
        /// `b/a` or `d/c`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A length or material value that must be positive.
    #[error("{name} = {value} must be positive and finite")]
    NotPositive {
        /// What it is.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// Configuration 2 (iron in the magnet, `f/e > 0`).
    #[error(
        "f/e = {0}: configuration 2 (iron replacing part of the magnet) needs the finite-element \
         model; the analytic stack model supports f/e = 0 only"
    )]
    IronNeedsFem(f64),
    /// A bad equilibrium search interval.
    #[error("the equilibrium search interval {low}..{high} m must be positive and increasing")]
    BadSearch {
        /// Lower end (m).
        low: f64,
        /// Upper end (m).
        high: f64,
    },
    /// A coil tolerance outside the calibrated range.
    #[error(
        "coil tolerance {0} must be in [{MIN_COIL_TOLERANCE}, {MAX_COIL_TOLERANCE}] (relative error of k1 and k2)"
    )]
    BadTolerance(f64),
    /// The coil window cannot be wound.
    #[error("coil: {0}")]
    Winding(#[from] WindingError),
}

/// One stack's geometry (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackGeometry {
    /// Outer radius `c` (m).
    pub outer_radius: f64,
    /// Bore ratio `d/c`, in (0, 1).
    pub bore_ratio: f64,
    /// Magnet share of the radial room `b/a`, in (0, 1).
    pub magnet_ratio: f64,
    /// Stack height `e` (m).
    pub height: f64,
    /// Iron share of the magnet height `f/e` (configuration 2; must be 0 here).
    pub iron_ratio: f64,
}

impl Default for StackGeometry {
    /// The thesis's configuration-1 optimum: `b/a = 0.6`, `d/c = 1/12`, `e = 25` mm, `c = 60` mm.
    fn default() -> Self {
        StackGeometry {
            outer_radius: 0.06,
            bore_ratio: 1.0 / 12.0,
            magnet_ratio: 0.6,
            height: 0.025,
            iron_ratio: 0.0,
        }
    }
}

impl StackGeometry {
    /// Bore radius `d`.
    pub fn bore_radius(&self) -> f64 {
        self.bore_ratio * self.outer_radius
    }

    /// Magnet outer radius `d + b` (the coil's inner radius).
    pub fn magnet_outer_radius(&self) -> f64 {
        let d = self.bore_radius();
        d + self.magnet_ratio * (self.outer_radius - d)
    }

    /// Checks the ratios and sizes.
    pub fn validate(&self) -> Result<(), StackError> {
        for (name, value) in [("b/a", self.magnet_ratio), ("d/c", self.bore_ratio)] {
            if !(value > 0.0 && value < 1.0) {
                return Err(StackError::BadRatio { name, value });
            }
        }
        for (name, value) in [
            ("outer radius c", self.outer_radius),
            ("height e", self.height),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(StackError::NotPositive { name, value });
            }
        }
        if self.iron_ratio != 0.0 {
            return Err(StackError::IronNeedsFem(self.iron_ratio));
        }
        Ok(())
    }
}

/// Materials, winding and operating assumptions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackMaterials {
    /// Magnet remanence `B_rem` (T).
    pub remanence: f64,
    /// Wire gauge (AWG).
    pub awg: f64,
    /// Copper fill factor of the coil window.
    pub fill_factor: f64,
    /// Wire conductivity (S/m).
    pub conductivity: f64,
    /// Maximum coil current (A).
    pub max_current: f64,
    /// Magnet density (kg/m³).
    pub magnet_density: f64,
    /// Copper density (kg/m³).
    pub copper_density: f64,
    /// Static load carried at zero current (N).
    pub static_load: f64,
    /// Gap interval searched for the equilibrium (m).
    pub search: (f64, f64),
    /// Gravitational acceleration, to turn the load into a mass (m/s²).
    pub gravity: f64,
}

impl Default for StackMaterials {
    fn default() -> Self {
        StackMaterials {
            remanence: 1.3,
            awg: 28.0,
            fill_factor: 0.6,
            conductivity: winding::COPPER_CONDUCTIVITY,
            max_current: 2.0,
            magnet_density: 7500.0,
            copper_density: winding::COPPER_DENSITY,
            static_load: 600.0,
            search: (1e-4, 5e-2),
            gravity: hevis_model::units::STANDARD_GRAVITY,
        }
    }
}

impl StackMaterials {
    /// Checks that every value is usable.
    pub fn validate(&self) -> Result<(), StackError> {
        for (name, value) in [
            ("remanence", self.remanence),
            ("max current", self.max_current),
            ("magnet density", self.magnet_density),
            ("copper density", self.copper_density),
            ("static load", self.static_load),
            ("gravity", self.gravity),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(StackError::NotPositive { name, value });
            }
        }
        let (low, high) = self.search;
        if !(low > 0.0 && high > low && high.is_finite()) {
            return Err(StackError::BadSearch { low, high });
        }
        winding::awg_diameter(self.awg)?;
        Ok(())
    }
}

/// `F(z, I) = f0 + k1 I + k2 I²` at one gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceCoefficients {
    /// Zero-current force (N).
    pub f0: f64,
    /// Linear current coefficient (N/A).
    pub k1: f64,
    /// Quadratic current coefficient (N/A²).
    pub k2: f64,
}

impl ForceCoefficients {
    /// The force at current `i` (A).
    pub fn at(&self, i: f64) -> f64 {
        self.f0 + (self.k1 + self.k2 * i) * i
    }
}

/// The magnetic spring at its equilibrium under the static load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// Gap where `F0 = W` (m).
    pub gap: f64,
    /// `-dF0/dz` there (N/m).
    pub stiffness: f64,
    /// `sqrt(stiffness g / W) / (2 pi)` (Hz).
    pub natural_frequency: f64,
}

/// Every design figure of one stack design at one gap and current.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StackReport {
    /// The force coefficients at the design gap.
    pub coefficients: ForceCoefficients,
    /// The force at the requested current (N).
    pub force: f64,
    /// `F(+Imax) - F(-Imax)` (N).
    pub force_variation: f64,
    /// The equilibrium under the static load, if the spring can carry it in the search range.
    pub equilibrium: Option<Equilibrium>,
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil (ohm).
    pub coil_resistance: f64,
    /// Air-core self-inductance of one coil (H).
    pub coil_inductance: f64,
    /// `L/R` (s).
    pub time_constant: f64,
    /// Copper loss of both coils at `Imax` (W).
    pub copper_loss: f64,
    /// Magnet mass of both stacks (kg).
    pub magnet_mass: f64,
    /// Copper mass of both stacks (kg).
    pub copper_mass: f64,
    /// Total active mass of both stacks (kg).
    pub mass: f64,
    /// Force variation per kilogram of active mass (N/kg).
    pub force_variation_per_kg: f64,
}

/// A validated pair of mirrored stacks, ready to evaluate at any gap.
#[derive(Clone, Copy, Debug)]
pub struct StackPair<'a> {
    geometry: StackGeometry,
    materials: StackMaterials,
    winding: Winding,
    rules: CoilRules<'a>,
}

/// The coils' quadrature of a [`StackPair`]: one rule, or orders chosen at each gap.
#[derive(Clone, Copy, Debug)]
enum CoilRules<'a> {
    Fixed(&'a GaussLegendre),
    Tolerance(f64),
}

impl<'a> StackPair<'a> {
    /// Validates the design; `rule` is the coils' radial quadrature.
    pub fn new(
        geometry: StackGeometry,
        materials: StackMaterials,
        rule: &'a GaussLegendre,
    ) -> Result<Self, StackError> {
        Self::validated(geometry, materials, CoilRules::Fixed(rule))
    }

    fn validated(
        geometry: StackGeometry,
        materials: StackMaterials,
        rules: CoilRules<'a>,
    ) -> Result<Self, StackError> {
        geometry.validate()?;
        materials.validate()?;
        let winding = super::coil::stack_winding(&geometry, &materials)?;
        Ok(StackPair {
            geometry,
            materials,
            winding,
            rules,
        })
    }

    /// Validates the design; the coils' orders are chosen at each gap for a relative error of
    /// `tolerance` in `k1` and `k2` ([`CoilOrders::for_tolerance`]).
    pub fn with_tolerance(
        geometry: StackGeometry,
        materials: StackMaterials,
        tolerance: f64,
    ) -> Result<StackPair<'static>, StackError> {
        if !(MIN_COIL_TOLERANCE..=MAX_COIL_TOLERANCE).contains(&tolerance) {
            return Err(StackError::BadTolerance(tolerance));
        }
        StackPair::validated(geometry, materials, CoilRules::Tolerance(tolerance))
    }

    /// The coils' quadrature orders at `gap` (m).
    pub fn coil_orders(&self, gap: f64) -> CoilOrders {
        match self.rules {
            CoilRules::Fixed(rule) => CoilOrders::fixed(rule.order()),
            CoilRules::Tolerance(tolerance) => {
                CoilOrders::for_tolerance(&self.geometry, gap, tolerance)
            }
        }
    }

    /// The magnet-coil and coil-coil rules at `gap`.
    fn rules_at(&self, gap: f64) -> (&GaussLegendre, &GaussLegendre) {
        match self.rules {
            CoilRules::Fixed(rule) => (rule, rule),
            CoilRules::Tolerance(_) => {
                let orders = self.coil_orders(gap);
                (
                    shared_rule(orders.magnet_coil),
                    shared_rule(orders.coil_coil),
                )
            }
        }
    }

    /// The rule of the magnet-coil integrals at `gap` (the coil's field at a magnet, too).
    pub fn magnet_coil_rule(&self, gap: f64) -> &GaussLegendre {
        self.rules_at(gap).0
    }

    /// The coil winding (the same in both stacks).
    pub fn winding(&self) -> &Winding {
        &self.winding
    }

    /// The bodies of both stacks at `gap` with coil current `current`:
    /// `[M1, C1, M2, C2]`.
    pub fn bodies(&self, gap: f64, current: f64) -> [Body; 4] {
        let g = &self.geometry;
        let (d, rm, c, e) = (
            g.bore_radius(),
            g.magnet_outer_radius(),
            g.outer_radius,
            g.height,
        );
        let j = self.materials.remanence;
        let n = self.winding.turns;
        let bottom = -0.5 * e;
        let top = gap + 0.5 * e;
        let magnet = |z, polarization| {
            Body::Magnet(Magnet {
                r_inner: d,
                r_outer: rm,
                height: e,
                z_center: z,
                polarization,
            })
        };
        let coil = |z, i| {
            Body::Coil(Coil {
                r_inner: rm,
                r_outer: c,
                height: e,
                z_center: z,
                turns: n,
                current: i,
            })
        };
        [
            magnet(bottom, j),
            coil(bottom, current),
            magnet(top, -j),
            coil(top, -current),
        ]
    }

    /// `F0`, `k1`, `k2` at `gap` (m).
    pub fn coefficients(&self, gap: f64) -> ForceCoefficients {
        let [m1, c1, m2, c2] = self.bodies(gap, 1.0);
        let (magnet_coil, coil_coil) = self.rules_at(gap);
        // F0 has no coil: its rule is never read.
        let f0 = body_force(&m1, &m2, magnet_coil);
        // F(M1, C2) = F(C1, M2) by the mirror symmetry of the pair.
        let k1 = 2.0 * body_force(&m1, &c2, magnet_coil);
        let k2 = body_force(&c1, &c2, coil_coil);
        ForceCoefficients { f0, k1, k2 }
    }

    /// The zero-current force `F0` (N) and its gap derivative `dF0/dz` (N/m) at `gap`.
    pub fn magnet_force_and_slope(&self, gap: f64) -> (f64, f64) {
        match self.bodies(gap, 0.0) {
            [Body::Magnet(m1), _, Body::Magnet(m2), _] => magnet_pair_force_and_slope(&m1, &m2),
            _ => unreachable!("bodies() puts the magnets first and third"),
        }
    }

    /// The gap where the zero-current force carries `load`, searched in `search`.
    ///
    /// `F0` falls monotonically with the gap for opposed magnets, so a bracket is kept and
    /// Newton steps on `ln F0` (nearly linear in the gap) fall back to bisection whenever they
    /// leave it. Converges to `1e-12` of the gap in a few iterations.
    pub fn equilibrium_gap(&self, load: f64, search: (f64, f64)) -> Option<f64> {
        let start = 0.5 * (search.0 + search.1);
        self.equilibrium_from(load, search, start).map(|(z, _)| z)
    }

    /// [`StackPair::equilibrium_gap`] started from `start` (clamped into the search), with
    /// `dF0/dz` at the gap found: a start near the answer (the design gap, in a sweep) saves
    /// most of the Newton steps, and the last step's slope saves the stiffness's evaluation.
    ///
    /// The ends of the search are evaluated only when the iteration has not already shown what
    /// they would: `F0` falls with the gap, so once a gap inside with `F0 > load` (`< load`) has
    /// been seen, the lower (upper) end carries (cannot carry) the load too. An end is checked
    /// when a Newton step would leave the search through it, or after the iteration if the
    /// bracket never moved off it. The iterates, and so the answer, are the same as with both
    /// ends evaluated first; a converged search inside saves those two evaluations.
    fn equilibrium_from(&self, load: f64, search: (f64, f64), start: f64) -> Option<(f64, f64)> {
        let (mut low, mut high) = search;
        let (mut low_checked, mut high_checked) = (false, false);
        // F0 at an end of the search.
        let carries = |end: f64| self.magnet_force_and_slope(end).0;
        let target = load.ln();
        let mut z = if start > low && start < high {
            start
        } else {
            0.5 * (low + high)
        };
        let mut slope = f64::NAN;
        let mut found = None;
        for _ in 0..100 {
            let (f, df) = self.magnet_force_and_slope(z);
            slope = df;
            if f > load {
                low = z;
            } else {
                high = z;
            }
            // d ln F / dz = slope / f
            let newton = z - (f.ln() - target) * f / df;
            if !(newton > low) && low == search.0 && !low_checked {
                if carries(search.0) < load {
                    return None;
                }
                low_checked = true;
            }
            if !(newton < high) && high == search.1 && !high_checked {
                if carries(search.1) > load {
                    return None;
                }
                high_checked = true;
            }
            let next = if newton > low && newton < high && newton.is_finite() {
                newton
            } else {
                0.5 * (low + high)
            };
            if (next - z).abs() <= 1e-12 * z || high - low <= 1e-15 * high {
                // Newton converges quadratically: the slope at `z`, within 1e-12 of the
                // answer, is the slope at the answer to far better than the force's accuracy
                if (next - z).abs() > 1e-9 * z {
                    slope = self.magnet_force_and_slope(next).1;
                }
                found = Some((next, slope));
                break;
            }
            z = next;
        }
        // A converged root well inside the search (beyond the iteration's 1e-12) settles both
        // ends by monotonicity; one at an end, or no convergence, has them evaluated.
        let inside = |end: f64, towards: f64| match found {
            Some((root, _)) => (root - end) * towards > 1e-9 * end,
            None => false,
        };
        if low == search.0 && !low_checked && !inside(search.0, 1.0) && carries(search.0) < load {
            return None;
        }
        if high == search.1 && !high_checked && !inside(search.1, -1.0) && carries(search.1) > load
        {
            return None;
        }
        Some(found.unwrap_or((z, slope)))
    }

    /// Every design figure at `gap` (m) and `current` (A).
    pub fn report(&self, gap: f64, current: f64) -> StackReport {
        let coefficients = self.coefficients(gap);
        let materials = &self.materials;
        let imax = materials.max_current;
        let force_variation = coefficients.at(imax) - coefficients.at(-imax);
        let equilibrium = self
            .equilibrium_from(materials.static_load, materials.search, gap)
            .map(|(z, slope)| {
                let stiffness = -slope;
                let mass = materials.static_load / materials.gravity;
                let natural_frequency = (stiffness / mass).max(0.0).sqrt() / core::f64::consts::TAU;
                Equilibrium {
                    gap: z,
                    stiffness,
                    natural_frequency,
                }
            });
        let g = &self.geometry;
        let w = &self.winding;
        let resistance = w.resistance();
        let inductance = crate::force::coil_self_inductance(
            w.window.inner_radius,
            w.window.outer_radius,
            w.window.length,
            w.turns,
        );
        let magnet_mass = 2.0 * materials.magnet_density * super::coil::stack_magnet_volume(g);
        let copper_mass = 2.0 * w.copper_mass(materials.copper_density);
        let mass = magnet_mass + copper_mass;
        StackReport {
            coefficients,
            force: coefficients.at(current),
            force_variation,
            equilibrium,
            turns: w.turns,
            coil_resistance: resistance,
            coil_inductance: inductance,
            time_constant: inductance / resistance,
            copper_loss: 2.0 * resistance * imax * imax,
            magnet_mass,
            copper_mass,
            mass,
            force_variation_per_kg: force_variation / mass,
        }
    }
}
