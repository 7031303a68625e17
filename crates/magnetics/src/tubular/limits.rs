//! The damper's thermal and demagnetisation limits: the steady temperature of its most loaded
//! coil at the operating point, the damping in that hot state, the continuous rating at a
//! winding class limit, and the magnets' demagnetisation margin.
//!
//! # Thermal network of one coil
//! [`crate::thermal`]'s two-node network, per coil: radial conduction across the winding
//! `r_a..r_c`, `tau / 3` long, from its mean temperature to the conductor tube (the housing,
//! adiabatic bore: the coil's inner face looks at the air gap and the moving armature), then
//! convection from the tube's outer surface `2 pi r_p tau / 3` to the ambient. Every coil has
//! its own network and no heat flows between coils (axial flow neglected), so the most loaded
//! coil, the one with the largest RMS current, is the hottest; with every coil equally loaded
//! the per-coil networks are the whole machine's.
//!
//! # Hot operating point (a coupled fixed point, solved by iteration)
//! The coil current at a given stroke depends on the temperatures: the winding's resistance
//! rises 0.393 %/K ([`crate::thermal::COPPER_ALPHA`]), and the magnets, at the housing
//! temperature, lose 0.12 %/K of remanence ([`crate::thermal::NDFEB_BETA`]), which lowers the
//! back-EMF. The hot state is the same design with its conductivity divided by
//! `1 + alpha (T_w - 20)` and its remanence multiplied by `1 + beta (T_h - 20)` (the
//! inductance held at its value at 20 C; the load resistors stay cold), evaluated by the
//! point's own method. With one coil's loss `P(T_w) = R(T_w) I(T_w)²` and
//! `T_h - T_a = (T_w - T_a) R_ha / R_th`, the winding temperature solves the scalar equation
//! `T_w = T_a + R_th P(T_w)`. It has no closed form once the impedance holds the load, the
//! inductance and the remanence, so [`hot_operating_point`] solves it by a safeguarded secant
//! (bracketed, bisection when the secant leaves the bracket) to a residual of 1e-11 K; a few evaluations
//! of the method. For the short circuit the loss falls as the resistance rises (`I ≈ K v / R`),
//! so the iteration always has a root; a large load makes the loss grow with the resistance,
//! and when no steady state exists with the magnets below their Curie temperature (310 C) and
//! the copper below its melting point (thermal runaway, or a coil that burns: the sweep's
//! status `no_steady_temperature`) the result is `None`.
//!
//! # Continuous rating
//! `I_c` is the current whose steady winding temperature is the limit
//! ([`crate::thermal::ThermalNetwork::continuous_current`], closed form). The design at the
//! limit temperature (and the housing temperature that goes with it) is evaluated at the
//! point's stroke; the back-EMF and so every current are linear in the velocity, so the
//! velocity amplitude at which the most loaded coil carries `I_c` is `v0 I_c / I(v0)` and the
//! peak force there `F(v0) I_c / I(v0)`. Exact for the small-stroke methods; for the dynamic
//! model the current waveform of the point's stroke is kept (its amplitude scaled).
//!
//! # Demagnetisation (an estimate: the arrangement has iron)
//! The magnets are axially magnetised rings between iron poles, so the air-core field kernels
//! cannot give a magnet's own and its neighbours' field: the poles carry that flux. The
//! magnet's own reverse field is the lumped circuit's operating point instead,
//! `-H_m = (B_rem - B_m) / (mu0 mu_rec)` (uniform over the magnet, at the housing temperature's
//! remanence). The coils' field is taken from the thick-coil kernels (air core, which ignores
//! the poles' shunting of the coils' flux: pessimistic) on an `n x n` Gauss-Legendre grid
//! inside each magnet at the armature's mean position, every coil at the most loaded coil's
//! peak current with the sign that opposes the magnet at that sample (an upper bound: the
//! three phases never peak together). The margin is the grade's intrinsic coercivity at the
//! housing temperature minus the largest reverse field over every magnet.

use super::damper::{perform, Excitation, Model, TubularDamper};
use super::dynamic::Workspace;
use super::electrical::InductanceModel;
use super::error::DamperError;
use super::machine::{Machine, Performance};
use crate::body::{Body, Coil};
use crate::demag::{DemagSettings, MagnetGrade};
use crate::field::body_field;
use crate::force::DEFAULT_COIL_ORDER;
use crate::quadrature::{shared_rule, GaussLegendre};
use crate::thermal::{self, ThermalNetwork, ThermalSettings};
use crate::MU0;

