//! The co-design as a sweepable model (`hevis sweep codesign`): the damper's geometry and
//! winding under the flags of `hevis sweep damper`, the car and road under those of
//! `hevis sweep suspension` (less `--rc`, `--kv` and `--alpha`, which the damper gives), the
//! mass convention and the co-design's own options; the result columns; the
//! [`hevis_model::Study`] that maps them onto [`CoDesign::evaluate`].
//!
//! Neither table is flattened whole: the damper's holds its excitation and method options
//! (`--freq-hz`, `--amp-mm`, `--r-ext-ohm`, `--model`, the finite elements), which the
//! co-design does not read, and the car's holds `R_c`, `k_v` and `alpha`. The inputs shared
//! with those tables are declared here with the same names, units, defaults (the libraries'
//! values), domains and help; a test keeps them equal.

use hevis_magnetics::materials::{AtanLaw, IronLaw};
use hevis_magnetics::tubular::linkage::FluxProfile;
use hevis_magnetics::tubular::table::{
    prototype_iron_permeability, prototype_smoothing, prototype_turns, DamperInductance, DamperIron,
};
use hevis_magnetics::tubular::{
    Connection, Excitation, InductanceModel, MagnetMaterial, TubularDamper,
    PROTOTYPE_COIL_TIME_CONSTANT_S, PROTOTYPE_FILL_FACTOR,
};
use hevis_magnetics::winding::{TurnsSpec, MAX_FILL_FACTOR};
use hevis_model::bounds::{
    ANGULAR_FREQUENCY_RAD_S, CONDUCTIVITY_S_PER_M, DAMPING_N_S_PER_M, DENSITY_KG_PER_M3,
    FLUX_DENSITY_T, LENGTH_MM, MASS_KG, RATIO, SPEED_M_S, STIFFNESS_N_PER_M, TIME_S,
};
use hevis_model::{
    format_float, Domain, InputSpecs, Inputs, ModelOption, Objective, OptimizeDefaults, OptionRole,
    Outputs, Status, Study,
};
use hevis_suspension::params::{Band, Conditions, QuarterCar, Road};
use hevis_suspension::problem::{THESIS_LOWER, THESIS_UPPER};
use hevis_suspension::table::{expand_band, expand_preset, RoadChoice, ROAD_COEFFICIENT_M};

use crate::design::{CoDesign, CodesignOutcome, THESIS_STROKE};
use crate::mass::{DamperMasses, Densities, Envelope, MassConvention, ALUMINIUM_DENSITY};
use crate::thermal::{DEFAULT_HEAT_TRANSFER, DEFAULT_PEAK_FACTOR};

/// Convective coefficients h: 1e6 W/(m2 K) (boiling water reaches about 1e5); with no
/// physical bound, one that keeps the thermal arithmetic finite.
const HEAT_TRANSFER_W_PER_M2_K: f64 = 1e6;

/// The library's default road coefficient (the thesis's `G_r`).
fn default_road_coefficient() -> f64 {
    Road::default().coefficient()
}

