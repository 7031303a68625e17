//! The quarter car as sweepable models:
//! - `suspension`: ride comfort, road holding, harvested power and the equivalent electrical
//!   damping `c_e` of each design under a road, a speed and an RMS band (the exact H2 norm by
//!   default: `--band-hi-rad-s inf`); the objectives against speed (thesis figures 4.6-4.8) are a
//!   sweep over `--speed`;
//! - `suspension-bode`: magnitude and phase of `Z1 = s^2 X_s / Y`, `Z2 = (X_u - Y) / Y` and
//!   `Z3 = sqrt(R_l) F_e / (k_v Y)` (figures 4.9-4.11) over `--freq-hz`.
//!
//! Every input is SI (the band in rad/s, the Bode frequency in Hz, as their names say). The car
//! ([`CarInputs`]) is one table both models share, and the one the optimiser and the bump
//! simulation take their car flags from. Two run-wide options supply input specs:
//! `--preset thesis-table-4-1` (the conventions that reproduce Tables 4.1 and 4.2: `G_r = 64e-7`,
//! 60 mph, RMS over 0-200 rad/s, thesis car; flags override it) and `--band-rad-s LO:HI`
//! (shorthand for `--band-lo-rad-s LO --band-hi-rad-s HI`).

use crate::evaluate;
use crate::params::{Band, Conditions, Preset, QuarterCar, Road, RoadClass};
use crate::problem::{THESIS_LOWER, THESIS_UPPER};
use crate::response::bode;
use hevis_model::bounds::{
    ANGULAR_FREQUENCY_RAD_S, DAMPING_N_S_PER_M, FREQUENCY_HZ, MASS_KG, RATIO, RESISTANCE_OHM,
    SPEED_M_S, STIFFNESS_N_PER_M, TIME_S,
};
use hevis_model::{
    format_float, Choice, Domain, InputSpecs, Inputs, ModelOption, Objective, OptimizeDefaults,
    OptionRole, Outputs, Status, Study,
};

/// Machine constants k_v: 1e6 V s/m (the thesis's design has 198); with no physical bound,
/// one that keeps the objectives' arithmetic finite.
pub const MACHINE_CONSTANT_V_S_PER_M: f64 = 1e6;
/// Road-roughness coefficients G_r: 1 m (ISO 8608 class H is about 5e-4 m).
pub const ROAD_COEFFICIENT_M: f64 = 1.0;

/// The columns of eq 4.18's design vector `(k_s, c_s, R_c, k_v)`: the first four of
/// [`CarInputs`].
pub const DESIGN_VARIABLES: [&str; 4] = ["ks", "cs", "rc", "kv"];

/// The car of both models: its four design variables (eq 4.18) and its fixed parameters, with
/// the thesis's conventional car as the default.
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct CarInputs {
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
    /// coil resistance R_c (ohm)
    #[input(
        unit = "ohm",
        name = "rc",
        default = QuarterCar::default().coil_resistance,
        domain = Domain::positive_up_to(RESISTANCE_OHM)
    )]
    pub coil_resistance: f64,
    /// machine constant k_v (V s/m); 0 is the conventional suspension
    #[input(
        unit = "V s/m",
        name = "kv",
        default = QuarterCar::default().machine_constant,
        domain = Domain::non_negative_up_to(MACHINE_CONSTANT_V_S_PER_M)
    )]
    pub machine_constant: f64,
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
    /// load resistance as a ratio of the coil resistance, R_l / R_c
    #[input(
        name = "rl_ratio",
        default = QuarterCar::default().load_ratio,
        domain = Domain::non_negative_up_to(RATIO)
    )]
    pub load_ratio: f64,
    /// coil time constant alpha = L_c / R_c (s)
    #[input(
        unit = "s",
        name = "alpha",
        default = QuarterCar::default().coil_time_constant,
        domain = Domain::positive_up_to(TIME_S)
    )]
    pub coil_time_constant: f64,
}

impl CarInputs {
    /// The library's car.
    pub fn car(&self) -> QuarterCar {
        QuarterCar {
            spring_stiffness: self.spring_stiffness,
            hydraulic_damping: self.hydraulic_damping,
            coil_resistance: self.coil_resistance,
            machine_constant: self.machine_constant,
            sprung_mass: self.sprung_mass,
            unsprung_mass: self.unsprung_mass,
            tyre_stiffness: self.tyre_stiffness,
            load_ratio: self.load_ratio,
            coil_time_constant: self.coil_time_constant,
            ..QuarterCar::default()
        }
    }

