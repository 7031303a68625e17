//! The stack as a sweepable model (`hevis sweep stack`): its inputs in the flags' units, its
//! result columns, and the [`hevis_model::Study`] that maps them onto [`StackStudy`].
//!
//! `--model analytic` (the default) writes the analytic columns; `--model fem` adds the
//! finite-element inputs (recoil permeability, iron law, back iron, yoke, mesh and solver) and
//! results (error estimates, mid-gap stress, Newton steps, the iron's largest flux density).
//! Configuration 2 (`--f-over-e` > 0) needs the finite elements.

use super::coil::stack_coil_network;
use super::pair::{StackGeometry, StackMaterials};
use super::quadrature::{
    CoilQuadrature, DEFAULT_COIL_TOLERANCE, MAX_COIL_TOLERANCE, MIN_COIL_TOLERANCE,
};
use super::study::{EquilibriumSearch, StackDesign, StackMethod, StackStudy};
use crate::body::Body;
use crate::demag;
use crate::fem::stack::StackIron;
use crate::fem::FemSettings;
use crate::force::DEFAULT_COIL_ORDER;
use crate::materials::{AtanLaw, IronLaw};
use crate::quadrature::MAX_ORDER;
use crate::thermal;
use crate::winding::MAX_FILL_FACTOR;
use hevis_model::bounds::{
    CONDUCTIVITY_S_PER_M, CURRENT_A, DENSITY_KG_PER_M3, FLUX_DENSITY_T, FORCE_N, LENGTH_MM,
};
use hevis_model::{Choice, Domain, Inputs, Outputs, Status, Study, Summary};

/// The method of a stack design point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum StackMethodName {
    /// The exact kernels, configuration 1.
    Analytic,
    /// Axisymmetric finite elements.
    #[choice(describe = "finite-element")]
    Fem,
}

/// How the coils' radial integrals are discretised ([`CoilQuadrature`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum CoilQuadratureName {
    /// One Gauss-Legendre order, `coil_order`.
    Order,
    /// Orders chosen per design point for `coil_tolerance`.
    Tolerance,
}

/// The law of the finite elements' iron.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum StackIronLaw {
    /// The atan saturation law.
    Saturating,
    /// Linear iron of the initial permeability.
    Linear,
}

impl StackIronLaw {
    /// The choice that names `law` (a table saturates too).
    pub fn of(law: &IronLaw) -> StackIronLaw {
        match law {
            IronLaw::Linear { .. } => StackIronLaw::Linear,
            IronLaw::Atan(_) | IronLaw::Table(_) => StackIronLaw::Saturating,
        }
    }
}

