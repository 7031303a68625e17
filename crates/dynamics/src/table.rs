//! The active isolator under control as a sweepable model (`hevis sweep isolator`, and the
//! constants of `hevis simulate isolator`): transmissibility and its reduction against the
//! passive isolator under harmonic or random base motion, every parameter and gain a flag.
//!
//! A design point is read into [`IsolatorPoint`]: the [`IsolatorParams`], the controller and its
//! gains, the excitation and the run options; [`IsolatorPoint::build`] makes the isolator and
//! checks the controller (the case it is for, its gains' closed-loop stability), each error
//! naming the flags it is about.

use crate::controller::{Amplifier, Case, ControllerKind, Gains, Penalty};
use crate::excitation::{HarmonicBase, RandomBase};
use crate::friction::Friction;
use crate::isolator::SeriesSample;
use crate::isolator::{
    default_pneumatic, HarmonicRunOptions, Isolator, IsolatorParams, DEFAULT_GAUGE_PRESSURE,
    DEFAULT_LOSS_PEAK_HZ,
};
use crate::linear::{check_controller, passive_transmissibility, periodic_state};
use crate::stack_force::CurveFit;
use crate::DynamicsError;
use hevis_hydraulics::pneumatic::{PneumaticSpringParams, STANDARD_GRAVITY};
use hevis_model::{Choice, Domain, Inputs, Outputs, Status, Study};

/// The base motion of a design point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
pub enum ExcitationKind {
    /// Sinusoidal: the settled first-harmonic ratio at `freq_hz`.
    Harmonic,
    /// Band-limited random: the RMS ratio.
    Random,
}

/// Whole numbers from 1.
const WHOLE_POSITIVE: Domain = Domain::closed(1.0, 1e9).integers();

