//! The hybrid quarter car on a random road under semi-active load control as a sweepable model
//! (`hevis sweep road`, and the constants of `hevis simulate road`).
//!
//! The car, damper and road flags are those of `sweep suspension` (`--ks --cs --rc --kv --alpha
//! --ms --mu --kt --speed --road-class --road-gr`); the defaults are the thesis's Table 4.2
//! case 1 hybrid car (`k_s = 9808.5`, `c_s = 189.7`, `R_c = 23.12`, `k_v = 197.55`) with the
//! load of section 4.1, `R_l = 0.3 R_c`, on an ISO 8608 class C road at 60 mph. The outputs
//! `ride_comfort` and `road_holding` are `sweep suspension`'s definitions (eq 4.10 weighting,
//! dynamic-to-static tyre load), as RMS over the record after `--settle-s`.
//!
//! Seeds: `--road-seed` (the sweep engine's own `--seed` draws random designs) drives the road's xoshiro256++ stream ([`super::profile`]); the same seed is
//! the same road for every controller, damper and car, so points of a sweep are paired.

use super::control::{
    Fixed, Groundhook, Hybrid, LoadController, LoadLimits, MaxPower, Skyhook, SkyhookOnOff,
};
use super::profile::{Profile, DEFAULT_ROAD_STEP_M};
use super::quarter_car::{simulate, Hydraulic, RoadCar, RoadResult, RunOptions};
use crate::friction::Friction;
use crate::DynamicsError;
use hevis_hydraulics::{TwinTubeDamper, TwinTubeParams};
use hevis_model::bounds::{DAMPING_N_S_PER_M, MASS_KG, RESISTANCE_OHM, STIFFNESS_N_PER_M, TIME_S};
use hevis_model::{Choice, Domain, Inputs, Outputs, Status, Study};
use hevis_suspension::params::SIXTY_MPH;
use hevis_suspension::{QuarterCar, Road, RoadClass};

/// Most integration steps one point may take (about 20 s of work).
pub const MAX_STEPS: f64 = 2e7;

/// The load-resistance control law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum ControllerChoice {
    /// `R_l = --rl-ohm`.
    Fixed,
    /// On-off skyhook.
    #[choice(name = "skyhook-onoff")]
    SkyhookOnOff,
    /// Clipped continuous skyhook, `--c-sky`.
    Skyhook,
    /// Clipped continuous groundhook, `--c-gnd`.
    Groundhook,
    /// Skyhook-groundhook blend, `--hybrid-weight`.
    Hybrid,
    /// Matched load under a comfort bound.
    #[choice(name = "max-power")]
    MaxPower,
}

/// The hydraulic element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum HydraulicChoice {
    /// `F = -c_s v`.
    Linear,
    /// hevis's reference twin-tube damper.
    #[choice(name = "twin-tube")]
    TwinTube,
}

/// Road classes as `sweep suspension` names them.
pub use hevis_suspension::table::RoadChoice;

fn case1() -> QuarterCar {
    QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55)
}