/// The inputs of `hevis sweep stack`; the first six are the design card's sweep axes.
#[derive(Clone, Debug, PartialEq, Inputs)]
#[inputs(method = model)]
pub struct StackInputs {
    /// magnet share b/a of the radial room a = c - d, in (0, 1)
    #[input(default = "lin:0.05:0.95:19", domain = Domain::OPEN_UNIT)]
    pub b_over_a: f64,
    /// bore ratio d/c, in (0, 1)
    #[input(default = "lin:0.05:0.9:18", domain = Domain::OPEN_UNIT)]
    pub d_over_c: f64,
    /// stack height e (mm)
    #[input(unit = "mm", default = "lin:3:27:9", domain = Domain::positive_up_to(LENGTH_MM))]
    pub e: f64,
    /// iron share f/e of the magnet height (configuration 2 needs --model fem; 0 here)
    #[input(
        default = StackGeometry::default().iron_ratio,
        domain = Domain::half_open(0.0, 1.0)
    )]
    pub f_over_e: f64,
    /// air gap between the stacks' facing surfaces (mm)
    #[input(unit = "mm", default = "4", domain = Domain::positive_up_to(LENGTH_MM))]
    pub gap: f64,
    /// coil current for force_N (A); positive raises the repulsion
    #[input(unit = "A", default = "0", domain = Domain::closed(-CURRENT_A, CURRENT_A))]
    pub current: f64,
    /// stack outer radius c (mm)
    #[input(
        unit = "mm",
        default = StackGeometry::default().outer_radius,
        domain = Domain::positive_up_to(LENGTH_MM)
    )]
    pub c: f64,
    /// magnet remanence B_rem (T)
    #[input(
        unit = "T",
        default = StackMaterials::default().remanence,
        domain = Domain::positive_up_to(FLUX_DENSITY_T)
    )]
    pub brem: f64,
    /// coil wire gauge (AWG, 0-40)
    #[input(default = StackMaterials::default().awg, domain = Domain::closed(0.0, 40.0))]
    pub awg: f64,
    /// copper fill factor of the coil window
    #[input(
        default = StackMaterials::default().fill_factor,
        domain = Domain::open_closed(0.0, MAX_FILL_FACTOR)
    )]
    pub fill_factor: f64,
    /// maximum coil current for the force variation and copper loss (A)
    #[input(
        unit = "A",
        default = StackMaterials::default().max_current,
        domain = Domain::positive_up_to(CURRENT_A)
    )]
    pub imax: f64,
    /// wire conductivity (S/m)
    #[input(
        unit = "S/m",
        default = StackMaterials::default().conductivity,
        domain = Domain::positive_up_to(CONDUCTIVITY_S_PER_M)
    )]
    pub conductivity: f64,
    /// static load the magnetic spring carries at zero current (N)
    #[input(
        unit = "N",
        default = StackMaterials::default().static_load,
        domain = Domain::positive_up_to(FORCE_N)
    )]
    pub load: f64,
    /// smallest gap searched for the equilibrium (mm)
    #[input(
        unit = "mm",
        default = StackMaterials::default().search.0,
        domain = Domain::positive_up_to(LENGTH_MM),
        below = gap_max
    )]
    pub gap_min: f64,
    /// largest gap searched for the equilibrium (mm)
    #[input(
        unit = "mm",
        default = StackMaterials::default().search.1,
        domain = Domain::positive_up_to(LENGTH_MM)
    )]
    pub gap_max: f64,
    /// magnet density (kg/m3)
    #[input(
        unit = "kg/m3",
        default = StackMaterials::default().magnet_density,
        domain = Domain::positive_up_to(DENSITY_KG_PER_M3)
    )]
    pub magnet_density: f64,
    /// copper density (kg/m3)
    #[input(
        unit = "kg/m3",
        default = StackMaterials::default().copper_density,
        domain = Domain::positive_up_to(DENSITY_KG_PER_M3)
    )]
    pub copper_density: f64,
    /// Gauss-Legendre order of the coils' radial integrals (coil_quadrature order)
    #[input(
        default = DEFAULT_COIL_ORDER as f64,
        domain = Domain::closed(1.0, MAX_ORDER as f64).integers()
    )]
    pub coil_order: usize,
    /// the coils' radial quadrature: order (coil_order points) or tolerance (orders chosen per point for coil_tolerance)
    #[input(default = "tolerance")]
    pub coil_quadrature: CoilQuadratureName,
    /// relative error of k1 and k2 the coils' orders are chosen for (coil_quadrature tolerance)
    #[input(
        default = DEFAULT_COIL_TOLERANCE,
        domain = Domain::closed(MIN_COIL_TOLERANCE, MAX_COIL_TOLERANCE)
    )]
    pub coil_tolerance: f64,
    /// analytic (configuration 1, exact kernels) or fem (finite elements: iron, configuration 2)
    #[input(default = "analytic")]
    pub model: StackMethodName,
    /// magnets' relative recoil permeability (fem; the analytic model assumes 1; NdFeB is about 1.05)
    #[input(
        default = StackIron::default().recoil_permeability,
        domain = Domain::closed(1.0, 2.0),
        methods = "fem"
    )]
    pub mu_rec: f64,
    /// iron of the f part, back iron and yoke (fem): saturating (atan law) or linear (mu_r = iron_mu_i)
    #[input(default = StackIronLaw::of(&StackIron::default().iron), methods = "fem")]
    pub iron_law: StackIronLaw,
    /// iron's initial relative permeability (fem)
    #[input(
        default = AtanLaw::default().initial_relative_permeability,
        domain = Domain::open_closed(1.0, 1e6),
        methods = "fem"
    )]
    pub iron_mu_i: f64,
    /// iron's saturation polarization J_s of the atan law (fem) (T)
    #[input(
        unit = "T",
        default = AtanLaw::default().saturation_polarization,
        domain = Domain::positive_up_to(FLUX_DENSITY_T),
        methods = "fem"
    )]
    pub iron_js: f64,
    /// back-iron plate on the back of each stack, d to c + yoke (fem; 0 = none) (mm)
    #[input(
        unit = "mm",
        default = StackIron::default().back_iron,
        domain = Domain::non_negative_up_to(LENGTH_MM),
        methods = "fem"
    )]
    pub back_iron: f64,
    /// radial thickness of the iron yoke around each coil (fem; 0 = none) (mm)
    #[input(
        unit = "mm",
        default = StackIron::default().yoke,
        domain = Domain::non_negative_up_to(LENGTH_MM),
        methods = "fem"
    )]
    pub yoke: f64,
    /// The finite elements' mesh and solver.
    #[input(flatten, methods = "fem")]
    pub fem: FemSettings,
    /// search the equilibrium gap by finite elements (fem; one field solution per step, about +5 s)
    #[input(default = "off", methods = "fem")]
    pub fem_equilibrium: bool,
    /// The thermal network's flags (`--ambient-C`, `--winding-limit-C`, ...).
    #[input(flatten)]
    pub thermal: thermal::ThermalSettings,
    /// The demagnetisation check's flags (`--demag-samples`, `--coercivity-kA-per-m`, ...).
    #[input(flatten)]
    pub demag: demag::DemagSettings,
}

