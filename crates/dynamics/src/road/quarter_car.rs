//! The hybrid quarter car on a road profile in the time domain (thesis eqs 4.1-4.2, with the
//! hydraulic element either linear or the twin-tube model of `hevis-hydraulics`), its load
//! resistance under a [`LoadController`], and an energy ledger integrated alongside.
//!
//! # Model (deviations from static equilibrium)
//! States `u = [x_s - x_u, v_s, x_u - y, v_u, I, r, p_B, p_C, p_D, p_E]` (the last five optional):
//! ```text
//! m_s dv_s/dt = -k_s (x_s - x_u) + F_d
//! m_u dv_u/dt =  k_s (x_s - x_u) - F_d - k_t (x_u - y)
//! L_c dI/dt   = -k_v (v_s - v_u) - (R_c + R_l) I            (eq 4.1 with f_e = k_v I)
//! F_d = F_h + k_v I + F_r
//! ```
//! `F_h = -c_s (v_s - v_u)` (linear, the model of `sweep suspension`) or the twin-tube force less
//! its value at rest (the gas force at rest is carried by the spring's preload) with its four
//! chamber pressures as states; `F_r` the friction of [`crate::friction`]. `R_l` is the
//! controller's clipped request, held over a step, or with a converter lag `tau_c > 0` the state
//! `r`, `dr/dt = (R_req - r) / tau_c`.
//!
//! # Integrator: implicit midpoint on the road's nodes
//! The ground velocity is constant over each road segment (see [`super::profile`]), so every
//! step ends on a node (`h = dx / (V n_sub)`). Each step solves
//! `u1 = u0 + h f((u0 + u1) / 2)` by Newton's method from `u1 = u0` (finite-difference Jacobian,
//! kept across steps and refreshed when the iteration contracts by less than 0.3; converged when
//! the estimated error left is below 1e-12 of each state's scale); a step whose iteration fails
//! (a twin-tube valve's kink can make it cycle) is halved, up to [`MAX_HALVINGS`] times. The implicit midpoint rule is A-stable, which the stiff parts need (the
//! electrical pole `(R_c + R_max) / L_c` near an open circuit, the twin-tube chambers at
//! 1e5-1e6 1/s), and it conserves quadratic invariants exactly: with the stored energy
//! `E = m_s v_s^2/2 + m_u v_u^2/2 + k_s (x_s - x_u)^2/2 + k_t (x_u - y)^2/2 + L_c I^2/2`,
//! `E(u1) - E(u0) = h grad E(u_mid) . f(u_mid)` identically. The ledger books the powers at the
//! midpoint, so the balance
//! ```text
//! W_road = E_hydraulic + E_friction + E_coil + E_load + (E(T) - E(0))
//! W_road = int -k_t (x_u - y) dy/dt dt,  E_hydraulic = int -F_h v dt,  E_friction = int -F_r v dt,
//! E_coil = int R_c I^2 dt,  E_load = int R_l I^2 dt
//! ```
//! closes to the Newton tolerance (1e-12 relative), for any controller. With the twin-tube model
//! `E_hydraulic` is the work the damper absorbs: its dissipation plus the (small, bounded) energy
//! stored in the compressed oil and gas.

use hevis_hydraulics::TwinTubeDamper;
use hevis_suspension::QuarterCar;
use nalgebra::{SMatrix, SVector};

use super::control::{LoadController, LoadLimits, LoadMeasurement};
use super::filters::Weighting;
use super::profile::Profile;
use crate::error::{non_negative, positive, DynamicsError};
use crate::friction::Friction;

const N: usize = 10;
type Vector = SVector<f64, N>;
type Matrix = SMatrix<f64, N, N>;

const ZS: usize = 0;
const VS: usize = 1;
const ZT: usize = 2;
const VU: usize = 3;
const CUR: usize = 4;
const RL: usize = 5;
const P0: usize = 6;

