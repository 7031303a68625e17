//! [`IsolatorParams`], every parameter of the isolator, with hevis's defaults: the two-stack
//! prototype under a 60 kg load, the Table 5.3 force law, and the pneumatic spring the thesis gives
//! no data for ([`default_pneumatic`], its loss peak at [`DEFAULT_LOSS_PEAK_HZ`]).

use super::coils::{CurrentLoop, StackCoils};
use crate::controller::{Amplifier, Case, Penalty};
use crate::friction::Friction;
use crate::stack_force::CurveFit;
use hevis_hydraulics::pneumatic::PneumaticSpringParams;
use hevis_hydraulics::twin_tube::PSI;

/// Every parameter of the isolator (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsolatorParams {
    /// Isolation case.
    pub case: Case,
    /// Number of stacks `n` (>= 2), the base stack included.
    pub stacks: usize,
    /// Mass of each moving stack (kg).
    pub stack_mass: f64,
    /// Load (dead) mass on the top stack in case `T_a` (kg; ignored in case `T_f`).
    pub load_mass: f64,
    /// Constant external force on the top stack in case `T_a` (N, up).
    pub external_force: f64,
    /// Gap of the top pair with the top locked, case `T_f` (m).
    pub locked_gap: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: f64,
    /// The electromagnetic force law.
    pub force_model: CurveFit,
    /// The pneumatic spring's physical parameters.
    pub pneumatic: PneumaticSpringParams,
    /// Whether the auxiliary tank is connected.
    pub tank: bool,
    /// Friction between each moving stack and the guide (eq 5.20).
    pub friction: Friction,
    /// The current amplifier.
    pub amplifier: Amplifier,
    /// The penalty function of eq 5.27.
    pub penalty: Penalty,
    /// Controller sample period `T_s` (s).
    pub sample_period: f64,
    /// The stacks' coils: their circuit and thermal network.
    pub coils: StackCoils,
    /// Whether the current loop's time constant is the amplifier's or the coils' `L/R`.
    pub current_loop: CurrentLoop,
}

/// hevis's default pneumatic spring for the isolator (the thesis gives no pneumatic data):
/// the 120 mm stack face as effective area, 1 psi gauge (so that the Table 5.3 magnetic spring
/// still carries most of the 62 kg of load and top stack, at a 7.5 mm gap), 0.5 l of gas in the
/// spring (the air gap, the shell and the hose), a 0.5 l tank, n = 1.4, and the flow resistance
/// that puts the pneumatic loss peak at [`DEFAULT_LOSS_PEAK_HZ`], near the passive resonance,
/// where a designer would put it.
pub fn default_pneumatic() -> PneumaticSpringParams {
    let base = PneumaticSpringParams::default();
    let mut p = PneumaticSpringParams {
        initial_pressure: base.atmospheric_pressure + DEFAULT_GAUGE_PRESSURE,
        spring_volume: 0.5e-3,
        tank_volume: 0.5e-3,
        ..base
    };
    // (1 + lambda) k1 / c_n = w_peak with c_n = R A^2 W0 and k1 = n A^2 P0 / V_a.
    let lambda = p.spring_volume / p.tank_volume;
    let k1_over_area2 = p.polytropic_index * p.initial_pressure / p.spring_volume;
    let specific_weight = p.gas_density() * hevis_hydraulics::pneumatic::STANDARD_GRAVITY;
    let omega = core::f64::consts::TAU * DEFAULT_LOSS_PEAK_HZ;
    p.flow_resistance = (1.0 + lambda) * k1_over_area2 / (omega * specific_weight);
    p
}

/// The default pneumatic spring's gauge pressure (Pa): 1 psi.
pub const DEFAULT_GAUGE_PRESSURE: f64 = 1.0 * PSI;

/// The default pneumatic spring's loss-peak frequency (Hz).
pub const DEFAULT_LOSS_PEAK_HZ: f64 = 5.0;

impl Default for IsolatorParams {
    /// Two stacks (the prototype), 2 kg top stack, 60 kg load (the nominal 600 N), Table 5.3
    /// force law, [`default_pneumatic`] with its tank, 150 N s/m viscous and 2 N Coulomb friction
    /// over 1 mm/s (the o-ring and the bushing; the thesis gives no values), the default
    /// [`Amplifier`] (an ideal current source, +-2.5 A) and [`Penalty`], a 4 mm locked gap,
    /// 1 kHz sampling, the stack model's coils ([`StackCoils::default`]) in parallel, the
    /// amplifier's own current loop.
    fn default() -> Self {
        Self {
            case: Case::Acceleration,
            stacks: 2,
            stack_mass: 2.0,
            load_mass: 60.0,
            external_force: 0.0,
            locked_gap: 4e-3,
            gravity: hevis_model::units::STANDARD_GRAVITY,
            force_model: CurveFit::table_5_3(),
            pneumatic: default_pneumatic(),
            tank: true,
            friction: Friction::new(150.0, 2.0, 1e-3).unwrap_or_else(|_| Friction::none()),
            amplifier: Amplifier::default(),
            penalty: Penalty::default(),
            sample_period: 1e-3,
            coils: StackCoils::default(),
            current_loop: CurrentLoop::Given,
        }
    }
}