    /// The car validated (its stability included), with a message naming the design.
    pub fn checked(&self, flags: &CarInputsFlags) -> Result<QuarterCar, String> {
        let car = self.car();
        car.validate().map_err(|e| {
            format!(
                "ks={} cs={} rc={} kv={}: {e}",
                flags.ks, flags.cs, flags.rc, flags.kv
            )
        })?;
        Ok(car)
    }
}

/// The road: an ISO 8608 class, or `none` for the coefficient `--road-gr`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum RoadChoice {
    /// The coefficient `G_r`.
    None,
    /// ISO 8608 class A.
    #[choice(name = "A")]
    A,
    /// Class B.
    #[choice(name = "B")]
    B,
    /// Class C.
    #[choice(name = "C")]
    C,
    /// Class D.
    #[choice(name = "D")]
    D,
    /// Class E.
    #[choice(name = "E")]
    E,
    /// Class F.
    #[choice(name = "F")]
    F,
    /// Class G.
    #[choice(name = "G")]
    G,
    /// Class H.
    #[choice(name = "H")]
    H,
}

impl RoadChoice {
    /// The choice that names `road`.
    pub fn of(road: Road) -> RoadChoice {
        match road {
            Road::Coefficient(_) => RoadChoice::None,
            Road::Iso8608(class) => RoadChoice::from_index(class as usize + 1),
        }
    }

    /// The ISO class, if one.
    pub fn class(self) -> Option<RoadClass> {
        RoadClass::parse(self.name()).ok()
    }
}

/// The library's default road coefficient (the thesis's `G_r`).
fn default_road_coefficient() -> f64 {
    Road::default().coefficient()
}

/// The inputs of `hevis sweep suspension`: the car, then the speed, the road and the band.
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct SuspensionInputs {
    /// The car.
    #[input(flatten)]
    pub car: CarInputs,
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
}

impl SuspensionInputs {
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
}

/// The result columns of `hevis sweep suspension`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct SuspensionOutputs {
    /// f1: ISO 2631-weighted RMS sprung-mass acceleration (m/s^2)
    pub ride_comfort: f64,
    /// f2: RMS dynamic-to-static tyre load ratio
    pub road_holding: f64,
    /// mean power harvested in the load R_l (sigma_fe / k_v)^2
    #[output(unit = "W")]
    pub power: f64,
    /// equivalent electrical damping k_v^2 / ((1 + R_l/R_c) R_c); the objectives depend on R_c and k_v only through it
    #[output(unit = "N s/m")]
    pub ce: f64,
    /// the G_r evaluated: --road-gr, or the ISO class's equivalent
    #[output(unit = "m")]
    pub road_gr_used: f64,
}

/// `--preset NAME`: the conventions of a published table, as input specs.
pub fn expand_preset(name: &str) -> Result<InputSpecs, String> {
    let preset = Preset::parse(name).map_err(|e| e.to_string())?;
    let conditions = preset.conditions();
    let car = QuarterCar::default();
    let mut specs = vec![
        ("ms", format_float(car.sprung_mass)),
        ("mu", format_float(car.unsprung_mass)),
        ("kt", format_float(car.tyre_stiffness)),
        ("rl_ratio", format_float(car.load_ratio)),
        ("alpha", format_float(car.coil_time_constant)),
        ("speed_m_s", format_float(conditions.speed)),
        ("band_lo_rad_s", format_float(conditions.band.lo)),
        ("band_hi_rad_s", format_float(conditions.band.hi)),
    ];
    match conditions.road {
        Road::Coefficient(g_r) => {
            specs.push(("road_class", "none".to_string()));
            specs.push(("road_gr", format_float(g_r)));
        }
        Road::Iso8608(class) => specs.push(("road_class", format!("{class:?}"))),
    }
    Ok(specs)
}

/// `--band-rad-s LO:HI`: the band's two edges.
pub fn expand_band(text: &str) -> Result<InputSpecs, String> {
    let shape = "expected LO:HI in rad/s, e.g. 0:200 or 0:inf";
    let (lo, hi) = text.split_once(':').ok_or(shape)?;
    let edge = |s: &str| -> Result<f64, String> {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("'{s}' is not a number ({shape})"))
    };
    let band = Band::new(edge(lo)?, edge(hi)?).map_err(|e| e.to_string())?;
    Ok(vec![
        ("band_lo_rad_s", format_float(band.lo)),
        ("band_hi_rad_s", format_float(band.hi)),
    ])
}

