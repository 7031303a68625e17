//! A coil's lumped thermal network and the temperature dependence of copper and magnets:
//! steady winding temperature, the continuous current at a winding class limit.
//!
//! # Network
//! Two nodes: the winding (temperature `T_w`, heat capacity `C_w`) and the housing around it
//! (`T_h`, `C_h`), with the winding-to-housing resistance `R_wh` and the housing-to-ambient
//! resistance `R_ha` (K/W) in series to the ambient `T_a`. All the copper loss `P` is generated
//! in the winding:
//!
//! ```text
//! C_w dT_w/dt = P - (T_w - T_h) / R_wh,     C_h dT_h/dt = (T_w - T_h) / R_wh - (T_h - T_a) / R_ha
//! ```
//!
//! In steady state `T_h = T_a + P R_ha` and `T_w = T_h + P R_wh`. The capacitances only set the
//! transient: [`ThermalNetwork::rates`] gives the right-hand sides above for a caller that
//! integrates them with its own states (the isolator's time-domain run), and
//! [`ThermalNetwork::time_constants`] (fixed loss) and [`ThermalNetwork::time_constants_at`] (the
//! loss `I² R(T_w)` following the winding temperature at a constant current) the network's two
//! time constants.
//!
//! # Temperature dependence
//! - Copper: `R(T) = R_20 (1 + alpha (T - 20 C))`, `alpha = 0.00393 /K` ([`COPPER_ALPHA`]; the
//!   annealed-copper value, IEC 60028). The loss at current `I` is `I² R(T_w)`, so the steady
//!   winding temperature solves a linear equation:
//!   `T_w - T_a = I² R_20 (1 + alpha (T_w - 20)) R_th`, `R_th = R_wh + R_ha`, i.e.
//!   `T_w = (T_a + g (1 - 20 alpha)) / (1 - g alpha)` with `g = I² R_20 R_th`. There is no
//!   steady state when `g alpha >= 1` (thermal runaway: the loss grows faster than the network
//!   removes it); [`ThermalNetwork::steady`] then returns `None`.
//! - Magnets: the remanence `B_r(T) = B_r,20 (1 + beta (T - 20 C))`, `beta = -0.0012 /K`
//!   ([`NDFEB_BETA`], sintered NdFeB such as N42; the intrinsic coercivity falls faster, about
//!   -0.6 %/K, which is the demagnetisation check's concern). The magnets sit at the housing
//!   temperature in this network (they are outside the winding).
//!
//! # Continuous current
//! The current whose steady winding temperature equals the limit `T_lim` (default 155 C,
//! insulation class F) is `I_c = sqrt((T_lim - T_a) / (R_20 (1 + alpha (T_lim - 20)) R_th))`:
//! at `T_w = T_lim` the loss must equal `(T_lim - T_a) / R_th`. Zero when the ambient is at or
//! above the limit.
//!
//! # Default resistances from geometry
//! [`convective_resistance`]: `R_ha = 1 / (h A)` over the cooled surface `A` with the
//! coefficient `h` ([`DEFAULT_HEAT_TRANSFER`] = 25 W/(m² K), where free convection in air ends
//! and forced convection begins: Incropera et al., *Fundamentals of Heat and Mass Transfer*,
//! table 1.1). [`winding_conduction_resistance`]: radial conduction across an annular winding
//! of effective conductivity `k` with uniform heat generation, cooled on its outer face, from
//! its mean temperature: `R_wh = [1/4 - r_i² / (2 w) + r_i⁴ ln(r_o / r_i) / w²] / (2 pi k L)`,
//! `w = r_o² - r_i²` (the mean of `T(r) = q (r_o² - r²) / (4k) + q r_i² ln(r / r_o) / (2k)`, exact for
//! a long winding with an adiabatic bore and no axial flow; loses digits to cancellation for a
//! build below about 1e-4 of the radius); the default `k` = 0.8 W/(m K) ([`DEFAULT_WINDING_CONDUCTIVITY`]) is typical of
//! an impregnated round-wire winding across its layers.