/// The inputs of `hevis sweep codesign`: the damper (as `sweep damper`), the car and road (as
/// `sweep suspension`), then the co-design's own.
#[derive(Clone, Debug, PartialEq, Inputs)]
pub struct CodesignInputs {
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
    /// coil connection: standard (each coil on its own load), star or delta (thesis figure 3.7)
    #[input(default = Excitation::default().connection)]
    pub connection: Connection,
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
        domain = Domain::non_negative_up_to(LENGTH_MM)
    )]
    pub return_depth: f64,
    /// air-gap fringing allowance c_f (0 = none; widens the gap flux length by c_f (r_c - r_w); trends only)
    #[input(default = TubularDamper::default().fringing, domain = Domain::non_negative_up_to(RATIO))]
    pub fringing: f64,
    /// half-width of the smoothed gap-flux profile (mm, at scale 1; 0 = square profile; r_c - r_w = 5.22 is the gap)
    #[input(unit = "mm", default = prototype_smoothing(), domain = Domain::non_negative_up_to(LENGTH_MM))]
    pub smoothing: f64,
    /// mean armature position relative to the stator centre (mm, at scale 1; not published, 0 = centred)
    #[input(unit = "mm", default = TubularDamper::default().armature_offset, domain = Domain::closed(-LENGTH_MM, LENGTH_MM))]
    pub offset: f64,
    /// suspension spring stiffness k_s (N/m)
    #[input(
        unit = "N/m",
        name = "ks",
        default = QuarterCar::default().spring_stiffness,
        domain = Domain::positive_up_to(STIFFNESS_N_PER_M)
    )]
    pub spring_stiffness: f64,
    /// hydraulic damping c_s (N s/m)
    #[input(
        unit = "N s/m",
        name = "cs",
        default = QuarterCar::default().hydraulic_damping,
        domain = Domain::non_negative_up_to(DAMPING_N_S_PER_M)
    )]
    pub hydraulic_damping: f64,
    /// load resistance as a ratio of the coil resistance, R_l / R_c
    #[input(
        name = "rl_ratio",
        default = QuarterCar::default().load_ratio,
        domain = Domain::non_negative_up_to(RATIO)
    )]
    pub load_ratio: f64,
    /// sprung mass m_s (kg)
    #[input(
        unit = "kg",
        name = "ms",
        default = QuarterCar::default().sprung_mass,
        domain = Domain::positive_up_to(MASS_KG)
    )]
    pub sprung_mass: f64,
    /// unsprung mass m_u (kg)
    #[input(
        unit = "kg",
        name = "mu",
        default = QuarterCar::default().unsprung_mass,
        domain = Domain::positive_up_to(MASS_KG)
    )]
    pub unsprung_mass: f64,
    /// tyre stiffness k_t (N/m)
    #[input(
        unit = "N/m",
        name = "kt",
        default = QuarterCar::default().tyre_stiffness,
        domain = Domain::positive_up_to(STIFFNESS_N_PER_M)
    )]
    pub tyre_stiffness: f64,
    /// vehicle speed V (m/s; 26.8224 is 60 mph); also --speed
    #[input(
        unit = "m/s",
        name = "speed_m_s",
        alias = "speed",
        default = Conditions::default().speed,
        domain = Domain::positive_up_to(SPEED_M_S)
    )]
    pub speed: f64,
    /// ISO 8608 road class A-H (G_r = pi G_d(n0) n0^2), or none to use --road-gr
    #[input(default = RoadChoice::of(Conditions::default().road))]
    pub road_class: RoadChoice,
    /// road-roughness coefficient G_r of eq 4.6 (m); ground-velocity intensity 2 pi G_r V; used with --road-class none
    #[input(
        unit = "m",
        name = "road_gr",
        default = default_road_coefficient(),
        domain = Domain::positive_up_to(ROAD_COEFFICIENT_M)
    )]
    pub road_gr: f64,
    /// lower edge of the RMS band (rad/s)
    #[input(
        unit = "rad/s",
        name = "band_lo_rad_s",
        default = Conditions::default().band.lo,
        domain = Domain::non_negative_up_to(ANGULAR_FREQUENCY_RAD_S),
        below = band_hi
    )]
    pub band_lo: f64,
    /// upper edge of the RMS band (rad/s); inf with a lower edge 0 is the exact H2 norm (written as null in MCAP)
    #[input(
        unit = "rad/s",
        name = "band_hi_rad_s",
        default = Conditions::default().band.hi,
        domain = Domain::closed(0.0, f64::INFINITY)
    )]
    pub band_hi: f64,
    /// where the damper's mass goes: stator-unsprung (coils and tube on the wheel, magnets, poles and rod on the body: a damper fitted rod up), stator-sprung (inverted), all-unsprung, or none (the car's masses as given: sweep suspension's numbers)
    #[input(default = MassConvention::default())]
    pub mass_convention: MassConvention,
    /// amplitude of the sinusoidal stroke over which k_v, R_c and L_c average the coil constants, weighted by the velocity squared (mm; 0 = at the mean position: the small-stroke constants of sweep damper --model lumped)
    #[input(
        unit = "mm",
        name = "kv_amp_mm",
        default = CoDesign::default().kv_amplitude,
        domain = Domain::non_negative_up_to(LENGTH_MM)
    )]
    pub kv_amplitude: f64,
    /// full travel of the damper, peak to peak, for damper_length_mm (mm, not scaled; the thesis asks for 76.2)
    #[input(unit = "mm", default = THESIS_STROKE, domain = Domain::non_negative_up_to(LENGTH_MM))]
    pub stroke: f64,
    /// magnet density (kg/m3; sintered NdFeB)
    #[input(
        unit = "kg/m3",
        default = Densities::default().magnet,
        domain = Domain::non_negative_up_to(DENSITY_KG_PER_M3)
    )]
    pub magnet_density: f64,
    /// density of the poles and the conductor tube (kg/m3; low-carbon steel)
    #[input(
        unit = "kg/m3",
        default = Densities::default().iron,
        domain = Domain::non_negative_up_to(DENSITY_KG_PER_M3)
    )]
    pub iron_density: f64,
    /// copper density (kg/m3)
    #[input(
        unit = "kg/m3",
        default = Densities::default().copper,
        domain = Domain::non_negative_up_to(DENSITY_KG_PER_M3)
    )]
    pub copper_density: f64,
    /// density of the rod inside the armature (kg/m3; aluminium, as the thesis's)
    #[input(unit = "kg/m3", default = ALUMINIUM_DENSITY, domain = Domain::non_negative_up_to(DENSITY_KG_PER_M3))]
    pub shaft_density: f64,
    /// convective coefficient h of the machine's outer cylinder, housing to ambient (W/(m2 K); 25: free convection ends, forced begins, Incropera table 1.1)
    #[input(
        unit = "W/(m2 K)",
        name = "heat_transfer_W_per_m2_K",
        default = DEFAULT_HEAT_TRANSFER,
        domain = Domain::positive_up_to(HEAT_TRANSFER_W_PER_M2_K)
    )]
    pub heat_transfer: f64,
    /// peak current density over the RMS one (3: a Gaussian response's three standard deviations)
    #[input(default = DEFAULT_PEAK_FACTOR, domain = Domain::positive_up_to(RATIO))]
    pub peak_factor: f64,
}