impl StackInputs {
    /// The library's design and method of this point.
    pub fn design(&self) -> (StackDesign, StackMethod) {
        let design = StackDesign {
            geometry: StackGeometry {
                outer_radius: self.c,
                bore_ratio: self.d_over_c,
                magnet_ratio: self.b_over_a,
                height: self.e,
                iron_ratio: self.f_over_e,
            },
            materials: StackMaterials {
                remanence: self.brem,
                awg: self.awg,
                fill_factor: self.fill_factor,
                conductivity: self.conductivity,
                max_current: self.imax,
                magnet_density: self.magnet_density,
                copper_density: self.copper_density,
                static_load: self.load,
                search: (self.gap_min, self.gap_max),
                ..StackMaterials::default()
            },
            gap: self.gap,
            current: self.current,
        };
        let method = match self.model {
            StackMethodName::Analytic => StackMethod::Analytic {
                coils: self.coil_quadrature(),
            },
            StackMethodName::Fem => StackMethod::Fem {
                iron: StackIron {
                    recoil_permeability: self.mu_rec,
                    iron: match self.iron_law {
                        StackIronLaw::Linear => IronLaw::Linear {
                            relative_permeability: self.iron_mu_i,
                        },
                        StackIronLaw::Saturating => IronLaw::Atan(AtanLaw {
                            initial_relative_permeability: self.iron_mu_i,
                            saturation_polarization: self.iron_js,
                        }),
                    },
                    back_iron: self.back_iron,
                    yoke: self.yoke,
                },
                study: self.fem.study_options(),
                equilibrium: self.fem_equilibrium,
                coil_order: self.coil_order,
            },
        };
        (design, method)
    }
}

impl StackInputs {
    /// The coils' quadrature these inputs name.
    pub fn coil_quadrature(&self) -> CoilQuadrature {
        match self.coil_quadrature {
            CoilQuadratureName::Order => CoilQuadrature::Order(self.coil_order),
            CoilQuadratureName::Tolerance => CoilQuadrature::Tolerance(self.coil_tolerance),
        }
    }
}

