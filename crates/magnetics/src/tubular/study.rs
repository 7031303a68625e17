//! One design point of the tubular damper by the method the caller chooses:
//! - **lumped**: the lumped magnetic circuit and the small-stroke closed form of the
//!   coil-by-coil machine, under a microsecond ([`super::evaluate_with`]);
//! - **dynamic**: every circuit channel integrated over a settled cycle of the sinusoidal
//!   stroke ([`super::dynamic`]), about a millisecond;
//! - **finite elements**: the field solved by axisymmetric finite elements
//!   ([`crate::fem::tubular`]: saturating poles and tube, the field outside the tube) with the
//!   armature at its mean position, every coil's force constant `d lambda_k / dx` fed to the
//!   same small-stroke closed form; or, with an odd number of positions from 3, the field solved
//!   evenly over the stroke (side by side on the cores), interpolated by a
//!   [`LinkageTable`], and the time-domain model run on it, for strokes that cross the flux
//!   profile. About a second a position.
//!
//! A winding that does not fit its window (given turns above ideal packing, or a window that
//! holds no turn) is a property of the design, not an error: the point then has the magnetic
//! circuit's figures only ([`DamperOutcome::WindingDoesNotFit`]).

use rayon::prelude::*;

use super::circuit::CircuitSolution;
use super::damper::{evaluate_with, Excitation, Model, TubularDamper};
use super::dynamic::simulate_with;
use super::dynamic::{DynamicOptions, Workspace};
use super::error::DamperError;
use super::machine::Performance;
use crate::fem::tubular::{LinkageTable, TubularFem, TubularFemOptions, TubularPoint};
use crate::fem::{Estimate, FemError, TopologyCache};
use crate::winding::WindingError;
use thiserror::Error;

/// How a damper design is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DamperMethod {
    /// The lumped circuit and the small-stroke closed form.
    Lumped,
    /// The coil-by-coil time-domain model.
    Dynamic(DynamicOptions),
    /// The small-stroke closed form with the full inductance matrix ([`super::coupled`]).
    Coupled,
    /// The time-domain model with the full inductance matrix ([`super::dynamic_coupled`]).
    CoupledDynamic(DynamicOptions),
    /// The field by finite elements.
    Fem {
        /// Tube overhang, mesh, solver and error estimate.
        options: TubularFemOptions,
        /// Armature positions solved: 1 (the mean position, closed form) or an odd number
        /// evenly over the stroke (time domain on the interpolated constants).
        positions: usize,
        /// The time stepping used with more than one position.
        dynamic: DynamicOptions,
    },
}

/// The lumped circuit's own figures (the lumped and dynamic methods).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircuitFigures {
    /// Magnet flux density `B_m` (T).
    pub magnet_flux_density: f64,
    /// `phi / tau` (Wb/m).
    pub flux_per_pitch: f64,
    /// Eq 2.14's coil voltage constant, all turns excited (V s/m).
    pub voltage_constant: f64,
    /// The thesis's machine damping, eq 2.41 times the magnet-pole pairs (N s/m).
    pub damping_short_thesis: f64,
}

/// The field solution's own figures (finite elements).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldFigures {
    /// Detent force on the armature at zero current, at the mean position (N), with its
    /// mesh-refinement error (NaN without the estimate).
    pub cogging: Estimate,
    /// `sum_k K_k^2` at the mean position (N²/A²).
    pub k_squared_sum: f64,
    /// The most Newton steps of the solved positions.
    pub newton_iterations: usize,
}

/// Every figure of one damper design point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperPoint {
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil (ohm).
    pub coil_resistance: f64,
    /// Inductance of one coil (H).
    pub coil_inductance: f64,
    /// `F_max / v_max` with the loads shorted, same connection (N s/m).
    pub damping_short: f64,
    /// Force and power at the given load.
    pub performance: Performance,
    /// `L / R` of one coil (s).
    pub alpha: f64,
    /// Conductor-tube flux density (T; finite elements: the largest over the solved positions).
    pub tube_flux_density: f64,
    /// Largest pole flux density (T; likewise).
    pub pole_flux_density: f64,
    /// The lumped circuit's own figures (lumped and dynamic methods).
    pub circuit: Option<CircuitFigures>,
    /// The field solution's own figures (finite elements).
    pub field: Option<FieldFigures>,
}

