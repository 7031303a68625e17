//! One design point of the actuator stack by the method the caller chooses: the exact analytic
//! kernels ([`super::StackPair`], configuration 1) or axisymmetric finite elements
//! ([`crate::fem::stack::StackFem`]: configurations 1 and 2, back iron and yoke, saturating iron,
//! the magnets' recoil permeability), each giving the same design figures.
//!
//! With finite elements the equilibrium gap under the static load is optional (one field
//! solution per step of the search, several seconds a point); the search starts from the
//! analytic configuration-1 equilibrium of the same stack, which the analytic kernels find in
//! microseconds and which lies within a few percent of the finite-element one.

use super::pair::{Equilibrium, StackError, StackGeometry, StackMaterials, StackPair};
use super::quadrature::{CoilOrders, CoilQuadrature};
use crate::fem::stack::{StackFem, StackIron};
use crate::fem::{FemError, StudyOptions, TopologyCache};
use crate::quadrature::GaussLegendre;
use thiserror::Error;

/// One stack design at one operating point (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct StackDesign {
    /// The geometry of one stack.
    pub geometry: StackGeometry,
    /// Materials, winding and the static load.
    pub materials: StackMaterials,
    /// The gap between the stacks' facing surfaces at which forces are reported (m).
    pub gap: f64,
    /// The coil current of the reported force (A).
    pub current: f64,
}

/// How a stack design is evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum StackMethod {
    /// The exact kernels (configuration 1 only), the coils' radial integrals by Gauss-Legendre
    /// quadrature of a fixed order or of orders chosen for a tolerance.
    Analytic {
        /// The coils' radial quadrature.
        coils: CoilQuadrature,
    },
    /// Axisymmetric finite elements.
    Fem {
        /// The iron parts and the magnets' recoil permeability.
        iron: StackIron,
        /// Mesh, solver and error estimate.
        study: StudyOptions,
        /// Whether to search the equilibrium gap by field solutions.
        equilibrium: bool,
        /// The quadrature order of the analytic equilibrium that starts that search.
        coil_order: usize,
    },
}

/// What became of the equilibrium search.
#[derive(Clone, Debug, PartialEq)]
pub enum EquilibriumSearch {
    /// The gap where the zero-current force carries the static load, and the spring there.
    Found(Equilibrium),
    /// The zero-current force does not carry the load anywhere in the search interval.
    OutOfRange,
    /// Not asked for (finite elements without the search).
    NotSearched,
    /// The search's field solutions failed.
    Failed(FemError),
}

/// The figures the finite elements add.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FemFigures {
    /// Mesh-refinement estimate of the force's error (N).
    pub force_error: f64,
    /// The same for the zero-current force (N).
    pub f0_error: f64,
    /// The same for the force variation (N).
    pub force_variation_error: f64,
    /// The force from the Maxwell stress on the mid-gap plane, a cross-check (N).
    pub force_plane: f64,
    /// The largest number of Newton steps of the current cases.
    pub newton_iterations: usize,
    /// The largest flux density sampled in the iron at zero current (T).
    pub iron_flux_density_max: f64,
}

/// Every design figure of a stack design point.
#[derive(Clone, Debug, PartialEq)]
pub struct StackPoint {
    /// Force on the top stack at the design's current, repulsion positive (N).
    pub force: f64,
    /// Zero-current force `F0` (N).
    pub f0: f64,
    /// Linear current coefficient of `F = F0 + k1 I + k2 I²` (N/A).
    pub k1: f64,
    /// Quadratic current coefficient (N/A²).
    pub k2: f64,
    /// `F(+Imax) - F(-Imax)` (N).
    pub force_variation: f64,
    /// The equilibrium under the static load.
    pub equilibrium: EquilibriumSearch,
    /// Turns of one coil.
    pub turns: f64,
    /// Resistance of one coil (ohm).
    pub coil_resistance: f64,
    /// Self-inductance of one coil (H; air core analytically, incremental with iron by finite
    /// elements).
    pub coil_inductance: f64,
    /// `L / R` of one coil (s).
    pub time_constant: f64,
    /// Copper loss of both coils at `Imax` (W).
    pub copper_loss: f64,
    /// Magnet mass of both stacks (kg).
    pub magnet_mass: f64,
    /// Copper mass of both stacks (kg).
    pub copper_mass: f64,
    /// Iron mass of both stacks (kg; 0 for the analytic method).
    pub iron_mass: f64,
    /// Active mass of both stacks (kg).
    pub mass: f64,
    /// Force variation per kilogram of active mass (N/kg).
    pub force_variation_per_kg: f64,
    /// The coils' quadrature orders at the gap (the analytic method).
    pub coil_orders: Option<CoilOrders>,
    /// What only the finite elements give.
    pub fem: Option<FemFigures>,
}

