//! The default twin-tube damper at 10 Hz, 4 mm, 4 cycles, integrated by diffsol's TR-BDF2,
//! ESDIRK34 and BDF and by the hand-written TR-BDF2 (hand_ode.rs, the integrator hevis-hydraulics
//! had before it moved to diffsol), side by side in one run.

use std::f64::consts::PI;
use std::time::Instant;

use diffsol::{NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason};
use hevis_hydraulics::harmonic::HarmonicOptions;
mod hand_ode;
use hand_ode::{Integrator, OdeSystem, Tolerances, TrBdf2};
use nalgebra::SVector;

/// The damper's four pressures alone, driven by the stroke: the same problem diffsol gets.
struct Pressures<'a> {
    damper: &'a TwinTubeDamper,
    w: f64,
    scale: f64,
}

impl OdeSystem<4> for Pressures<'_> {
    fn rhs(&self, t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let x = AMPLITUDE * (self.w * t).sin();
        let v = AMPLITUDE * self.w * (self.w * t).cos();
        let mut out = SVector::<f64, 4>::zeros();
        self.damper
            .pressure_rates(x, v, y.as_slice(), out.as_mut_slice());
        out
    }
    fn typical_magnitude(&self) -> SVector<f64, 4> {
        SVector::from_element(self.scale)
    }
}
use hevis_hydraulics::{Harmonic, TwinTubeDamper, TwinTubeParams};

const FREQUENCY: f64 = 10.0;
const AMPLITUDE: f64 = 4e-3;
const CYCLES: f64 = 4.0;