/// Temperature coefficient of copper's resistance at 20 C (1/K).
pub const COPPER_ALPHA: f64 = 0.00393;
/// Temperature coefficient of sintered NdFeB's remanence (1/K).
pub const NDFEB_BETA: f64 = -0.0012;
/// Reference temperature of resistances and remanences (C).
pub const REFERENCE_C: f64 = 20.0;
/// Default winding temperature limit (C): insulation class F.
pub const DEFAULT_LIMIT_C: f64 = 155.0;
/// Default ambient temperature (C).
pub const DEFAULT_AMBIENT_C: f64 = 25.0;
/// Default convective coefficient of the housing to the air (W/(m² K)).
pub const DEFAULT_HEAT_TRANSFER: f64 = 25.0;
/// Default effective thermal conductivity of a winding across its layers (W/(m K)).
pub const DEFAULT_WINDING_CONDUCTIVITY: f64 = 0.8;
/// Specific heat of copper at room temperature (J/(kg K); 385, Incropera et al. table A.1).
pub const COPPER_SPECIFIC_HEAT: f64 = 385.0;
/// Specific heat of sintered NdFeB (J/(kg K); magnet makers' data sheets give 420-460).
pub const NDFEB_SPECIFIC_HEAT: f64 = 440.0;

/// Upper bound of a temperature flag (C).
const TEMPERATURE_C: f64 = 10_000.0;
/// Upper bound of a heat-transfer or conductivity flag.
const HEAT_TRANSFER_W_PER_M2_K: f64 = 1e6;

/// The thermal flags every coil model's table offers (`--ambient-C`, `--winding-limit-C`,
/// `--heat-transfer-W-per-m2-K`, `--winding-conductivity-W-per-m-K`), declared once here and
/// spliced into the stack's and the damper's inputs; the defaults are this module's constants.
#[derive(Clone, Copy, Debug, PartialEq, hevis_model::Inputs)]
pub struct ThermalSettings {
    /// ambient temperature of the thermal network (C)
    #[input(unit = "C", name = "ambient_C", default = DEFAULT_AMBIENT_C, domain = hevis_model::Domain::closed(-273.0, TEMPERATURE_C))]
    pub ambient: f64,
    /// winding temperature limit for continuous_current_A (C; 155 = insulation class F)
    #[input(unit = "C", name = "winding_limit_C", default = DEFAULT_LIMIT_C, domain = hevis_model::Domain::closed(-273.0, TEMPERATURE_C))]
    pub winding_limit: f64,
    /// convective coefficient h of the machine's outer cylinder, housing to ambient (W/(m2 K); 25: free convection ends, forced begins, Incropera table 1.1)
    #[input(
        unit = "W/(m2 K)",
        name = "heat_transfer_W_per_m2_K",
        default = DEFAULT_HEAT_TRANSFER,
        domain = hevis_model::Domain::positive_up_to(HEAT_TRANSFER_W_PER_M2_K)
    )]
    pub heat_transfer: f64,
    /// effective thermal conductivity of the winding across its layers, winding to housing (W/(m K); 0.8 is typical of an impregnated round-wire coil)
    #[input(
        unit = "W/(m K)",
        name = "winding_conductivity_W_per_m_K",
        default = DEFAULT_WINDING_CONDUCTIVITY,
        domain = hevis_model::Domain::positive_up_to(HEAT_TRANSFER_W_PER_M2_K)
    )]
    pub winding_conductivity: f64,
}

impl Default for ThermalSettings {
    /// The library's defaults ([`DEFAULT_AMBIENT_C`], ...), the tables' too.
    fn default() -> Self {
        ThermalSettings {
            ambient: DEFAULT_AMBIENT_C,
            winding_limit: DEFAULT_LIMIT_C,
            heat_transfer: DEFAULT_HEAT_TRANSFER,
            winding_conductivity: DEFAULT_WINDING_CONDUCTIVITY,
        }
    }
}