impl CodesignInputs {
    /// The library's damper of this point (the mapping of `DamperInputs::design`).
    pub fn damper(&self) -> TubularDamper {
        TubularDamper {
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
        }
    }

    /// The speed, road and band.
    pub fn conditions(&self) -> Conditions {
        Conditions {
            speed: self.speed,
            road: match self.road_class.class() {
                Some(class) => Road::Iso8608(class),
                None => Road::Coefficient(self.road_gr),
            },
            band: Band {
                lo: self.band_lo,
                hi: self.band_hi,
            },
        }
    }

    /// The library's co-design of this point.
    pub fn design(&self) -> CoDesign {
        CoDesign {
            damper: self.damper(),
            connection: self.connection,
            car: QuarterCar {
                spring_stiffness: self.spring_stiffness,
                hydraulic_damping: self.hydraulic_damping,
                sprung_mass: self.sprung_mass,
                unsprung_mass: self.unsprung_mass,
                tyre_stiffness: self.tyre_stiffness,
                load_ratio: self.load_ratio,
                ..QuarterCar::default()
            },
            conditions: self.conditions(),
            convention: self.mass_convention,
            kv_amplitude: self.kv_amplitude,
            stroke: self.stroke,
            densities: Densities {
                magnet: self.magnet_density,
                iron: self.iron_density,
                copper: self.copper_density,
                shaft: self.shaft_density,
            },
            heat_transfer: self.heat_transfer,
            peak_factor: self.peak_factor,
        }
    }
}