/// A design the chosen method cannot evaluate.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StackStudyError {
    /// Refused by the analytic model.
    #[error(transparent)]
    Analytic(#[from] StackError),
    /// Refused or failed by the finite elements.
    #[error(transparent)]
    Fem(#[from] FemError),
}

/// The stack study: the finite-element mesh topologies shared by every design point (they change
/// no number, only the time); the analytic kernels' quadrature rules come from the process-wide
/// table of [`crate::quadrature::shared_rule`], built once however many studies are made (the
/// model registry makes one for every command).
#[derive(Debug)]
pub struct StackStudy {
    topologies: TopologyCache,
}

impl Default for StackStudy {
    fn default() -> Self {
        StackStudy::new()
    }
}

impl StackStudy {
    /// The study (cheap: the quadrature rules are shared, the topologies built on demand).
    pub fn new() -> StackStudy {
        StackStudy {
            topologies: TopologyCache::new(),
        }
    }

    /// The Gauss-Legendre rule of `order` points (clamped to `1..=MAX_ORDER`).
    fn rule(&self, order: usize) -> &'static GaussLegendre {
        crate::quadrature::shared_rule(order)
    }

    fn fem<'c>(
        &'c self,
        design: &StackDesign,
        iron: &StackIron,
        study: &StudyOptions,
    ) -> Result<StackFem<'c>, FemError> {
        StackFem::new(
            design.geometry,
            design.materials,
            iron.clone(),
            *study,
            &self.topologies,
        )
    }

    /// Checks that the method can evaluate the design, without evaluating it.
    pub fn validate(
        &self,
        design: &StackDesign,
        method: &StackMethod,
    ) -> Result<(), StackStudyError> {
        match method {
            StackMethod::Analytic { coils } => {
                self.pair(design, *coils)?;
            }
            StackMethod::Fem { iron, study, .. } => {
                self.fem(design, iron, study)?.check(design.gap)?;
            }
        }
        Ok(())
    }

    /// Evaluates the design by the method.
    pub fn analyse(
        &self,
        design: &StackDesign,
        method: &StackMethod,
    ) -> Result<StackPoint, StackStudyError> {
        match method {
            StackMethod::Analytic { coils } => Ok(self.analytic(design, *coils)?),
            StackMethod::Fem {
                iron,
                study,
                equilibrium,
                coil_order,
            } => self.finite_elements(design, iron, study, *equilibrium, *coil_order),
        }
    }

    /// The analytic pair of `design` with the coils' quadrature `coils`.
    pub(super) fn pair(
        &self,
        design: &StackDesign,
        coils: CoilQuadrature,
    ) -> Result<StackPair<'static>, StackError> {
        match coils {
            CoilQuadrature::Order(order) => {
                StackPair::new(design.geometry, design.materials, self.rule(order))
            }
            CoilQuadrature::Tolerance(tolerance) => {
                StackPair::with_tolerance(design.geometry, design.materials, tolerance)
            }
        }
    }

    fn analytic(
        &self,
        design: &StackDesign,
        coils: CoilQuadrature,
    ) -> Result<StackPoint, StackError> {
        let pair = self.pair(design, coils)?;
        let r = pair.report(design.gap, design.current);
        Ok(StackPoint {
            force: r.force,
            f0: r.coefficients.f0,
            k1: r.coefficients.k1,
            k2: r.coefficients.k2,
            force_variation: r.force_variation,
            equilibrium: match r.equilibrium {
                Some(eq) => EquilibriumSearch::Found(eq),
                None => EquilibriumSearch::OutOfRange,
            },
            turns: r.turns,
            coil_resistance: r.coil_resistance,
            coil_inductance: r.coil_inductance,
            time_constant: r.time_constant,
            copper_loss: r.copper_loss,
            magnet_mass: r.magnet_mass,
            copper_mass: r.copper_mass,
            iron_mass: 0.0,
            mass: r.mass,
            force_variation_per_kg: r.force_variation_per_kg,
            coil_orders: Some(pair.coil_orders(design.gap)),
            fem: None,
        })
    }

    fn finite_elements(
        &self,
        design: &StackDesign,
        iron: &StackIron,
        study: &StudyOptions,
        search: bool,
        coil_order: usize,
    ) -> Result<StackPoint, StackStudyError> {
        let model = self.fem(design, iron, study)?;
        let report = model.evaluate(design.gap, design.current)?;
        let materials = &design.materials;
        let resistance = model.winding().resistance();
        let imax = materials.max_current;
        let mass = report.magnet_mass + report.copper_mass + report.iron_mass;
        let equilibrium = if search {
            // The analytic configuration-1 equilibrium of the same stack starts the search.
            let config1 = StackGeometry {
                iron_ratio: 0.0,
                ..design.geometry
            };
            let start = StackPair::new(config1, *materials, self.rule(coil_order))
                .ok()
                .and_then(|pair| pair.equilibrium_gap(materials.static_load, materials.search))
                .unwrap_or(design.gap);
            match model.equilibrium(materials.static_load, materials.search, start) {
                Ok(Some(eq)) => EquilibriumSearch::Found(eq),
                Ok(None) => EquilibriumSearch::OutOfRange,
                Err(e) => EquilibriumSearch::Failed(e),
            }
        } else {
            EquilibriumSearch::NotSearched
        };
        Ok(StackPoint {
            force: report.force.value,
            f0: report.f0.value,
            k1: report.k1.value,
            k2: report.k2.value,
            force_variation: report.force_variation.value,
            equilibrium,
            turns: model.winding().turns,
            coil_resistance: resistance,
            coil_inductance: report.coil_inductance,
            time_constant: report.coil_inductance / resistance,
            copper_loss: 2.0 * resistance * imax * imax,
            magnet_mass: report.magnet_mass,
            copper_mass: report.copper_mass,
            iron_mass: report.iron_mass,
            mass,
            force_variation_per_kg: report.force_variation.value / mass,
            coil_orders: None,
            fem: Some(FemFigures {
                force_error: report.force.error,
                f0_error: report.f0.error,
                force_variation_error: report.force_variation.error,
                force_plane: report.force_plane,
                newton_iterations: report.newton_iterations,
                iron_flux_density_max: report.iron_flux_density_max,
            }),
        })
    }
}