/// Convergence of the hot winding temperature: the residual `T_a + R_th P(T) - T` (K).
const TOLERANCE_K: f64 = 1e-11;
/// Most evaluations of the method the fixed point may take.
const MAX_EVALUATIONS: usize = 200;
/// The highest winding temperature modelled (C): copper's melting point.
const COPPER_MELTING_C: f64 = 1085.0;
/// The highest magnet temperature modelled (C): sintered NdFeB's Curie temperature (about
/// 310 C), where the linear remanence law has long stopped holding.
const NDFEB_CURIE_C: f64 = 310.0;

impl Machine {
    /// One coil's thermal network (see the module documentation).
    pub fn thermal_network(&self, settings: &ThermalSettings) -> ThermalNetwork {
        let g = &self.geometry;
        settings.network(
            g.coil_inner_radius,
            g.tube_inner_radius,
            g.tube_outer_radius,
            g.pitch() / 3.0,
        )
    }
}

impl TubularDamper {
    /// The design with its copper at `winding` C and its magnets at `magnet` C, the coil
    /// inductance held at `inductance` (H, its value at 20 C).
    pub fn at_temperature(&self, inductance: f64, winding: f64, magnet: f64) -> TubularDamper {
        let mut hot = self.clone();
        hot.conductivity = self.conductivity / thermal::copper_resistance(1.0, winding);
        hot.magnet.remanence = self.magnet.remanence * thermal::remanence_factor(magnet);
        hot.inductance = InductanceModel::Given(inductance);
        hot
    }
}

/// One steady thermal state of the damper and its performance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HotState {
    /// Winding temperature of the most loaded coil (C).
    pub winding: f64,
    /// Housing (and magnet) temperature (C).
    pub housing: f64,
    /// The machine at those temperatures (its coil resistance is the hot one).
    pub machine: Machine,
    /// Force, power and coil currents at those temperatures.
    pub performance: Performance,
    /// `F_max / v_max` with the loads shorted at those temperatures (N s/m).
    pub damping_short: f64,
}

/// The continuous rating at the winding limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousRating {
    /// Current whose steady winding temperature is the limit (A, RMS).
    pub current: f64,
    /// Velocity amplitude at which the most loaded coil carries it (m/s).
    pub velocity: f64,
    /// Peak force at that velocity (N).
    pub force: f64,
    /// The state at the limit, evaluated at the point's stroke.
    pub state: HotState,
}

/// Evaluates `design` by `model` at the temperatures of a winding at `winding` C in
/// `network`: the housing then sits at `T_a + (T_w - T_a) R_ha / R_th`.
struct Heated<'a> {
    design: &'a TubularDamper,
    excitation: &'a Excitation,
    model: Model,
    network: ThermalNetwork,
    inductance: f64,
    coupling: Option<Vec<f64>>,
}

impl Heated<'_> {
    fn housing(&self, winding: f64) -> f64 {
        let n = &self.network;
        n.ambient + (winding - n.ambient) * n.housing_to_ambient / n.total_resistance()
    }

    fn state(&self, winding: f64, ws: &mut Workspace) -> Result<Option<HotState>, DamperError> {
        let housing = self.housing(winding);
        if !(housing <= NDFEB_CURIE_C && winding <= COPPER_MELTING_C)
            || thermal::copper_resistance(1.0, winding) <= 0.0
        {
            return Ok(None);
        }
        let hot = self
            .design
            .at_temperature(self.inductance, winding, housing);
        let machine = hot.build()?;
        let (performance, damping_short) = perform(
            &machine,
            self.excitation,
            self.model,
            self.coupling.as_deref(),
            ws,
        )?;
        Ok(Some(HotState {
            winding,
            housing,
            machine,
            performance,
            damping_short,
        }))
    }

    /// `T_a + R_th P(T) - T` with the state at `T`, or `None` past the magnets' ceiling.
    fn residual(
        &self,
        winding: f64,
        ws: &mut Workspace,
    ) -> Result<Option<(f64, HotState)>, DamperError> {
        Ok(self.state(winding, ws)?.map(|s| {
            let i = s.performance.coil_current_rms;
            let loss = s.machine.coil_resistance * i * i;
            (
                self.network.ambient + self.network.total_resistance() * loss - winding,
                s,
            )
        }))
    }
}

