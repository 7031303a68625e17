//! [`TubularDamper`], the design with the thesis prototype as its default, its [`Excitation`],
//! and [`evaluate`]: the lumped and the dynamic model of one design point (the module
//! documentation of [`super`] gives the layers, the scale factor and the known limits).

use super::circuit::{self, CircuitGeometry, CircuitSolution, MagnetMaterial};
use super::coupled;
use super::dynamic::{self, DynamicOptions, Workspace};
use super::dynamic_coupled;
use super::electrical::InductanceModel;
use super::error::DamperError;
use super::linkage::{CoilLayout, FluxProfile};
use super::machine::{Connection, Machine};
use crate::materials::IronLaw;
use crate::winding::{self, CoilWindow, TurnsSpec, Winding};

/// Every design parameter of the tubular damper. Lengths in metres at scale 1.
///
/// The default is the thesis prototype (docs/conventions.md): `2 r_p = 50.8 mm`,
/// `2 r_c = 48.54 mm`, `2 r_s = 12.7 mm`, `2 r_w = 38.1 mm` N42 magnets, `r_a = 20.4 mm` (not given
/// by the thesis; consistent with 7.97 ohm and alpha = 0.00321 s), 4 poles and 3 magnets,
/// `tau_m / tau_i = 3`, `tau = 25.4 mm`, AWG 28 at fill factor 0.68 (275 turns, the design), copper
/// at 5.96e7 S/m, linear iron `mu_r = 1000`, no fringing, no return path outside the tube, square
/// flux profile, armature centred.
#[derive(Debug, Clone, PartialEq)]
pub struct TubularDamper {
    /// Shaft radius `r_s` (m, >= 0).
    pub shaft_radius: f64,
    /// Magnet and pole outer radius `r_w` (m).
    pub magnet_radius: f64,
    /// Coil inner radius `r_a` (m).
    pub coil_inner_radius: f64,
    /// Conductor-tube inner radius `r_c` = coil outer radius (m).
    pub tube_inner_radius: f64,
    /// Conductor-tube outer radius `r_p` (m).
    pub tube_outer_radius: f64,
    /// Pitch `tau = tau_m + tau_i` (m).
    pub pitch: f64,
    /// `tau_m / tau_i`.
    pub magnet_to_pole_ratio: f64,
    /// Scale factor `Sc` applied to every length.
    pub scale: f64,
    /// Number of iron poles (magnets = poles - 1).
    pub poles: usize,
    /// Coils per phase (three phases).
    pub coils_per_phase: usize,
    /// Magnet material.
    pub magnet: MagnetMaterial,
    /// Iron law of poles and tube.
    pub iron: IronLaw,
    /// Fringing allowance factor `c_f` (0 = off; see [`circuit`]).
    pub fringing: f64,
    /// Depth of a non-magnetic return path outside the tube (m at scale 1; 0 = off, the
    /// thesis's circuit; see [`circuit`]; `pitch / pi` is the natural choice).
    pub return_depth: f64,
    /// Wire gauge (AWG, 0-40).
    pub awg: f64,
    /// Turns of each coil.
    pub turns: TurnsSpec,
    /// Wire conductivity (S/m).
    pub conductivity: f64,
    /// Coil inductance estimate.
    pub inductance: InductanceModel,
    /// Radial gap-flux profile of the dynamic model.
    pub flux_profile: FluxProfile,
    /// Mean armature position relative to the stator centre (m at scale 1).
    pub armature_offset: f64,
}

/// The prototype's coil fill factor: back-fitted so that the prototype window holds the
/// designed 275 turns of AWG 28 (the thesis does not give it).
pub const PROTOTYPE_FILL_FACTOR: f64 = 0.68;

/// The coil time constant L/R the thesis quotes for the prototype (s), the default of
/// `--inductance alpha`'s `--coil-time-constant-s`.
pub const PROTOTYPE_COIL_TIME_CONSTANT_S: f64 = 0.00321;

