//! The tubular damper as a sweepable model (`hevis sweep damper`): its inputs in the flags'
//! units (lengths in millimetres at scale 1), its result columns, and the
//! [`hevis_model::Study`] that maps them onto [`DamperStudy`].
//!
//! The defaults are the thesis prototype as designed ([`TubularDamper::default`]: 275 turns of
//! AWG 28, 5.96e7 S/m, `r_a = 20.4 mm`), excited as in thesis figure 3.8
//! ([`Excitation::default`]: 10 Hz, 3.82 mm, coils shorted, standard connection). The lumped
//! circuit's options (fringing, return path, flux profile) belong to the lumped and dynamic
//! methods; the time stepping to the dynamic and finite-element methods; the mesh, tube
//! overhang and positions to the finite elements. Each method's rows carry its own columns.
//!
//! Cross-input rules (radii in the order `r_s < r_w < r_a < r_c < r_p`, a saturating iron's
//! permeability above 1, whole quarter-cycles of time steps, an odd number of positions) are
//! usage errors.

use std::cell::RefCell;

use super::circuit::MagnetMaterial;
use super::damper::{
    Excitation, Model, TubularDamper, PROTOTYPE_COIL_TIME_CONSTANT_S, PROTOTYPE_FILL_FACTOR,
};
use super::dynamic::{DynamicOptions, Workspace};
use super::electrical::InductanceModel;
use super::limits::limits;
use super::linkage::FluxProfile;
use super::machine::Connection;
use super::study::{DamperMethod, DamperOutcome, DamperStudy};
use crate::demag::DemagSettings;
use crate::fem::tubular::TubularFemOptions;
use crate::fem::FemSettings;
use crate::materials::{AtanLaw, IronLaw};
use crate::thermal::ThermalSettings;
use crate::winding::{TurnsSpec, MAX_FILL_FACTOR};
use hevis_model::bounds::{
    CONDUCTIVITY_S_PER_M, FLUX_DENSITY_T, FREQUENCY_HZ, LENGTH_MM, RATIO, RESISTANCE_OHM, TIME_S,
};
use hevis_model::{Choice, Domain, Inputs, Outputs, Status, Study};

/// The method of a damper design point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum DamperMethodName {
    /// The lumped circuit and the small-stroke closed form.
    Lumped,
    /// The coil-by-coil time-domain model.
    Dynamic,
    /// The small-stroke closed form with the full inductance matrix (air-core mutual coupling
    /// between the coils).
    Coupled,
    /// The coil-by-coil time-domain model with the full inductance matrix, at any stroke.
    #[choice(name = "coupled-dynamic")]
    CoupledDynamic,
    /// The field by finite elements.
    #[choice(describe = "finite-element")]
    Fem,
}

/// The coil inductance estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum DamperInductance {
    /// Long solenoid (the thesis's eq 2.43).
    Solenoid,
    /// Wheeler's multilayer air core.
    Wheeler,
    /// `L = alpha R`.
    Alpha,
}

impl DamperInductance {
    /// The choice that names `model`.
    pub fn of(model: InductanceModel) -> DamperInductance {
        match model {
            InductanceModel::LongSolenoid => DamperInductance::Solenoid,
            InductanceModel::Wheeler => DamperInductance::Wheeler,
            // The sweep gives a fixed inductance through its time constant.
            InductanceModel::Alpha(_) | InductanceModel::Given(_) => DamperInductance::Alpha,
        }
    }
}

/// The iron law of poles and tube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum DamperIron {
    /// Linear iron.
    Linear,
    /// The atan saturation law.
    Atan,
}

impl DamperIron {
    /// The choice that names `iron` (a table is not a choice of the sweep).
    pub fn of(iron: &IronLaw) -> DamperIron {
        match iron {
            IronLaw::Linear { .. } => DamperIron::Linear,
            IronLaw::Atan(_) | IronLaw::Table(_) => DamperIron::Atan,
        }
    }
}