/// The result columns of `hevis sweep codesign`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct CodesignOutputs {
    /// f1: ISO 2631-weighted RMS sprung-mass acceleration (m/s^2)
    pub ride_comfort: Option<f64>,
    /// f2: RMS dynamic-to-static tyre load ratio
    pub road_holding: Option<f64>,
    /// mean power harvested in the load R_l (sigma_fe / k_v)^2
    #[output(unit = "W")]
    pub power: Option<f64>,
    /// equivalent electrical damping k_v^2 / ((1 + R_l/R_c) R_c); the objectives depend on R_c and k_v only through it
    #[output(unit = "N s/m")]
    pub ce: Option<f64>,
    /// the G_r evaluated: --road-gr, or the ISO class's equivalent
    #[output(unit = "m")]
    pub road_gr_used: Option<f64>,
    /// eq 4.1's machine constant k_v of the whole machine, the root-sum-square of the loaded channels' constants (sweep suspension's --kv)
    #[output(unit = "V s/m")]
    pub kv: Option<f64>,
    /// eq 4.1's coil resistance R_c: the winding one load sees, a coil (standard) or a phase (star, delta) (sweep suspension's --rc)
    #[output(unit = "ohm")]
    pub rc: Option<f64>,
    /// eq 4.1's inductance L_c
    #[output(unit = "H")]
    pub lc: Option<f64>,
    /// alpha = L_c / R_c (sweep suspension's --alpha)
    #[output(unit = "s")]
    pub alpha: Option<f64>,
    /// R_l / R_c of the single circuit (sweep suspension's --rl-ratio): --rl-ratio, lower for delta, whose circulating current damps but feeds no load
    pub rl_ratio_used: Option<f64>,
    /// one load resistor, --rl-ratio times R_c, per coil (standard) or per branch (star, delta): sweep damper's --r-ext-ohm
    #[output(unit = "ohm")]
    pub r_ext: Option<f64>,
    /// load power over the power the electrical damping dissipates, at a constant velocity
    pub efficiency: Option<f64>,
    /// turns of one coil
    pub turns: Option<f64>,
    /// resistance of one coil
    #[output(unit = "ohm")]
    pub coil_resistance: Option<f64>,
    /// inductance of one coil (--inductance)
    #[output(unit = "H")]
    pub coil_inductance: Option<f64>,
    /// eq 2.14's coil voltage constant, all turns excited (sweep damper's kv_V_s_per_m)
    #[output(unit = "V s/m")]
    pub kv_coil: Option<f64>,
    /// magnet flux density B_m at the circuit's operating point
    #[output(unit = "T")]
    pub bm: Option<f64>,
    /// flux density in the conductor tube
    #[output(unit = "T")]
    pub tube_flux_density: Option<f64>,
    /// largest pole flux density (at r_w)
    #[output(unit = "T")]
    pub pole_flux_density: Option<f64>,
    /// mass of the ring magnets
    #[output(unit = "kg")]
    pub magnet_mass: Option<f64>,
    /// mass of the iron pole rings
    #[output(unit = "kg")]
    pub pole_mass: Option<f64>,
    /// mass of the rod inside the armature
    #[output(unit = "kg")]
    pub shaft_mass: Option<f64>,
    /// mass of the coils' copper
    #[output(unit = "kg")]
    pub copper_mass: Option<f64>,
    /// mass of the conductor tube over the stator
    #[output(unit = "kg")]
    pub tube_mass: Option<f64>,
    /// the armature's mass: magnets, poles and rod
    #[output(unit = "kg")]
    pub moving_mass: Option<f64>,
    /// the stator's mass: copper and tube
    #[output(unit = "kg")]
    pub fixed_mass: Option<f64>,
    /// the electromagnetic damper's mass, moving plus fixed
    #[output(unit = "kg")]
    pub damper_mass: Option<f64>,
    /// outer diameter of the conductor tube, 2 r_p
    #[output(unit = "mm")]
    pub damper_outer_diameter: Option<f64>,
    /// axial room of the electromagnetic part over --stroke-mm: the stator and the armature's reach at both ends of its travel
    #[output(unit = "mm")]
    pub damper_length: Option<f64>,
    /// the stator's length, coils per phase times tau
    #[output(unit = "mm")]
    pub stator_length: Option<f64>,
    /// the armature's length, poles times tau_i plus magnets times tau_m
    #[output(unit = "mm")]
    pub armature_length: Option<f64>,
    /// sprung mass the car was evaluated with: --ms plus the damper's share
    #[output(unit = "kg")]
    pub ms_used: Option<f64>,
    /// unsprung mass the car was evaluated with: --mu plus the damper's share
    #[output(unit = "kg")]
    pub mu_used: Option<f64>,
    /// RMS current of the single circuit, sigma_fe / k_v
    #[output(unit = "A")]
    pub current_rms: Option<f64>,
    /// RMS current of the most loaded winding
    #[output(unit = "A")]
    pub winding_current_rms: Option<f64>,
    /// --peak-factor times the most loaded winding's RMS current over the bare wire's area
    #[output(unit = "A/mm2")]
    pub current_density_peak: Option<f64>,
    /// copper loss R_c I_rms^2 on the road
    #[output(unit = "W")]
    pub copper_loss: Option<f64>,
    /// steady coil temperature rise: the copper loss over h times the stator's outer surface
    #[output(unit = "K")]
    pub temperature_rise: Option<f64>,
}