/// The inputs of `hevis sweep road`.
#[derive(Clone, Copy, Debug, PartialEq, Inputs)]
pub struct RoadInputs {
    /// load law: fixed, skyhook-onoff, skyhook, groundhook, hybrid, max-power
    #[input(default = "fixed")]
    pub controller: ControllerChoice,
    /// hydraulic element: linear (c_s) or twin-tube (hevis's reference damper, about 1300 N s/m)
    #[input(default = "linear")]
    pub hydraulic: HydraulicChoice,
    /// suspension spring stiffness k_s (N/m)
    #[input(unit = "N/m", name = "ks", default = case1().spring_stiffness, domain = Domain::positive_up_to(STIFFNESS_N_PER_M))]
    pub ks: f64,
    /// linear hydraulic damping c_s (N s/m; unused with --hydraulic twin-tube)
    #[input(unit = "N s/m", name = "cs", default = case1().hydraulic_damping, domain = Domain::non_negative_up_to(DAMPING_N_S_PER_M))]
    pub cs: f64,
    /// coil resistance R_c (ohm)
    #[input(unit = "ohm", name = "rc", default = case1().coil_resistance, domain = Domain::closed(1e-3, 1e6))]
    pub rc: f64,
    /// machine constant k_v (V s/m)
    #[input(unit = "V s/m", name = "kv", default = case1().machine_constant, domain = Domain::non_negative_up_to(1e4))]
    pub kv: f64,
    /// sprung mass m_s (kg)
    #[input(unit = "kg", name = "ms", default = case1().sprung_mass, domain = Domain::closed(1.0, MASS_KG))]
    pub ms: f64,
    /// unsprung mass m_u (kg)
    #[input(unit = "kg", name = "mu", default = case1().unsprung_mass, domain = Domain::closed(0.1, MASS_KG))]
    pub mu: f64,
    /// tyre stiffness k_t (N/m)
    #[input(unit = "N/m", name = "kt", default = case1().tyre_stiffness, domain = Domain::closed(1e3, 1e8))]
    pub kt: f64,
    /// coil time constant alpha = L_c / R_c (s)
    #[input(unit = "s", name = "alpha", default = case1().coil_time_constant, domain = Domain::closed(1e-6, 1.0))]
    pub alpha: f64,
    /// fixed load R_l (ohm; default 0.3 R_c of case 1)
    #[input(unit = "ohm", name = "rl_ohm", default = "6.936", domain = Domain::non_negative_up_to(RESISTANCE_OHM))]
    pub rl: f64,
    /// smallest load the converter presents R_min (ohm)
    #[input(unit = "ohm", name = "r_min_ohm", default = "0", domain = Domain::non_negative_up_to(RESISTANCE_OHM))]
    pub r_min: f64,
    /// largest load R_max (ohm; near an open circuit)
    #[input(unit = "ohm", name = "r_max_ohm", default = "1000", domain = Domain::non_negative_up_to(RESISTANCE_OHM))]
    pub r_max: f64,
    /// converter lag tau_c of R_l (s; 0: at once)
    #[input(unit = "s", name = "converter_lag_s", default = "0", domain = Domain::non_negative_up_to(1.0))]
    pub converter_lag: f64,
    /// skyhook gain c_sky (N s/m; skyhook, hybrid, max-power above the bound)
    #[input(unit = "N s/m", name = "c_sky", default = "3000", domain = Domain::non_negative_up_to(DAMPING_N_S_PER_M))]
    pub c_sky: f64,
    /// groundhook gain c_gnd (N s/m; groundhook, hybrid)
    #[input(unit = "N s/m", name = "c_gnd", default = "3000", domain = Domain::non_negative_up_to(DAMPING_N_S_PER_M))]
    pub c_gnd: f64,
    /// hybrid weight w (1: skyhook, 0: groundhook)
    #[input(default = "0.5", domain = Domain::closed(0.0, 1.0))]
    pub hybrid_weight: f64,
    /// max-power: bound on the running RMS body acceleration (m/s^2)
    #[input(unit = "m/s2", name = "comfort_bound_m_s2", default = "1.0", domain = Domain::positive_up_to(1e3))]
    pub comfort_bound: f64,
    /// max-power: time constant of the running mean square (s)
    #[input(unit = "s", name = "comfort_window_s", default = "1.0", domain = Domain::closed(1e-3, TIME_S))]
    pub comfort_window: f64,
    /// seal friction, viscous part c_v (N s/m)
    #[input(unit = "N s/m", name = "friction_viscous", default = "0", domain = Domain::non_negative_up_to(1e5))]
    pub friction_viscous: f64,
    /// seal friction, Coulomb force c_c (N; regularised by tanh(v / v_s))
    #[input(unit = "N", name = "friction_coulomb_n", default = "0", domain = Domain::non_negative_up_to(1e4))]
    pub friction_coulomb: f64,
    /// seal friction regularisation velocity v_s (m/s)
    #[input(unit = "m/s", name = "friction_velocity_m_s", default = "0.01", domain = Domain::closed(1e-4, 1.0))]
    pub friction_velocity: f64,
    /// vehicle speed V (m/s; 26.8224 is 60 mph); also --speed
    #[input(unit = "m/s", name = "speed_m_s", alias = "speed", default = SIXTY_MPH, domain = Domain::closed(0.1, 100.0))]
    pub speed: f64,
    /// ISO 8608 road class A-H, or none to use --road-gr
    #[input(default = "C")]
    pub road_class: RoadChoice,
    /// road-roughness coefficient G_r of eq 4.6 (m), with --road-class none
    #[input(unit = "m", name = "road_gr", default = "6.4e-6", domain = Domain::closed(1e-12, 1e-2))]
    pub road_gr: f64,
    /// road grid spacing dx (m): heights are linear between nodes, the ground velocity constant
    #[input(unit = "m", name = "road_step_m", default = DEFAULT_ROAD_STEP_M, domain = Domain::closed(1e-3, 1.0))]
    pub road_step: f64,
    /// simulated time (s)
    #[input(unit = "s", name = "duration_s", default = "60", domain = Domain::closed(0.1, 3600.0))]
    pub duration: f64,
    /// leading time left out of the statistics (s)
    #[input(unit = "s", name = "settle_s", default = "0", domain = Domain::non_negative_up_to(3600.0))]
    pub settle: f64,
    /// integration steps per road segment
    #[input(default = "1", domain = Domain::closed(1.0, 1000.0).integers())]
    pub substeps: usize,
    /// seed of the road profile (xoshiro256++); --road-seed, as the sweep's own --seed draws designs
    #[input(name = "road_seed", default = "1", domain = Domain::closed(0.0, 9.007_199_254_740_992e15).integers())]
    pub seed: u64,
}

