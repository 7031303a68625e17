//! The time-domain simulation: the sampled closed loop ([`Runner`]) advanced between samples by
//! classical RK4 with equal sub-steps, the coil current in closed form through the amplifier's
//! lag, the output's quadratures integrated as extra states, the controller updated at every
//! sample; and the time series it records ([`Isolator::time_series`]). See the
//! [module documentation](super) for the step-size rule.

use super::plant::{Isolator, PlantOutputs, MAX_STACKS};
use crate::controller::{Controller, Measurement, MAX_CONTROLLER_STATES};
use crate::error::{non_negative, positive, DynamicsError};
use crate::excitation::{BaseMotion, HarmonicBase};
use hevis_magnetics::thermal::copper_resistance;

/// The most RK4 steps one run may take (about 30 s of computing); a run asking for more is an
/// error rather than a hang.
pub const MAX_STEPS: f64 = 5e7;

/// Plant states: two per moving stack, the pneumatic state, the coil current.
const MAX_PLANT: usize = 2 * MAX_STACKS + 2;
/// Quadratures integrated beside the plant.
const QUADRATURES: usize = 6;
/// The coil's thermal states after the quadratures: winding and housing temperatures (C).
const THERMAL: usize = 2;
const MAX_STATE: usize = MAX_PLANT + QUADRATURES + THERMAL;
/// Quadrature slots after the plant's states.
pub(super) const Q_MEAN: usize = 0;
pub(super) const Q_COS: usize = 1;
pub(super) const Q_SIN: usize = 2;
pub(super) const Q_SQUARE: usize = 3;
pub(super) const Q_CURRENT_SQUARE: usize = 4;
pub(super) const Q_BASE_SQUARE: usize = 5;
/// Thermal slots after the plant's states.
const T_WINDING: usize = QUADRATURES;
const T_HOUSING: usize = QUADRATURES + 1;

/// One sample of a time series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesSample {
    /// Time (s).
    pub time: f64,
    /// Base displacement (m).
    pub base_displacement: f64,
    /// Base acceleration (m/s^2).
    pub base_acceleration: f64,
    /// The measurement at this sample.
    pub measurement: Measurement,
    /// Control signal `V` (V), penalty included.
    pub signal: f64,
    /// Commanded current (A).
    pub command: f64,
    /// Coil current (A).
    pub current: f64,
    /// The smallest gap (m).
    pub min_gap: f64,
    /// Winding temperature of a coil (C).
    pub coil_temperature: f64,
    /// Housing (and magnet) temperature of a stack (C).
    pub housing_temperature: f64,
    /// Resistance of a coil at its winding temperature (ohm).
    pub coil_resistance: f64,
}

/// The time-only inputs of one RK4 stage.
struct Stage {
    base: [f64; 3],
    current: f64,
    sin: f64,
    cos: f64,
}

/// The sampled closed loop, stepped by RK4 with quadratures.
pub(crate) struct Runner<'a> {
    iso: &'a Isolator,
    controller: Option<&'a dyn Controller>,
    motion: &'a dyn BaseMotion,
    harmonic: Option<HarmonicBase>,
    state: [f64; MAX_STATE],
    controller_state: [f64; MAX_CONTROLLER_STATES],
    len: usize,
    pub(super) time: f64,
    next_sample: u64,
    at_sample: bool,
    started: bool,
    h_nominal: f64,
    command: f64,
    signal: f64,
    pub(super) steps: u64,
    last_outputs: PlantOutputs,
    pub(super) peaks: Peaks,
    sample_time: f64,
    current_at_sample: f64,
    controller_start: f64,
}