impl ThermalSettings {
    /// The network of an annular winding `r_inner..r_outer`, `length` long, in a housing
    /// whose outer cylinder of radius `r_housing` is cooled over the same length: radial
    /// conduction across the winding ([`winding_conduction_resistance`], adiabatic bore), then
    /// convection ([`convective_resistance`] over `2 pi r_housing length`); no capacities.
    pub fn network(
        &self,
        r_inner: f64,
        r_outer: f64,
        r_housing: f64,
        length: f64,
    ) -> ThermalNetwork {
        ThermalNetwork {
            winding_to_housing: winding_conduction_resistance(
                r_inner,
                r_outer,
                length,
                self.winding_conductivity,
            ),
            housing_to_ambient: convective_resistance(
                self.heat_transfer,
                core::f64::consts::TAU * r_housing * length,
            ),
            winding_capacity: 0.0,
            housing_capacity: 0.0,
            ambient: self.ambient,
        }
    }
}

/// The two-node network of one coil (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalNetwork {
    /// Winding-to-housing resistance `R_wh` (K/W, >= 0).
    pub winding_to_housing: f64,
    /// Housing-to-ambient resistance `R_ha` (K/W, > 0).
    pub housing_to_ambient: f64,
    /// Winding heat capacity `C_w` (J/K).
    pub winding_capacity: f64,
    /// Housing heat capacity `C_h` (J/K).
    pub housing_capacity: f64,
    /// Ambient temperature (C).
    pub ambient: f64,
}

/// A steady operating point of the network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Winding temperature (C).
    pub winding: f64,
    /// Housing (and magnet) temperature (C).
    pub housing: f64,
    /// Copper loss at the winding temperature (W).
    pub loss: f64,
    /// Resistance at the winding temperature (ohm).
    pub resistance: f64,
}

impl ThermalNetwork {
    /// Total resistance winding to ambient `R_wh + R_ha` (K/W).
    #[inline]
    pub fn total_resistance(&self) -> f64 {
        self.winding_to_housing + self.housing_to_ambient
    }

    /// Steady rise of the winding and the housing over ambient (K) for a fixed loss `loss` (W).
    #[inline]
    pub fn steady_rise(&self, loss: f64) -> (f64, f64) {
        (
            loss * self.total_resistance(),
            loss * self.housing_to_ambient,
        )
    }

    /// Steady state at current `current` (A, RMS) through a coil of resistance `r20` at 20 C,
    /// the resistance following the winding temperature; `None` past thermal runaway.
    pub fn steady(&self, current: f64, r20: f64) -> Option<SteadyState> {
        let g = current * current * r20 * self.total_resistance();
        let denom = 1.0 - g * COPPER_ALPHA;
        if denom.is_nan() || denom <= 0.0 {
            return None;
        }
        let winding = (self.ambient + g * (1.0 - REFERENCE_C * COPPER_ALPHA)) / denom;
        let resistance = copper_resistance(r20, winding);
        let loss = current * current * resistance;
        Some(SteadyState {
            winding,
            housing: self.ambient + loss * self.housing_to_ambient,
            loss,
            resistance,
        })
    }

    /// The continuous current (A, RMS) at which the steady winding temperature is `limit` (C)
    /// for a coil of resistance `r20` at 20 C (0 when the ambient is at or above the limit).
    pub fn continuous_current(&self, r20: f64, limit: f64) -> f64 {
        let rise = limit - self.ambient;
        if rise.is_nan() || rise <= 0.0 {
            return 0.0;
        }
        (rise / (copper_resistance(r20, limit) * self.total_resistance())).sqrt()
    }

    /// The network's two time constants (s) at a fixed loss, slow first: the reciprocals of the
    /// eigenvalues of the 2 x 2 system matrix (`R_wh = 0` merges the nodes: one constant, the
    /// other 0).
    pub fn time_constants(&self) -> (f64, f64) {
        self.time_constants_with(0.0)
    }

    /// The two time constants (s), slow first, at the constant current `current` (A) through a
    /// coil of resistance `r20` at 20 C: the loss `I² R_20 (1 + alpha (T_w - 20))` grows with the
    /// winding temperature, a negative conductance `g = I² R_20 alpha` from the winding node
    /// that slows the network (`None` past thermal runaway, where no steady state exists).
    pub fn time_constants_at(&self, current: f64, r20: f64) -> Option<(f64, f64)> {
        self.steady(current, r20)?;
        Some(self.time_constants_with(current * current * r20 * COPPER_ALPHA))
    }