fn heated<'a>(
    design: &'a TubularDamper,
    excitation: &'a Excitation,
    model: Model,
    settings: &ThermalSettings,
) -> Result<(Heated<'a>, Machine), DamperError> {
    excitation.validate()?;
    let cold = design.build()?;
    let coupling = match model {
        Model::Coupled | Model::CoupledDynamic(_) => Some(super::coupled::coil_coupling(&cold)?),
        _ => None,
    };
    Ok((
        Heated {
            design,
            excitation,
            model,
            network: cold.thermal_network(settings),
            inductance: cold.coil_inductance,
            coupling,
        },
        cold,
    ))
}

/// The steady hot operating point of `design` under `excitation` by `model` (see the module
/// documentation); `None` when there is no steady state with the housing (and the magnets)
/// below NdFeB's Curie temperature (310 C) and the winding below copper's melting point
/// (1085 C).
pub fn hot_operating_point(
    design: &TubularDamper,
    excitation: &Excitation,
    model: Model,
    settings: &ThermalSettings,
    ws: &mut Workspace,
) -> Result<Option<HotState>, DamperError> {
    let (h, _) = heated(design, excitation, model, settings)?;
    h.operating_point(ws)
}

impl Heated<'_> {
    /// [`hot_operating_point`] of this design.
    fn operating_point(&self, ws: &mut Workspace) -> Result<Option<HotState>, DamperError> {
        let ceiling = {
            // The winding temperature whose housing reaches the magnets' ceiling.
            let n = &self.network;
            let magnets = n.ambient
                + (NDFEB_CURIE_C - n.ambient) * n.total_resistance() / n.housing_to_ambient;
            magnets.min(COPPER_MELTING_C)
        };
        let mut lo = self.network.ambient;
        let mut hi: Option<f64> = None;
        let (mut prev, mut g_prev) = (f64::NAN, f64::NAN);
        let mut t = lo;
        for _ in 0..MAX_EVALUATIONS {
            let Some((g, s)) = self.residual(t, ws)? else {
                return Ok(None);
            };
            if g.is_nan() {
                // Beyond the range of the arithmetic (the cold point's checks passed).
                return Ok(None);
            }
            if g.abs() < TOLERANCE_K {
                return Ok(Some(s));
            }
            if g > 0.0 {
                lo = t;
            } else {
                hi = Some(t);
            }
            if hi.is_some_and(|b| (b - lo).abs() < 1e-3 * TOLERANCE_K) {
                return Ok(Some(s));
            }
            // Secant through the last two points (a fixed-point step at the first).
            let secant = if prev.is_nan() {
                t + g
            } else {
                t - g * (t - prev) / (g - g_prev)
            };
            (prev, g_prev) = (t, g);
            t = match hi {
                // Kept inside the bracket, else bisection.
                Some(b) => {
                    if secant.is_finite() && secant > lo.min(b) && secant < lo.max(b) {
                        secant
                    } else {
                        0.5 * (lo + b)
                    }
                }
                None => {
                    if t >= ceiling {
                        // Still heating at the ceiling: runaway.
                        return Ok(None);
                    }
                    if secant.is_finite() && secant > t {
                        secant.min(ceiling)
                    } else {
                        (t + g).min(ceiling)
                    }
                }
            };
        }
        Ok(None)
    }
}

/// The continuous rating of `design` at the winding limit of `settings` (see the module
/// documentation); `None` when the state at the limit is past the magnets' ceiling or no coil
/// carries current.
pub fn continuous_rating(
    design: &TubularDamper,
    excitation: &Excitation,
    model: Model,
    settings: &ThermalSettings,
    ws: &mut Workspace,
) -> Result<Option<ContinuousRating>, DamperError> {
    let (h, cold) = heated(design, excitation, model, settings)?;
    rating(&h, &cold, settings, ws)
}

/// [`continuous_rating`] of the design of `h`, whose machine at 20 C is `cold`.
fn rating(
    h: &Heated<'_>,
    cold: &Machine,
    settings: &ThermalSettings,
    ws: &mut Workspace,
) -> Result<Option<ContinuousRating>, DamperError> {
    let excitation = h.excitation;
    let current = h
        .network
        .continuous_current(cold.coil_resistance, settings.winding_limit);
    let limit = settings.winding_limit.max(h.network.ambient);
    let Some(state) = h.state(limit, ws)? else {
        return Ok(None);
    };
    let i = state.performance.coil_current_rms;
    if i.is_nan() || i <= 0.0 {
        return Ok(None);
    }
    let ratio = current / i;
    Ok(Some(ContinuousRating {
        current,
        velocity: excitation.omega() * excitation.amplitude * ratio,
        force: state.performance.force_max * ratio,
        state,
    }))
}