impl Default for TubularDamper {
    fn default() -> Self {
        Self {
            shaft_radius: 6.35e-3,
            magnet_radius: 19.05e-3,
            // 20.4 mm as the product, so that the millimetre flag that shows it reads back
            // as 20.4 (20.4e-3 / 1e-3 is 20.400000000000002).
            coil_inner_radius: 20.4 * 1e-3,
            tube_inner_radius: 24.27e-3,
            tube_outer_radius: 25.4e-3,
            pitch: 25.4e-3,
            magnet_to_pole_ratio: 3.0,
            scale: 1.0,
            poles: 4,
            coils_per_phase: 5,
            magnet: MagnetMaterial::default(),
            iron: IronLaw::linear(1000.0),
            fringing: 0.0,
            return_depth: 0.0,
            awg: 28.0,
            turns: TurnsSpec::FromFill(PROTOTYPE_FILL_FACTOR),
            conductivity: winding::COPPER_CONDUCTIVITY,
            inductance: InductanceModel::LongSolenoid,
            flux_profile: FluxProfile::Square,
            armature_offset: 0.0,
        }
    }
}

/// The sinusoidal excitation and the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    /// Frequency (Hz, > 0).
    pub frequency: f64,
    /// Stroke amplitude (m, > 0).
    pub amplitude: f64,
    /// Load resistance per coil or per load branch (ohm, >= 0; 0 = short circuit).
    pub load_resistance: f64,
    /// Circuit connection.
    pub connection: Connection,
}

impl Default for Excitation {
    /// 10 Hz, 3.82 mm, short circuit, standard connection (thesis figure 3.8).
    fn default() -> Self {
        Self {
            frequency: 10.0,
            amplitude: 3.82e-3,
            load_resistance: 0.0,
            connection: Connection::Standard,
        }
    }
}

impl Excitation {
    /// Check the domain: positive frequency and amplitude, non-negative finite load.
    pub fn validate(&self) -> Result<(), DamperError> {
        positive("frequency", self.frequency)?;
        positive("amplitude", self.amplitude)?;
        if !(self.load_resistance >= 0.0 && self.load_resistance.is_finite()) {
            return Err(DamperError::Invalid {
                name: "load resistance",
                requirement: "non-negative and finite",
                value: self.load_resistance,
            });
        }
        Ok(())
    }

    /// Angular frequency (rad/s).
    #[inline]
    pub fn omega(&self) -> f64 {
        core::f64::consts::TAU * self.frequency
    }
}

/// Which model computes force and power.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// The lumped circuit with the small-stroke closed form: no time stepping.
    #[default]
    Lumped,
    /// The coil-by-coil time-domain model.
    Dynamic(DynamicOptions),
    /// The small-stroke closed form with the full inductance matrix: the air-core coupling
    /// between the coils ([`super::coupled`]).
    Coupled,
    /// The coil-by-coil time-domain model with the full inductance matrix
    /// ([`super::dynamic_coupled`]).
    CoupledDynamic(DynamicOptions),
}

fn positive(name: &'static str, value: f64) -> Result<f64, DamperError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(DamperError::Invalid {
            name,
            requirement: "positive and finite",
            value,
        })
    }
}

impl TubularDamper {
    /// The prototype as built (thesis section 3.1): 245 turns a coil, copper measured at
    /// 5.3e7 S/m.
    pub fn built_prototype() -> Self {
        Self {
            turns: TurnsSpec::Given(245.0),
            conductivity: 5.3e7,
            ..Self::default()
        }
    }

