//! The isolator table's inputs for the stacks' coils (flattened into
//! [`crate::table::IsolatorInputs`]): the connection, hevis's stack geometry and winding (the
//! flags of `hevis sweep stack`), and the coil's thermal network
//! ([`hevis_magnetics::stack::ThermalSettings`], the stack's definitions).

use crate::isolator::{Connection, StackCoils};
use hevis_magnetics::stack::{StackGeometry, StackMaterials, ThermalSettings};
use hevis_magnetics::winding::MAX_FILL_FACTOR;
use hevis_model::bounds::{CONDUCTIVITY_S_PER_M, LENGTH_MM};
use hevis_model::{Domain, Inputs};

/// The stacks' coils of `hevis sweep isolator`.
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct CoilInputs {
    /// how the amplifier feeds the stacks' coils: parallel (eq 5.26's k_n coils) or series
    #[input(default = StackCoils::default().connection)]
    pub connection: Connection,
    /// stack coils: magnet share b/a of the radial room a = c - d, in (0, 1) (hevis's stack model, for the coils' circuit and heat)
    #[input(default = StackCoils::default().geometry.magnet_ratio, domain = Domain::OPEN_UNIT)]
    pub b_over_a: f64,
    /// stack coils: bore ratio d/c, in (0, 1)
    #[input(default = StackCoils::default().geometry.bore_ratio, domain = Domain::OPEN_UNIT)]
    pub d_over_c: f64,
    /// stack coils: stack height e (mm)
    #[input(
        unit = "mm",
        default = StackCoils::default().geometry.height,
        domain = Domain::positive_up_to(LENGTH_MM)
    )]
    pub e: f64,
    /// stack coils: stack outer radius c (mm)
    #[input(
        unit = "mm",
        default = StackCoils::default().geometry.outer_radius,
        domain = Domain::positive_up_to(LENGTH_MM)
    )]
    pub c: f64,
    /// stack coils: wire gauge (AWG, 0-40; the force law's current is this winding's)
    #[input(default = StackCoils::default().materials.awg, domain = Domain::closed(0.0, 40.0))]
    pub awg: f64,
    /// stack coils: copper fill factor of the coil window
    #[input(
        default = StackCoils::default().materials.fill_factor,
        domain = Domain::open_closed(0.0, MAX_FILL_FACTOR)
    )]
    pub fill_factor: f64,
    /// stack coils: wire conductivity (S/m)
    #[input(
        unit = "S/m",
        default = StackCoils::default().materials.conductivity,
        domain = Domain::positive_up_to(CONDUCTIVITY_S_PER_M)
    )]
    pub conductivity: f64,
    /// One coil's thermal network.
    #[input(flatten)]
    pub thermal: ThermalSettings,
}

impl CoilInputs {
    /// The library's coils of these inputs (densities at the stack model's defaults).
    pub fn stack_coils(&self) -> StackCoils {
        StackCoils {
            geometry: StackGeometry {
                outer_radius: self.c,
                bore_ratio: self.d_over_c,
                magnet_ratio: self.b_over_a,
                height: self.e,
                iron_ratio: 0.0,
            },
            materials: StackMaterials {
                awg: self.awg,
                fill_factor: self.fill_factor,
                conductivity: self.conductivity,
                ..StackMaterials::default()
            },
            connection: self.connection,
            thermal: self.thermal,
        }
    }
}