fn main() {
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).unwrap();
    let w = 2.0 * PI * FREQUENCY;
    let t_end = CYCLES / FREQUENCY;
    let period = 1.0 / FREQUENCY;
    let p_gas = damper.params().gas_pressure;

    for rtol in [1e-6, 1e-8] {
        // hevis reference and timing
        let options = HarmonicOptions {
            relative_tolerance: rtol,
            settle_cycles: 3,
            ..Default::default()
        };
        let ex = Harmonic::new(AMPLITUDE, FREQUENCY).unwrap();
        let start = Instant::now();
        let reps = 20;
        let mut hevis_c = 0.0;
        let mut steps = 0;
        for _ in 0..reps {
            let r = damper.simulate_harmonic(ex, &options).unwrap();
            hevis_c = r.equivalent_damping();
            steps = r.stats.steps;
        }
        let hevis_time = start.elapsed().as_secs_f64() / reps as f64;
        println!(
            "rtol {rtol:e}: hevis-hydraulics simulate_harmonic (diffsol BDF, 7 states with quadratures, 800 samples): c_eq {hevis_c:.6} steps {steps} time {:.3} ms",
            hevis_time * 1e3
        );
        let system = Pressures {
            damper: &damper,
            w,
            scale: p_gas,
        };
        let solver = TrBdf2 {
            tolerances: Tolerances {
                relative: rtol,
                absolute: SVector::from_element(rtol * p_gas),
                max_step: f64::INFINITY,
                max_steps: 10_000_000,
            },
        };
        // correctness: the hand-written TR-BDF2's loop energy over the last cycle (4000 samples)
        let n_out = 4000;
        let times: Vec<f64> = (0..=n_out)
            .map(|j| t_end - period + period * j as f64 / n_out as f64)
            .collect();
        let mut energy = 0.0;
        let mut prev: Option<(f64, f64)> = None;
        solver
            .integrate(
                &system,
                0.0,
                SVector::from_element(p_gas),
                t_end,
                None,
                &times,
                |_, t, y| {
                    let x = AMPLITUDE * (w * t).sin();
                    let f = damper.force(y.as_slice());
                    if let Some((x0, f0)) = prev {
                        energy -= 0.5 * (f + f0) * (x - x0);
                    }
                    prev = Some((x, f));
                },
            )
            .unwrap();
        let hand_c = energy / (PI * w * AMPLITUDE * AMPLITUDE);
        let start = Instant::now();
        let mut bare_steps = 0;
        for _ in 0..reps {
            let end = solver
                .integrate(
                    &system,
                    0.0,
                    SVector::from_element(p_gas),
                    t_end,
                    None,
                    &[],
                    |_, _, _| {},
                )
                .unwrap();
            bare_steps = end.stats.steps;
        }
        let bare_time = start.elapsed().as_secs_f64() / reps as f64;
        println!(
            "rtol {rtol:e}: hand-written tr-bdf2 (4 states, no output): c_eq {hand_c:.6} steps {bare_steps} time {:.3} ms",
            bare_time * 1e3
        );
        for method in ["tr_bdf2", "esdirk34", "bdf"] {
            let d = &damper;
            let rhs = move |y: &[f64], _p: &[f64], t: f64, out: &mut [f64]| {
                let x = AMPLITUDE * (w * t).sin();
                let v = AMPLITUDE * w * (w * t).cos();
                d.pressure_rates(x, v, y, out);
            };
            let jac = move |y: &[f64], _p: &[f64], t: f64, dir: &[f64], out: &mut [f64]| {
                // forward-difference Jacobian-vector product
                let x = AMPLITUDE * (w * t).sin();
                let v = AMPLITUDE * w * (w * t).cos();
                let norm = dir.iter().map(|a| a * a).sum::<f64>().sqrt();
                if norm == 0.0 {
                    out.fill(0.0);
                    return;
                }
                let eps = f64::EPSILON.sqrt() * p_gas / norm;
                let mut y1 = [0.0; 4];
                for i in 0..4 {
                    y1[i] = y[i] + eps * dir[i];
                }
                let mut f0 = [0.0; 4];
                let mut f1 = [0.0; 4];
                d.pressure_rates(x, v, y, &mut f0);
                d.pressure_rates(x, v, &y1, &mut f1);
                for i in 0..4 {
                    out[i] = (f1[i] - f0[i]) / eps;
                }
            };
            let problem = OdeBuilder::<NalgebraMat<f64>>::new()
                .rtol(rtol)
                .atol([rtol * p_gas; 4])
                .rhs_implicit(rhs, jac)
                .init(move |_p, _t, y| y.fill(p_gas), 4)
                .build()
                .unwrap();
            let run = |sample: bool| -> Result<(f64, usize, f64), String> {
                let start = Instant::now();
                let mut energy = 0.0;
                let mut steps = 0;
                macro_rules! drive {
                    ($solver:expr) => {{
                        let mut s = $solver.map_err(|e| e.to_string())?;
                        s.set_stop_time(t_end).map_err(|e| e.to_string())?;
                        let n = 4000;
                        let t_start = t_end - period;
                        let mut next = 0usize;
                        let mut prev: Option<(f64, f64)> = None;
                        loop {
                            let reason = s.step().map_err(|e| e.to_string())?;
                            let t_now = match reason {
                                OdeSolverStopReason::InternalTimestep => s.state().t,
                                OdeSolverStopReason::TstopReached => t_end,
                                _ => return Err("root".into()),
                            };
                            if sample {
                                while next <= n
                                    && t_start + period * next as f64 / n as f64 <= t_now
                                {
                                    let ts = t_start + period * next as f64 / n as f64;
                                    let y = s.interpolate(ts).map_err(|e| e.to_string())?;
                                    let yv = [y[0], y[1], y[2], y[3]];
                                    let f = d.force(&yv);
                                    let x = AMPLITUDE * (w * ts).sin();
                                    if let Some((x0, f0)) = prev {
                                        energy -= 0.5 * (f + f0) * (x - x0);
                                    }
                                    prev = Some((x, f));
                                    next += 1;
                                }
                            }
                            if matches!(reason, OdeSolverStopReason::TstopReached) {
                                break;
                            }
                        }
                        steps = s.get_statistics().number_of_steps;
                    }};
                }
                match method {
                    "tr_bdf2" => drive!(problem.tr_bdf2::<NalgebraLU<f64>>()),
                    "esdirk34" => drive!(problem.esdirk34::<NalgebraLU<f64>>()),
                    _ => drive!(problem.bdf::<NalgebraLU<f64>>()),
                }
                Ok((
                    energy / (PI * w * AMPLITUDE * AMPLITUDE),
                    steps,
                    start.elapsed().as_secs_f64(),
                ))
            };
            match run(true) {
                Ok((c, steps, _)) => {
                    let reps = 5;
                    let start = Instant::now();
                    for _ in 0..reps {
                        run(false).unwrap();
                    }
                    let time = start.elapsed().as_secs_f64() / reps as f64;
                    println!(
                        "rtol {rtol:e}: diffsol {method} (4 states, no output): c_eq {c:.6} ({:+.2e} vs hevis) steps {steps} time {:.3} ms (diffsol / hand-written = {:.2})",
                        c / hevis_c - 1.0,
                        time * 1e3,
                        time / bare_time
                    );
                }
                Err(e) => println!("rtol {rtol:e}: diffsol {method}: failed: {e}"),
            }
        }
    }
}