/// The result columns of `hevis sweep road`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct RoadOutputs {
    /// f1 of sweep suspension: RMS eq 4.10-weighted body acceleration (m/s^2)
    pub ride_comfort: f64,
    /// f2 of sweep suspension: RMS dynamic-to-static tyre load ratio
    pub road_holding: f64,
    /// mean power harvested in the load R_l I^2
    #[output(unit = "W")]
    pub power: f64,
    /// RMS ISO 2631-1 W_k-weighted body acceleration
    #[output(unit = "m/s2", name = "wk_rms_m_s2")]
    pub wk_rms: f64,
    /// vibration dose value of the W_k-weighted acceleration
    #[output(unit = "m/s1.75", name = "vdv_m_s1_75")]
    pub vdv: f64,
    /// RMS unweighted body acceleration
    #[output(unit = "m/s2", name = "accel_rms_m_s2")]
    pub accel_rms: f64,
    /// RMS suspension travel x_s - x_u
    #[output(unit = "m")]
    pub travel_rms: f64,
    /// largest |x_s - x_u|
    #[output(unit = "m")]
    pub travel_peak: f64,
    /// largest |I|
    #[output(unit = "A")]
    pub current_peak: f64,
    /// mean R_l in force
    #[output(unit = "ohm")]
    pub rl_mean: f64,
    /// share of the steps with the requested R_l at R_min or R_max
    pub time_at_limit: f64,
    /// work of the road on the tyre over the run
    #[output(unit = "J")]
    pub energy_road: f64,
    /// work absorbed by the hydraulic element
    #[output(unit = "J")]
    pub energy_hydraulic: f64,
    /// dissipated by friction
    #[output(unit = "J")]
    pub energy_friction: f64,
    /// dissipated in the coil R_c
    #[output(unit = "J")]
    pub energy_coil: f64,
    /// harvested in the load R_l
    #[output(unit = "J")]
    pub energy_load: f64,
    /// stored mechanical and magnetic energy, end less start
    #[output(unit = "J")]
    pub energy_stored_change: f64,
    /// (road work - every sink - stored change) / road work
    pub energy_imbalance: f64,
    /// batch-means standard error of ride_comfort (10 batches)
    pub ride_comfort_stderr: f64,
    /// batch-means standard error of road_holding (10 batches)
    pub road_holding_stderr: f64,
}