/// `--preset` and `--band-rad-s`.
pub const OPTIONS: &[ModelOption] = &[
    ModelOption {
        name: "preset",
        value_name: "NAME",
        help: "thesis-table-4-1 (alias thesis-table-4-2): G_r 6.4e-6, 60 mph, RMS over 0-200 rad/s, thesis car; flags override it",
        role: OptionRole::Defaults,
        expand: expand_preset,
    },
    ModelOption {
        name: "band_rad_s",
        value_name: "LO:HI",
        help: "RMS band in rad/s, shorthand for --band-lo-rad-s LO --band-hi-rad-s HI (0:inf is the exact H2 norm)",
        role: OptionRole::Shorthand,
        expand: expand_band,
    },
];

/// The objectives model (`hevis sweep suspension`).
#[derive(Clone, Copy, Debug, Default)]
pub struct SuspensionStudy;

impl Study for SuspensionStudy {
    type Inputs = SuspensionInputs;
    type Outputs = SuspensionOutputs;

    fn name(&self) -> &'static str {
        "suspension"
    }

    fn about(&self) -> &'static str {
        "the hybrid quarter car's ride comfort, road holding and harvested power (thesis chapter 4)"
    }

    fn options(&self) -> &[ModelOption] {
        OPTIONS
    }

    /// Thesis eq 4.18: minimise ride comfort and road holding, maximise the harvested power,
    /// over `(k_s, c_s, R_c, k_v)` within the bounds of section 4.3.1; the reference point is
    /// worse than every design in those bounds on the thesis's roads.
    fn optimization(&self) -> OptimizeDefaults {
        let range = |k: usize| {
            format!(
                "lin:{}:{}:2",
                format_float(THESIS_LOWER[k]),
                format_float(THESIS_UPPER[k])
            )
        };
        OptimizeDefaults {
            objectives: vec![
                Objective::minimize("ride_comfort"),
                Objective::minimize("road_holding"),
                Objective::maximize("power_W"),
            ],
            search: DESIGN_VARIABLES
                .iter()
                .enumerate()
                .map(|(k, &name)| (name, range(k)))
                .collect(),
            hypervolume_reference: vec![2.0, 0.4, 0.0],
        }
    }

    fn check(&self, x: &SuspensionInputs, flags: &SuspensionInputsFlags) -> Result<(), String> {
        x.car.checked(&flags.car)?;
        x.conditions().validate().map_err(|e| e.to_string())
    }

    fn evaluate(&self, x: &SuspensionInputs, out: &mut SuspensionOutputs) -> Status {
        let car = x.car.car();
        let conditions = x.conditions();
        match evaluate(&car, &conditions) {
            Ok(o) => {
                out.ride_comfort = o.ride_comfort;
                out.road_holding = o.road_holding;
                out.power = o.power;
                out.ce = car.equivalent_damping();
                out.road_gr_used = conditions.road.coefficient();
                Status::Ok
            }
            Err(e) => Status::Failed(e.to_string()),
        }
    }
}

/// The inputs of `hevis sweep suspension-bode`: the car, then the frequency (varying fastest).
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct BodeInputs {
    /// The car.
    #[input(flatten)]
    pub car: CarInputs,
    /// excitation frequency (Hz)
    #[input(unit = "Hz", default = "log:0.1:100:61", domain = Domain::positive_up_to(FREQUENCY_HZ))]
    pub freq: f64,
}

/// The result columns of `hevis sweep suspension-bode`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct BodeOutputs {
    /// |Z1| = |s^2 X_s / Y|, unweighted sprung acceleration per road displacement
    #[output(unit = "1/s2", name = "z1_mag_per_s2")]
    pub z1_mag: f64,
    /// 20 log10 |Z1| (re 1/s^2)
    pub z1_db: f64,
    /// arg Z1 in (-180, 180]
    pub z1_phase_deg: f64,
    /// |Z2| = |(X_u - Y) / Y|, tyre deflection per road displacement
    pub z2_mag: f64,
    /// 20 log10 |Z2|
    pub z2_db: f64,
    /// arg Z2 in (-180, 180]
    pub z2_phase_deg: f64,
    /// |Z3| = |sqrt(R_l) F_e / (k_v Y)|, square root of the load power per road displacement (empty when kv = 0)
    #[output(unit = "sqrt(W)/m", name = "z3_mag_sqrt_W_per_m")]
    pub z3_mag: Option<f64>,
    /// 20 log10 |Z3| (re 1 sqrt(W)/m)
    pub z3_db: Option<f64>,
    /// arg Z3 in (-180, 180]
    pub z3_phase_deg: Option<f64>,
}

/// The frequency-response model (`hevis sweep suspension-bode`).
#[derive(Clone, Copy, Debug, Default)]
pub struct BodeStudy;