/// The result columns of `hevis sweep stack`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct StackOutputs {
    /// force on the top stack at current_A, repulsion positive
    #[output(unit = "N")]
    pub force: f64,
    /// zero-current force F0
    #[output(unit = "N")]
    pub force0: f64,
    /// linear current coefficient of F = F0 + k1 I + k2 I^2
    #[output(unit = "N/A")]
    pub k1: f64,
    /// quadratic current coefficient
    #[output(unit = "N/A2")]
    pub k2: f64,
    /// F(+imax) - F(-imax)
    #[output(unit = "N")]
    pub force_variation: f64,
    /// gap where F0 carries load_N (empty: no equilibrium in the search range)
    #[output(unit = "mm")]
    pub equilibrium_gap: Option<f64>,
    /// magnetic-spring stiffness -dF0/dz at the equilibrium
    #[output(unit = "N/m")]
    pub stiffness: Option<f64>,
    /// natural frequency of the load mass on that stiffness
    #[output(unit = "Hz")]
    pub natural_freq: Option<f64>,
    /// turns of one coil
    pub turns: f64,
    /// resistance of one coil
    #[output(unit = "ohm")]
    pub coil_resistance: f64,
    /// air-core self-inductance of one coil
    #[output(unit = "H")]
    pub coil_inductance: f64,
    /// L/R of one coil
    #[output(unit = "s")]
    pub time_constant: f64,
    /// copper loss of both coils at imax
    #[output(unit = "W")]
    pub copper_loss: f64,
    /// magnet mass of both stacks
    #[output(unit = "kg")]
    pub magnet_mass: f64,
    /// copper mass of both stacks
    #[output(unit = "kg")]
    pub copper_mass: f64,
    /// active mass of both stacks (magnets, copper and, with fem, iron)
    #[output(unit = "kg")]
    pub mass: f64,
    /// force variation per kilogram of active mass
    #[output(unit = "N/kg")]
    pub force_variation_per_kg: f64,
    /// iron mass of both stacks (f part, back iron, yoke; 0 for the analytic model)
    #[output(unit = "kg")]
    pub iron_mass: f64,
    /// steady winding temperature at imax_A, resistance following it (empty: thermal runaway)
    #[output(unit = "C", name = "coil_temperature_C")]
    pub coil_temperature: Option<f64>,
    /// resistance of one coil at coil_temperature_C (+0.393 %/K from 20 C)
    #[output(unit = "ohm")]
    pub coil_resistance_hot: Option<f64>,
    /// F(+imax) - F(-imax) in that steady state, the magnets' remanence at the housing temperature (-0.12 %/K)
    #[output(unit = "N")]
    pub force_variation_hot: Option<f64>,
    /// current whose steady winding temperature is winding_limit_C
    #[output(unit = "A")]
    pub continuous_current: f64,
    /// F(+I_c) - F(-I_c) at continuous_current_A, the magnets' remanence at the housing temperature (-0.12 %/K)
    #[output(unit = "N")]
    pub force_variation_continuous: f64,
    /// H_cJ at the housing temperature of continuous duty minus the largest reverse field in the bottom magnet (its own, the other magnet's, both coils' at -imax; sampled inside, --demag-samples); negative = irreversible loss; empty when not computed
    #[output(unit = "kA/m", name = "demag_margin_kA_per_m")]
    pub demag_margin: Option<f64>,
    /// Gauss-Legendre points of the coil integrals of k1 (analytic; 64 where coil_tolerance asked for more and is not guaranteed)
    #[output(methods = "analytic")]
    pub k1_coil_order: Option<usize>,
    /// Gauss-Legendre points of the coil integral of k2 (analytic; 64 where coil_tolerance asked for more and is not guaranteed)
    #[output(methods = "analytic")]
    pub k2_coil_order: Option<usize>,
    /// mesh-refinement estimate of force_N's error (fem)
    #[output(unit = "N", methods = "fem")]
    pub force_err: Option<f64>,
    /// mesh-refinement estimate of force0_N's error (fem)
    #[output(unit = "N", methods = "fem")]
    pub force0_err: Option<f64>,
    /// mesh-refinement estimate of force_variation_N's error (fem)
    #[output(unit = "N", methods = "fem")]
    pub force_variation_err: Option<f64>,
    /// force_N from the Maxwell stress on the mid-gap plane, a cross-check (fem)
    #[output(unit = "N", methods = "fem")]
    pub force_plane: Option<f64>,
    /// largest number of Newton steps of the current cases (fem; 1 for linear iron)
    #[output(methods = "fem")]
    pub newton_iterations: Option<usize>,
    /// largest flux density sampled in the iron at zero current (fem; corners are singular)
    #[output(unit = "T", methods = "fem")]
    pub iron_b_max: Option<f64>,
}

impl Study for StackStudy {
    type Inputs = StackInputs;
    type Outputs = StackOutputs;