/// The magnets of `machine` at the armature's mean position: `(z_low, z_high, sign of J)`.
pub fn magnet_spans(machine: &Machine) -> Vec<(f64, f64, f64)> {
    let g = &machine.geometry;
    let poles = machine.layout.poles();
    let length = poles as f64 * g.pole_length + (poles - 1) as f64 * g.magnet_length;
    (0..poles - 1)
        .map(|j| {
            let low = machine.armature_offset - 0.5 * length + j as f64 * g.pitch() + g.pole_length;
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            (low, low + g.magnet_length, sign)
        })
        .collect()
}

/// The coils of `machine` as field sources, each at `current` (A).
pub fn coil_bodies(machine: &Machine, current: f64) -> Vec<Body> {
    let w = machine.winding.window;
    (0..machine.layout.coils())
        .map(|k| {
            let (a, b) = (machine.layout.edge(k), machine.layout.edge(k + 1));
            Body::Coil(Coil {
                r_inner: w.inner_radius,
                r_outer: w.outer_radius,
                height: b - a,
                z_center: 0.5 * (a + b),
                turns: machine.winding.turns,
                current,
            })
        })
        .collect()
}

/// The coils' largest reverse field at `(r, z)` (A/m): every coil at `peak` amperes with the
/// sign that opposes the magnet there, `sum_k |B_z,k| / mu0`.
pub fn coil_reverse_field(coils: &[Body], r: f64, z: f64, rule: &GaussLegendre) -> f64 {
    coils
        .iter()
        .map(|c| body_field(c, r, z, rule).1.abs())
        .sum::<f64>()
        / MU0
}

/// The demagnetisation margin (A/m) of `machine`'s magnets (see the module documentation):
/// `grade`'s coercivity at `housing` C minus the largest reverse field, the coils at the
/// most loaded coil's `peak` current, sampled on `samples x samples` Gauss nodes inside each
/// magnet (`1..=64`), thick coils integrated by `rule`.
pub fn demag_margin(
    machine: &Machine,
    grade: &MagnetGrade,
    housing: f64,
    peak: f64,
    samples: usize,
    rule: &GaussLegendre,
) -> f64 {
    let own = -machine.circuit.magnet_field_strength;
    let coils = coil_bodies(machine, peak.abs());
    let grid = shared_rule(samples);
    let g = &machine.geometry;
    let mut worst = f64::NEG_INFINITY;
    for (low, high, _) in magnet_spans(machine) {
        for (r, _) in grid.on_interval(g.shaft_radius, g.magnet_radius) {
            for (z, _) in grid.on_interval(low, high) {
                worst = worst.max(coil_reverse_field(&coils, r, z, rule));
            }
        }
    }
    grade.coercivity_at(housing) - (own + worst)
}

/// Every limit of one design point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// The hot operating point (`None`: no steady temperature, see [`hot_operating_point`]).
    pub hot: Option<HotState>,
    /// The continuous rating (`None`: no state at the limit, or no current).
    pub rating: Option<ContinuousRating>,
    /// The magnets' demagnetisation margin at the hot operating point (A/m; `None`: not
    /// asked for, or no hot operating point).
    pub demag_margin: Option<f64>,
}

/// [`hot_operating_point`], [`continuous_rating`] and, with `demag.demag_samples > 0`,
/// [`demag_margin`] at the hot operating point (its housing temperature, its most loaded
/// coil's peak current).
pub fn limits(
    design: &TubularDamper,
    excitation: &Excitation,
    model: Model,
    thermal: &ThermalSettings,
    demag: &DemagSettings,
    ws: &mut Workspace,
) -> Result<Limits, DamperError> {
    // One cold machine and one set of coil couplings for both.
    let (h, cold) = heated(design, excitation, model, thermal)?;
    let hot = h.operating_point(ws)?;
    let rating = rating(&h, &cold, thermal, ws)?;
    let demag_margin = match hot {
        Some(h) if demag.demag_samples > 0 => Some(demag_margin(
            &h.machine,
            &demag.grade(),
            h.housing,
            h.performance.coil_current_peak,
            demag.demag_samples,
            shared_rule(DEFAULT_COIL_ORDER),
        )),
        _ => None,
    };
    Ok(Limits {
        hot,
        rating,
        demag_margin,
    })
}

#[cfg(test)]
#[path = "limits_tests.rs"]
mod tests;