impl Study for BodeStudy {
    type Inputs = BodeInputs;
    type Outputs = BodeOutputs;

    fn name(&self) -> &'static str {
        "suspension-bode"
    }

    fn about(&self) -> &'static str {
        "the hybrid quarter car's frequency responses (thesis figures 4.9-4.11)"
    }

    fn check(&self, x: &BodeInputs, flags: &BodeInputsFlags) -> Result<(), String> {
        x.car.checked(&flags.car).map(|_| ())
    }

    fn evaluate(&self, x: &BodeInputs, out: &mut BodeOutputs) -> Status {
        let car = x.car.car();
        let point = match bode(&car, &[x.freq]) {
            Ok(points) => match points.first() {
                Some(&p) => p,
                None => return Status::Failed("no Bode point".to_string()),
            },
            Err(e) => return Status::Failed(e.to_string()),
        };
        out.z1_mag = point.z1.magnitude;
        out.z1_db = point.z1.magnitude_db();
        out.z1_phase_deg = point.z1.phase_deg;
        out.z2_mag = point.z2.magnitude;
        out.z2_db = point.z2.magnitude_db();
        out.z2_phase_deg = point.z2.phase_deg;
        if car.machine_constant > 0.0 {
            out.z3_mag = Some(point.z3.magnitude);
            out.z3_db = Some(point.z3.magnitude_db());
            out.z3_phase_deg = Some(point.z3.phase_deg);
            Status::Ok
        } else {
            Status::Note("no_generator")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults<I: Inputs>() -> I {
        let row = hevis_model::default_row(I::table()).expect("constant defaults");
        I::from_row(&row)
    }

    #[test]
    fn tables_and_defaults_are_the_librarys() {
        hevis_model::validate(hevis_model::model(SuspensionStudy).as_ref()).unwrap();
        hevis_model::validate(hevis_model::model(BodeStudy).as_ref()).unwrap();
        let x: SuspensionInputs = defaults();
        assert_eq!(x.car.car(), QuarterCar::default());
        assert_eq!(x.conditions(), Conditions::default());
        assert!(x.conditions().band.is_full());
        let names: Vec<&str> = SuspensionInputs::table().iter().map(|i| i.name).collect();
        assert_eq!(
            names,
            [
                "ks",
                "cs",
                "rc",
                "kv",
                "ms",
                "mu",
                "kt",
                "rl_ratio",
                "alpha",
                "speed_m_s",
                "road_class",
                "road_gr",
                "band_lo_rad_s",
                "band_hi_rad_s"
            ]
        );
        assert_eq!(names[..4], DESIGN_VARIABLES);
        let outputs: Vec<&str> = BodeOutputs::TABLE.iter().map(|o| o.name).collect();
        assert_eq!(outputs[0], "z1_mag_per_s2");
        assert_eq!(outputs[6], "z3_mag_sqrt_W_per_m");
    }

    #[test]
    fn preset_and_band_expand_to_the_librarys_conditions() {
        let specs = expand_preset("thesis-table-4-1").unwrap();
        let get = |name: &str| specs.iter().find(|(n, _)| *n == name).unwrap().1.clone();
        let preset = Preset::ThesisTable41.conditions();
        assert_eq!(get("speed_m_s").parse::<f64>().unwrap(), preset.speed);
        assert_eq!(get("band_hi_rad_s").parse::<f64>().unwrap(), preset.band.hi);
        assert_eq!(get("road_class"), "none");
        assert_eq!(
            Road::Coefficient(get("road_gr").parse().unwrap()),
            preset.road
        );
        assert_eq!(expand_preset("thesis-table-4-2").unwrap(), specs);
        assert!(expand_preset("table")
            .unwrap_err()
            .contains("thesis-table-4-1"));
        assert_eq!(
            expand_band("0:inf").unwrap(),
            vec![
                ("band_lo_rad_s", "0.0".to_string()),
                ("band_hi_rad_s", "inf".to_string())
            ]
        );
        assert!(expand_band("200").unwrap_err().contains("LO:HI"));
        assert!(expand_band("5:2").unwrap_err().contains("lo < hi"));
    }

    #[test]
    fn road_class_overrides_the_coefficient() {
        let mut x: SuspensionInputs = defaults();
        x.road_gr = 1.0;
        x.road_class = RoadChoice::C;
        assert_eq!(x.conditions().road, Road::Iso8608(RoadClass::C));
        x.road_class = RoadChoice::None;
        assert_eq!(x.conditions().road, Road::Coefficient(1.0));
        assert_eq!(RoadChoice::of(Road::Iso8608(RoadClass::H)), RoadChoice::H);
    }
}
