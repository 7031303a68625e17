//! [`CoDesign`]: a tubular damper in a quarter car, and [`CoDesign::evaluate`], which builds the
//! damper by its lumped model, derives eq 4.1's constants ([`crate::circuit`]) and masses
//! ([`crate::mass`]), and evaluates the car's objectives (thesis eqs 4.11-4.17) and the coils'
//! loading ([`crate::thermal`]).

use hevis_magnetics::tubular::{CircuitSolution, Connection, DamperError, TubularDamper};
use hevis_magnetics::winding::WindingError;
use hevis_suspension::objectives::unit_variances_band;
use hevis_suspension::{Conditions, Objectives, QuarterCar};

use crate::circuit::SingleCircuit;
use crate::error::CodesignError;
use crate::mass::{Build, DamperMasses, Densities, Envelope, MassConvention};
use crate::thermal::{CoilLoading, DEFAULT_HEAT_TRANSFER, DEFAULT_PEAK_FACTOR};

/// The thesis's stroke requirement, 76.2 mm (3 in) of travel (section 2.1.1).
pub const THESIS_STROKE: f64 = 76.2e-3;

/// A damper and the car it is fitted to. SI throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct CoDesign {
    /// The damper's geometry, winding and materials (its lumped model is used).
    pub damper: TubularDamper,
    /// How its coils are connected to the loads.
    pub connection: Connection,
    /// The car: spring, hydraulic damping, masses without the damper, tyre, and the load
    /// ratio `R_l / R_c` (`load_ratio`, one load resistor per coil or branch). Its coil
    /// resistance, machine constant and time constant are not read: they come from the damper.
    pub car: QuarterCar,
    /// Road, speed and band.
    pub conditions: Conditions,
    /// Where the damper's mass goes.
    pub convention: MassConvention,
    /// Amplitude of the sinusoidal stroke over which the coil constants are averaged (m; 0 = at
    /// the mean position).
    pub kv_amplitude: f64,
    /// Full travel of the damper, peak to peak (m; for the envelope's length only).
    pub stroke: f64,
    /// Densities of the parts.
    pub densities: Densities,
    /// Convective coefficient of the stator's outer surface (W/(m^2 K)).
    pub heat_transfer: f64,
    /// Peak factor of the current density.
    pub peak_factor: f64,
}

impl Default for CoDesign {
    /// The thesis prototype (`TubularDamper::default`, standard connection) in the thesis's
    /// conventional car with `R_l / R_c = 0.3`, road `G_r = 64e-7` at 60 mph (exact H2), the
    /// stator on the wheel, constants at the mean position, 76.2 mm of travel,
    /// `h = 25 W/(m^2 K)`, peak factor 3.
    fn default() -> Self {
        CoDesign {
            damper: TubularDamper::default(),
            connection: Connection::Standard,
            car: QuarterCar::default(),
            conditions: Conditions::default(),
            convention: MassConvention::default(),
            kv_amplitude: 0.0,
            stroke: THESIS_STROKE,
            densities: Densities::default(),
            heat_transfer: DEFAULT_HEAT_TRANSFER,
            peak_factor: DEFAULT_PEAK_FACTOR,
        }
    }
}

/// Everything a co-design point gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CodesignPoint {
    /// The car's objectives.
    pub objectives: Objectives,
    /// The car evaluated: the derived constants and the masses with the damper's.
    pub car: QuarterCar,
    /// Eq 4.1's constants.
    pub circuit: SingleCircuit,
    /// The damper's magnetic circuit.
    pub magnetic: CircuitSolution,
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil (ohm).
    pub coil_resistance: f64,
    /// Inductance of one coil (H).
    pub coil_inductance: f64,
    /// Eq 2.14's coil voltage constant, all turns excited (V s/m).
    pub coil_voltage_constant: f64,
    /// The parts' masses.
    pub masses: DamperMasses,
    /// The outer dimensions.
    pub envelope: Envelope,
    /// Current, current density, temperature rise.
    pub loading: CoilLoading,
}

/// What a co-design point came to.
// Returned by value once per design point; boxing the large variant would allocate on each.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CodesignOutcome {
    /// Every figure.
    Evaluated(CodesignPoint),
    /// The winding does not fit its window: the magnetic circuit, the masses without copper
    /// and the envelope only.
    WindingDoesNotFit {
        /// The damper's magnetic circuit.
        magnetic: CircuitSolution,
        /// The masses (copper 0).
        masses: DamperMasses,
        /// The outer dimensions.
        envelope: Envelope,
    },
}

impl CoDesign {
    /// The armature and stator the masses and envelope come from.
    fn build(&self) -> Result<Build, CodesignError> {
        Ok(Build {
            geometry: self.damper.geometry()?,
            poles: self.damper.poles,
            coils_per_phase: self.damper.coils_per_phase,
        })
    }

