//! `hevis sweep isolator`: the active hybrid isolator under control
//! ([`hevis_dynamics::isolator`]): transmissibility and its reduction against the passive
//! isolator, harmonic or random base motion, every parameter and gain a sweepable flag.
//!
//! `hevis simulate isolator` takes the same flags (constants only) and writes the time series.

use crate::sweep::{Domain, Input, InputKind, Model, Output, Status};
use hevis_dynamics::controller::{Amplifier, ControllerKind, Gains, Penalty};
use hevis_dynamics::excitation::{HarmonicBase, RandomBase};
use hevis_dynamics::friction::Friction;
use hevis_dynamics::isolator::{HarmonicRunOptions, Isolator, IsolatorParams};
use hevis_dynamics::linear::{check_controller, passive_transmissibility};
use hevis_dynamics::stack_force::CurveFit;
use hevis_dynamics::{Case, DynamicsError};
use hevis_hydraulics::pneumatic::{PneumaticSpringParams, STANDARD_GRAVITY};
use hevis_hydraulics::twin_tube::PSI;

const MM: f64 = 1e-3;

/// Case choices, in index order.
pub const CASES: &[&str] = &["accel", "force"];
/// Controller choices, in index order (the [`ControllerKind::ALL`] order).
pub const CONTROLLERS: &[&str] = &["off", "pi", "smc", "pid", "fl"];
/// Excitation choices.
pub const EXCITATIONS: &[&str] = &["harmonic", "random"];

macro_rules! indices {
    ($($name:ident),* $(,)?) => {
        indices!(@ 0usize; $($name),*);
    };
    (@ $n:expr; $head:ident $(, $tail:ident)*) => {
        #[allow(missing_docs)]
        pub const $head: usize = $n;
        indices!(@ $n + 1usize; $($tail),*);
    };
    (@ $n:expr;) => {};
}

/// Positions of the inputs in [`INPUTS`].
pub mod at {
    indices!(
        CASE,
        CONTROLLER,
        EXCITATION,
        FREQ,
        AMP,
        RMS,
        BAND_LOW,
        BAND_HIGH,
        COMPONENTS,
        SEED,
        SETTLE_S,
        DURATION_S,
        STACKS,
        STACK_MASS,
        LOAD,
        LOCKED_GAP,
        EXTERNAL_FORCE,
        FIT_A,
        FIT_B,
        FIT_C,
        FIT_D,
        FIT_E,
        AREA,
        AREA_SLOPE,
        PRESSURE,
        SPRING_VOLUME,
        TANK_VOLUME,
        POLYTROPIC,
        LOSS_PEAK,
        FRICTION_VISCOUS,
        FRICTION_COULOMB,
        FRICTION_VELOCITY,
        AMP_GAIN,
        IMAX,
        AMP_TAU,
        KPE,
        XMAX,
        SAMPLE_RATE,
        KP_A,
        KI_A,
        GAMMA,
        R1,
        R2,
        KP_F,
        KI_F,
        KD_F,
        LAMBDA,
        R3,
        R4,
        SETTLE_TOL,
        MAX_SETTLE,
        RECORDED,
    );
}

const fn number(
    name: &'static str,
    help: &'static str,
    default: &'static str,
    domain: Domain,
) -> Input {
    Input {
        name,
        help,
        default,
        kind: InputKind::Number(domain),
    }
}

const WHOLE_POSITIVE: Domain = Domain::closed(1.0, 1e9).integers();