/// The prototype's iron permeability (the linear law's, or the saturating law's initial one).
pub fn prototype_iron_permeability() -> f64 {
    match TubularDamper::default().iron {
        IronLaw::Linear {
            relative_permeability,
        } => relative_permeability,
        IronLaw::Atan(law) => law.initial_relative_permeability,
        IronLaw::Table(_) => AtanLaw::default().initial_relative_permeability,
    }
}

/// The prototype's given turns (0: as many as fit).
pub fn prototype_turns() -> f64 {
    match TubularDamper::default().turns {
        TurnsSpec::Given(n) => n,
        TurnsSpec::FromFill(_) => 0.0,
    }
}

/// The prototype's smoothing half-width (0: the square profile).
pub fn prototype_smoothing() -> f64 {
    match TubularDamper::default().flux_profile {
        FluxProfile::Square => 0.0,
        FluxProfile::Smoothed { half_width } => half_width,
    }
}

/// The inputs of `hevis sweep damper`: the design ratios and operating point first (the design
/// card's columns), then geometry, winding, materials and method options.
#[derive(Clone, Debug, PartialEq, Inputs)]
#[inputs(method = model)]
pub struct DamperInputs {
    /// magnet to pole length ratio tau_m/tau_i
    #[input(
        default = TubularDamper::default().magnet_to_pole_ratio,
        domain = Domain::positive_up_to(RATIO)
    )]
    pub tau_m_over_tau_i: f64,
    /// pitch tau = tau_m + tau_i (mm, at scale 1)
    #[input(unit = "mm", default = TubularDamper::default().pitch, domain = Domain::positive_up_to(LENGTH_MM))]
    pub tau: f64,
    /// coil wire gauge (AWG, 0-40; fractional gauges follow the AWG law)
    #[input(default = TubularDamper::default().awg, domain = Domain::closed(0.0, 40.0))]
    pub awg: f64,
    /// scale factor Sc multiplying every length (not the wire gauge; thesis eqs 2.45-2.47)
    #[input(default = TubularDamper::default().scale, domain = Domain::positive_up_to(RATIO))]
    pub scale: f64,
    /// stroke frequency (Hz)
    #[input(unit = "Hz", default = Excitation::default().frequency, domain = Domain::positive_up_to(FREQUENCY_HZ))]
    pub freq: f64,
    /// stroke amplitude (mm)
    #[input(unit = "mm", default = Excitation::default().amplitude, domain = Domain::positive_up_to(LENGTH_MM))]
    pub amp: f64,
    /// load resistance per coil (standard) or per load branch (star, delta) (ohm; 0 = short circuit)
    #[input(
        unit = "ohm",
        default = Excitation::default().load_resistance,
        domain = Domain::non_negative_up_to(RESISTANCE_OHM)
    )]
    pub r_ext: f64,
    /// coil connection: standard (each coil on its own load), star or delta (thesis figure 3.7)
    #[input(default = Excitation::default().connection)]
    pub connection: Connection,
    /// lumped (circuit and small-stroke closed form, no time stepping), dynamic (coil-by-coil time domain) or fem (finite-element force constants in the small-stroke closed form, about 1 s a point); also coupled (the small-stroke closed form with the coils' mutual inductance) and coupled-dynamic (the time domain with it, any stroke)
    #[input(default = "lumped")]
    pub model: DamperMethodName,
    /// shaft radius r_s (mm, at scale 1)
    #[input(
        unit = "mm",
        default = TubularDamper::default().shaft_radius,
        domain = Domain::non_negative_up_to(LENGTH_MM),
        below = rw,
        what = "shaft radius r_s"
    )]
    pub rs: f64,
    /// magnet and pole outer radius r_w (mm, at scale 1)
    #[input(
        unit = "mm",
        default = TubularDamper::default().magnet_radius,
        domain = Domain::positive_up_to(LENGTH_MM),
        below = ra,
        what = "magnet radius r_w"
    )]
    pub rw: f64,
    /// coil inner radius r_a (mm, at scale 1; not published, 20.4 fits 7.97 ohm and alpha = 0.00321 s)
    #[input(
        unit = "mm",
        default = TubularDamper::default().coil_inner_radius,
        domain = Domain::positive_up_to(LENGTH_MM),
        below = rc,
        what = "coil inner radius r_a"
    )]
    pub ra: f64,
    /// conductor-tube inner radius r_c = coil outer radius (mm, at scale 1)
    #[input(
        unit = "mm",
        default = TubularDamper::default().tube_inner_radius,
        domain = Domain::positive_up_to(LENGTH_MM),
        below = rp,
        what = "tube inner radius r_c"
    )]
    pub rc: f64,
    /// conductor-tube outer radius r_p (mm, at scale 1)
    #[input(
        unit = "mm",
        default = TubularDamper::default().tube_outer_radius,
        domain = Domain::positive_up_to(LENGTH_MM),
        what = "tube outer radius r_p"
    )]
    pub rp: f64,
    /// iron poles of the armature (magnets = poles - 1)
    #[input(
        default = TubularDamper::default().poles as f64,
        domain = Domain::closed(2.0, 16.0).integers()
    )]
    pub poles: usize,
    /// coils in each of the three phases
    #[input(
        default = TubularDamper::default().coils_per_phase as f64,
        domain = Domain::closed(1.0, 16.0).integers()
    )]
    pub coils_per_phase: usize,
    /// turns of each coil, or 0 = as many whole turns as fit the window at --fill-factor (275 at the defaults; the built prototype has 245); the output column turns is the count used
    #[input(
        default = prototype_turns(),
        domain = Domain::non_negative_up_to(1e9).integers(),
        alias = "turns"
    )]
    pub turns_given: f64,
    /// copper fill factor of the coil window, used when --turns is 0 (0.68 gives the designed 275 turns)
    #[input(
        default = PROTOTYPE_FILL_FACTOR,
        domain = Domain::open_closed(0.0, MAX_FILL_FACTOR)
    )]
    pub fill_factor: f64,
    /// wire conductivity (S/m; the built prototype's copper measured 5.3e7)
    #[input(
        unit = "S/m",
        name = "conductivity",
        default = TubularDamper::default().conductivity,
        domain = Domain::positive_up_to(CONDUCTIVITY_S_PER_M)
    )]
    pub conductivity: f64,
    /// coil inductance estimate: solenoid (long solenoid, the thesis's eq 2.43), wheeler (multilayer air core) or alpha (L = --coil-time-constant-s times R)
    #[input(default = DamperInductance::of(TubularDamper::default().inductance))]
    pub inductance: DamperInductance,
    /// L/R of one coil for --inductance alpha (s; the thesis quotes 0.00321; 0 = no inductance)
    #[input(unit = "s", default = PROTOTYPE_COIL_TIME_CONSTANT_S, domain = Domain::non_negative_up_to(TIME_S))]
    pub coil_time_constant: f64,
    /// magnet remanence B_rem (T; N42)
    #[input(
        unit = "T",
        default = MagnetMaterial::default().remanence,
        domain = Domain::positive_up_to(FLUX_DENSITY_T)
    )]
    pub brem: f64,
    /// relative recoil permeability of the magnets
    #[input(
        default = MagnetMaterial::default().recoil_permeability,
        domain = Domain::closed(1.0, RATIO)
    )]
    pub mu_rec: f64,
    /// iron law of poles and tube: linear (the thesis's) or atan (B = mu0 H + Js (2/pi) atan(pi mu0 (mu_iron - 1) H / (2 Js)))
    #[input(default = DamperIron::of(&TubularDamper::default().iron))]
    pub iron: DamperIron,
    /// relative permeability of the iron (the initial one for --iron atan, which needs it above 1)
    #[input(default = prototype_iron_permeability(), domain = Domain::closed(1.0, RATIO))]
    pub mu_iron: f64,
    /// saturation polarization J_s of --iron atan (T)
    #[input(
        unit = "T",
        default = AtanLaw::default().saturation_polarization,
        domain = Domain::positive_up_to(FLUX_DENSITY_T)
    )]
    pub js: f64,
    /// depth of a non-magnetic flux return path outside the tube (mm, at scale 1; 0 = none, the thesis's circuit; tau/pi is the natural value when the iron saturates)
    #[input(
        unit = "mm",
        default = TubularDamper::default().return_depth,
        domain = Domain::non_negative_up_to(LENGTH_MM),
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub return_depth: f64,
    /// air-gap fringing allowance c_f (0 = none; widens the gap flux length by c_f (r_c - r_w); trends only)
    #[input(
        default = TubularDamper::default().fringing,
        domain = Domain::non_negative_up_to(RATIO),
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub fringing: f64,
    /// half-width of the smoothed gap-flux profile (mm, at scale 1; 0 = square profile; r_c - r_w = 5.22 is the gap)
    #[input(
        unit = "mm",
        default = prototype_smoothing(),
        domain = Domain::non_negative_up_to(LENGTH_MM),
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub smoothing: f64,
    /// mean armature position relative to the stator centre (mm, at scale 1; not published, 0 = centred)
    #[input(unit = "mm", default = TubularDamper::default().armature_offset, domain = Domain::closed(-LENGTH_MM, LENGTH_MM))]
    pub offset: f64,
    /// time steps per cycle of --model dynamic (a multiple of 4); also of coupled-dynamic
    #[input(
        default = DynamicOptions::default().steps_per_cycle as f64,
        domain = Domain::closed(16.0, 1_048_576.0).integers(),
        methods = "dynamic,coupled-dynamic,fem"
    )]
    pub steps_per_cycle: usize,
    /// settled cycles recorded by --model dynamic (the periodic state is exact, so 1 suffices)
    #[input(
        default = DynamicOptions::default().cycles as f64,
        domain = Domain::closed(1.0, 1000.0).integers(),
        methods = "dynamic,coupled-dynamic,fem"
    )]
    pub cycles: usize,
    /// The finite elements' mesh and solver.
    #[input(flatten, methods = "fem")]
    pub fem: FemSettings,
    /// conductor tube beyond the coils at each end (fem; mm, at scale 1)
    #[input(
        unit = "mm",
        default = TubularFemOptions::default().tube_overhang,
        domain = Domain::non_negative_up_to(LENGTH_MM),
        methods = "fem"
    )]
    pub tube_overhang: f64,
    /// armature positions the field is solved at (fem): 1 = the mean position, force constants in the small-stroke closed form; an odd number from 3 = evenly over the stroke, interpolated, and the coil-by-coil time-domain model (--steps-per-cycle, --cycles) run on them, for strokes that cross the flux profile
    #[input(
        default = "1",
        domain = Domain::closed(1.0, 65.0).integers(),
        methods = "fem"
    )]
    pub fem_positions: usize,
    /// The thermal network's flags (`--ambient-C`, `--winding-limit-C`, ...), shared with the
    /// stack.
    #[input(flatten, methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub thermal: ThermalSettings,
    /// The demagnetisation check's flags (`--demag-samples`, `--coercivity-kA-per-m`, ...),
    /// shared with the stack.
    #[input(flatten, methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub demag: DemagSettings,
}