    /// The scaled circuit geometry, validated.
    pub fn geometry(&self) -> Result<CircuitGeometry, DamperError> {
        let sc = positive("scale factor", self.scale)?;
        let ratio = positive("tau_m / tau_i", self.magnet_to_pole_ratio)?;
        let pitch = positive("pitch tau", self.pitch)? * sc;
        if !(self.shaft_radius >= 0.0 && self.shaft_radius.is_finite()) {
            return Err(DamperError::Invalid {
                name: "shaft radius r_s",
                requirement: "non-negative and finite",
                value: self.shaft_radius,
            });
        }
        let rs = self.shaft_radius * sc;
        let rw = positive("magnet radius r_w", self.magnet_radius)? * sc;
        let ra = positive("coil inner radius r_a", self.coil_inner_radius)? * sc;
        let rc = positive("tube inner radius r_c", self.tube_inner_radius)? * sc;
        let rp = positive("tube outer radius r_p", self.tube_outer_radius)? * sc;
        let order = [
            ("shaft radius r_s", rs, "magnet radius r_w", rw),
            ("magnet radius r_w", rw, "coil inner radius r_a", ra),
            ("coil inner radius r_a", ra, "tube inner radius r_c", rc),
            ("tube inner radius r_c", rc, "tube outer radius r_p", rp),
        ];
        for (inner_name, inner, outer_name, outer) in order {
            if inner >= outer {
                return Err(DamperError::RadiusOrder {
                    inner_name,
                    inner,
                    outer_name,
                    outer,
                });
            }
        }
        let pole_length = pitch / (1.0 + ratio);
        Ok(CircuitGeometry {
            shaft_radius: rs,
            magnet_radius: rw,
            coil_inner_radius: ra,
            tube_inner_radius: rc,
            tube_outer_radius: rp,
            magnet_length: pitch - pole_length,
            pole_length,
            return_depth: self.return_depth * sc,
        })
    }

    /// Check every parameter (geometry, materials, winding, counts).
    pub fn validate(&self) -> Result<(), DamperError> {
        self.build().map(|_| ())
    }

    /// Solve the magnetic circuit alone (no winding).
    pub fn circuit(&self) -> Result<CircuitSolution, DamperError> {
        let geometry = self.geometry()?;
        self.check_materials()?;
        Ok(circuit::solve(
            &geometry,
            &self.magnet,
            &self.iron,
            self.fringing,
        ))
    }

    fn check_materials(&self) -> Result<(), DamperError> {
        positive("magnet remanence", self.magnet.remanence)?;
        if !(self.magnet.recoil_permeability >= 1.0 && self.magnet.recoil_permeability.is_finite())
        {
            return Err(DamperError::Invalid {
                name: "magnet recoil permeability",
                requirement: "at least 1 and finite",
                value: self.magnet.recoil_permeability,
            });
        }
        self.iron.validate()?;
        if !(self.fringing >= 0.0 && self.fringing.is_finite()) {
            return Err(DamperError::Invalid {
                name: "fringing factor",
                requirement: "non-negative and finite",
                value: self.fringing,
            });
        }
        if !(self.return_depth >= 0.0 && self.return_depth.is_finite()) {
            return Err(DamperError::Invalid {
                name: "outside return depth",
                requirement: "non-negative and finite",
                value: self.return_depth,
            });
        }
        if !self.armature_offset.is_finite() {
            return Err(DamperError::Invalid {
                name: "armature offset",
                requirement: "finite",
                value: self.armature_offset,
            });
        }
        Ok(())
    }

    /// One coil's winding: window `(r_a..r_c) x tau / 3` (eq 2.36), AWG wire, turns.
    pub fn winding(&self, geometry: &CircuitGeometry) -> Result<Winding, DamperError> {
        let window = CoilWindow::new(
            geometry.coil_inner_radius,
            geometry.tube_inner_radius,
            geometry.pitch() / 3.0,
        )?;
        let diameter = winding::awg_diameter(self.awg)?;
        Ok(Winding::new(
            window,
            diameter,
            self.turns,
            self.conductivity,
        )?)
    }