impl RoadInputs {
    /// The road.
    pub fn road(&self) -> Road {
        match self.road_class.class() {
            Some(class) => Road::Iso8608(class),
            None => Road::Coefficient(self.road_gr),
        }
    }

    /// The car, damper and converter.
    pub fn road_car(&self) -> Result<RoadCar, DynamicsError> {
        let car = QuarterCar {
            spring_stiffness: self.ks,
            hydraulic_damping: match self.hydraulic {
                HydraulicChoice::Linear => self.cs,
                HydraulicChoice::TwinTube => 0.0,
            },
            coil_resistance: self.rc,
            machine_constant: self.kv,
            sprung_mass: self.ms,
            unsprung_mass: self.mu,
            tyre_stiffness: self.kt,
            coil_time_constant: self.alpha,
            load_ratio: self.rl / self.rc,
            ..QuarterCar::default()
        };
        let hydraulic = match self.hydraulic {
            HydraulicChoice::Linear => Hydraulic::Linear,
            HydraulicChoice::TwinTube => {
                Hydraulic::TwinTube(Box::new(TwinTubeDamper::new(TwinTubeParams::default())?))
            }
        };
        Ok(RoadCar {
            car,
            hydraulic,
            friction: Friction::new(
                self.friction_viscous,
                self.friction_coulomb,
                self.friction_velocity,
            )?,
            limits: LoadLimits::new(self.kv, self.rc, self.r_min, self.r_max)?,
            converter_lag: self.converter_lag,
        })
    }

    /// The controller with its gains.
    pub fn controller(&self) -> Box<dyn LoadController> {
        match self.controller {
            ControllerChoice::Fixed => Box::new(Fixed { load: self.rl }),
            ControllerChoice::SkyhookOnOff => Box::new(SkyhookOnOff),
            ControllerChoice::Skyhook => Box::new(Skyhook { c_sky: self.c_sky }),
            ControllerChoice::Groundhook => Box::new(Groundhook {
                c_ground: self.c_gnd,
            }),
            ControllerChoice::Hybrid => Box::new(Hybrid {
                c_sky: self.c_sky,
                c_ground: self.c_gnd,
                weight: self.hybrid_weight,
            }),
            ControllerChoice::MaxPower => Box::new(MaxPower {
                bound: self.comfort_bound,
                window: self.comfort_window,
                c_sky: self.c_sky,
            }),
        }
    }

    /// Run options (no series).
    pub fn options(&self, record_every: usize) -> RunOptions {
        RunOptions {
            speed: self.speed,
            duration: self.duration,
            settle: self.settle,
            substeps: self.substeps,
            record_every,
        }
    }

    /// The synthesised profile, just long enough for the run.
    pub fn profile(&self) -> Result<Profile, DynamicsError> {
        Profile::synthesise(
            self.road(),
            self.road_step,
            self.speed * self.duration + 2.0 * self.road_step,
            self.seed,
        )
    }

    /// Checks everything a run needs; errors name the flags.
    pub fn validate(&self) -> Result<(), String> {
        if self.r_min > self.r_max {
            return Err(format!(
                "--r-min-ohm {} must not exceed --r-max-ohm {}",
                self.r_min, self.r_max
            ));
        }
        if self.settle >= self.duration {
            return Err(format!(
                "--settle-s {} must be below --duration-s {}",
                self.settle, self.duration
            ));
        }
        let steps = self.duration * self.speed / self.road_step * self.substeps as f64;
        if steps > MAX_STEPS {
            return Err(format!(
                "--duration-s {} at --speed {} over --road-step-m {} with --substeps {} is {steps:.3e} steps, above the {MAX_STEPS:e} a point may take",
                self.duration, self.speed, self.road_step, self.substeps
            ));
        }
        if self.duration * self.speed < self.road_step {
            return Err(format!(
                "--duration-s {} at --speed {} covers less than one --road-step-m {}",
                self.duration, self.speed, self.road_step
            ));
        }
        let rc = self.road_car().map_err(|e| e.to_string())?;
        rc.car.validate().map_err(|e| {
            format!(
                "ks={} cs={} rc={} kv={}: {e}",
                self.ks, self.cs, self.rc, self.kv
            )
        })?;
        self.controller().check().map_err(|e| e.to_string())
    }