/// `--preset NAME`: the suspension's presets, less the inputs the damper gives (`alpha`).
pub fn expand_codesign_preset(name: &str) -> Result<InputSpecs, String> {
    let table = CodesignInputs::table();
    Ok(expand_preset(name)?
        .into_iter()
        .filter(|(input, _)| table.iter().any(|i| i.name == *input))
        .collect())
}

/// `--preset` and `--band-rad-s`, as `sweep suspension` has them.
pub const OPTIONS: &[ModelOption] = &[
    ModelOption {
        name: "preset",
        value_name: "NAME",
        help: "thesis-table-4-1 (alias thesis-table-4-2): G_r 6.4e-6, 60 mph, RMS over 0-200 rad/s, thesis car; flags override it",
        role: OptionRole::Defaults,
        expand: expand_codesign_preset,
    },
    ModelOption {
        name: "band_rad_s",
        value_name: "LO:HI",
        help: "RMS band in rad/s, shorthand for --band-lo-rad-s LO --band-hi-rad-s HI (0:inf is the exact H2 norm)",
        role: OptionRole::Shorthand,
        expand: expand_band,
    },
];

/// `hevis optimize codesign`'s search where the user fixes nothing: the spring and the
/// hydraulic damping over the thesis's bounds (eq 4.18's `k_s`, `c_s`), the load ratio over two
/// decades around the thesis's 0.3 (searched in log space), and the machine's proportion, pitch,
/// size and wire around the prototype (`tau_m/tau_i` 3, `tau` 25.4 mm, AWG 28, scale 1). Scale
/// 1.5 is the largest damper that keeps the conductor tube inside the thesis's 76.2 mm
/// envelope for the whole damper (the prototype's tube is 50.8 mm).
pub const DEFAULT_SEARCH: [(&str, &str); 5] = [
    ("rl_ratio", "log:0.05:5:2"),
    ("tau_m_over_tau_i", "lin:0.5:5:2"),
    ("tau_mm", "lin:12.7:38.1:2"),
    ("scale", "lin:0.75:1.5:2"),
    ("awg", "lin:22:34:2"),
];

/// The co-design model (`hevis sweep codesign`).
#[derive(Clone, Copy, Debug, Default)]
pub struct CodesignStudy;

impl Study for CodesignStudy {
    type Inputs = CodesignInputs;
    type Outputs = CodesignOutputs;