impl DamperInputs {
    /// The library's design, excitation and method of this point.
    pub fn design(&self) -> (TubularDamper, Excitation, DamperMethod) {
        let dynamic = DynamicOptions {
            steps_per_cycle: self.steps_per_cycle,
            cycles: self.cycles,
        };
        let method = match self.model {
            DamperMethodName::Lumped => DamperMethod::Lumped,
            DamperMethodName::Dynamic => DamperMethod::Dynamic(dynamic),
            DamperMethodName::Coupled => DamperMethod::Coupled,
            DamperMethodName::CoupledDynamic => DamperMethod::CoupledDynamic(dynamic),
            DamperMethodName::Fem => DamperMethod::Fem {
                options: TubularFemOptions {
                    tube_overhang: self.tube_overhang,
                    study: self.fem.study_options(),
                    ..TubularFemOptions::default()
                },
                positions: self.fem_positions,
                dynamic,
            },
        };
        let design = TubularDamper {
            shaft_radius: self.rs,
            magnet_radius: self.rw,
            coil_inner_radius: self.ra,
            tube_inner_radius: self.rc,
            tube_outer_radius: self.rp,
            pitch: self.tau,
            magnet_to_pole_ratio: self.tau_m_over_tau_i,
            scale: self.scale,
            poles: self.poles,
            coils_per_phase: self.coils_per_phase,
            magnet: MagnetMaterial {
                remanence: self.brem,
                recoil_permeability: self.mu_rec,
            },
            iron: match self.iron {
                DamperIron::Linear => IronLaw::linear(self.mu_iron),
                DamperIron::Atan => IronLaw::Atan(AtanLaw {
                    initial_relative_permeability: self.mu_iron,
                    saturation_polarization: self.js,
                }),
            },
            fringing: self.fringing,
            return_depth: self.return_depth,
            awg: self.awg,
            turns: if self.turns_given == 0.0 {
                TurnsSpec::FromFill(self.fill_factor)
            } else {
                TurnsSpec::Given(self.turns_given)
            },
            conductivity: self.conductivity,
            inductance: match self.inductance {
                DamperInductance::Solenoid => InductanceModel::LongSolenoid,
                DamperInductance::Wheeler => InductanceModel::Wheeler,
                DamperInductance::Alpha => InductanceModel::Alpha(self.coil_time_constant),
            },
            flux_profile: if self.smoothing == 0.0 {
                FluxProfile::Square
            } else {
                FluxProfile::Smoothed {
                    half_width: self.smoothing,
                }
            },
            armature_offset: self.offset,
        };
        let excitation = Excitation {
            frequency: self.freq,
            amplitude: self.amp,
            load_resistance: self.r_ext,
            connection: self.connection,
        };
        (design, excitation, method)
    }
}