/// The inputs, in column order.
pub const INPUTS: &[Input] = &[
    Input {
        name: "case",
        help: "accel: T_a, load mass on a moving base (figure 1.5a); force: T_f, top locked to a fixture (figure 1.5b)",
        default: "accel",
        kind: InputKind::Choice(CASES),
    },
    Input {
        name: "controller",
        help: "off; accel: pi (eq 5.28), smc (eqs 5.29-5.30); force: pid (eq 5.32), smc (eqs 5.33-5.34), fl (eqs 5.35-5.37)",
        default: "off",
        kind: InputKind::Choice(CONTROLLERS),
    },
    Input {
        name: "excitation",
        help: "harmonic: settled first-harmonic ratio at freq_hz; random: RMS ratio under band-limited random base motion",
        default: "harmonic",
        kind: InputKind::Choice(EXCITATIONS),
    },
    number("freq_hz", "harmonic base frequency (Hz; unused when random)", "5", Domain::POSITIVE),
    number("amp_mm", "harmonic base amplitude, zero to peak (mm)", "0.5", Domain::POSITIVE),
    number("rms_mm", "random base RMS displacement (mm)", "0.2", Domain::POSITIVE),
    number("band_low_hz", "random band, low end (Hz)", "5", Domain::POSITIVE),
    number("band_high_hz", "random band, high end (Hz)", "30", Domain::POSITIVE),
    number("components", "random: sinusoids of equal acceleration, random phases", "100", Domain::closed(1.0, 100_000.0).integers()),
    number("random_seed", "random: seed of the phases", "1", Domain::closed(0.0, 9.007_199_254_740_992e15).integers()),
    number("settle_s", "random: simulated time discarded before recording (s)", "2", Domain::NON_NEGATIVE),
    number("duration_s", "random: recorded time (s); simulate isolator: series length (s)", "8", Domain::POSITIVE),
    number("stacks", "number of stacks n, the base stack included (eqs 1.2-1.4)", "2", Domain::closed(2.0, 16.0).integers()),
    number("stack_mass_kg", "mass of each moving stack (kg)", "2", Domain::POSITIVE),
    number("load_kg", "load (dead) mass on the top stack, case accel (kg)", "60", Domain::NON_NEGATIVE),
    number("locked_gap_mm", "gap of the top pair with the top locked, case force (mm)", "4", Domain::POSITIVE),
    number("external_force_N", "constant external force on the top stack, case accel (N, up)", "0", Domain::ANY),
    number("fit_a_N_per_mm2", "force law F = a z^2 + b z + c + (d z + e) I, z in mm (eqs 5.21-5.23; default Table 5.3): a", "1.942", Domain::ANY),
    number("fit_b_N_per_mm", "force law: b", "-56.85", Domain::ANY),
    number("fit_c_N", "force law: c", "846.8", Domain::ANY),
    number("fit_d_N_per_A_mm", "force law: d", "61.32", Domain::ANY),
    number("fit_e_N_per_A", "force law: e", "-2.638", Domain::ANY),
    number("area_cm2", "pneumatic effective area A_e (cm2; default the 120 mm stack face)", "113.09733552923255", Domain::POSITIVE),
    number("area_slope_cm2_per_mm", "growth of A_e per mm of compression (cm2/mm)", "0", Domain::ANY),
    number("pressure_psi", "pneumatic gauge pressure P0 - P_at (psi); below 0 is below atmospheric", "1", Domain::ANY),
    number("spring_volume_l", "pneumatic spring volume V_a (l)", "0.5", Domain::POSITIVE),
    number("tank_volume_l", "auxiliary tank volume V_b (l); 0 removes the tank", "0.5", Domain::NON_NEGATIVE),
    number("polytropic_index", "polytropic index n, in [1, 5/3]", "1.4", Domain::POSITIVE),
    number("loss_peak_hz", "pneumatic loss-peak frequency, which sets the flow resistance R (Hz)", "5", Domain::POSITIVE),
    number("friction_viscous_N_s_per_m", "friction, viscous c_v (N s/m; eq 5.20)", "150", Domain::NON_NEGATIVE),
    number("friction_coulomb_N", "friction, Coulomb c_c (N)", "2", Domain::NON_NEGATIVE),
    number("friction_velocity_mm_per_s", "friction, regularisation velocity v_s of tanh(v/v_s) (mm/s)", "1", Domain::POSITIVE),
    number("amp_gain_A_per_V", "current amplifier gain g_amp (A/V)", "1", Domain::POSITIVE),
    number("imax_A", "current amplifier saturation I_max (A)", "2.5", Domain::POSITIVE),
    number("amp_tau_ms", "current loop time constant (ms; 0 = ideal current source)", "0", Domain::NON_NEGATIVE),
    number("kpe_V_per_mm", "penalty gain k_pe of eq 5.27 (V/mm)", "0.5", Domain::NON_NEGATIVE),
    number("xmax_mm", "penalty limit x_max of eq 5.27 (mm)", "2", Domain::POSITIVE),
    number("sample_rate_hz", "controller sample rate (Hz)", "1000", Domain::POSITIVE),
    number("kp_a", "pi: k_P,a (V s^2/m)", "0.01", Domain::ANY),
    number("ki_a", "pi: k_I,a (V s/m)", "5", Domain::ANY),
    number("gamma", "smc accel: surface constant gamma (1/s)", "5", Domain::ANY),
    number("r1", "smc accel: r1 (V), r1 > r2 > 0", "0.03", Domain::ANY),
    number("r2", "smc accel: r2 (V)", "0.015", Domain::ANY),
    number("kp_f", "pid and fl: k_P,f (V/N)", "0.001", Domain::ANY),
    number("ki_f", "pid and fl: k_I,f (V/(N s))", "3", Domain::ANY),
    number("kd_f", "pid and fl: k_D,f (V s/N)", "0", Domain::ANY),
    number("lambda", "smc force: surface constant lambda (1/s)", "1000", Domain::ANY),
    number("r3", "smc force: r3 (V), r3 > r4 > 0", "0.06", Domain::ANY),
    number("r4", "smc force: r4 (V)", "0.02", Domain::ANY),
    number("settle_tolerance", "harmonic: relative change of the first harmonic a settled run allows", "1e-4", Domain::POSITIVE),
    number("max_settle_s", "harmonic: longest settling before recording anyway (s)", "10", Domain::NON_NEGATIVE),
    number("recorded_cycles", "harmonic: cycles recorded and averaged", "4", WHOLE_POSITIVE),
];