    fn name(&self) -> &'static str {
        "stack"
    }

    fn about(&self) -> &'static str {
        "the active actuator's mirrored magnet-coil stacks (thesis section 5.1.1)"
    }

    fn check(&self, x: &StackInputs, flags: &StackInputsFlags) -> Result<(), String> {
        let f = flags;
        match x.model {
            StackMethodName::Analytic => {
                if x.f_over_e > 0.0 {
                    return Err(format!(
                        "--f-over-e {}: configuration 2 (iron in the magnet) needs --model fem; the analytic model has f/e = 0 only",
                        f.f_over_e
                    ));
                }
                let (design, method) = x.design();
                self.validate(&design, &method).map_err(|e| {
                    format!(
                        "b_over_a={} d_over_c={} e_mm={} c_mm={}: {e}",
                        f.b_over_a, f.d_over_c, f.e_mm, f.c_mm
                    )
                })
            }
            StackMethodName::Fem => {
                let describe = |e: &dyn std::fmt::Display| {
                    format!(
                        "b_over_a={} d_over_c={} e_mm={} f_over_e={} gap_mm={}: {e}",
                        f.b_over_a, f.d_over_c, f.e_mm, f.f_over_e, f.gap_mm
                    )
                };
                let (design, method) = x.design();
                self.validate(&design, &method).map_err(|e| describe(&e))
            }
        }
    }

    fn block_rows(&self, x: &StackInputs) -> u64 {
        match x.model {
            StackMethodName::Analytic => hevis_model::BLOCK_ROWS,
            StackMethodName::Fem => 1,
        }
    }

    fn evaluate(&self, x: &StackInputs, out: &mut StackOutputs) -> Status {
        let (design, method) = x.design();
        let p = match self.analyse(&design, &method) {
            Ok(p) => p,
            Err(e) => return Status::Failed(e.to_string()),
        };
        out.force = p.force;
        out.force0 = p.f0;
        out.k1 = p.k1;
        out.k2 = p.k2;
        out.k1_coil_order = p.coil_orders.map(|o| o.magnet_coil);
        out.k2_coil_order = p.coil_orders.map(|o| o.coil_coil);
        out.force_variation = p.force_variation;
        out.turns = p.turns;
        out.coil_resistance = p.coil_resistance;
        out.coil_inductance = p.coil_inductance;
        out.time_constant = p.time_constant;
        out.copper_loss = p.copper_loss;
        out.magnet_mass = p.magnet_mass;
        out.copper_mass = p.copper_mass;
        out.mass = p.mass;
        out.force_variation_per_kg = p.force_variation_per_kg;
        out.iron_mass = p.iron_mass;
        // One coil's network: the point's copper and magnet masses are both stacks'.
        let network = stack_coil_network(
            &x.thermal,
            &design.geometry,
            0.5 * p.copper_mass,
            0.5 * p.magnet_mass,
        );
        let hot = network.steady(x.imax, p.coil_resistance);
        out.coil_temperature = hot.map(|s| s.winding);
        out.coil_resistance_hot = hot.map(|s| s.resistance);
        // F(+I) - F(-I) = 2 k1 I, and k1 (magnet-coil) scales with the remanence.
        out.force_variation_hot =
            hot.map(|s| 2.0 * p.k1 * thermal::remanence_factor(s.housing) * x.imax);
        let continuous = network.continuous_current(p.coil_resistance, x.thermal.winding_limit);
        out.continuous_current = continuous;
        let housing = network
            .steady(continuous, p.coil_resistance)
            .map_or(x.thermal.winding_limit, |s| s.housing);
        out.force_variation_continuous =
            2.0 * p.k1 * thermal::remanence_factor(housing) * continuous;
        if x.demag.demag_samples > 0 {
            match self.pair(&design, x.coil_quadrature()) {
                Ok(pair) => {
                    // The coil's field at the magnet integrates the same sheets as k1: its rule.
                    let rule = pair.magnet_coil_rule(x.gap);
                    let bodies = pair.bodies(x.gap, -x.imax);
                    if let Body::Magnet(magnet) = bodies[0] {
                        let grade = x.demag.grade();
                        let margin = demag::demag_margin(
                            &grade,
                            housing,
                            &magnet,
                            &bodies,
                            x.demag.demag_samples,
                            rule,
                        );
                        out.demag_margin = Some(margin / 1e3);
                    }
                }
                Err(e) => return Status::Failed(e.to_string()),
            }
        }
        if let Some(fem) = p.fem {
            out.force_err = Some(fem.force_error);
            out.force0_err = Some(fem.f0_error);
            out.force_variation_err = Some(fem.force_variation_error);
            out.force_plane = Some(fem.force_plane);
            out.newton_iterations = Some(fem.newton_iterations);
            out.iron_b_max = Some(fem.iron_flux_density_max);
        }
        match p.equilibrium {
            EquilibriumSearch::Found(eq) => {
                out.equilibrium_gap = Some(eq.gap);
                out.stiffness = Some(eq.stiffness);
                out.natural_freq = Some(eq.natural_frequency);
                Status::Ok
            }
            EquilibriumSearch::OutOfRange => Status::Note("no_equilibrium"),
            EquilibriumSearch::NotSearched => Status::Note("equilibrium_off"),
            EquilibriumSearch::Failed(e) => Status::Failed(format!("equilibrium: {e}")),
        }
    }

    fn summary(&self) -> Option<Box<dyn Summary<StackInputs, StackOutputs>>> {
        Some(Box::new(BestDesigns::default()))
    }
}

