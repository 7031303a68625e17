//! The damper's masses and envelope from its geometry (thesis figure 2.2 and section 2.4,
//! step 1), and where its mass goes in the quarter car of thesis eq 4.2.
//!
//! # Parts and volumes
//! Every length is the scaled one (`hevis_magnetics::tubular::CircuitGeometry`). With `P`
//! poles, `n` coils per phase, pole length `tau_i`, magnet length `tau_m`:
//! - **armature** (moving, on the piston rod): `P - 1` ring magnets `pi (r_w^2 - r_s^2) tau_m`,
//!   `P` iron pole rings `pi (r_w^2 - r_s^2) tau_i`, and the rod inside them, a cylinder
//!   `pi r_s^2 L_a` over the armature's length `L_a = P tau_i + (P - 1) tau_m` (aluminium: the
//!   thesis makes every part but the coils, magnets, poles, conductor tube and bushings of
//!   aluminium);
//! - **stator** (fixed, in the cylinder): `3 n` coils of copper, each the winding's
//!   `N l_turn pi d^2 / 4` (bare copper: no enamel, no leads), and the steel conductor tube
//!   `pi (r_p^2 - r_c^2) L_s` over the stator's length `L_s = 3 n tau / 3 = n tau`.
//!
//! Not counted: the thin separator tube between armature and coils, bushings, end caps, the
//! rest of the piston rod and everything of the hydraulic damper, which a conventional damper
//! has too. The damper mass here is what the electromagnetic component adds.
//!
//! # Densities (kg/m^3)
//! Sintered NdFeB 7500 (the magnetics crate's stack magnets; manufacturers give 7400-7600),
//! low-carbon steel 7870 for poles and tube (`hevis_magnetics::fem::stack::IRON_DENSITY`;
//! AISI 1010), copper 8960 (`hevis_magnetics::winding::COPPER_DENSITY`), aluminium 2700.
//!
//! # Envelope
//! The outer diameter is the conductor tube's, `2 r_p` (the twin-tube body around it is not
//! modelled; the thesis allows 50.8 mm for this tube and 76.2 mm for the whole damper). The
//! length is the axial room the electromagnetic part needs over its stroke: from the lower of
//! the stator's end and the armature's lowest reach to the higher of the stator's other end
//! and the armature's highest reach, with the armature centred at its offset `x_0` and moving
//! `± stroke / 2` (`stroke` the full travel, peak to peak, not scaled: it is the vehicle's):
//! `max(L_s / 2, x_0 + (L_a + stroke) / 2) - min(-L_s / 2, x_0 - (L_a + stroke) / 2)`.
//!
//! # Mass conventions
//! The thesis mounts the magnets on the moving central piston and the coils in the stator,
//! inside the damper's inner tube (section 2.1.1). A twin-tube damper is normally fitted with
//! its cylinder on the wheel and its rod on the body, so the default puts the stator on the
//! unsprung mass and the armature on the sprung mass ([`MassConvention::StatorUnsprung`]).

use hevis_magnetics::tubular::CircuitGeometry;
use hevis_magnetics::winding::Winding;
use hevis_model::Choice;

/// Material densities of the damper's parts (kg/m^3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Densities {
    /// Magnets (sintered NdFeB).
    pub magnet: f64,
    /// Poles and conductor tube (low-carbon steel).
    pub iron: f64,
    /// Coils (copper).
    pub copper: f64,
    /// The rod inside the armature (aluminium).
    pub shaft: f64,
}

/// Aluminium's density (kg/m^3), for the armature's rod.
pub const ALUMINIUM_DENSITY: f64 = 2700.0;

impl Default for Densities {
    /// NdFeB 7500, steel 7870, copper 8960, aluminium 2700 (see the module documentation).
    fn default() -> Self {
        Densities {
            magnet: hevis_magnetics::stack::StackMaterials::default().magnet_density,
            iron: hevis_magnetics::fem::stack::IRON_DENSITY,
            copper: hevis_magnetics::winding::COPPER_DENSITY,
            shaft: ALUMINIUM_DENSITY,
        }
    }
}

/// The masses of the damper's parts (kg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperMasses {
    /// The ring magnets.
    pub magnets: f64,
    /// The iron pole rings.
    pub poles: f64,
    /// The rod inside the armature.
    pub shaft: f64,
    /// The coils' copper.
    pub copper: f64,
    /// The conductor tube over the stator.
    pub tube: f64,
}