/// The hydraulic element.
#[derive(Debug, Clone, PartialEq)]
pub enum Hydraulic {
    /// `F_h = -c_s v` with the car's `c_s`.
    Linear,
    /// The twin-tube damper, its rest force removed.
    TwinTube(Box<TwinTubeDamper>),
}

/// The car, its damper and its converter.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadCar {
    /// Masses, springs, `c_s`, `R_c`, `k_v`, `alpha = L_c / R_c` (its `load_ratio` is unused).
    pub car: QuarterCar,
    /// The hydraulic element.
    pub hydraulic: Hydraulic,
    /// Seal friction.
    pub friction: Friction,
    /// `k_v`, `R_c` and the converter's range `[R_min, R_max]`.
    pub limits: LoadLimits,
    /// Converter lag `tau_c` (s); 0 sets `R_l` at once.
    pub converter_lag: f64,
}

/// Run options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Vehicle speed (m/s).
    pub speed: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Leading time left out of the statistics (s).
    pub settle: f64,
    /// Integration steps per road segment.
    pub substeps: usize,
    /// Keep every `record_every`-th step's sample (0: none).
    pub record_every: usize,
}

/// One recorded sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time (s).
    pub time: f64,
    /// Road height under the tyre (m).
    pub road_height: f64,
    /// Body acceleration (m/s^2).
    pub body_acceleration: f64,
    /// Dynamic-to-static tyre load ratio `k_t (x_u - y) / ((m_s + m_u) g)`.
    pub tyre_load_ratio: f64,
    /// Suspension travel `x_s - x_u` (m).
    pub travel: f64,
    /// Load resistance in force (ohm).
    pub load_resistance: f64,
    /// Coil current (A).
    pub current: f64,
    /// Power into the load `R_l I^2` (W).
    pub power: f64,
}

/// The energy ledger (J), over the whole run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ledger {
    /// Work the road does on the tyre.
    pub road_work: f64,
    /// Absorbed by the hydraulic element.
    pub hydraulic: f64,
    /// Dissipated by friction.
    pub friction: f64,
    /// Dissipated in the coil.
    pub coil: f64,
    /// Delivered to the load (harvested).
    pub load: f64,
    /// Stored energy at the end less at the start.
    pub stored_change: f64,
}

impl Ledger {
    /// `(W_road - sum) / |W_road|`.
    pub fn relative_imbalance(&self) -> f64 {
        let out = self.hydraulic + self.friction + self.coil + self.load + self.stored_change;
        (self.road_work - out) / self.road_work.abs().max(f64::MIN_POSITIVE)
    }
}

/// Statistics over the record (after the settling time).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RoadResult {
    /// RMS of the eq 4.10-weighted body acceleration (m/s^2), `sweep suspension`'s f1.
    pub ride_comfort: f64,
    /// RMS dynamic-to-static tyre load ratio, `sweep suspension`'s f2.
    pub road_holding: f64,
    /// Mean power into the load (W).
    pub power: f64,
    /// RMS of the ISO 2631-1 `W_k`-weighted body acceleration (m/s^2).
    pub wk_rms: f64,
    /// Vibration dose value of the `W_k`-weighted acceleration (m/s^1.75).
    pub vdv: f64,
    /// RMS unweighted body acceleration (m/s^2).
    pub body_acceleration_rms: f64,
    /// RMS suspension travel (m).
    pub travel_rms: f64,
    /// Largest `|travel|` (m).
    pub travel_peak: f64,
    /// Largest `|I|` (A).
    pub current_peak: f64,
    /// Mean load resistance in force (ohm).
    pub load_resistance_mean: f64,
    /// Share of the steps with the request clipped to a limit (or at one).
    pub time_at_limit: f64,
    /// The ledger of the whole run.
    pub ledger: Ledger,
    /// Batch-means standard error of `ride_comfort` over 10 batches (m/s^2).
    pub ride_comfort_stderr: f64,
    /// Batch-means standard error of `road_holding` over 10 batches.
    pub road_holding_stderr: f64,
    /// Integration steps taken.
    pub steps: usize,
    /// Recorded samples.
    pub samples: Vec<Sample>,
}