/// What a design point came to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DamperOutcome {
    /// Every figure.
    Evaluated(DamperPoint),
    /// The winding does not fit its window; the magnetic circuit's solution alone.
    WindingDoesNotFit(CircuitSolution),
}

/// A design the chosen method cannot evaluate.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DamperStudyError {
    /// Refused by the damper model.
    #[error(transparent)]
    Damper(#[from] DamperError),
    /// Refused or failed by the finite elements.
    #[error(transparent)]
    Fem(#[from] FemError),
}

/// The damper study: the finite-element mesh topologies shared by every design point.
#[derive(Debug, Default)]
pub struct DamperStudy {
    topologies: TopologyCache,
}

impl DamperStudy {
    /// The study.
    pub fn new() -> DamperStudy {
        DamperStudy::default()
    }

    /// The armature positions the finite elements solve (m, scaled): the mean alone, or an odd
    /// count evenly over the stroke `mean ± amplitude`.
    pub fn positions(design: &TubularDamper, excitation: &Excitation, count: usize) -> Vec<f64> {
        let mean = design.armature_offset * design.scale;
        if count <= 1 {
            return vec![mean];
        }
        (0..count)
            .map(|i| mean + excitation.amplitude * (2.0 * i as f64 / (count - 1) as f64 - 1.0))
            .collect()
    }

    fn field_model(
        &self,
        design: &TubularDamper,
        options: &TubularFemOptions,
    ) -> Result<TubularFem<'_>, FemError> {
        TubularFem::new(design, *options, &self.topologies)
    }

    /// Checks that the finite elements can mesh the design at every position of the stroke
    /// (the stroke's ends are the extreme geometries); the other methods check as they
    /// evaluate.
    pub fn validate(
        &self,
        design: &TubularDamper,
        excitation: &Excitation,
        method: &DamperMethod,
    ) -> Result<(), FemError> {
        if let DamperMethod::Fem {
            options, positions, ..
        } = method
        {
            let model = self.field_model(design, options)?;
            for x in DamperStudy::positions(design, excitation, *positions) {
                model.check(x)?;
            }
        }
        Ok(())
    }

    /// Evaluates the design under the excitation by the method; `workspace` holds the
    /// time-domain model's buffers (cleared by every evaluation).
    pub fn analyse(
        &self,
        design: &TubularDamper,
        excitation: &Excitation,
        method: &DamperMethod,
        workspace: &mut Workspace,
    ) -> Result<DamperOutcome, DamperStudyError> {
        let model = match method {
            DamperMethod::Lumped => Model::Lumped,
            DamperMethod::Dynamic(options) => Model::Dynamic(*options),
            DamperMethod::Coupled => Model::Coupled,
            DamperMethod::CoupledDynamic(options) => Model::CoupledDynamic(*options),
            DamperMethod::Fem {
                options,
                positions,
                dynamic,
            } => {
                return Ok(DamperOutcome::Evaluated(self.field(
                    design, excitation, options, *positions, dynamic, workspace,
                )?))
            }
        };
        match evaluate_with(design, excitation, model, workspace) {
            Ok(e) => Ok(DamperOutcome::Evaluated(DamperPoint {
                turns: e.turns,
                coil_resistance: e.coil_resistance_ohm,
                coil_inductance: e.coil_inductance_h,
                damping_short: e.damping_short_n_s_per_m,
                performance: Performance {
                    force_max: e.force_max_n,
                    damping_peak: e.damping_peak_n_s_per_m,
                    damping_energy: e.damping_energy_n_s_per_m,
                    power_load_mean: e.power_mean_w,
                    power_load_rms: e.power_rms_w,
                    power_copper_mean: e.copper_loss_w,
                    efficiency: e.efficiency,
                    coil_current_rms: e.coil_current_rms_a,
                    coil_current_peak: e.coil_current_peak_a,
                },
                alpha: e.alpha_s,
                tube_flux_density: e.tube_flux_density_t,
                pole_flux_density: e.pole_flux_density_t,
                circuit: Some(CircuitFigures {
                    magnet_flux_density: e.bm_t,
                    flux_per_pitch: e.flux_per_pitch_wb_per_m,
                    voltage_constant: e.kv_v_s_per_m,
                    damping_short_thesis: e.damping_short_thesis_n_s_per_m,
                }),
                field: None,
            })),
            Err(DamperError::Winding(
                WindingError::WindowTooSmall { .. } | WindingError::Overfilled { .. },
            )) => {
                let circuit = design.circuit()?;
                for (column, value) in [
                    ("bm_T", circuit.magnet_flux_density),
                    ("flux_per_pitch_Wb_per_m", circuit.flux_per_pitch),
                    ("tube_flux_density_T", circuit.tube_flux_density),
                    ("pole_flux_density_T", circuit.pole_flux_density_max),
                ] {
                    if !value.is_finite() {
                        return Err(DamperError::NotFinite { column, value }.into());
                    }
                }
                Ok(DamperOutcome::WindingDoesNotFit(circuit))
            }
            Err(e) => Err(e.into()),
        }
    }

    /// The finite-element method.
    fn field(
        &self,
        design: &TubularDamper,
        excitation: &Excitation,
        options: &TubularFemOptions,
        positions: usize,
        dynamic: &DynamicOptions,
        workspace: &mut Workspace,
    ) -> Result<DamperPoint, DamperStudyError> {
        excitation.validate()?;
        let machine = design.build()?;
        let model = self.field_model(design, options)?;
        // The positions are independent solutions: solved side by side, so that one point of
        // many positions uses every core (the sweep's own points already do).
        let solutions: Vec<_> = DamperStudy::positions(design, excitation, positions)
            .par_iter()
            .map(|&x| model.at(x))
            .collect();
        // The first failure in position order, whatever order the threads finished in.
        let table = LinkageTable {
            points: solutions.into_iter().collect::<Result<Vec<_>, _>>()?,
        };
        // Odd counts put the mean position in the middle.
        let point = &table.points[table.points.len() / 2];
        let (performance, damping_short) = if table.points.len() == 1 {
            machine.small_stroke_with_gradients(
                &point.gradient,
                excitation.connection,
                excitation.load_resistance,
                excitation.omega(),
                excitation.amplitude,
            )
        } else {
            simulate_with(
                &machine,
                &table,
                excitation.connection,
                excitation.load_resistance,
                excitation.frequency,
                excitation.amplitude,
                dynamic,
                workspace,
            )?
        };
        let largest = |f: fn(&TubularPoint) -> f64| table.points.iter().map(f).fold(0.0, f64::max);
        let result = DamperPoint {
            turns: machine.winding.turns,
            coil_resistance: machine.coil_resistance,
            coil_inductance: machine.coil_inductance,
            damping_short,
            performance,
            alpha: machine.coil_inductance / machine.coil_resistance,
            tube_flux_density: largest(|p| p.tube_flux_density_max),
            pole_flux_density: largest(|p| p.pole_flux_density_max),
            circuit: None,
            field: Some(FieldFigures {
                cogging: point.cogging,
                k_squared_sum: point.gradient.iter().map(|k| k * k).sum(),
                newton_iterations: table
                    .points
                    .iter()
                    .map(|p| p.newton_iterations)
                    .max()
                    .unwrap_or(0),
            }),
        };
        let p = &result.performance;
        for (column, value) in [
            ("turns", result.turns),
            ("coil_resistance_ohm", result.coil_resistance),
            ("coil_inductance_H", result.coil_inductance),
            ("damping_short_N_s_per_m", result.damping_short),
            ("force_max_N", p.force_max),
            ("damping_peak_N_s_per_m", p.damping_peak),
            ("power_mean_W", p.power_load_mean),
            ("damping_energy_N_s_per_m", p.damping_energy),
            ("power_rms_W", p.power_load_rms),
            ("copper_loss_W", p.power_copper_mean),
            ("efficiency", p.efficiency),
            ("alpha_s", result.alpha),
            ("tube_flux_density_T", result.tube_flux_density),
            ("pole_flux_density_T", result.pole_flux_density),
            ("cogging_N", point.cogging.value),
            (
                "k_squared_sum_N2_per_A2",
                result.field.map_or(0.0, |f| f.k_squared_sum),
            ),
        ] {
            if !value.is_finite() {
                return Err(DamperError::NotFinite { column, value }.into());
            }
        }
        Ok(result)
    }
}
