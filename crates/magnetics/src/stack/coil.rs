//! A stack coil as a heat source: the thermal settings a model's table offers
//! ([`ThermalSettings`], the flags `--ambient-C`, `--winding-limit-C`,
//! `--heat-transfer-W-per-m2-K`, `--winding-conductivity-W-per-m-K` of `hevis sweep stack` and
//! `hevis sweep isolator`) and the two-node network of one coil of a stack
//! ([`ThermalSettings::network`], see [`crate::thermal`]), and the winding the stack model winds
//! into its coil window ([`stack_winding`]).
//!
//! # The network of a stack coil
//! - `R_wh`: radial conduction from the mean temperature of the winding `d + b .. c` by `e`
//!   to its outer face ([`thermal::winding_conduction_resistance`]);
//! - `R_ha`: convection from the stack's outer cylinder `2 pi c e` ([`thermal::convective_resistance`]);
//! - `C_w`: the coil's copper mass times [`thermal::COPPER_SPECIFIC_HEAT`] (the insulation and
//!   resin, a few percent of the heat capacity, left out);
//! - `C_h`: the stack's magnet mass times [`thermal::NDFEB_SPECIFIC_HEAT`] (the magnets sit at
//!   the housing temperature; a shell or iron around the stack would add to it).

use super::pair::{StackError, StackGeometry, StackMaterials};
use crate::thermal;
use crate::winding::{self, CoilWindow, TurnsSpec, Winding};
use hevis_model::{Domain, Inputs};

/// Upper bound of a temperature flag (C).
const TEMPERATURE_C: f64 = 10_000.0;
/// Upper bound of a heat-transfer or conductivity flag.
const HEAT_TRANSFER_W_PER_M2_K: f64 = 1e6;

/// The thermal settings of a stack coil's network (flattened into a model's inputs).
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct ThermalSettings {
    /// ambient temperature of the thermal network (C)
    #[input(unit = "C", name = "ambient_C", default = thermal::DEFAULT_AMBIENT_C, domain = Domain::closed(-273.0, TEMPERATURE_C))]
    pub ambient: f64,
    /// winding temperature limit for continuous_current_A (C; 155 = insulation class F)
    #[input(unit = "C", name = "winding_limit_C", default = thermal::DEFAULT_LIMIT_C, domain = Domain::closed(-273.0, TEMPERATURE_C))]
    pub winding_limit: f64,
    /// convective coefficient h of the stack's outer cylinder, housing to ambient (W/(m2 K); 25: free convection ends, forced begins, Incropera table 1.1)
    #[input(
        unit = "W/(m2 K)",
        name = "heat_transfer_W_per_m2_K",
        default = thermal::DEFAULT_HEAT_TRANSFER,
        domain = Domain::positive_up_to(HEAT_TRANSFER_W_PER_M2_K)
    )]
    pub heat_transfer: f64,
    /// effective thermal conductivity of the winding across its layers, winding to housing (W/(m K); 0.8 is typical of an impregnated round-wire coil)
    #[input(
        unit = "W/(m K)",
        name = "winding_conductivity_W_per_m_K",
        default = thermal::DEFAULT_WINDING_CONDUCTIVITY,
        domain = Domain::positive_up_to(HEAT_TRANSFER_W_PER_M2_K)
    )]
    pub winding_conductivity: f64,
}

impl Default for ThermalSettings {
    /// The library's defaults ([`thermal::DEFAULT_AMBIENT_C`], ...), the tables' too.
    fn default() -> Self {
        ThermalSettings {
            ambient: thermal::DEFAULT_AMBIENT_C,
            winding_limit: thermal::DEFAULT_LIMIT_C,
            heat_transfer: thermal::DEFAULT_HEAT_TRANSFER,
            winding_conductivity: thermal::DEFAULT_WINDING_CONDUCTIVITY,
        }
    }
}

impl ThermalSettings {
    /// The network of one coil of a stack of `geometry` whose coil holds `copper_mass` (kg)
    /// and whose magnet weighs `magnet_mass` (kg) (see the module documentation).
    pub fn network(
        &self,
        geometry: &StackGeometry,
        copper_mass: f64,
        magnet_mass: f64,
    ) -> thermal::ThermalNetwork {
        let g = geometry;
        thermal::ThermalNetwork {
            winding_to_housing: thermal::winding_conduction_resistance(
                g.magnet_outer_radius(),
                g.outer_radius,
                g.height,
                self.winding_conductivity,
            ),
            housing_to_ambient: thermal::convective_resistance(
                self.heat_transfer,
                core::f64::consts::TAU * g.outer_radius * g.height,
            ),
            winding_capacity: copper_mass * thermal::COPPER_SPECIFIC_HEAT,
            housing_capacity: magnet_mass * thermal::NDFEB_SPECIFIC_HEAT,
            ambient: self.ambient,
        }
    }
}

/// The coil of one stack: the window `d + b .. c` by `e` wound with `materials`' wire at its
/// fill factor (the stack model's winding).
pub fn stack_winding(
    geometry: &StackGeometry,
    materials: &StackMaterials,
) -> Result<Winding, StackError> {
    let window = CoilWindow::new(
        geometry.magnet_outer_radius(),
        geometry.outer_radius,
        geometry.height,
    )?;
    let wire = winding::awg_diameter(materials.awg)?;
    Ok(Winding::new(
        window,
        wire,
        TurnsSpec::FromFill(materials.fill_factor),
        materials.conductivity,
    )?)
}

/// The magnet volume of one stack (m³): the ring `d .. d + b` by `e`.
pub fn stack_magnet_volume(geometry: &StackGeometry) -> f64 {
    let g = geometry;
    core::f64::consts::PI * (g.magnet_outer_radius().powi(2) - g.bore_radius().powi(2)) * g.height
}