/// The inputs of `hevis sweep isolator`.
#[derive(Clone, Debug, PartialEq, Inputs)]
pub struct IsolatorInputs {
    /// accel: T_a, load mass on a moving base (figure 1.5a); force: T_f, top locked to a fixture (figure 1.5b)
    #[input(default = IsolatorParams::default().case)]
    pub case: Case,
    /// off; accel: pi (eq 5.28), smc (eqs 5.29-5.30); force: pid (eq 5.32), smc (eqs 5.33-5.34), fl (eqs 5.35-5.37), smc-bl (boundary layer), smc-st (super-twisting)
    #[input(default = "off")]
    pub controller: ControllerKind,
    /// harmonic: settled first-harmonic ratio at freq_hz; random: RMS ratio under band-limited random base motion
    #[input(default = "harmonic")]
    pub excitation: ExcitationKind,
    /// harmonic base frequency (Hz; unused when random)
    #[input(unit = "Hz", default = "5", domain = Domain::POSITIVE)]
    pub freq: f64,
    /// harmonic base amplitude, zero to peak (mm)
    #[input(unit = "mm", default = "0.5", domain = Domain::POSITIVE)]
    pub amp: f64,
    /// random base RMS displacement (mm)
    #[input(unit = "mm", default = "0.2", domain = Domain::POSITIVE)]
    pub rms: f64,
    /// random band, low end (Hz)
    #[input(unit = "Hz", default = "5", domain = Domain::POSITIVE, below = band_high)]
    pub band_low: f64,
    /// random band, high end (Hz)
    #[input(unit = "Hz", default = "30", domain = Domain::POSITIVE)]
    pub band_high: f64,
    /// random: sinusoids of equal acceleration, random phases
    #[input(default = "100", domain = Domain::closed(1.0, 100_000.0).integers())]
    pub components: usize,
    /// random: seed of the phases
    #[input(default = "1", domain = Domain::closed(0.0, 9.007_199_254_740_992e15).integers())]
    pub random_seed: u64,
    /// random: simulated time discarded before recording (s)
    #[input(unit = "s", default = "2", domain = Domain::NON_NEGATIVE)]
    pub settle: f64,
    /// random: recorded time (s); simulate isolator: series length (s)
    #[input(unit = "s", default = "8", domain = Domain::POSITIVE)]
    pub duration: f64,
    /// number of stacks n, the base stack included (eqs 1.2-1.4)
    #[input(
        default = IsolatorParams::default().stacks as f64,
        domain = Domain::closed(2.0, 16.0).integers()
    )]
    pub stacks: usize,
    /// mass of each moving stack (kg)
    #[input(
        unit = "kg",
        default = IsolatorParams::default().stack_mass,
        domain = Domain::POSITIVE
    )]
    pub stack_mass: f64,
    /// load (dead) mass on the top stack, case accel (kg)
    #[input(
        unit = "kg",
        name = "load_kg",
        default = IsolatorParams::default().load_mass,
        domain = Domain::NON_NEGATIVE
    )]
    pub load_mass: f64,
    /// gap of the top pair with the top locked, case force (mm)
    #[input(
        unit = "mm",
        default = IsolatorParams::default().locked_gap,
        domain = Domain::POSITIVE
    )]
    pub locked_gap: f64,
    /// constant external force on the top stack, case accel (N, up)
    #[input(unit = "N", default = IsolatorParams::default().external_force)]
    pub external_force: f64,
    /// force law F = a z^2 + b z + c + (d z + e) I, z in mm (eqs 5.21-5.23; default Table 5.3): a
    #[input(unit = "N/mm2", default = CurveFit::table_5_3().a)]
    pub fit_a: f64,
    /// force law: b
    #[input(unit = "N/mm", default = CurveFit::table_5_3().b)]
    pub fit_b: f64,
    /// force law: c
    #[input(unit = "N", default = CurveFit::table_5_3().c)]
    pub fit_c: f64,
    /// force law: d
    #[input(unit = "N/(A mm)", default = CurveFit::table_5_3().d)]
    pub fit_d: f64,
    /// force law: e
    #[input(unit = "N/A", default = CurveFit::table_5_3().e)]
    pub fit_e: f64,
    /// pneumatic effective area A_e (cm2; default the 120 mm stack face)
    #[input(unit = "cm2", name = "area_cm2", default = "113.09733552923255", domain = Domain::POSITIVE)]
    pub area: f64,
    /// growth of A_e per mm of compression (cm2/mm)
    #[input(
        unit = "cm2/mm",
        name = "area_slope_cm2_per_mm",
        default = default_pneumatic().effective_area_slope
    )]
    pub area_slope: f64,
    /// pneumatic gauge pressure P0 - P_at (psi); below 0 is below atmospheric
    #[input(unit = "psi", default = DEFAULT_GAUGE_PRESSURE)]
    pub pressure: f64,
    /// pneumatic spring volume V_a (l)
    #[input(
        unit = "l",
        default = default_pneumatic().spring_volume,
        domain = Domain::POSITIVE
    )]
    pub spring_volume: f64,
    /// auxiliary tank volume V_b (l); 0 removes the tank
    #[input(
        unit = "l",
        default = default_pneumatic().tank_volume,
        domain = Domain::NON_NEGATIVE
    )]
    pub tank_volume: f64,
    /// polytropic index n, in [1, 5/3]
    #[input(default = default_pneumatic().polytropic_index, domain = Domain::POSITIVE)]
    pub polytropic_index: f64,
    /// pneumatic loss-peak frequency, which sets the flow resistance R (Hz)
    #[input(unit = "Hz", default = DEFAULT_LOSS_PEAK_HZ, domain = Domain::POSITIVE)]
    pub loss_peak: f64,
    /// friction, viscous c_v (N s/m; eq 5.20)
    #[input(
        unit = "N s/m",
        default = IsolatorParams::default().friction.viscous(),
        domain = Domain::NON_NEGATIVE
    )]
    pub friction_viscous: f64,
    /// friction, Coulomb c_c (N)
    #[input(
        unit = "N",
        default = IsolatorParams::default().friction.coulomb(),
        domain = Domain::NON_NEGATIVE
    )]
    pub friction_coulomb: f64,
    /// friction, regularisation velocity v_s of tanh(v/v_s) (mm/s)
    #[input(
        unit = "mm/s",
        default = IsolatorParams::default().friction.velocity_scale(),
        domain = Domain::POSITIVE
    )]
    pub friction_velocity: f64,
    /// current amplifier gain g_amp (A/V)
    #[input(unit = "A/V", default = Amplifier::default().gain(), domain = Domain::POSITIVE)]
    pub amp_gain: f64,
    /// current amplifier saturation I_max (A)
    #[input(
        unit = "A",
        default = Amplifier::default().max_current(),
        domain = Domain::POSITIVE
    )]
    pub imax: f64,
    /// current loop time constant (ms; 0 = ideal current source)
    #[input(
        unit = "ms",
        default = Amplifier::default().time_constant(),
        domain = Domain::NON_NEGATIVE
    )]
    pub amp_tau: f64,
    /// penalty gain k_pe of eq 5.27 (V/mm)
    #[input(unit = "V/mm", default = Penalty::default().gain(), domain = Domain::NON_NEGATIVE)]
    pub kpe: f64,
    /// penalty limit x_max of eq 5.27 (mm)
    #[input(unit = "mm", default = Penalty::default().limit(), domain = Domain::POSITIVE)]
    pub xmax: f64,
    /// controller sample rate (Hz)
    #[input(
        unit = "Hz",
        default = 1.0 / IsolatorParams::default().sample_period,
        domain = Domain::POSITIVE
    )]
    pub sample_rate: f64,
    /// pi: k_P,a (V s^2/m)
    #[input(default = Gains::default().kp_a)]
    pub kp_a: f64,
    /// pi: k_I,a (V s/m)
    #[input(default = Gains::default().ki_a)]
    pub ki_a: f64,
    /// smc accel: surface constant gamma (1/s)
    #[input(default = Gains::default().gamma)]
    pub gamma: f64,
    /// smc accel: r1 (V), r1 > r2 > 0
    #[input(default = Gains::default().r1)]
    pub r1: f64,
    /// smc accel: r2 (V)
    #[input(default = Gains::default().r2)]
    pub r2: f64,
    /// pid and fl: k_P,f (V/N)
    #[input(default = Gains::default().kp_f)]
    pub kp_f: f64,
    /// pid and fl: k_I,f (V/(N s))
    #[input(default = Gains::default().ki_f)]
    pub ki_f: f64,
    /// pid and fl: k_D,f (V s/N)
    #[input(default = Gains::default().kd_f)]
    pub kd_f: f64,
    /// smc force: surface constant lambda (1/s)
    #[input(default = Gains::default().lambda)]
    pub lambda: f64,
    /// smc force: r3 (V), r3 > r4 > 0
    #[input(default = Gains::default().r3)]
    pub r3: f64,
    /// smc force: r4 (V)
    #[input(default = Gains::default().r4)]
    pub r4: f64,
    /// smc-bl: switching amplitude k (V) outside the boundary layer; surface constant lambda
    #[input(default = Gains::default().k_bl)]
    pub k_bl: f64,
    /// smc-bl: boundary-layer width phi (N); inside it the law is a PI of gain k/phi
    #[input(default = Gains::default().phi_bl)]
    pub phi_bl: f64,
    /// smc-st: super-twisting alpha (V / sqrt(N s)) on sigma = int e dt
    #[input(default = Gains::default().alpha_st)]
    pub alpha_st: f64,
    /// smc-st: super-twisting beta (V/s)
    #[input(default = Gains::default().beta_st)]
    pub beta_st: f64,
    /// harmonic: relative change of the first harmonic a settled run allows
    #[input(
        default = HarmonicRunOptions::default().settle_tolerance,
        domain = Domain::POSITIVE
    )]
    pub settle_tolerance: f64,
    /// harmonic: longest settling before recording anyway (s)
    #[input(
        unit = "s",
        default = HarmonicRunOptions::default().max_settle_time,
        domain = Domain::NON_NEGATIVE
    )]
    pub max_settle: f64,
    /// harmonic: cycles recorded and averaged
    #[input(
        default = HarmonicRunOptions::default().recorded_cycles as f64,
        domain = WHOLE_POSITIVE
    )]
    pub recorded_cycles: usize,
}