impl DamperMasses {
    /// The armature's mass: magnets, poles and rod (kg).
    pub fn moving(&self) -> f64 {
        self.magnets + self.poles + self.shaft
    }

    /// The stator's mass: copper and tube (kg).
    pub fn fixed(&self) -> f64 {
        self.copper + self.tube
    }

    /// The damper's mass (kg).
    pub fn total(&self) -> f64 {
        self.moving() + self.fixed()
    }
}

/// The damper's outer dimensions (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Outer diameter of the conductor tube `2 r_p`.
    pub outer_diameter: f64,
    /// The stator's length `n tau`.
    pub stator_length: f64,
    /// The armature's length `P tau_i + (P - 1) tau_m`.
    pub armature_length: f64,
    /// The axial room over the stroke (see the module documentation).
    pub length: f64,
    /// The stator's outer surface `2 pi r_p L_s` (m^2).
    pub stator_surface: f64,
}

/// The armature and stator of a damper: what its masses and envelope depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Build {
    /// Scaled geometry (m).
    pub geometry: CircuitGeometry,
    /// Poles of the armature.
    pub poles: usize,
    /// Coils in each phase.
    pub coils_per_phase: usize,
}

impl Build {
    /// The armature's length `P tau_i + (P - 1) tau_m` (m).
    pub fn armature_length(&self) -> f64 {
        let g = &self.geometry;
        self.poles as f64 * g.pole_length + (self.poles - 1) as f64 * g.magnet_length
    }

    /// The stator's length, `3 n` coils of `tau / 3` (m).
    pub fn stator_length(&self) -> f64 {
        3.0 * self.coils_per_phase as f64 * (self.geometry.pitch() / 3.0)
    }

    /// The masses of every part but the copper, and the copper of `winding` if the coils
    /// are wound (`None`: the winding does not fit; its copper is then 0).
    pub fn masses(&self, winding: Option<&Winding>, rho: &Densities) -> DamperMasses {
        let g = &self.geometry;
        let pi = core::f64::consts::PI;
        let ring = pi * (g.magnet_radius * g.magnet_radius - g.shaft_radius * g.shaft_radius);
        let tube = pi
            * (g.tube_outer_radius * g.tube_outer_radius
                - g.tube_inner_radius * g.tube_inner_radius);
        DamperMasses {
            magnets: rho.magnet * ring * g.magnet_length * (self.poles - 1) as f64,
            poles: rho.iron * ring * g.pole_length * self.poles as f64,
            shaft: rho.shaft * pi * g.shaft_radius * g.shaft_radius * self.armature_length(),
            copper: winding.map_or(0.0, |w| {
                3.0 * self.coils_per_phase as f64 * w.copper_mass(rho.copper)
            }),
            tube: rho.iron * tube * self.stator_length(),
        }
    }

    /// The envelope with the armature's mean position `offset` (m, scaled) and a full travel
    /// `stroke` (m).
    pub fn envelope(&self, offset: f64, stroke: f64) -> Envelope {
        let stator = self.stator_length();
        let reach = 0.5 * (self.armature_length() + stroke);
        let top = (0.5 * stator).max(offset + reach);
        let bottom = (-0.5 * stator).min(offset - reach);
        Envelope {
            outer_diameter: 2.0 * self.geometry.tube_outer_radius,
            stator_length: stator,
            armature_length: self.armature_length(),
            length: top - bottom,
            stator_surface: 2.0 * core::f64::consts::PI * self.geometry.tube_outer_radius * stator,
        }
    }
}

/// Where the damper's mass goes in the quarter car.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Choice)]
pub enum MassConvention {
    /// Stator (coils, tube) on the wheel, armature (magnets, poles, rod) on the body: a damper
    /// fitted cylinder down, rod up.
    #[default]
    StatorUnsprung,
    /// Stator on the body, armature on the wheel: an inverted damper.
    StatorSprung,
    /// The whole damper on the wheel (the bound for road holding).
    AllUnsprung,
    /// No damper mass: the car's masses as given.
    None,
}

impl MassConvention {
    /// `(added sprung, added unsprung)` masses (kg) of `masses`.
    pub fn split(self, masses: &DamperMasses) -> (f64, f64) {
        match self {
            MassConvention::StatorUnsprung => (masses.moving(), masses.fixed()),
            MassConvention::StatorSprung => (masses.fixed(), masses.moving()),
            MassConvention::AllUnsprung => (0.0, masses.total()),
            MassConvention::None => (0.0, 0.0),
        }
    }
}