struct System<'a> {
    rc: &'a RoadCar,
    rest_force: f64,
    inductance: f64,
    lag: bool,
    twin: Option<&'a TwinTubeDamper>,
}

impl System<'_> {
    fn hydraulic_force(&self, u: &Vector) -> f64 {
        match self.twin {
            Some(t) => t.force(&u.as_slice()[P0..P0 + 4]) - self.rest_force,
            None => -self.rc.car.hydraulic_damping * (u[VS] - u[VU]),
        }
    }

    /// `du/dt` at `u` for the ground velocity `vy` and the held load `r_held`.
    fn rates(&self, u: &Vector, vy: f64, r_cmd: f64) -> Vector {
        let c = &self.rc.car;
        let v = u[VS] - u[VU];
        let r = if self.lag { u[RL] } else { r_cmd };
        let f_d = self.hydraulic_force(u) + c.machine_constant * u[CUR] + self.rc.friction.force(v);
        let mut d = Vector::zeros();
        d[ZS] = v;
        d[VS] = (-c.spring_stiffness * u[ZS] + f_d) / c.sprung_mass;
        d[ZT] = u[VU] - vy;
        d[VU] = (c.spring_stiffness * u[ZS] - f_d - c.tyre_stiffness * u[ZT]) / c.unsprung_mass;
        d[CUR] = (-c.machine_constant * v - (c.coil_resistance + r) * u[CUR]) / self.inductance;
        if self.lag {
            d[RL] = (r_cmd - u[RL]) / self.rc.converter_lag;
        }
        if let Some(t) = self.twin {
            let mut rates = [0.0; 4];
            t.pressure_rates(u[ZS], v, &u.as_slice()[P0..P0 + 4], &mut rates);
            for k in 0..4 {
                d[P0 + k] = rates[k];
            }
        }
        d
    }

    fn stored(&self, u: &Vector) -> f64 {
        let c = &self.rc.car;
        0.5 * (c.sprung_mass * u[VS] * u[VS]
            + c.unsprung_mass * u[VU] * u[VU]
            + c.spring_stiffness * u[ZS] * u[ZS]
            + c.tyre_stiffness * u[ZT] * u[ZT]
            + self.inductance * u[CUR] * u[CUR])
    }
}

/// Halvings of a step whose Newton iteration fails before the run gives up.
pub const MAX_HALVINGS: usize = 12;

struct Newton {
    jac: Matrix,
    fresh: bool,
    /// The held load the Jacobian was taken at (its current row depends on it).
    load: f64,
    active: [bool; N],
    scale: Vector,
}

impl Newton {
    /// `J = df/du` at `mid` by forward differences over the active states.
    fn refresh(&mut self, sys: &System, mid: &Vector, f: &Vector, vy: f64, r_cmd: f64) {
        self.jac = Matrix::zeros();
        for j in 0..N {
            if !self.active[j] {
                continue;
            }
            let dj = 1e-7 * (mid[j].abs() + self.scale[j]);
            let mut p = *mid;
            p[j] += dj;
            let fp = sys.rates(&p, vy, r_cmd);
            self.jac.set_column(j, &((fp - f) / dj));
        }
        self.fresh = true;
    }