/// What one design point asks for, in library terms.
#[derive(Clone, Debug)]
pub struct IsolatorPoint {
    /// The isolator.
    pub params: IsolatorParams,
    /// The controller kind.
    pub kind: ControllerKind,
    /// Every gain.
    pub gains: Gains,
    /// The base motion.
    pub excitation: ExcitationKind,
    /// Harmonic motion.
    pub harmonic: HarmonicBase,
    /// Random motion.
    pub random: RandomBase,
    /// Random: time discarded before recording (s).
    pub settle: f64,
    /// Random: time recorded (s); the length of a time series.
    pub duration: f64,
    /// Harmonic run options.
    pub options: HarmonicRunOptions,
}

impl IsolatorInputs {
    /// The pneumatic spring of a point and whether it has its tank; errors name the flags.
    fn pneumatic(
        &self,
        flags: &IsolatorInputsFlags,
    ) -> Result<(PneumaticSpringParams, bool), String> {
        let base = PneumaticSpringParams::default();
        let tank = self.tank_volume > 0.0;
        let mut p = PneumaticSpringParams {
            effective_area: self.area,
            effective_area_slope: self.area_slope,
            initial_pressure: base.atmospheric_pressure + self.pressure,
            spring_volume: self.spring_volume,
            // Without the tank its volume is not used; keep the model's domain.
            tank_volume: if tank { self.tank_volume } else { 1.0 },
            polytropic_index: self.polytropic_index,
            ..base
        };
        if p.initial_pressure < p.atmospheric_pressure {
            return Err(format!(
                "--pressure-psi {}: the gas would be charged to {} Pa, below atmospheric pressure {} Pa",
                flags.pressure_psi, p.initial_pressure, p.atmospheric_pressure
            ));
        }
        if !(1.0..=5.0 / 3.0).contains(&p.polytropic_index) {
            return Err(format!(
                "--polytropic-index {}: the polytropic index must be in [1, 5/3]",
                flags.polytropic_index
            ));
        }
        // (1 + lambda) k1 / c_n = w_peak, c_n = R A^2 W0, k1 = n A^2 P0 / V_a.
        let lambda = if tank {
            p.spring_volume / p.tank_volume
        } else {
            0.0
        };
        let k1_over_area2 = p.polytropic_index * p.initial_pressure / p.spring_volume;
        let specific_weight = p.gas_density() * STANDARD_GRAVITY;
        p.flow_resistance = (1.0 + lambda) * k1_over_area2
            / (core::f64::consts::TAU * self.loss_peak * specific_weight);
        Ok((p, tank))
    }