    fn check(&self) -> Result<(), CodesignError> {
        if !(self.stroke >= 0.0 && self.stroke.is_finite()) {
            return Err(CodesignError::Invalid {
                name: "stroke",
                requirement: "non-negative and finite",
                value: self.stroke,
            });
        }
        let d = &self.densities;
        for (name, value) in [
            ("magnet density", d.magnet),
            ("iron density", d.iron),
            ("copper density", d.copper),
            ("shaft density", d.shaft),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(CodesignError::Invalid {
                    name,
                    requirement: "non-negative and finite",
                    value,
                });
            }
        }
        Ok(())
    }

    /// Evaluates the design (see the module documentation).
    pub fn evaluate(&self) -> Result<CodesignOutcome, CodesignError> {
        self.check()?;
        let machine = match self.damper.build() {
            Ok(machine) => machine,
            Err(DamperError::Winding(
                WindingError::WindowTooSmall { .. } | WindingError::Overfilled { .. },
            )) => {
                let build = self.build()?;
                return Ok(CodesignOutcome::WindingDoesNotFit {
                    magnetic: self.damper.circuit()?,
                    masses: build.masses(None, &self.densities),
                    envelope: build
                        .envelope(self.damper.armature_offset * self.damper.scale, self.stroke),
                });
            }
            Err(e) => return Err(e.into()),
        };
        let circuit = SingleCircuit::derive(
            &machine,
            self.connection,
            self.car.load_ratio,
            self.kv_amplitude,
        )?;
        let build = Build {
            geometry: machine.geometry,
            poles: self.damper.poles,
            coils_per_phase: self.damper.coils_per_phase,
        };
        let masses = build.masses(Some(&machine.winding), &self.densities);
        let envelope = build.envelope(machine.armature_offset, self.stroke);
        let (sprung, unsprung) = self.convention.split(&masses);
        let car = QuarterCar {
            coil_resistance: circuit.coil_resistance,
            machine_constant: circuit.machine_constant,
            load_ratio: circuit.load_ratio,
            coil_time_constant: circuit.time_constant(),
            sprung_mass: self.car.sprung_mass + sprung,
            unsprung_mass: self.car.unsprung_mass + unsprung,
            ..self.car
        };
        // `hevis_suspension::evaluate`, step by step, to keep the force variance.
        car.validate()?;
        self.conditions.validate()?;
        let unit = unit_variances_band(&car, &self.conditions.band)?;
        let intensity = self.conditions.velocity_intensity();
        let objectives = unit.objectives(&car, intensity);
        let loading = CoilLoading::new(
            &circuit,
            intensity * unit.force,
            machine.winding.wire_area(),
            envelope.stator_surface,
            self.heat_transfer,
            self.peak_factor,
        )?;
        let point = CodesignPoint {
            objectives,
            car,
            circuit,
            magnetic: machine.circuit,
            turns: machine.winding.turns,
            coil_resistance: machine.coil_resistance,
            coil_inductance: machine.coil_inductance,
            coil_voltage_constant: machine.thesis_voltage_constant(),
            masses,
            envelope,
            loading,
        };
        point.finite()?;
        Ok(CodesignOutcome::Evaluated(point))
    }
}

impl CodesignPoint {
    /// Every figure with the name of its column.
    pub fn named(&self) -> [(&'static str, f64); 17] {
        [
            ("ride_comfort", self.objectives.ride_comfort),
            ("road_holding", self.objectives.road_holding),
            ("power_W", self.objectives.power),
            ("kv_V_s_per_m", self.circuit.machine_constant),
            ("rc_ohm", self.circuit.coil_resistance),
            ("lc_H", self.circuit.coil_inductance),
            ("rl_ratio_used", self.circuit.load_ratio),
            ("turns", self.turns),
            ("coil_resistance_ohm", self.coil_resistance),
            ("coil_inductance_H", self.coil_inductance),
            ("kv_coil_V_s_per_m", self.coil_voltage_constant),
            ("damper_mass_kg", self.masses.total()),
            ("damper_length_mm", self.envelope.length),
            ("current_rms_A", self.loading.current_rms),
            (
                "current_density_peak_A_per_mm2",
                self.loading.current_density_peak,
            ),
            ("copper_loss_W", self.loading.copper_loss),
            ("temperature_rise_K", self.loading.temperature_rise),
        ]
    }

    fn finite(&self) -> Result<(), CodesignError> {
        match self.named().into_iter().find(|(_, v)| !v.is_finite()) {
            Some((column, value)) => Err(CodesignError::NotFinite { column, value }),
            None => Ok(()),
        }
    }
}