    /// Solves `u1 = u0 + h f((u0 + u1) / 2)`; `None` if the iteration does not converge.
    fn solve(&mut self, sys: &System, u0: &Vector, h: f64, vy: f64, r_cmd: f64) -> Option<Vector> {
        if r_cmd != self.load {
            self.fresh = false;
            self.load = r_cmd;
        }
        // The stiff pressure modes make an explicit predictor overshoot: start from u0.
        let mut u1 = *u0;
        let mut last = f64::INFINITY;
        let mut damped = false;
        for _ in 0..12 {
            let mid = (u0 + u1) * 0.5;
            let f = sys.rates(&mid, vy, r_cmd);
            let g = u1 - u0 - f * h;
            if !self.fresh {
                self.refresh(sys, &mid, &f, vy, r_cmd);
            }
            let mut delta = (Matrix::identity() - self.jac * (0.5 * h)).lu().solve(&g)?;
            if damped {
                // Across a valve's kink the full step can cycle: halve it.
                delta *= 0.5;
            }
            u1 -= delta;
            let norm = (0..N)
                .filter(|&j| self.active[j])
                .map(|j| (delta[j] / (u1[j].abs() + self.scale[j])).abs())
                .fold(0.0, f64::max);
            if !norm.is_finite() {
                return None;
            }
            // Converged when the update, or the error left by a contracting iteration
            // (rate / (1 - rate) times the update), is below 1e-12 of the state's scale; or
            // stalled at roundoff below 1e-10.
            // The first update has no rate yet (taken as 1: no credit).
            let rate = if last.is_finite() { norm / last } else { 1.0 };
            if norm < 1e-12
                || (rate < 0.9 && norm * rate / (1.0 - rate) < 1e-12)
                || (norm < 1e-10 && rate >= 1.0 && last.is_finite())
            {
                return Some(u1);
            }
            if rate > 0.3 {
                self.fresh = false;
            }
            damped = rate > 0.9;
            last = norm;
        }
        self.fresh = false;
        None
    }
}

/// One step of `h`, halved recursively where Newton fails; books the ledger at each midpoint.
#[allow(clippy::too_many_arguments)]
fn advance(
    sys: &System,
    newton: &mut Newton,
    u0: &Vector,
    h: f64,
    vy: f64,
    r_cmd: f64,
    depth: usize,
    ledger: &mut Ledger,
) -> Option<Vector> {
    match newton.solve(sys, u0, h, vy, r_cmd) {
        Some(u1) => {
            let car = &sys.rc.car;
            let mid = (u0 + u1) * 0.5;
            let v = mid[VS] - mid[VU];
            let r = if sys.lag { mid[RL] } else { r_cmd };
            let i2 = mid[CUR] * mid[CUR];
            ledger.road_work += h * (-car.tyre_stiffness * mid[ZT] * vy);
            ledger.hydraulic += h * (-sys.hydraulic_force(&mid) * v);
            ledger.friction += h * (-sys.rc.friction.force(v) * v);
            ledger.coil += h * car.coil_resistance * i2;
            ledger.load += h * r * i2;
            Some(u1)
        }
        None if depth < MAX_HALVINGS => {
            let half = advance(sys, newton, u0, 0.5 * h, vy, r_cmd, depth + 1, ledger)?;
            advance(sys, newton, &half, 0.5 * h, vy, r_cmd, depth + 1, ledger)
        }
        None => None,
    }
}

fn not_finite(what: &str, t: f64) -> DynamicsError {
    DynamicsError::Diverged(format!("{what} at t = {t} s"))
}