    /// The library's isolator, controller, excitation and options of this point; errors name
    /// the flags.
    pub fn point(&self, flags: &IsolatorInputsFlags) -> Result<IsolatorPoint, String> {
        let (pneumatic, tank) = self.pneumatic(flags)?;
        let force_model = CurveFit::new(self.fit_a, self.fit_b, self.fit_c, self.fit_d, self.fit_e)
            .map_err(|e| e.to_string())?;
        let friction = Friction::new(
            self.friction_viscous,
            self.friction_coulomb,
            self.friction_velocity,
        )
        .map_err(|e| e.to_string())?;
        let amplifier =
            Amplifier::new(self.amp_gain, self.imax, self.amp_tau).map_err(|e| e.to_string())?;
        let penalty = Penalty::new(self.kpe, self.xmax).map_err(|e| e.to_string())?;
        let params = IsolatorParams {
            case: self.case,
            stacks: self.stacks,
            stack_mass: self.stack_mass,
            load_mass: self.load_mass,
            external_force: self.external_force,
            locked_gap: self.locked_gap,
            force_model,
            pneumatic,
            tank,
            friction,
            amplifier,
            penalty,
            sample_period: 1.0 / self.sample_rate,
            ..IsolatorParams::default()
        };
        let gains = Gains {
            kp_a: self.kp_a,
            ki_a: self.ki_a,
            gamma: self.gamma,
            r1: self.r1,
            r2: self.r2,
            kp_f: self.kp_f,
            ki_f: self.ki_f,
            kd_f: self.kd_f,
            lambda: self.lambda,
            r3: self.r3,
            r4: self.r4,
            k_bl: self.k_bl,
            phi_bl: self.phi_bl,
            alpha_st: self.alpha_st,
            beta_st: self.beta_st,
        };
        Ok(IsolatorPoint {
            params,
            kind: self.controller,
            gains,
            excitation: self.excitation,
            harmonic: HarmonicBase::new(self.amp, self.freq).map_err(|e| e.to_string())?,
            random: RandomBase::new(
                self.band_low,
                self.band_high,
                self.components,
                self.rms,
                self.random_seed,
            )
            .map_err(|e| e.to_string())?,
            settle: self.settle,
            duration: self.duration,
            options: HarmonicRunOptions {
                settle_tolerance: self.settle_tolerance,
                max_settle_time: self.max_settle,
                recorded_cycles: self.recorded_cycles,
                periodic_start: true,
            },
        })
    }
}