/// The outputs, in column order.
pub const OUTPUTS: &[Output] = &[
    Output {
        name: "transmissibility",
        help: "T_a (dimensionless) or T_f (N s^2/m): first-harmonic ratio (harmonic) or RMS ratio (random) of output to base acceleration",
    },
    Output {
        name: "transmissibility_off",
        help: "the same with the controller off (the passive isolator)",
    },
    Output {
        name: "reduction_pct",
        help: "100 (1 - transmissibility / transmissibility_off)",
    },
    Output {
        name: "rms_ratio",
        help: "RMS of the output about its mean over RMS of the base acceleration (harmonic: includes harmonics and chattering)",
    },
    Output {
        name: "linear_off",
        help: "harmonic: the linearised passive isolator's transmissibility in closed form (Coulomb friction left out)",
    },
    Output {
        name: "current_rms_A",
        help: "RMS coil current",
    },
    Output {
        name: "current_peak_A",
        help: "largest coil current at the samples",
    },
    Output {
        name: "relative_displacement_peak_mm",
        help: "largest |x_n - x_1| at the samples",
    },
    Output {
        name: "min_gap_mm",
        help: "smallest gap in the column at the samples",
    },
    Output {
        name: "static_gap_mm",
        help: "static gap of the top pair",
    },
    Output {
        name: "static_force_N",
        help: "F_st, the isolator's static force on the top stack (eq 5.31)",
    },
    Output {
        name: "spectral_radius",
        help: "largest eigenvalue magnitude of the linearised sampled closed loop (below 1: stable; empty for off and smc)",
    },
    Output {
        name: "settle_time_s",
        help: "harmonic: simulated time before recording",
    },
];

/// What one design point asks for, in library terms.
pub struct Point {
    /// The isolator.
    pub params: IsolatorParams,
    /// The controller kind.
    pub kind: ControllerKind,
    /// Every gain.
    pub gains: Gains,
    /// Harmonic or random.
    pub random: bool,
    /// Harmonic motion.
    pub harmonic: (f64, f64),
    /// Random motion: band, components, RMS, seed.
    pub random_motion: (f64, f64, usize, f64, u64),
    /// Random settle and duration (s).
    pub random_times: (f64, f64),
    /// Harmonic run options.
    pub options: HarmonicRunOptions,
}

fn flag(index: usize) -> String {
    INPUTS[index].flag()
}