    fn name(&self) -> &'static str {
        "codesign"
    }

    fn about(&self) -> &'static str {
        "the tubular damper in the quarter car: eq 4.1's constants and the masses from the damper's geometry and winding (thesis chapters 2 and 4)"
    }

    fn options(&self) -> &[ModelOption] {
        OPTIONS
    }

    /// Chapter 4's objectives (ride comfort and road holding down, harvested power up) over
    /// [`DEFAULT_SEARCH`], with the hypervolume reference of `hevis optimize suspension`.
    fn optimization(&self) -> OptimizeDefaults {
        let thesis = |k: usize| {
            format!(
                "lin:{}:{}:2",
                format_float(THESIS_LOWER[k]),
                format_float(THESIS_UPPER[k])
            )
        };
        let mut search: InputSpecs = vec![("ks", thesis(0)), ("cs", thesis(1))];
        search.extend(DEFAULT_SEARCH.iter().map(|&(k, v)| (k, v.to_string())));
        OptimizeDefaults {
            objectives: vec![
                Objective::minimize("ride_comfort"),
                Objective::minimize("road_holding"),
                Objective::maximize("power_W"),
            ],
            search,
            hypervolume_reference: vec![2.0, 0.4, 0.0],
        }
    }

    fn check(&self, x: &CodesignInputs, flags: &CodesignInputsFlags) -> Result<(), String> {
        if x.iron == DamperIron::Atan && x.mu_iron <= 1.0 {
            return Err(format!(
                "--mu-iron {}: --iron atan needs an initial permeability above 1",
                flags.mu_iron
            ));
        }
        x.conditions().validate().map_err(|e| e.to_string())
    }

    fn evaluate(&self, x: &CodesignInputs, out: &mut CodesignOutputs) -> Status {
        match x.design().evaluate() {
            Ok(CodesignOutcome::Evaluated(p)) => {
                out.ride_comfort = Some(p.objectives.ride_comfort);
                out.road_holding = Some(p.objectives.road_holding);
                out.power = Some(p.objectives.power);
                out.ce = Some(p.car.equivalent_damping());
                out.road_gr_used = Some(x.conditions().road.coefficient());
                out.kv = Some(p.circuit.machine_constant);
                out.rc = Some(p.circuit.coil_resistance);
                out.lc = Some(p.circuit.coil_inductance);
                out.alpha = Some(p.car.coil_time_constant);
                out.rl_ratio_used = Some(p.circuit.load_ratio);
                out.r_ext = Some(p.circuit.branch_load);
                out.efficiency = Some(p.circuit.load_fraction);
                out.turns = Some(p.turns);
                out.coil_resistance = Some(p.coil_resistance);
                out.coil_inductance = Some(p.coil_inductance);
                out.kv_coil = Some(p.coil_voltage_constant);
                out.bm = Some(p.magnetic.magnet_flux_density);
                out.tube_flux_density = Some(p.magnetic.tube_flux_density);
                out.pole_flux_density = Some(p.magnetic.pole_flux_density_max);
                write_masses(out, &p.masses, &p.envelope, true);
                out.ms_used = Some(p.car.sprung_mass);
                out.mu_used = Some(p.car.unsprung_mass);
                out.current_rms = Some(p.loading.current_rms);
                out.winding_current_rms = Some(p.loading.winding_current_rms);
                out.current_density_peak = Some(p.loading.current_density_peak);
                out.copper_loss = Some(p.loading.copper_loss);
                out.temperature_rise = Some(p.loading.temperature_rise);
                Status::Ok
            }
            Ok(CodesignOutcome::WindingDoesNotFit {
                magnetic,
                masses,
                envelope,
            }) => {
                out.bm = Some(magnetic.magnet_flux_density);
                out.tube_flux_density = Some(magnetic.tube_flux_density);
                out.pole_flux_density = Some(magnetic.pole_flux_density_max);
                write_masses(out, &masses, &envelope, false);
                Status::Note("winding_does_not_fit")
            }
            Err(e) => Status::Failed(e.to_string()),
        }
    }
}

/// The mass and envelope columns; without the copper (`wound` false) the copper, stator and
/// damper masses stay empty.
fn write_masses(
    out: &mut CodesignOutputs,
    masses: &DamperMasses,
    envelope: &Envelope,
    wound: bool,
) {
    out.magnet_mass = Some(masses.magnets);
    out.pole_mass = Some(masses.poles);
    out.shaft_mass = Some(masses.shaft);
    out.tube_mass = Some(masses.tube);
    out.moving_mass = Some(masses.moving());
    if wound {
        out.copper_mass = Some(masses.copper);
        out.fixed_mass = Some(masses.fixed());
        out.damper_mass = Some(masses.total());
    }
    out.damper_outer_diameter = Some(envelope.outer_diameter);
    out.damper_length = Some(envelope.length);
    out.stator_length = Some(envelope.stator_length);
    out.armature_length = Some(envelope.armature_length);
}