impl IsolatorPoint {
    /// The isolator, with the controller checked for the case and for the stability of its
    /// sampled closed loop; errors name the flags.
    pub fn build(&self, flags: &IsolatorInputsFlags) -> Result<Isolator, String> {
        let iso = Isolator::new(self.params).map_err(|e| match e {
            DynamicsError::NoEquilibrium(why) => format!(
                "--load-kg {} --stack-mass-kg {} --locked-gap-mm {} (and the force law, pressure): no static equilibrium: {why}",
                flags.load_kg, flags.stack_mass_kg, flags.locked_gap_mm
            ),
            other => other.to_string(),
        })?;
        let controller = iso.controller(self.kind, &self.gains).map_err(|e| {
            format!(
                "--case {} --controller {}: {e}",
                flags.case,
                self.kind.name()
            )
        })?;
        if let Some(c) = controller {
            check_controller(&iso, c.as_dyn())
                .map_err(|e| format!("{}: {e}", gain_flags(self.kind, self.params.case, flags)))?;
        }
        Ok(iso)
    }
}

impl IsolatorPoint {
    /// The time series of the point (`hevis simulate isolator -o`): a harmonic run from its
    /// periodic state for `duration`, a random one from rest over `settle + duration`, keeping
    /// one controller sample in `every`, the controller switched on at `controller_start` (s).
    pub fn time_series(
        &self,
        iso: &Isolator,
        every: usize,
        controller_start: f64,
    ) -> Result<Vec<SeriesSample>, DynamicsError> {
        let controller = iso.controller(self.kind, &self.gains)?;
        let controller = controller.as_ref().map(|c| c.as_dyn());
        match self.excitation {
            ExcitationKind::Random => iso.time_series_switched(
                controller,
                &self.random,
                None,
                self.settle + self.duration,
                every,
                controller_start,
            ),
            ExcitationKind::Harmonic => {
                let start = periodic_state(iso, self.harmonic)?;
                iso.time_series_switched(
                    controller,
                    &self.harmonic,
                    Some(&start),
                    self.duration,
                    every,
                    controller_start,
                )
            }
        }
    }
}