/// The pneumatic spring of a point; errors name the flags.
fn pneumatic(v: &[f64]) -> Result<(PneumaticSpringParams, bool), String> {
    let base = PneumaticSpringParams::default();
    let tank = v[at::TANK_VOLUME] > 0.0;
    let mut p = PneumaticSpringParams {
        effective_area: v[at::AREA] * 1e-4,
        effective_area_slope: v[at::AREA_SLOPE] * 1e-4 / MM,
        initial_pressure: base.atmospheric_pressure + v[at::PRESSURE] * PSI,
        spring_volume: v[at::SPRING_VOLUME] * 1e-3,
        // Without the tank its volume is not used; keep the model's domain.
        tank_volume: if tank { v[at::TANK_VOLUME] * 1e-3 } else { 1.0 },
        polytropic_index: v[at::POLYTROPIC],
        ..base
    };
    if p.initial_pressure < p.atmospheric_pressure {
        return Err(format!(
            "{} {}: the gas would be charged to {} Pa, below atmospheric pressure {} Pa",
            flag(at::PRESSURE),
            v[at::PRESSURE],
            p.initial_pressure,
            p.atmospheric_pressure
        ));
    }
    if !(1.0..=5.0 / 3.0).contains(&p.polytropic_index) {
        return Err(format!(
            "{} {}: the polytropic index must be in [1, 5/3]",
            flag(at::POLYTROPIC),
            v[at::POLYTROPIC]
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
        / (core::f64::consts::TAU * v[at::LOSS_PEAK] * specific_weight);
    Ok((p, tank))
}

/// Maps the input slice to the library's structures; errors name the flags.
pub fn point(v: &[f64]) -> Result<Point, String> {
    let case = if v[at::CASE] == 0.0 {
        Case::Acceleration
    } else {
        Case::Force
    };
    let kind = ControllerKind::ALL[v[at::CONTROLLER] as usize];
    let (pneumatic, tank) = pneumatic(v)?;
    let force_model = CurveFit::from_thesis_units(
        v[at::FIT_A],
        v[at::FIT_B],
        v[at::FIT_C],
        v[at::FIT_D],
        v[at::FIT_E],
    )
    .map_err(|e| e.to_string())?;
    let friction = Friction::new(
        v[at::FRICTION_VISCOUS],
        v[at::FRICTION_COULOMB],
        v[at::FRICTION_VELOCITY] * MM,
    )
    .map_err(|e| e.to_string())?;
    let amplifier = Amplifier::new(v[at::AMP_GAIN], v[at::IMAX], v[at::AMP_TAU] * 1e-3)
        .map_err(|e| e.to_string())?;
    let penalty = Penalty::new(v[at::KPE] / MM, v[at::XMAX] * MM).map_err(|e| e.to_string())?;
    let params = IsolatorParams {
        case,
        stacks: v[at::STACKS] as usize,
        stack_mass: v[at::STACK_MASS],
        load_mass: v[at::LOAD],
        external_force: v[at::EXTERNAL_FORCE],
        locked_gap: v[at::LOCKED_GAP] * MM,
        gravity: 9.80665,
        force_model,
        pneumatic,
        tank,
        friction,
        amplifier,
        penalty,
        sample_period: 1.0 / v[at::SAMPLE_RATE],
    };
    let gains = Gains {
        kp_a: v[at::KP_A],
        ki_a: v[at::KI_A],
        gamma: v[at::GAMMA],
        r1: v[at::R1],
        r2: v[at::R2],
        kp_f: v[at::KP_F],
        ki_f: v[at::KI_F],
        kd_f: v[at::KD_F],
        lambda: v[at::LAMBDA],
        r3: v[at::R3],
        r4: v[at::R4],
    };
    if v[at::BAND_HIGH] <= v[at::BAND_LOW] {
        return Err(format!(
            "{} {} must be above {} {}",
            flag(at::BAND_HIGH),
            v[at::BAND_HIGH],
            flag(at::BAND_LOW),
            v[at::BAND_LOW]
        ));
    }
    Ok(Point {
        params,
        kind,
        gains,
        random: v[at::EXCITATION] == 1.0,
        harmonic: (v[at::AMP] * MM, v[at::FREQ]),
        random_motion: (
            v[at::BAND_LOW],
            v[at::BAND_HIGH],
            v[at::COMPONENTS] as usize,
            v[at::RMS] * MM,
            v[at::SEED] as u64,
        ),
        random_times: (v[at::SETTLE_S], v[at::DURATION_S]),
        options: HarmonicRunOptions {
            settle_tolerance: v[at::SETTLE_TOL],
            max_settle_time: v[at::MAX_SETTLE],
            recorded_cycles: v[at::RECORDED] as usize,
            periodic_start: true,
        },
    })
}

/// The gain flags of a controller, for messages.
fn gain_flags(kind: ControllerKind, case: Case, v: &[f64]) -> String {
    let list: &[usize] = match (kind, case) {
        (ControllerKind::Pi, _) => &[at::KP_A, at::KI_A],
        (ControllerKind::Smc, Case::Acceleration) => &[at::GAMMA, at::R1, at::R2],
        (ControllerKind::Smc, Case::Force) => &[at::LAMBDA, at::R3, at::R4],
        (ControllerKind::Pid, _) | (ControllerKind::Fl, _) => &[at::KP_F, at::KI_F, at::KD_F],
        (ControllerKind::Off, _) => &[],
    };
    let mut text = format!("{} {}", flag(at::CONTROLLER), kind.name());
    for &i in list {
        text.push_str(&format!(" {} {}", flag(i), v[i]));
    }
    text.push_str(&format!(
        " {} {}",
        flag(at::SAMPLE_RATE),
        v[at::SAMPLE_RATE]
    ));
    text
}

/// Builds the isolator of a point; errors name the flags.
pub fn isolator(point: &Point, v: &[f64]) -> Result<Isolator, String> {
    Isolator::new(point.params).map_err(|e| match e {
        DynamicsError::NoEquilibrium(why) => format!(
            "{} {} {} {} {} {} (and the force law, pressure): no static equilibrium: {why}",
            flag(at::LOAD),
            v[at::LOAD],
            flag(at::STACK_MASS),
            v[at::STACK_MASS],
            flag(at::LOCKED_GAP),
            v[at::LOCKED_GAP]
        ),
        other => other.to_string(),
    })
}

/// Checks a point completely (isolator, controller for the case, gains' stability).
pub fn check_point(v: &[f64]) -> Result<(Point, Isolator), String> {
    let point = point(v)?;
    let iso = isolator(&point, v)?;
    let controller = iso.controller(point.kind, &point.gains).map_err(|e| {
        format!(
            "{} {} {} {}: {e}",
            flag(at::CASE),
            CASES[v[at::CASE] as usize],
            flag(at::CONTROLLER),
            point.kind.name()
        )
    })?;
    if let Some(c) = controller {
        check_controller(&iso, c.as_dyn())
            .map_err(|e| format!("{}: {e}", gain_flags(point.kind, point.params.case, v)))?;
    }
    Ok((point, iso))
}

/// The isolator model.
#[derive(Default)]
pub struct IsolatorModel;

impl Model for IsolatorModel {
    fn name(&self) -> &'static str {
        "isolator"
    }

    fn inputs(&self) -> &[Input] {
        INPUTS
    }

    fn outputs(&self) -> &[Output] {
        OUTPUTS
    }

    fn check(&self, v: &[f64]) -> Result<(), String> {
        check_point(v).map(|_| ())
    }

    /// A point is a time-domain simulation of about a millisecond.
    fn block_rows(&self, _: &[f64]) -> u64 {
        16
    }

    fn evaluate(&self, v: &[f64], out: &mut [f64]) -> Status {
        match evaluate(v, out) {
            Ok(status) => status,
            Err(message) => Status::Failed(message),
        }
    }
}

fn evaluate(v: &[f64], out: &mut [f64]) -> Result<Status, String> {
    let (point, iso) = check_point(v)?;
    let controller = iso
        .controller(point.kind, &point.gains)
        .map_err(|e| e.to_string())?;
    let dynamic = controller.as_ref().map(|c| c.as_dyn());
    out[9] = iso.static_gaps()[point.params.stacks - 2] / MM;
    out[10] = iso.static_force();
    if let Some(c) = dynamic {
        if c.smooth() {
            if let Ok(Some(s)) = check_controller(&iso, c) {
                out[11] = s.spectral_radius;
            }
        }
    }
    let mut status = Status::Ok;
    if point.random {
        let (low, high, n, rms, seed) = point.random_motion;
        let motion = RandomBase::new(low, high, n, rms, seed).map_err(|e| e.to_string())?;
        let (settle, duration) = point.random_times;
        let off = iso
            .random_response(None, &motion, settle, duration)
            .map_err(|e| e.to_string())?;
        let on = match dynamic {
            Some(c) => iso
                .random_response(Some(c), &motion, settle, duration)
                .map_err(|e| e.to_string())?,
            None => off,
        };
        out[0] = on.transmissibility;
        out[1] = off.transmissibility;
        out[3] = on.transmissibility;
        out[5] = on.current_rms;
        out[6] = on.current_peak;
        out[7] = on.relative_displacement_peak / MM;
        out[8] = on.min_gap / MM;
    } else {
        let (amp, freq) = point.harmonic;
        let motion = HarmonicBase::new(amp, freq).map_err(|e| e.to_string())?;
        let off = iso
            .harmonic_response(None, motion, &point.options)
            .map_err(|e| e.to_string())?;
        let on = match dynamic {
            Some(c) => iso
                .harmonic_response(Some(c), motion, &point.options)
                .map_err(|e| e.to_string())?,
            None => off,
        };
        out[0] = on.transmissibility;
        out[1] = off.transmissibility;
        out[3] = on.output_rms / (motion.acceleration_amplitude() / core::f64::consts::SQRT_2);
        if let Ok(t) = passive_transmissibility(&iso, motion.angular_frequency()) {
            out[4] = t;
        }
        out[5] = on.current_rms;
        out[6] = on.current_peak;
        out[7] = on.relative_displacement_peak / MM;
        out[8] = on.min_gap / MM;
        out[12] = on.settle_time;
        if !(on.settled && off.settled) {
            status = Status::Note("not_settled");
        }
    }
    out[2] = 100.0 * (1.0 - out[0] / out[1]);
    Ok(status)
}