/// Simulates `rc` over `profile` under `controller` (see the module documentation).
pub fn simulate(
    rc: &RoadCar,
    profile: &Profile,
    controller: &dyn LoadController,
    options: &RunOptions,
) -> Result<RoadResult, DynamicsError> {
    rc.car
        .validate()
        .map_err(|e| DynamicsError::Inconsistent(e.to_string()))?;
    controller.check()?;
    positive("speed", options.speed)?;
    positive("duration", options.duration)?;
    non_negative("settle time", options.settle)?;
    non_negative("converter lag", rc.converter_lag)?;
    if options.settle >= options.duration {
        return Err(DynamicsError::Inconsistent(format!(
            "settle time {} s must be below the duration {} s",
            options.settle, options.duration
        )));
    }
    if options.substeps == 0 {
        return Err(DynamicsError::BadCount {
            name: "substeps",
            requirement: "at least 1",
            value: 0,
        });
    }
    let segment_time = profile.step() / options.speed;
    let segments = (options.duration / segment_time).round() as usize;
    if segments > profile.segments() {
        return Err(DynamicsError::Inconsistent(format!(
            "the road is {} m long but {} s at {} m/s needs {} m",
            profile.length(),
            options.duration,
            options.speed,
            options.duration * options.speed
        )));
    }
    let twin = match &rc.hydraulic {
        Hydraulic::TwinTube(t) => Some(t.as_ref()),
        Hydraulic::Linear => None,
    };
    let sys = System {
        rc,
        rest_force: twin.map_or(0.0, |t| t.force(&t.rest_state())),
        inductance: rc.car.coil_inductance(),
        lag: rc.converter_lag > 0.0,
        twin,
    };
    let car = &rc.car;
    let limits = &rc.limits;
    let h = segment_time / options.substeps as f64;
    let steps = segments * options.substeps;
    let settle_steps = ((options.settle / h).round() as usize).min(steps.saturating_sub(1));

    // Scales for the Newton test and the difference increments.
    let mut scale = Vector::from_element(1.0);
    scale[ZS] = 1e-2;
    scale[VS] = 1e-1;
    scale[ZT] = 1e-3;
    scale[VU] = 1e-1;
    scale[CUR] = 1.0;
    scale[RL] = limits.max.max(1.0);
    let mut u = Vector::zeros();
    let mut active = [true; N];
    active[RL] = sys.lag;
    if let Some(t) = twin {
        let rest = t.rest_state();
        for k in 0..4 {
            u[P0 + k] = rest[k];
            scale[P0 + k] = t.params().gas_pressure;
        }
    } else {
        for flag in active.iter_mut().skip(P0) {
            *flag = false;
        }
    }
    let r0 = limits.clip(controller.request(
        &mut vec![0.0; controller.state_len()],
        &LoadMeasurement::default(),
        limits,
        h,
    ));
    if sys.lag {
        u[RL] = r0;
    }
    let mut cstate = vec![0.0; controller.state_len()];
    let mut ride = Weighting::thesis(h);
    let mut wk = Weighting::wk(h);
    let static_load = car.static_tyre_load();
    let stored0 = sys.stored(&u);
    let mut ledger = Ledger::default();
    let mut out = RoadResult::default();
    let mut accel = 0.0;
    let (mut s_ride, mut s_hold, mut s_wk, mut s_wk4, mut s_acc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut s_travel, mut s_rl, mut at_limit) = (0.0, 0.0, 0usize);
    let batches = 10usize;
    let mut batch = vec![(0.0f64, 0.0f64, 0usize); batches];
    let recorded = steps - settle_steps;
    let load_at_settle_start = std::cell::Cell::new(0.0);
    let mut newton = Newton {
        jac: Matrix::zeros(),
        fresh: false,
        load: f64::NAN,
        active,
        scale,
    };

    for n in 0..steps {
        let t = n as f64 * h;
        let seg = n / options.substeps;
        let vy = options.speed * profile.slope(seg);
        let m = LoadMeasurement {
            time: t,
            body_velocity: u[VS],
            wheel_velocity: u[VU],
            body_acceleration: accel,
            travel: u[ZS],
            current: u[CUR],
        };
        let req = controller.request(&mut cstate, &m, limits, h);
        let r_cmd = limits.clip(req);
        if !(r_cmd.is_finite()) {
            return Err(not_finite("load request", t));
        }
        let clipped = req <= limits.min || req >= limits.max;

        let u1 = advance(&sys, &mut newton, &u, h, vy, r_cmd, 0, &mut ledger)
            .ok_or_else(|| {
                DynamicsError::Diverged(format!(
                    "Newton's iteration did not converge at t = {t} s even on steps of h / 2^{MAX_HALVINGS} (try more --substeps)"
                ))
            })?;
        if twin.is_some() && (P0..P0 + 4).any(|k| u1[k].is_nan() || u1[k] <= 0.0) {
            return Err(DynamicsError::Diverged(format!(
                "a twin-tube chamber cavitated (pressure <= 0) at t = {t} s"
            )));
        }
        u = u1;

        // Outputs at the step end.
        let v1 = u[VS] - u[VU];
        let f_d = sys.hydraulic_force(&u) + car.machine_constant * u[CUR] + rc.friction.force(v1);
        accel = (-car.spring_stiffness * u[ZS] + f_d) / car.sprung_mass;
        let a_ride = ride.step(accel);
        let a_wk = wk.step(accel);
        let r_now = if sys.lag { u[RL] } else { r_cmd };
        let tyre = car.tyre_stiffness * u[ZT] / static_load;
        if n + 1 == settle_steps {
            load_at_settle_start.set(ledger.load);
        }
        if n >= settle_steps {
            s_ride += a_ride * a_ride;
            s_hold += tyre * tyre;
            s_wk += a_wk * a_wk;
            s_wk4 += a_wk.powi(4);
            s_acc += accel * accel;
            s_travel += u[ZS] * u[ZS];
            s_rl += r_now;
            if clipped {
                at_limit += 1;
            }
            out.travel_peak = out.travel_peak.max(u[ZS].abs());
            out.current_peak = out.current_peak.max(u[CUR].abs());
            let b = ((n - settle_steps) * batches / recorded).min(batches - 1);
            batch[b].0 += a_ride * a_ride;
            batch[b].1 += tyre * tyre;
            batch[b].2 += 1;
        }
        if options.record_every > 0 && (n + 1) % options.record_every == 0 {
            let frac = (n + 1 - seg * options.substeps) as f64 / options.substeps as f64;
            let hs = profile.heights();
            out.samples.push(Sample {
                time: (n + 1) as f64 * h,
                road_height: hs[seg] + frac * (hs[seg + 1] - hs[seg]),
                body_acceleration: accel,
                tyre_load_ratio: tyre,
                travel: u[ZS],
                load_resistance: r_now,
                current: u[CUR],
                power: r_now * u[CUR] * u[CUR],
            });
        }
    }
    ledger.stored_change = sys.stored(&u) - stored0;
    let count = recorded as f64;
    let window = count * h;
    out.ride_comfort = (s_ride / count).sqrt();
    out.road_holding = (s_hold / count).sqrt();
    out.wk_rms = (s_wk / count).sqrt();
    out.vdv = (s_wk4 * h).powf(0.25);
    out.body_acceleration_rms = (s_acc / count).sqrt();
    out.travel_rms = (s_travel / count).sqrt();
    out.load_resistance_mean = s_rl / count;
    out.time_at_limit = at_limit as f64 / count;
    out.power = (ledger.load - load_at_settle_start.get()) / window;
    out.ledger = ledger;
    out.steps = steps;
    let stderr = |pick: fn(&(f64, f64, usize)) -> f64, whole: f64| {
        let rms: Vec<f64> = batch
            .iter()
            .filter(|b| b.2 > 0)
            .map(|b| (pick(b) / b.2 as f64).sqrt())
            .collect();
        let k = rms.len() as f64;
        if k < 2.0 {
            return 0.0;
        }
        let var = rms.iter().map(|x| (x - whole).powi(2)).sum::<f64>() / (k - 1.0);
        (var / k).sqrt()
    };
    out.ride_comfort_stderr = stderr(|b| b.0, out.ride_comfort);
    out.road_holding_stderr = stderr(|b| b.1, out.road_holding);
    let finite = [
        out.ride_comfort,
        out.road_holding,
        out.power,
        out.wk_rms,
        out.vdv,
        out.travel_rms,
        out.current_peak,
    ];
    if finite.iter().any(|x| !x.is_finite()) {
        return Err(not_finite("non-finite statistics", options.duration));
    }
    Ok(out)
}