/// The gain flags of a controller, for messages.
fn gain_flags(kind: ControllerKind, case: Case, f: &IsolatorInputsFlags) -> String {
    let gains: Vec<(&str, f64)> = match (kind, case) {
        (ControllerKind::Pi, _) => vec![("--kp-a", f.kp_a), ("--ki-a", f.ki_a)],
        (ControllerKind::Smc, Case::Acceleration) => {
            vec![("--gamma", f.gamma), ("--r1", f.r1), ("--r2", f.r2)]
        }
        (ControllerKind::Smc, Case::Force) => {
            vec![("--lambda", f.lambda), ("--r3", f.r3), ("--r4", f.r4)]
        }
        (ControllerKind::SmcBl, _) => {
            vec![
                ("--lambda", f.lambda),
                ("--k-bl", f.k_bl),
                ("--phi-bl", f.phi_bl),
            ]
        }
        (ControllerKind::SmcSt, _) => vec![("--alpha-st", f.alpha_st), ("--beta-st", f.beta_st)],
        (ControllerKind::Pid, _) | (ControllerKind::Fl, _) => {
            vec![("--kp-f", f.kp_f), ("--ki-f", f.ki_f), ("--kd-f", f.kd_f)]
        }
        (ControllerKind::Off, _) => vec![],
    };
    let mut text = format!("--controller {}", kind.name());
    for (flag, value) in gains {
        text.push_str(&format!(" {flag} {value}"));
    }
    text.push_str(&format!(" --sample-rate-hz {}", f.sample_rate_hz));
    text
}

/// The result columns of `hevis sweep isolator`.
#[derive(Clone, Debug, PartialEq, Outputs)]
pub struct IsolatorOutputs {
    /// T_a (dimensionless) or T_f (N s^2/m): first-harmonic ratio (harmonic) or RMS ratio (random) of output to base acceleration
    pub transmissibility: f64,
    /// the same with the controller off (the passive isolator)
    pub transmissibility_off: f64,
    /// 100 (1 - transmissibility / transmissibility_off)
    pub reduction_pct: f64,
    /// RMS of the output about its mean over RMS of the base acceleration (harmonic: includes harmonics and chattering)
    pub rms_ratio: f64,
    /// harmonic: the linearised passive isolator's transmissibility in closed form (Coulomb friction left out)
    pub linear_off: Option<f64>,
    /// RMS coil current
    #[output(unit = "A")]
    pub current_rms: f64,
    /// largest coil current at the samples
    #[output(unit = "A")]
    pub current_peak: f64,
    /// largest |x_n - x_1| at the samples
    #[output(unit = "mm")]
    pub relative_displacement_peak: f64,
    /// smallest gap in the column at the samples
    #[output(unit = "mm")]
    pub min_gap: f64,
    /// static gap of the top pair
    #[output(unit = "mm")]
    pub static_gap: f64,
    /// F_st, the isolator's static force on the top stack (eq 5.31)
    #[output(unit = "N")]
    pub static_force: f64,
    /// largest eigenvalue magnitude of the linearised sampled closed loop (below 1: stable; empty for off and smc)
    pub spectral_radius: Option<f64>,
    /// harmonic: simulated time before recording
    #[output(unit = "s")]
    pub settle_time: Option<f64>,
}

/// The isolator model.
#[derive(Clone, Copy, Debug, Default)]
pub struct IsolatorStudy;

impl IsolatorStudy {
    /// Evaluates a point whose isolator is built; errors are the point's failure.
    fn run(
        point: &IsolatorPoint,
        iso: &Isolator,
        out: &mut IsolatorOutputs,
    ) -> Result<Status, DynamicsError> {
        let controller = iso.controller(point.kind, &point.gains)?;
        let dynamic = controller.as_ref().map(|c| c.as_dyn());
        out.static_gap = iso.static_gaps()[point.params.stacks - 2];
        out.static_force = iso.static_force();
        if let Some(c) = dynamic {
            if c.smooth() {
                if let Ok(Some(s)) = check_controller(iso, c) {
                    out.spectral_radius = Some(s.spectral_radius);
                }
            }
        }
        let mut status = Status::Ok;
        match point.excitation {
            ExcitationKind::Random => {
                let (settle, duration) = (point.settle, point.duration);
                let off = iso.random_response(None, &point.random, settle, duration)?;
                let on = match dynamic {
                    Some(c) => iso.random_response(Some(c), &point.random, settle, duration)?,
                    None => off,
                };
                out.transmissibility = on.transmissibility;
                out.transmissibility_off = off.transmissibility;
                out.rms_ratio = on.transmissibility;
                out.current_rms = on.current_rms;
                out.current_peak = on.current_peak;
                out.relative_displacement_peak = on.relative_displacement_peak;
                out.min_gap = on.min_gap;
            }
            ExcitationKind::Harmonic => {
                let motion = point.harmonic;
                let off = iso.harmonic_response(None, motion, &point.options)?;
                let on = match dynamic {
                    Some(c) => iso.harmonic_response(Some(c), motion, &point.options)?,
                    None => off,
                };
                out.transmissibility = on.transmissibility;
                out.transmissibility_off = off.transmissibility;
                out.rms_ratio =
                    on.output_rms / (motion.acceleration_amplitude() / core::f64::consts::SQRT_2);
                out.linear_off = passive_transmissibility(iso, motion.angular_frequency()).ok();
                out.current_rms = on.current_rms;
                out.current_peak = on.current_peak;
                out.relative_displacement_peak = on.relative_displacement_peak;
                out.min_gap = on.min_gap;
                out.settle_time = Some(on.settle_time);
                if !(on.settled && off.settled) {
                    status = Status::Note("not_settled");
                }
            }
        }
        out.reduction_pct = 100.0 * (1.0 - out.transmissibility / out.transmissibility_off);
        Ok(status)
    }
}