    /// Solve the circuit, wind the coils and place them: everything independent of the
    /// excitation.
    pub fn build(&self) -> Result<Machine, DamperError> {
        let geometry = self.geometry()?;
        self.check_materials()?;
        let winding = self.winding(&geometry)?;
        let circuit = circuit::solve(&geometry, &self.magnet, &self.iron, self.fringing);
        let coil_inductance = self.inductance.inductance(&winding)?;
        let layout = CoilLayout::new(
            self.poles,
            self.coils_per_phase,
            geometry.magnet_length,
            geometry.pole_length,
            circuit.flux,
            winding.turns,
            self.flux_profile,
            self.scale,
        )?;
        Ok(Machine {
            geometry,
            circuit,
            winding,
            coil_resistance: winding.resistance(),
            coil_inductance,
            layout,
            armature_offset: self.armature_offset * self.scale,
            coils_per_phase: self.coils_per_phase,
        })
    }
}

/// One design point's results by the lumped or the dynamic model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Magnet flux density `B_m` (T).
    pub bm_t: f64,
    /// `phi / tau` (Wb/m).
    pub flux_per_pitch_wb_per_m: f64,
    /// Eq 2.14's coil voltage constant (all turns excited), V s/m.
    pub kv_v_s_per_m: f64,
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil (ohm).
    pub coil_resistance_ohm: f64,
    /// Inductance of one coil (H).
    pub coil_inductance_h: f64,
    /// `F_max / v_max` with the loads shorted, same connection (N s/m).
    pub damping_short_n_s_per_m: f64,
    /// Peak force (N).
    pub force_max_n: f64,
    /// `F_max / v_max` at the given load (N s/m).
    pub damping_peak_n_s_per_m: f64,
    /// Mean power in the load (W).
    pub power_mean_w: f64,
    /// Energy-equivalent damping (N s/m).
    pub damping_energy_n_s_per_m: f64,
    /// RMS of the instantaneous load power (W).
    pub power_rms_w: f64,
    /// Mean copper loss (W).
    pub copper_loss_w: f64,
    /// Load power over total electrical power.
    pub efficiency: f64,
    /// RMS current of the most loaded coil (A).
    pub coil_current_rms_a: f64,
    /// Peak current of the most loaded coil (A).
    pub coil_current_peak_a: f64,
    /// `L / R` of one coil (s).
    pub alpha_s: f64,
    /// Conductor-tube flux density (T).
    pub tube_flux_density_t: f64,
    /// Largest pole flux density, at `r_w` (T).
    pub pole_flux_density_t: f64,
    /// The thesis's machine damping: eq 2.41 times the magnet-pole pairs (N s/m).
    pub damping_short_thesis_n_s_per_m: f64,
}