/// One of the best designs, as printed.
#[derive(Clone, Copy, Debug)]
struct Best {
    variation: f64,
    index: u64,
    b_over_a: f64,
    d_over_c: f64,
    e_mm: f64,
    gap_mm: f64,
    force0: f64,
    mass: f64,
    per_kg: f64,
}

/// The five best designs by force variation among those whose zero-current force at the design
/// gap carries the static load (thesis section 5.1.1: reach the nominal load, maximize the
/// force variation).
#[derive(Default)]
pub struct BestDesigns {
    best: Vec<Best>,
    carried: u64,
    seen: u64,
}

impl Summary<StackInputs, StackOutputs> for BestDesigns {
    fn observe(
        &mut self,
        index: u64,
        x: &StackInputs,
        flags: &StackInputsFlags,
        out: &StackOutputs,
        _status: &Status,
    ) {
        self.seen += 1;
        if out.force0.is_nan() || out.force0 < x.load {
            return;
        }
        self.carried += 1;
        let variation = out.force_variation;
        if self.best.len() < 5 || variation > self.best[self.best.len() - 1].variation {
            self.best.push(Best {
                variation,
                index,
                b_over_a: flags.b_over_a,
                d_over_c: flags.d_over_c,
                e_mm: flags.e_mm,
                gap_mm: flags.gap_mm,
                force0: out.force0,
                mass: out.mass,
                per_kg: out.force_variation_per_kg,
            });
            self.best.sort_by(|a, b| {
                b.variation
                    .total_cmp(&a.variation)
                    .then(a.index.cmp(&b.index))
            });
            self.best.truncate(5);
        }
    }

    fn report(&self) -> String {
        let mut text = format!(
            "{} of {} designs carry the static load at the design gap; best by force variation:\n",
            self.carried, self.seen
        );
        text.push_str("  b_over_a  d_over_c  e_mm    gap_mm  force0_N   force_variation_N  mass_kg  force_variation_per_kg_N_per_kg\n");
        for b in &self.best {
            text.push_str(&format!(
                "  {:<8.4} {:<9.4} {:<7.3} {:<7.3} {:<10.1} {:<18.2} {:<8.3} {:.2}\n",
                b.b_over_a, b.d_over_c, b.e_mm, b.gap_mm, b.force0, b.variation, b.mass, b.per_kg
            ));
        }
        if self.best.is_empty() {
            text.push_str("  (none)\n");
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_consistent() {
        hevis_model::validate(hevis_model::model(StackStudy::new()).as_ref()).unwrap();
        let names: Vec<&str> = StackInputs::table().iter().map(|i| i.name).collect();
        assert_eq!(
            names[..6],
            [
                "b_over_a",
                "d_over_c",
                "e_mm",
                "f_over_e",
                "gap_mm",
                "current_A"
            ]
        );
        assert_eq!(StackInputs::LEN, 39);
        assert_eq!(StackOutputs::TABLE.len(), 32);
    }
}