    /// Runs the point over its own synthesised road.
    pub fn run(&self, record_every: usize) -> Result<RoadResult, DynamicsError> {
        let rc = self.road_car()?;
        let profile = self.profile()?;
        simulate(
            &rc,
            &profile,
            self.controller().as_ref(),
            &self.options(record_every),
        )
    }
}

impl RoadOutputs {
    /// The columns of a run.
    pub fn fill(&mut self, r: &RoadResult) {
        self.ride_comfort = r.ride_comfort;
        self.road_holding = r.road_holding;
        self.power = r.power;
        self.wk_rms = r.wk_rms;
        self.vdv = r.vdv;
        self.accel_rms = r.body_acceleration_rms;
        self.travel_rms = r.travel_rms;
        self.travel_peak = r.travel_peak;
        self.current_peak = r.current_peak;
        self.rl_mean = r.load_resistance_mean;
        self.time_at_limit = r.time_at_limit;
        self.energy_road = r.ledger.road_work;
        self.energy_hydraulic = r.ledger.hydraulic;
        self.energy_friction = r.ledger.friction;
        self.energy_coil = r.ledger.coil;
        self.energy_load = r.ledger.load;
        self.energy_stored_change = r.ledger.stored_change;
        self.energy_imbalance = r.ledger.relative_imbalance();
        self.ride_comfort_stderr = r.ride_comfort_stderr;
        self.road_holding_stderr = r.road_holding_stderr;
    }
}

/// The road model.
#[derive(Clone, Copy, Debug, Default)]
pub struct RoadStudy;

impl Study for RoadStudy {
    type Inputs = RoadInputs;
    type Outputs = RoadOutputs;

    fn name(&self) -> &'static str {
        "road"
    }

    fn about(&self) -> &'static str {
        "the hybrid quarter car on an ISO 8608 random road in the time domain, its load resistance under semi-active control (thesis sections 4.1-4.3, 7.1)"
    }

    fn check(&self, x: &RoadInputs, _flags: &RoadInputsFlags) -> Result<(), String> {
        x.validate()
    }

    /// A point is a time-domain run of a fraction of a second or more.
    fn block_rows(&self, _: &RoadInputs) -> u64 {
        1
    }

    fn evaluate(&self, x: &RoadInputs, out: &mut RoadOutputs) -> Status {
        match x.run(0) {
            Ok(r) => {
                out.fill(&r);
                Status::Ok
            }
            Err(e) => Status::Failed(e.to_string()),
        }
    }
}

/// The ISO class of a road choice (for callers that hold a [`RoadChoice`]).
pub fn class_of(choice: RoadChoice) -> Option<RoadClass> {
    choice.class()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_consistent_and_its_defaults_are_case_1() {
        hevis_model::validate(hevis_model::model(RoadStudy).as_ref()).unwrap();
        let row = hevis_model::default_row(RoadInputs::table()).expect("constant defaults");
        let x = RoadInputs::from_row(&row);
        let rc = x.road_car().unwrap();
        assert_eq!(rc.car.spring_stiffness, case1().spring_stiffness);
        assert!((x.rl - 0.3 * case1().coil_resistance).abs() < 1e-12);
        assert_eq!(x.road(), Road::Iso8608(RoadClass::C));
        assert!(x.validate().is_ok());
    }
}