impl<'a> Runner<'a> {
    pub(crate) fn new(
        iso: &'a Isolator,
        controller: Option<&'a dyn Controller>,
        motion: &'a dyn BaseMotion,
        harmonic: Option<HarmonicBase>,
        initial: &[f64],
        duration: f64,
    ) -> Result<Self, DynamicsError> {
        if let Some(c) = controller {
            iso.check_case(c)?;
            c.check()?;
            if c.state_len() > MAX_CONTROLLER_STATES {
                return Err(DynamicsError::BadCount {
                    name: "controller states",
                    requirement: "at most 8",
                    value: c.state_len(),
                });
            }
        }
        let mut state = [0.0; MAX_STATE];
        state[..iso.plant_len].copy_from_slice(&initial[..iso.plant_len]);
        let ambient = iso.thermal_network().ambient;
        state[iso.plant_len + T_WINDING] = ambient;
        state[iso.plant_len + T_HOUSING] = ambient;
        let mut substeps = iso.substeps(motion.highest_frequency());
        // The coil current enters the stages in closed form, but its step at each sample is a
        // transient of time constant tau_a that the force (and the output's quadratures)
        // follow: RK4 resolves it to 1e-5 of the response with h <= tau_a / 2 (1e-3 with
        // h = tau_a, measured against scipy's DOP853 at rtol 1e-10).
        let tau = iso.params.amplifier.time_constant();
        if controller.is_some() && tau > 0.0 {
            let by_current = (2.0 * iso.params.sample_period / tau).ceil() as usize;
            substeps = substeps.max(by_current);
        }
        let steps = duration / iso.params.sample_period * substeps as f64;
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(DynamicsError::Inconsistent(format!(
                "the run would take {steps:.3e} integrator steps ({duration} s of simulated time at {} samples/s, {substeps} steps a sample), above the budget of {MAX_STEPS:e}: lower the sample rate, the frequency or the simulated time",
                1.0 / iso.params.sample_period
            )));
        }
        Ok(Self {
            iso,
            controller,
            motion,
            harmonic,
            state,
            controller_state: [0.0; MAX_CONTROLLER_STATES],
            len: iso.plant_len + QUADRATURES + THERMAL,
            time: 0.0,
            next_sample: 0,
            at_sample: true,
            started: false,
            h_nominal: iso.params.sample_period / substeps as f64,
            command: 0.0,
            signal: 0.0,
            steps: 0,
            last_outputs: PlantOutputs::default(),
            peaks: Peaks::new(),
            sample_time: 0.0,
            current_at_sample: iso.current_index.map_or(0.0, |i| initial[i]),
            controller_start: 0.0,
        })
    }

    /// The coil current at `t` within the current sample: the held command reached through the
    /// current loop's first-order lag, in closed form.
    #[inline]
    fn current_at(&self, t: f64) -> f64 {
        match self.iso.current_index {
            Some(_) => {
                let tau = self.iso.params.amplifier.time_constant();
                self.command
                    + (self.current_at_sample - self.command)
                        * (-(t - self.sample_time) / tau).exp()
            }
            None => self.command,
        }
    }

    /// What a stage needs that depends on time only: the base motion, the coil current and the
    /// quadratures' weights. RK4's two middle stages share them.
    #[inline]
    fn stage(&self, t: f64) -> Stage {
        let base = self.motion.at(t);
        let (s, c) = match self.harmonic {
            // The weights are the base motion's own phase.
            Some(h) => (
                base[0] / h.amplitude(),
                base[1] / (h.amplitude() * h.angular_frequency()),
            ),
            None => (0.0, 0.0),
        };
        Stage {
            base,
            current: self.current_at(t),
            sin: s,
            cos: c,
        }
    }

    #[inline]
    fn derivative(&self, stage: &Stage, y: &[f64], dy: &mut [f64]) -> PlantOutputs {
        let np = self.iso.plant_len;
        let o = self.iso.evaluate_with_current(
            stage.base,
            &y[..np],
            stage.current,
            self.command,
            &mut dy[..np],
        );
        let out = self.iso.output(&o);
        dy[np + Q_MEAN] = out;
        dy[np + Q_COS] = out * stage.cos;
        dy[np + Q_SIN] = out * stage.sin;
        dy[np + Q_SQUARE] = out * out;
        dy[np + Q_CURRENT_SQUARE] = o.current * o.current;
        dy[np + Q_BASE_SQUARE] = stage.base[2] * stage.base[2];
        let (tw, th) = (y[np + T_WINDING], y[np + T_HOUSING]);
        let loss = o.current * o.current * copper_resistance(self.iso.coil_resistance(), tw);
        let (dw, dh) = self.iso.thermal_network().rates(tw, th, loss);
        dy[np + T_WINDING] = dw;
        dy[np + T_HOUSING] = dh;
        o
    }

    fn rk4(&mut self, h: f64) {
        let n = self.len;
        let t = self.time;
        let y0 = self.state;
        let mut k1 = [0.0; MAX_STATE];
        let mut k2 = [0.0; MAX_STATE];
        let mut k3 = [0.0; MAX_STATE];
        let mut k4 = [0.0; MAX_STATE];
        let mut y = [0.0; MAX_STATE];
        let start = self.stage(t);
        let middle = self.stage(t + 0.5 * h);
        let end = self.stage(t + h);
        self.derivative(&start, &y0[..n], &mut k1[..n]);
        for i in 0..n {
            y[i] = y0[i] + 0.5 * h * k1[i];
        }
        self.derivative(&middle, &y[..n], &mut k2[..n]);
        for i in 0..n {
            y[i] = y0[i] + 0.5 * h * k2[i];
        }
        self.derivative(&middle, &y[..n], &mut k3[..n]);
        for i in 0..n {
            y[i] = y0[i] + h * k3[i];
        }
        self.derivative(&end, &y[..n], &mut k4[..n]);
        for i in 0..n {
            self.state[i] = y0[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        if let Some(i) = self.iso.current_index {
            self.state[i] = end.current;
        }
        self.steps += 1;
    }

    /// The control update at a sample time.
    fn sample(&mut self) -> Result<(), DynamicsError> {
        let base = self.motion.at(self.time);
        let np = self.iso.plant_len;
        let mut scratch = [0.0; MAX_PLANT];
        let o = self
            .iso
            .evaluate(base, &self.state[..np], self.command, &mut scratch[..np]);
        let collided = o.min_gap.is_nan() || o.min_gap <= 0.0;
        if collided || !self.state[..self.len].iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::Diverged(format!(
                "the stacks collided or the state diverged at t = {} s (smallest gap {} mm)",
                self.time,
                o.min_gap * 1e3
            )));
        }
        let m = self.iso.measurement(self.time, base, &o);
        let p = &self.iso.params;
        let active = self
            .controller
            .filter(|_| self.time >= self.controller_start);
        if let Some(c) = active {
            let k = c.state_len();
            if !self.started {
                c.start(&mut self.controller_state[..k], &m);
                self.started = true;
            }
            let v = c.control(&mut self.controller_state[..k], &m, p.sample_period)
                + p.penalty.signal(m.relative_displacement);
            self.signal = v;
            self.command = p.amplifier.command(v);
        }
        self.sample_time = self.time;
        self.current_at_sample = o.current;
        self.last_outputs = o;
        self.peaks.observe(&o);
        Ok(())
    }

    /// Advances to `t_end` (>= now), updating the controller at every sample time.
    pub(crate) fn advance_to(&mut self, t_end: f64) -> Result<(), DynamicsError> {
        let ts = self.iso.params.sample_period;
        while self.time < t_end {
            if self.at_sample {
                self.sample()?;
                self.at_sample = false;
                self.next_sample += 1;
            }
            let t_sample = self.next_sample as f64 * ts;
            let stop = t_sample.min(t_end);
            let span = stop - self.time;
            if span > 0.0 {
                let steps = ((span / self.h_nominal) * (1.0 - 1e-12)).ceil().max(1.0);
                let h = span / steps;
                for _ in 0..steps as usize {
                    self.rk4(h);
                    self.time += h;
                }
            }
            self.time = stop;
            if stop == t_sample {
                self.at_sample = true;
            }
        }
        Ok(())
    }

    /// The winding and housing temperatures now (C).
    pub(super) fn temperatures(&self) -> (f64, f64) {
        let np = self.iso.plant_len;
        (self.state[np + T_WINDING], self.state[np + T_HOUSING])
    }

    pub(super) fn quadratures(&self) -> [f64; QUADRATURES] {
        let np = self.iso.plant_len;
        let mut q = [0.0; QUADRATURES];
        q.copy_from_slice(&self.state[np..np + QUADRATURES]);
        q
    }
}