/// The result columns of `hevis sweep damper`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct DamperOutputs {
    /// magnet flux density B_m at the circuit's operating point
    #[output(unit = "T", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub bm: Option<f64>,
    /// magnet flux per pitch phi/tau (thesis figure 2.6's objective)
    #[output(unit = "Wb/m", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub flux_per_pitch: Option<f64>,
    /// eq 2.14's coil voltage constant, all turns excited (the thesis's figure of merit)
    #[output(unit = "V s/m", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub kv: Option<f64>,
    /// turns of one coil
    pub turns: Option<f64>,
    /// resistance of one coil
    #[output(unit = "ohm")]
    pub coil_resistance: Option<f64>,
    /// inductance of one coil (--inductance)
    #[output(unit = "H")]
    pub coil_inductance: Option<f64>,
    /// F_max/v_max with the loads shorted, same connection
    #[output(unit = "N s/m")]
    pub damping_short: Option<f64>,
    /// peak force on the armature
    #[output(unit = "N")]
    pub force_max: Option<f64>,
    /// F_max/v_max at --r-ext-ohm (the thesis's damping coefficient)
    #[output(unit = "N s/m")]
    pub damping_peak: Option<f64>,
    /// mean power in the loads
    #[output(unit = "W")]
    pub power_mean: Option<f64>,
    /// energy-equivalent damping -mean(F v)/mean(v^2)
    #[output(unit = "N s/m")]
    pub damping_energy: Option<f64>,
    /// RMS of the instantaneous load power
    #[output(unit = "W")]
    pub power_rms: Option<f64>,
    /// mean copper loss
    #[output(unit = "W")]
    pub copper_loss: Option<f64>,
    /// load power over total electrical power
    pub efficiency: Option<f64>,
    /// L/R of one coil
    #[output(unit = "s")]
    pub alpha: Option<f64>,
    /// flux density in the conductor tube (fem: its largest; over the solved positions with --fem-positions above 1)
    #[output(unit = "T")]
    pub tube_flux_density: Option<f64>,
    /// largest pole flux density (at r_w; fem: over the solved positions with --fem-positions above 1)
    #[output(unit = "T")]
    pub pole_flux_density: Option<f64>,
    /// the thesis's machine damping: eq 2.41 times the magnet-pole pairs (overstates about threefold)
    #[output(unit = "N s/m", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub damping_short_thesis: Option<f64>,
    /// detent force on the armature at zero current (fem)
    #[output(unit = "N", methods = "fem")]
    pub cogging: Option<f64>,
    /// mesh-refinement estimate of cogging_N's error (fem, with --error-estimate on)
    #[output(unit = "N", methods = "fem")]
    pub cogging_err: Option<f64>,
    /// sum over the coils of K_k^2, K_k = d lambda_k / dx: short-circuit damping times the coil resistance (fem)
    #[output(unit = "N2/A2", methods = "fem")]
    pub k_squared_sum: Option<f64>,
    /// Newton steps of the field solution (fem; 1 for linear iron; the most over the solved positions)
    #[output(methods = "fem")]
    pub newton_iterations: Option<usize>,
    /// RMS current of the most loaded coil, coils at 20 C
    #[output(unit = "A", name = "coil_current_rms_A")]
    pub coil_current_rms: Option<f64>,
    /// steady winding temperature of the most loaded coil at this stroke and load, resistance and remanence following the temperatures (docs/thermal.md; empty: no steady state below 310 C in the magnets and 1085 C in the copper)
    #[output(
        unit = "C",
        name = "coil_temperature_C",
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub coil_temperature: Option<f64>,
    /// housing (conductor tube) and magnet temperature in that steady state
    #[output(
        unit = "C",
        name = "housing_temperature_C",
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub housing_temperature: Option<f64>,
    /// RMS current of the most loaded coil in that steady state
    #[output(
        unit = "A",
        name = "coil_current_rms_hot_A",
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub coil_current_rms_hot: Option<f64>,
    /// resistance of one coil at coil_temperature_C (+0.393 %/K from 20 C)
    #[output(unit = "ohm", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub coil_resistance_hot: Option<f64>,
    /// F_max/v_max at --r-ext-ohm in that steady state (magnets' remanence -0.12 %/K at the housing temperature)
    #[output(unit = "N s/m", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub damping_peak_hot: Option<f64>,
    /// peak force on the armature in that steady state
    #[output(unit = "N", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub force_max_hot: Option<f64>,
    /// current of a coil whose steady winding temperature is winding_limit_C (RMS)
    #[output(unit = "A", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub continuous_current: Option<f64>,
    /// velocity amplitude at which the most loaded coil carries continuous_current_A, at this frequency and load, windings at the limit
    #[output(unit = "m/s", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub velocity_continuous: Option<f64>,
    /// peak force at velocity_continuous_m_per_s: the continuous force rating
    #[output(unit = "N", methods = "lumped,dynamic,coupled,coupled-dynamic")]
    pub force_continuous: Option<f64>,
    /// H_cJ at housing_temperature_C minus the largest reverse field in the magnets (the circuit's operating point plus every coil's air-core field at the most loaded coil's peak current, opposing; sampled inside, --demag-samples); negative = irreversible loss; empty when not computed
    #[output(
        unit = "kA/m",
        name = "demag_margin_kA_per_m",
        methods = "lumped,dynamic,coupled,coupled-dynamic"
    )]
    pub demag_margin: Option<f64>,
}