impl Study for IsolatorStudy {
    type Inputs = IsolatorInputs;
    type Outputs = IsolatorOutputs;

    fn name(&self) -> &'static str {
        "isolator"
    }

    fn about(&self) -> &'static str {
        "the active hybrid isolator under feedback control (thesis sections 5.2-5.4, chapter 6)"
    }

    fn check(&self, x: &IsolatorInputs, flags: &IsolatorInputsFlags) -> Result<(), String> {
        x.point(flags)?.build(flags).map(|_| ())
    }

    /// A point is a time-domain simulation of about a millisecond.
    fn block_rows(&self, _: &IsolatorInputs) -> u64 {
        16
    }

    fn evaluate(&self, x: &IsolatorInputs, out: &mut IsolatorOutputs) -> Status {
        let flags = IsolatorInputs::flags_of(x);
        let built = x
            .point(&flags)
            .and_then(|point| point.build(&flags).map(|iso| (point, iso)));
        match built {
            Ok((point, iso)) => IsolatorStudy::run(&point, &iso, out)
                .unwrap_or_else(|e| Status::Failed(e.to_string())),
            Err(message) => Status::Failed(message),
        }
    }
}

impl IsolatorInputs {
    /// The point's flag values (for messages), from the typed inputs.
    pub fn flags_of(&self) -> IsolatorInputsFlags {
        let mut row = vec![0.0; IsolatorInputs::LEN];
        self.to_row(&mut row);
        IsolatorInputs::flags(&row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_consistent_and_its_defaults_are_the_librarys() {
        hevis_model::validate(hevis_model::model(IsolatorStudy).as_ref()).unwrap();
        assert_eq!(IsolatorInputs::LEN, 56);
        assert_eq!(IsolatorOutputs::TABLE.len(), 13);
        let row = hevis_model::default_row(IsolatorInputs::table()).expect("constant defaults");
        let x = IsolatorInputs::from_row(&row);
        let point = x.point(&IsolatorInputs::flags(&row)).unwrap();
        let library = IsolatorParams::default();
        // The table gives the stack face in cm2 to the digits it always showed: one ulp of the
        // library's pi 0.06^2.
        assert!(
            (point.params.pneumatic.effective_area - library.pneumatic.effective_area).abs()
                < 1e-17
        );
        let same_area = IsolatorParams {
            pneumatic: PneumaticSpringParams {
                effective_area: library.pneumatic.effective_area,
                ..point.params.pneumatic
            },
            ..point.params
        };
        assert_eq!(same_area.stacks, library.stacks);
        assert_eq!(same_area.force_model, library.force_model);
        assert_eq!(same_area.friction, library.friction);
        assert_eq!(same_area.amplifier, library.amplifier);
        assert_eq!(same_area.penalty, library.penalty);
        assert_eq!(same_area.sample_period, library.sample_period);
        assert_eq!(point.gains, Gains::default());
        assert_eq!(point.options, HarmonicRunOptions::default());
    }
}