/// Peaks tracked at the samples of a recording window.
#[derive(Debug, Clone, Copy)]
pub(super) struct Peaks {
    pub(super) current: f64,
    pub(super) displacement: f64,
    pub(super) gap: f64,
}

impl Peaks {
    pub(super) fn new() -> Self {
        Self {
            current: 0.0,
            displacement: 0.0,
            gap: f64::INFINITY,
        }
    }
    fn observe(&mut self, o: &PlantOutputs) {
        self.current = self.current.max(o.current.abs());
        self.displacement = self.displacement.max(o.relative_displacement.abs());
        self.gap = self.gap.min(o.min_gap);
    }
}

impl Isolator {
    /// The time series of a run from `initial` (plant state; `None` = rest) over `duration`,
    /// one sample every `every` controller samples.
    pub fn time_series(
        &self,
        controller: Option<&dyn Controller>,
        motion: &dyn BaseMotion,
        initial: Option<&[f64]>,
        duration: f64,
        every: usize,
    ) -> Result<Vec<SeriesSample>, DynamicsError> {
        self.time_series_switched(controller, motion, initial, duration, every, 0.0)
    }

    /// [`Isolator::time_series`] with the controller switched on at `controller_start` (s),
    /// the isolator passive before (as in thesis figures 6.6a and 6.9a).
    pub fn time_series_switched(
        &self,
        controller: Option<&dyn Controller>,
        motion: &dyn BaseMotion,
        initial: Option<&[f64]>,
        duration: f64,
        every: usize,
        controller_start: f64,
    ) -> Result<Vec<SeriesSample>, DynamicsError> {
        positive("duration", duration)?;
        non_negative("controller start", controller_start)?;
        let every = every.max(1);
        let rest = vec![0.0; self.plant_len];
        let initial = initial.unwrap_or(&rest);
        if initial.len() != self.plant_len {
            return Err(DynamicsError::Inconsistent(format!(
                "initial state has {} values, the plant has {} states",
                initial.len(),
                self.plant_len
            )));
        }
        let mut runner = Runner::new(self, controller, motion, None, initial, duration)?;
        runner.controller_start = controller_start;
        let ts = self.params.sample_period;
        let samples = (duration / ts).floor() as u64;
        let mut out = Vec::with_capacity((samples / every as u64 + 1) as usize);
        for k in 0..=samples {
            let t = k as f64 * ts;
            runner.advance_to(t)?;
            if runner.at_sample {
                runner.sample()?;
                runner.at_sample = false;
                runner.next_sample += 1;
            }
            if k % every as u64 == 0 {
                let base = motion.at(t);
                let o = runner.last_outputs;
                let (coil_temperature, housing_temperature) = runner.temperatures();
                out.push(SeriesSample {
                    time: t,
                    base_displacement: base[0],
                    base_acceleration: base[2],
                    measurement: self.measurement(t, base, &o),
                    signal: runner.signal,
                    command: runner.command,
                    current: o.current,
                    min_gap: o.min_gap,
                    coil_temperature,
                    housing_temperature,
                    coil_resistance: copper_resistance(self.coil_resistance(), coil_temperature),
                });
            }
        }
        Ok(out)
    }
}