thread_local! {
    /// The dynamic model's scratch buffers, one set per worker thread: every buffer is cleared
    /// and refilled by each evaluation, so results do not depend on what ran before.
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

impl Study for DamperStudy {
    type Inputs = DamperInputs;
    type Outputs = DamperOutputs;

    fn name(&self) -> &'static str {
        "damper"
    }

    fn about(&self) -> &'static str {
        "the three-phase tubular electromagnetic damper (thesis chapter 2 and section 3.3)"
    }

    fn check(&self, x: &DamperInputs, flags: &DamperInputsFlags) -> Result<(), String> {
        if x.iron == DamperIron::Atan && x.mu_iron <= 1.0 {
            return Err(format!(
                "--mu-iron {}: --iron atan needs an initial permeability above 1",
                flags.mu_iron
            ));
        }
        if x.model != DamperMethodName::Fem {
            if !x.steps_per_cycle.is_multiple_of(4) {
                return Err(format!(
                    "--steps-per-cycle {}: must be a multiple of 4 (the stroke's quarter cycles)",
                    flags.steps_per_cycle
                ));
            }
            return Ok(());
        }
        if x.fem_positions.is_multiple_of(2) {
            return Err(format!(
                "--fem-positions {}: must be 1 or odd (the mean position is the middle one)",
                flags.fem_positions
            ));
        }
        let (design, excitation, method) = x.design();
        self.validate(&design, &excitation, &method).map_err(|e| {
            format!(
                "tau_m_over_tau_i={} tau_mm={} scale={}: {e}",
                flags.tau_m_over_tau_i, flags.tau_mm, flags.scale
            )
        })
    }

    fn block_rows(&self, x: &DamperInputs) -> u64 {
        match x.model {
            DamperMethodName::Lumped => hevis_model::BLOCK_ROWS,
            // a dynamic point is about a millisecond
            DamperMethodName::Dynamic => 16,
            // a coupled point computes its coils' mutual inductances, about 10 ms
            DamperMethodName::Coupled | DamperMethodName::CoupledDynamic => 4,
            DamperMethodName::Fem => 1,
        }
    }

    fn evaluate(&self, x: &DamperInputs, out: &mut DamperOutputs) -> Status {
        let (design, excitation, method) = x.design();
        let outcome = WORKSPACE.with(|workspace| {
            self.analyse(&design, &excitation, &method, &mut workspace.borrow_mut())
        });
        match outcome {
            Ok(DamperOutcome::Evaluated(p)) => {
                out.turns = Some(p.turns);
                out.coil_resistance = Some(p.coil_resistance);
                out.coil_inductance = Some(p.coil_inductance);
                out.damping_short = Some(p.damping_short);
                out.force_max = Some(p.performance.force_max);
                out.damping_peak = Some(p.performance.damping_peak);
                out.power_mean = Some(p.performance.power_load_mean);
                out.damping_energy = Some(p.performance.damping_energy);
                out.power_rms = Some(p.performance.power_load_rms);
                out.copper_loss = Some(p.performance.power_copper_mean);
                out.efficiency = Some(p.performance.efficiency);
                out.alpha = Some(p.alpha);
                out.coil_current_rms = Some(p.performance.coil_current_rms);
                out.tube_flux_density = Some(p.tube_flux_density);
                out.pole_flux_density = Some(p.pole_flux_density);
                if let Some(c) = p.circuit {
                    out.bm = Some(c.magnet_flux_density);
                    out.flux_per_pitch = Some(c.flux_per_pitch);
                    out.kv = Some(c.voltage_constant);
                    out.damping_short_thesis = Some(c.damping_short_thesis);
                }
                if let Some(f) = p.field {
                    out.cogging = Some(f.cogging.value);
                    out.cogging_err = x.fem.error_estimate.then_some(f.cogging.error);
                    out.k_squared_sum = Some(f.k_squared_sum);
                    out.newton_iterations = Some(f.newton_iterations);
                }
                let model = match method {
                    DamperMethod::Lumped => Model::Lumped,
                    DamperMethod::Dynamic(options) => Model::Dynamic(options),
                    DamperMethod::Coupled => Model::Coupled,
                    DamperMethod::CoupledDynamic(options) => Model::CoupledDynamic(options),
                    DamperMethod::Fem { .. } => return Status::Ok,
                };
                let found = WORKSPACE.with(|workspace| {
                    limits(
                        &design,
                        &excitation,
                        model,
                        &x.thermal,
                        &x.demag,
                        &mut workspace.borrow_mut(),
                    )
                });
                let l = match found {
                    Ok(l) => l,
                    Err(e) => return Status::Failed(format!("thermal: {e}")),
                };
                if let Some(r) = l.rating {
                    out.continuous_current = Some(r.current);
                    out.velocity_continuous = Some(r.velocity);
                    out.force_continuous = Some(r.force);
                }
                out.demag_margin = l.demag_margin.map(|m| m / 1e3);
                match l.hot {
                    Some(h) => {
                        out.coil_temperature = Some(h.winding);
                        out.housing_temperature = Some(h.housing);
                        out.coil_current_rms_hot = Some(h.performance.coil_current_rms);
                        out.coil_resistance_hot = Some(h.machine.coil_resistance);
                        out.damping_peak_hot = Some(h.performance.damping_peak);
                        out.force_max_hot = Some(h.performance.force_max);
                        Status::Ok
                    }
                    None => Status::Note("no_steady_temperature"),
                }
            }
            Ok(DamperOutcome::WindingDoesNotFit(circuit)) => {
                out.bm = Some(circuit.magnet_flux_density);
                out.flux_per_pitch = Some(circuit.flux_per_pitch);
                out.tube_flux_density = Some(circuit.tube_flux_density);
                out.pole_flux_density = Some(circuit.pole_flux_density_max);
                Status::Note("winding_does_not_fit")
            }
            Err(e) => Status::Failed(e.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> DamperInputs {
        let row = hevis_model::default_row(DamperInputs::table()).expect("constant defaults");
        DamperInputs::from_row(&row)
    }

    #[test]
    fn the_table_is_consistent() {
        hevis_model::validate(hevis_model::model(DamperStudy::new()).as_ref()).unwrap();
        assert_eq!(DamperInputs::LEN, 45);
        assert_eq!(DamperOutputs::TABLE.len(), 33);
    }

    #[test]
    fn defaults_are_the_thesis_prototype() {
        let (design, excitation, method) = defaults().design();
        assert_eq!(design, TubularDamper::default());
        assert_eq!(excitation, Excitation::default());
        assert_eq!(method, DamperMethod::Lumped);
    }

    #[test]
    fn flags_reach_the_library_fields_in_si() {
        let mut row = vec![0.0; DamperInputs::LEN];
        defaults().to_row(&mut row);
        let at = |name: &str| {
            DamperInputs::table()
                .iter()
                .position(|i| i.name == name)
                .unwrap()
        };
        row[at("ra_mm")] = 20.0;
        row[at("tau_mm")] = 30.0;
        row[at("amp_mm")] = 12.7;
        row[at("turns_given")] = 245.0;
        row[at("smoothing_mm")] = 5.22;
        row[at("offset_mm")] = -1.5;
        row[at("return_depth_mm")] = 8.0;
        row[at("connection")] = 2.0;
        row[at("model")] = 1.0;
        row[at("inductance")] = 2.0;
        row[at("iron")] = 1.0;
        let (d, e, m) = DamperInputs::from_row(&row).design();
        assert_eq!(d.coil_inner_radius, 20.0 * 1e-3);
        assert_eq!(d.pitch, 30.0 * 1e-3);
        assert_eq!(e.amplitude, 12.7 * 1e-3);
        assert_eq!(d.turns, TurnsSpec::Given(245.0));
        assert_eq!(
            d.flux_profile,
            FluxProfile::Smoothed {
                half_width: 5.22 * 1e-3
            }
        );
        assert_eq!(d.armature_offset, -1.5 * 1e-3);
        assert_eq!(d.return_depth, 8.0 * 1e-3);
        assert_eq!(e.connection, Connection::Delta);
        assert_eq!(m, DamperMethod::Dynamic(DynamicOptions::default()));
        assert_eq!(d.inductance, InductanceModel::Alpha(0.00321));
        assert_eq!(d.iron, IronLaw::Atan(AtanLaw::default()));
    }
}