    fn time_constants_with(&self, g: f64) -> (f64, f64) {
        let (rwh, rha, cw, ch) = (
            self.winding_to_housing,
            self.housing_to_ambient,
            self.winding_capacity,
            self.housing_capacity,
        );
        if rwh == 0.0 {
            return (rha * (cw + ch) / (1.0 - g * rha), 0.0);
        }
        // A = [[-(1/Rwh - g)/Cw, 1/(Rwh Cw)], [1/(Rwh Ch), -(1/Rwh + 1/Rha)/Ch]]
        let a = (1.0 / rwh - g) / cw;
        let d = (1.0 / rwh + 1.0 / rha) / ch;
        let trace = a + d;
        let det = a * d - 1.0 / (rwh * rwh * cw * ch);
        let disc = (trace * trace - 4.0 * det).max(0.0).sqrt();
        // Stable roots of l^2 - trace l + det = 0 (both positive).
        let big = 0.5 * (trace + disc);
        let small = det / big;
        (1.0 / small, 1.0 / big)
    }

    /// The rates `(dT_w/dt, dT_h/dt)` (K/s) of the network at winding and housing temperatures
    /// `winding`, `housing` (C) with the loss `loss` (W) generated in the winding (the equations
    /// of the module documentation).
    #[inline]
    pub fn rates(&self, winding: f64, housing: f64, loss: f64) -> (f64, f64) {
        let through = (winding - housing) / self.winding_to_housing;
        let out = (housing - self.ambient) / self.housing_to_ambient;
        (
            (loss - through) / self.winding_capacity,
            (through - out) / self.housing_capacity,
        )
    }
}

/// `R(T) = r20 (1 + alpha (T - 20))` (ohm) of copper at `temperature` (C).
#[inline]
pub fn copper_resistance(r20: f64, temperature: f64) -> f64 {
    r20 * (1.0 + COPPER_ALPHA * (temperature - REFERENCE_C))
}

/// The remanence factor `B_r(T) / B_r,20 = 1 + beta (T - 20)` of NdFeB at `temperature` (C).
#[inline]
pub fn remanence_factor(temperature: f64) -> f64 {
    1.0 + NDFEB_BETA * (temperature - REFERENCE_C)
}

/// `1 / (h A)` (K/W): convection at `h` (W/(m² K)) from a surface of area `area` (m²).
#[inline]
pub fn convective_resistance(h: f64, area: f64) -> f64 {
    1.0 / (h * area)
}