impl Evaluation {
    /// Every figure with the name of its sweep column.
    pub fn named(&self) -> [(&'static str, f64); 20] {
        [
            ("bm_T", self.bm_t),
            ("flux_per_pitch_Wb_per_m", self.flux_per_pitch_wb_per_m),
            ("kv_V_s_per_m", self.kv_v_s_per_m),
            ("turns", self.turns),
            ("coil_resistance_ohm", self.coil_resistance_ohm),
            ("coil_inductance_H", self.coil_inductance_h),
            ("damping_short_N_s_per_m", self.damping_short_n_s_per_m),
            ("force_max_N", self.force_max_n),
            ("damping_peak_N_s_per_m", self.damping_peak_n_s_per_m),
            ("power_mean_W", self.power_mean_w),
            ("damping_energy_N_s_per_m", self.damping_energy_n_s_per_m),
            ("power_rms_W", self.power_rms_w),
            ("copper_loss_W", self.copper_loss_w),
            ("efficiency", self.efficiency),
            ("coil_current_rms_A", self.coil_current_rms_a),
            ("coil_current_peak_A", self.coil_current_peak_a),
            ("alpha_s", self.alpha_s),
            ("tube_flux_density_T", self.tube_flux_density_t),
            ("pole_flux_density_T", self.pole_flux_density_t),
            (
                "damping_short_thesis_N_s_per_m",
                self.damping_short_thesis_n_s_per_m,
            ),
        ]
    }
}

/// Evaluate one design point (allocates a [`Workspace`] for the dynamic model; use
/// [`evaluate_with`] in loops).
pub fn evaluate(
    design: &TubularDamper,
    excitation: &Excitation,
    model: Model,
) -> Result<Evaluation, DamperError> {
    let mut workspace = Workspace::default();
    evaluate_with(design, excitation, model, &mut workspace)
}

/// [`evaluate`] with caller-owned buffers for the dynamic model.
pub fn evaluate_with(
    design: &TubularDamper,
    excitation: &Excitation,
    model: Model,
    workspace: &mut Workspace,
) -> Result<Evaluation, DamperError> {
    excitation.validate()?;
    let machine = design.build()?;
    let omega = excitation.omega();
    let (performance, damping_short) = perform(&machine, excitation, model, None, workspace)?;
    let evaluation = Evaluation {
        bm_t: machine.circuit.magnet_flux_density,
        flux_per_pitch_wb_per_m: machine.circuit.flux_per_pitch,
        kv_v_s_per_m: machine.thesis_voltage_constant(),
        turns: machine.winding.turns,
        coil_resistance_ohm: machine.coil_resistance,
        coil_inductance_h: machine.coil_inductance,
        damping_short_n_s_per_m: damping_short,
        force_max_n: performance.force_max,
        damping_peak_n_s_per_m: performance.damping_peak,
        power_mean_w: performance.power_load_mean,
        damping_energy_n_s_per_m: performance.damping_energy,
        power_rms_w: performance.power_load_rms,
        copper_loss_w: performance.power_copper_mean,
        efficiency: performance.efficiency,
        coil_current_rms_a: performance.coil_current_rms,
        coil_current_peak_a: performance.coil_current_peak,
        alpha_s: machine.coil_inductance / machine.coil_resistance,
        tube_flux_density_t: machine.circuit.tube_flux_density,
        pole_flux_density_t: machine.circuit.pole_flux_density_max,
        damping_short_thesis_n_s_per_m: machine.thesis_damping_short(omega),
    };
    // Every check above is on the inputs; at the extremes of floating point a valid input can
    // still overflow or underflow on the way, which must not pass as a number.
    if let Some((column, value)) = evaluation.named().into_iter().find(|(_, v)| !v.is_finite()) {
        return Err(DamperError::NotFinite { column, value });
    }
    Ok(evaluation)
}

/// Force and power of the built `machine` under `excitation` by `model` (the excitation is
/// taken as validated); also `F_max / v_max` with the loads shorted. The coupled models need
/// the coils' air-core coupling coefficients ([`coupled::coil_coupling`]), which depend on the
/// coil geometry alone: pass them to reuse them across evaluations of one geometry, or `None`
/// to compute them here.
pub fn perform(
    machine: &Machine,
    excitation: &Excitation,
    model: Model,
    coupling: Option<&[f64]>,
    workspace: &mut Workspace,
) -> Result<(super::machine::Performance, f64), DamperError> {
    let omega = excitation.omega();
    let matrix = || -> Result<Vec<f64>, DamperError> {
        match coupling {
            Some(c) => Ok(coupled::inductance_matrix(machine, c)),
            None => coupled::air_core_matrix(machine),
        }
    };
    match model {
        Model::Lumped => Ok(machine.small_stroke(
            excitation.connection,
            excitation.load_resistance,
            omega,
            excitation.amplitude,
        )),
        Model::Coupled => coupled::small_stroke_at_mean(
            machine,
            &matrix()?,
            excitation.connection,
            excitation.load_resistance,
            omega,
            excitation.amplitude,
        ),
        Model::CoupledDynamic(options) => dynamic_coupled::simulate_coupled(
            machine,
            &matrix()?,
            excitation.connection,
            excitation.load_resistance,
            excitation.frequency,
            excitation.amplitude,
            &options,
            workspace,
        ),
        Model::Dynamic(options) => dynamic::simulate(
            machine,
            excitation.connection,
            excitation.load_resistance,
            excitation.frequency,
            excitation.amplitude,
            &options,
            workspace,
        ),
    }
}
