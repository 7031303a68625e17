//! A stack coil as a heat source: the two-node network of one coil of a stack
//! ([`stack_coil_network`], from the thermal settings every coil model's table offers,
//! [`crate::thermal::ThermalSettings`]; see [`crate::thermal`]), and the winding the stack
//! model winds into its coil window ([`stack_winding`]).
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
use crate::thermal::{self, ThermalSettings};
use crate::winding::{self, CoilWindow, TurnsSpec, Winding};

/// The network of one coil of a stack of `geometry` under `settings`, whose coil holds
/// `copper_mass` (kg) and whose magnet weighs `magnet_mass` (kg) (see the module documentation):
/// [`ThermalSettings::network`] across the winding `d + b .. c` by `e` and from the stack's
/// outer cylinder, with the copper and the magnet as the capacities.
pub fn stack_coil_network(
    settings: &ThermalSettings,
    geometry: &StackGeometry,
    copper_mass: f64,
    magnet_mass: f64,
) -> thermal::ThermalNetwork {
    let g = geometry;
    thermal::ThermalNetwork {
        winding_capacity: copper_mass * thermal::COPPER_SPECIFIC_HEAT,
        housing_capacity: magnet_mass * thermal::NDFEB_SPECIFIC_HEAT,
        ..settings.network(
            g.magnet_outer_radius(),
            g.outer_radius,
            g.outer_radius,
            g.height,
        )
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