/// Radial conduction resistance (K/W) from the mean temperature of an annular winding
/// `r_inner..r_outer`, `length` long, of conductivity `k` with uniform generation to its outer
/// face (see the module documentation; `r_inner = 0` is the solid limit `1 / (8 pi k L)`).
pub fn winding_conduction_resistance(r_inner: f64, r_outer: f64, length: f64, k: f64) -> f64 {
    let scale = 1.0 / (2.0 * core::f64::consts::PI * k * length);
    if r_inner == 0.0 {
        return 0.25 * scale;
    }
    let (a2, b2) = (r_inner * r_inner, r_outer * r_outer);
    let w = b2 - a2;
    scale * (0.25 - a2 / (2.0 * w) + a2 * a2 * (r_outer / r_inner).ln() / (w * w))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn network() -> ThermalNetwork {
        ThermalNetwork {
            winding_to_housing: 0.7,
            housing_to_ambient: 2.3,
            winding_capacity: 40.0,
            housing_capacity: 300.0,
            ambient: 25.0,
        }
    }

    #[test]
    fn steady_state_is_the_fixed_point_of_the_loss() {
        // Independent route: iterate T -> T_a + I² R(T) R_th to convergence.
        let n = network();
        let (i, r20) = (1.5, 3.0);
        let s = n.steady(i, r20).unwrap();
        let mut t = n.ambient;
        for _ in 0..200 {
            t = n.ambient + i * i * copper_resistance(r20, t) * n.total_resistance();
        }
        assert!((s.winding - t).abs() < 1e-9, "{} {t}", s.winding);
        assert!((s.housing - (n.ambient + s.loss * 2.3)).abs() < 1e-12);
        assert!(n.steady(100.0, r20).is_none(), "runaway");
    }

    #[test]
    fn continuous_current_reaches_the_limit() {
        let n = network();
        for &r20 in &[0.5, 3.0, 40.0] {
            let ic = n.continuous_current(r20, DEFAULT_LIMIT_C);
            let s = n.steady(ic, r20).unwrap();
            assert!((s.winding - DEFAULT_LIMIT_C).abs() < 1e-6, "{}", s.winding);
        }
        assert_eq!(n.continuous_current(1.0, 20.0), 0.0);
    }

    #[test]
    fn conduction_resistance_matches_quadrature_of_the_profile() {
        let (a, b, k, l) = (0.02, 0.03, 0.8, 0.01);
        // Mean of T(r) over the annulus by a fine midpoint rule, per unit loss.
        let q = 1.0;
        let t = |r: f64| q / (4.0 * k) * (b * b - r * r) + q * a * a / (2.0 * k) * (r / b).ln();
        let n = 200_000;
        let h = (b - a) / n as f64;
        let integral: f64 = (0..n)
            .map(|j| {
                let r = a + (j as f64 + 0.5) * h;
                t(r) * r * h
            })
            .sum();
        let mean = 2.0 * integral / (b * b - a * a);
        let loss = q * core::f64::consts::PI * (b * b - a * a) * l;
        let want = mean / loss;
        let got = winding_conduction_resistance(a, b, l, k);
        assert!((got / want - 1.0).abs() < 1e-8, "{got} {want}");
        let solid = winding_conduction_resistance(0.0, b, l, k);
        assert!((solid - 1.0 / (8.0 * core::f64::consts::PI * k * l)).abs() < 1e-15);
    }

    #[test]
    fn time_constants_of_merged_and_split_nodes() {
        let n = network();
        let (slow, fast) = n.time_constants();
        assert!(slow > fast && fast > 0.0);
        // Product of the eigenvalues = det = 1 / (Rwh Cw Rha Ch).
        let det = 1.0 / (0.7 * 40.0 * 2.3 * 300.0);
        assert!((1.0 / (slow * fast) / det - 1.0).abs() < 1e-12);
        let merged = ThermalNetwork {
            winding_to_housing: 0.0,
            ..n
        };
        assert_eq!(merged.time_constants(), (2.3 * 340.0, 0.0));
    }

    #[test]
    fn time_constants_with_the_resistance_following_temperature() {
        let n = network();
        let (i, r20) = (1.5, 3.0);
        let (slow, fast) = n.time_constants_at(i, r20).unwrap();
        // Independent route: the characteristic polynomial of the matrix with the winding's
        // negative conductance g, l^2 + (a + d) l + (a d - b c) with a = (1/Rwh - g)/Cw ...
        let g = i * i * r20 * COPPER_ALPHA;
        let (a, b) = ((1.0 / 0.7 - g) / 40.0, 1.0 / (0.7 * 40.0));
        let (c, d) = (1.0 / (0.7 * 300.0), (1.0 / 0.7 + 1.0 / 2.3) / 300.0);
        for tau in [slow, fast] {
            let l = -1.0 / tau;
            let p = l * l + (a + d) * l + (a * d - b * c);
            assert!(p.abs() < 1e-12 * (a * d), "{tau} {p}");
        }
        assert!(
            slow > n.time_constants().0,
            "the growing loss slows the network"
        );
        assert_eq!(n.time_constants_at(0.0, r20), Some(n.time_constants()));
        assert!(n.time_constants_at(100.0, r20).is_none());
    }

    #[test]
    fn rates_vanish_at_the_steady_state() {
        let n = network();
        let s = n.steady(1.5, 3.0).unwrap();
        let (dw, dh) = n.rates(s.winding, s.housing, s.loss);
        assert!(dw.abs() < 1e-12 && dh.abs() < 1e-12, "{dw} {dh}");
        let (dw, dh) = n.rates(n.ambient, n.ambient, 40.0);
        assert_eq!((dw, dh), (1.0, 0.0));
    }
}
