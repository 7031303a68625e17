//! The isolator against closed forms written out here from the thesis's equations (eqs 1.2,
//! 5.19-5.25, Table 5.3), independent of the library's linearisation: passive transmissibility
//! in both cases, n = 3 stacks, the random RMS ratio, and the sampled loop's stability against
//! its hand-derived eigenvalues.

use hevis_dynamics::controller::{
    Amplifier, ControllerKind, ForceBoundaryLayer, ForcePid, Gains, Measurement,
};
use hevis_dynamics::excitation::{HarmonicBase, RandomBase};
use hevis_dynamics::friction::Friction;
use hevis_dynamics::isolator::{HarmonicRunOptions, Isolator, IsolatorParams};
use hevis_dynamics::linear::{check_controller, closed_loop_stability};
use hevis_dynamics::{Case, DynamicsError};
use hevis_hydraulics::pneumatic::STANDARD_GRAVITY;
use nalgebra::Complex;

/// Table 5.3 in N and mm: `F_e1(z) = a z^2 + b z + c`.
const A: f64 = 1.942;
const B: f64 = -56.85;
const C: f64 = 846.8;

/// The falling-branch root of `F_e1(z) = force`, z in mm.
fn table_gap_mm(force: f64) -> f64 {
    let c = C - force;
    (-B - (B * B - 4.0 * A * c).sqrt()) / (2.0 * A)
}

/// The magnetic spring's stiffness at `z_mm` (N/m).
fn table_stiffness(z_mm: f64) -> f64 {
    -(2.0 * A * z_mm + B) * 1e3
}

/// Nishimura's `K(w)` from eq 5.25 written out, and `F_n0`.
fn air(p: &IsolatorParams, omega: f64) -> (Complex<f64>, f64) {
    let g = &p.pneumatic;
    let area = g.effective_area;
    let f_n0 = area * (g.initial_pressure - g.atmospheric_pressure);
    let k1 = g.polytropic_index * area * area * g.initial_pressure / g.spring_volume;
    let k2 = (g.initial_pressure - g.atmospheric_pressure) * g.effective_area_slope;
    if !p.tank {
        return (Complex::new(k1 + k2, 0.0), f_n0);
    }
    let lambda = g.spring_volume / g.tank_volume;
    let w0 = g.initial_pressure / (g.gas_constant * g.gas_temperature) * STANDARD_GRAVITY;
    let c_n = g.flow_resistance * area * area * w0;
    let k = Complex::new(k1 + k2, 0.0) - k1 * k1 / Complex::new((1.0 + lambda) * k1, omega * c_n);
    (k, f_n0)
}

fn linear_friction() -> Friction {
    Friction::new(150.0, 0.0, 1e-3).expect("friction")
}

fn run(iso: &Isolator, f: f64, amp: f64) -> f64 {
    iso.harmonic_response(
        None,
        HarmonicBase::new(amp, f).expect("stroke"),
        &HarmonicRunOptions::default(),
    )
    .expect("runs")
    .transmissibility
}

const FREQUENCIES: [f64; 16] = [
    1.5, 2.0, 3.0, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 13.0, 16.0, 20.0, 25.0, 30.0,
];

#[test]
fn passive_acceleration_transmissibility_matches_the_linearised_closed_form() {
    // Without the tank the resonance is sharper (T_a 9.4), so the same gap swing needs a
    // smaller stroke.
    for (tank, stroke) in [(true, 0.2e-3), (false, 0.05e-3)] {
        let p = IsolatorParams {
            friction: linear_friction(),
            tank,
            ..Default::default()
        };
        let iso = Isolator::new(p).expect("isolator");
        let m = p.stack_mass + p.load_mass;
        let (_, f_n0) = air(&p, 0.0);
        let z0 = table_gap_mm(m * p.gravity - f_n0);
        assert!(
            (iso.static_gaps()[0] * 1e3 - z0).abs() < 1e-9,
            "{:?} {z0}",
            iso.static_gaps()
        );
        let k_m = table_stiffness(z0);
        let mut worst: f64 = 0.0;
        for f in FREQUENCIES {
            let w = core::f64::consts::TAU * f;
            let (k_p, _) = air(&p, w);
            let spring = k_m + k_p + Complex::new(0.0, w * 150.0);
            let want = (spring / (spring - m * w * w)).norm();
            // At 0.2 mm the top pair's gap swings by up to 0.8 mm at the resonance; the quadratic
            // F_e1's stiffness changes by 10 % over that, which moves T_a by 0.2 % (at 0.5 mm by
            // 1.1 %: the nonlinearity, not an error; see small_strokes_converge_to_the_closed_form).
            let got = run(&iso, f, stroke);
            let err = (got / want - 1.0).abs();
            worst = worst.max(err);
            assert!(
                err < 0.01,
                "tank {tank} f {f}: hevis {got} closed form {want} ({err:e})"
            );
        }
        eprintln!("T_a, tank {tank}: worst relative difference {worst:.2e}");
    }
}

#[test]
fn small_strokes_converge_to_the_closed_form() {
    // The residual at 0.5 mm is the quadratic F_e1's and the RK4's; at 0.05 mm only the
    // integrator's is left.
    let p = IsolatorParams {
        friction: linear_friction(),
        ..Default::default()
    };
    let iso = Isolator::new(p).expect("isolator");
    let m = p.stack_mass + p.load_mass;
    let (_, f_n0) = air(&p, 0.0);
    let k_m = table_stiffness(table_gap_mm(m * p.gravity - f_n0));
    for f in [3.0, 5.0, 8.0] {
        let w = core::f64::consts::TAU * f;
        let (k_p, _) = air(&p, w);
        let spring = k_m + k_p + Complex::new(0.0, w * 150.0);
        let want = (spring / (spring - m * w * w)).norm();
        let got = run(&iso, f, 0.05e-3);
        assert!((got / want - 1.0).abs() < 2e-4, "f {f}: {got} vs {want}");
    }
}

#[test]
fn passive_force_transmissibility_matches_the_closed_form() {
    let p = IsolatorParams {
        case: Case::Force,
        friction: linear_friction(),
        ..Default::default()
    };
    let iso = Isolator::new(p).expect("isolator");
    let z0 = p.locked_gap * 1e3;
    let k_m = table_stiffness(z0);
    let (_, f_n0) = air(&p, 0.0);
    let f_st = (A * z0 + B) * z0 + C + f_n0;
    assert!((iso.static_force() - f_st).abs() < 1e-9 * f_st);
    for f in FREQUENCIES {
        let w = core::f64::consts::TAU * f;
        let (k_p, _) = air(&p, w);
        let want = (k_m + k_p + Complex::new(0.0, w * 150.0)).norm() / (w * w);
        let got = run(&iso, f, 0.5e-3);
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "f {f}: hevis {got} closed form {want}"
        );
    }
}

#[test]
fn three_stacks_match_the_two_degree_of_freedom_closed_form() {
    let p = IsolatorParams {
        stacks: 3,
        friction: linear_friction(),
        ..Default::default()
    };
    let iso = Isolator::new(p).expect("isolator");
    let (m2, m3) = (p.stack_mass, p.stack_mass + p.load_mass);
    let (_, f_n0) = air(&p, 0.0);
    let top = m3 * p.gravity - f_n0;
    let z_top = table_gap_mm(top);
    let z_bottom = table_gap_mm(top + m2 * p.gravity);
    let gaps = iso.static_gaps();
    assert!((gaps[0] * 1e3 - z_bottom).abs() < 1e-9 && (gaps[1] * 1e3 - z_top).abs() < 1e-9);
    let (k1, k2) = (table_stiffness(z_bottom), table_stiffness(z_top));
    for f in [2.0, 4.0, 5.0, 6.0, 10.0, 20.0, 30.0, 40.0] {
        let w = core::f64::consts::TAU * f;
        let (k_p, _) = air(&p, w);
        let c = Complex::new(0.0, w * 150.0);
        // Base displacement 1: (-m w^2 + K) X = forcing.
        let a11 = -m2 * w * w + k1 + k2 + c;
        let a12 = Complex::new(-k2, 0.0);
        let a22 = -m3 * w * w + k2 + k_p + c;
        let (b1, b2) = (k1 + c, k_p + c);
        let det = a11 * a22 - a12 * a12;
        let x3 = (a11 * b2 - a12 * b1) / det;
        let want = x3.norm();
        let got = run(&iso, f, 0.2e-3);
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "f {f}: hevis {got} closed form {want}"
        );
    }
}

#[test]
fn random_rms_ratio_matches_the_multisine_sum() {
    let p = IsolatorParams {
        friction: linear_friction(),
        ..Default::default()
    };
    let iso = Isolator::new(p).expect("isolator");
    let m = p.stack_mass + p.load_mass;
    let (_, f_n0) = air(&p, 0.0);
    let k_m = table_stiffness(table_gap_mm(m * p.gravity - f_n0));
    let motion = RandomBase::new(3.0, 30.0, 54, 0.1e-3, 7).expect("motion");
    let (mut num, mut den) = (0.0, 0.0);
    for (w, amp, _) in motion.components() {
        let (k_p, _) = air(&p, w);
        let spring = k_m + k_p + Complex::new(0.0, w * 150.0);
        let t = (spring / (spring - m * w * w)).norm();
        let a = amp * w * w;
        num += (t * a).powi(2);
        den += a * a;
    }
    let want = (num / den).sqrt();
    // Over exactly one period of the multisine the cross terms vanish.
    let got = iso
        .random_response(None, &motion, 8.0, motion.period())
        .expect("runs");
    assert!(
        (got.transmissibility / want - 1.0).abs() < 0.01,
        "hevis {} multisine sum {want}",
        got.transmissibility
    );
    // The base's RMS acceleration over a period is the sum's.
    assert!((got.base_acceleration_rms / motion.rms_acceleration() - 1.0).abs() < 1e-6);
}

#[test]
fn random_runs_are_deterministic_for_a_seed() {
    let iso = Isolator::new(IsolatorParams::default()).expect("isolator");
    let gains = Gains::default();
    let smc = iso
        .controller(ControllerKind::Smc, &gains)
        .expect("smc")
        .expect("on");
    let a = RandomBase::new(5.0, 30.0, 40, 0.2e-3, 3).expect("motion");
    let b = RandomBase::new(5.0, 30.0, 40, 0.2e-3, 4).expect("motion");
    let r1 = iso
        .random_response(Some(smc.as_dyn()), &a, 1.0, 2.0)
        .expect("runs");
    let r2 = iso
        .random_response(Some(smc.as_dyn()), &a, 1.0, 2.0)
        .expect("runs");
    let r3 = iso
        .random_response(Some(smc.as_dyn()), &b, 1.0, 2.0)
        .expect("runs");
    assert_eq!(r1, r2);
    assert_ne!(r1.transmissibility, r3.transmissibility);
}

#[test]
fn every_controller_lowers_the_transmissibility_at_the_passive_resonance() {
    let gains = Gains::default();
    for (case, kinds) in [
        (
            Case::Acceleration,
            &[ControllerKind::Pi, ControllerKind::Smc][..],
        ),
        (
            Case::Force,
            &[ControllerKind::Pid, ControllerKind::Smc, ControllerKind::Fl][..],
        ),
    ] {
        let iso = Isolator::new(IsolatorParams {
            case,
            ..Default::default()
        })
        .expect("isolator");
        // The passive T_a peak of the default isolator lies near 5 Hz.
        let ex = HarmonicBase::new(0.5e-3, 5.0).expect("stroke");
        let opts = HarmonicRunOptions::default();
        let off = iso.harmonic_response(None, ex, &opts).expect("off");
        for &kind in kinds {
            let c = iso.controller(kind, &gains).expect("builds").expect("on");
            check_controller(&iso, c.as_dyn()).expect("default gains are stable");
            let on = iso
                .harmonic_response(Some(c.as_dyn()), ex, &opts)
                .expect("on");
            // Sliding mode on the force chatters (its output responds within one sample), so
            // it removes least: about 40 % here, the others 74-99 %.
            assert!(
                on.transmissibility < 0.7 * off.transmissibility,
                "{case:?} {}: {} against {} off",
                kind.name(),
                on.transmissibility,
                off.transmissibility
            );
        }
    }
}

/// The force case with two stacks, no tank and an ideal amplifier has no plant state: the
/// loop is `u_k = g V(m_k)`, `m_k` seeing `u_(k-1)` through `dF/dI = F_e2(z0)`.
fn algebraic_force_plant() -> (Isolator, f64) {
    let p = IsolatorParams {
        case: Case::Force,
        tank: false,
        amplifier: Amplifier::new(1.0, 2.5, 0.0).expect("amplifier"),
        ..Default::default()
    };
    let iso = Isolator::new(p).expect("isolator");
    assert_eq!(iso.plant_len(), 0);
    let z0 = p.locked_gap * 1e3;
    (iso, 61.32 * z0 - 2.638)
}

#[test]
fn a_plant_without_states_runs_every_controller() {
    let (iso, _) = algebraic_force_plant();
    let gains = Gains::default();
    let ex = HarmonicBase::new(0.5e-3, 5.0).expect("stroke");
    let off = iso
        .harmonic_response(None, ex, &HarmonicRunOptions::default())
        .expect("off");
    for kind in [ControllerKind::Pid, ControllerKind::Smc, ControllerKind::Fl] {
        let c = iso.controller(kind, &gains).expect("builds").expect("on");
        let on = iso
            .harmonic_response(Some(c.as_dyn()), ex, &HarmonicRunOptions::default())
            .expect("runs");
        assert!(
            on.transmissibility < off.transmissibility,
            "{}",
            kind.name()
        );
    }
    let motion = RandomBase::new(5.0, 30.0, 20, 0.2e-3, 1).expect("motion");
    iso.random_response(None, &motion, 0.5, 1.0)
        .expect("random");
}

#[test]
fn proportional_force_loop_has_the_eigenvalue_minus_the_loop_gain() {
    let (iso, d) = algebraic_force_plant();
    for loop_gain in [0.5, 0.9, 1.5, 3.0] {
        let pid = ForcePid {
            kp: loop_gain / d,
            ki: 0.0,
            kd: 0.0,
        };
        let s = closed_loop_stability(&iso, &pid).expect("analysis");
        // Eigenvalues: -L (the loop), 1 (the unused integral), 0 (the previous error).
        let want = loop_gain.max(1.0);
        assert!(
            (s.spectral_radius - want).abs() < 1e-6,
            "L {loop_gain}: {s:?}"
        );
        assert_eq!(s.is_stable(), loop_gain < 1.0);
        let checked = check_controller(&iso, &pid);
        assert_eq!(
            matches!(checked, Err(DynamicsError::Unstable(_))),
            loop_gain > 1.0
        );
    }
}

#[test]
fn integral_force_loop_is_stable_for_loop_gains_below_two() {
    // S_k = S_(k-1) + T e_k, e_k = D u_(k-1), u_k = -k_I S_k: eigenvalues 0, 0 and 1 - L with
    // L = k_I T D.
    let (iso, d) = algebraic_force_plant();
    let ts = iso.params().sample_period;
    for loop_gain in [0.3, 1.0, 1.9, 2.1, 3.0] {
        let pid = ForcePid {
            kp: 0.0,
            ki: loop_gain / (ts * d),
            kd: 0.0,
        };
        let s = closed_loop_stability(&iso, &pid).expect("analysis");
        let want = (1.0f64 - loop_gain).abs();
        // At L = 1 the zero eigenvalue is threefold and defective: it is found only to about
        // the cube root of the rounding error.
        let tolerance = if loop_gain == 1.0 { 1e-4 } else { 1e-6 };
        assert!(
            (s.spectral_radius - want).abs() < tolerance,
            "L {loop_gain}: {s:?}"
        );
        assert_eq!(s.is_stable(), loop_gain < 2.0);
    }
}

#[test]
fn an_unstable_loop_diverges_in_simulation_too() {
    let iso = Isolator::new(IsolatorParams::default()).expect("isolator");
    let gains = Gains {
        kp_a: -0.5,
        ..Gains::default()
    };
    let pi = iso
        .controller(ControllerKind::Pi, &gains)
        .expect("builds")
        .expect("on");
    assert!(matches!(
        check_controller(&iso, pi.as_dyn()),
        Err(DynamicsError::Unstable(_))
    ));
    let opts = HarmonicRunOptions {
        max_settle_time: 3.0,
        ..Default::default()
    };
    let ex = HarmonicBase::new(0.5e-3, 5.0).expect("stroke");
    match iso.harmonic_response(Some(pi.as_dyn()), ex, &opts) {
        Err(DynamicsError::Diverged(_)) => {}
        Ok(r) => assert!(r.current_peak >= 2.5 - 1e-12, "not saturated: {r:?}"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn feedback_linearisation_cancels_the_model_force_at_the_sample() {
    let iso = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })
    .expect("isolator");
    let c = iso
        .controller(
            ControllerKind::Fl,
            &Gains {
                kp_f: 0.0,
                ki_f: 0.0,
                kd_f: 0.0,
                ..Gains::default()
            },
        )
        .expect("builds")
        .expect("on");
    let hevis_dynamics::controller::AnyController::Fl(fl) = c else {
        panic!("not fl")
    };
    let p = iso.params();
    for (x, v, y) in [(0.3e-3, 0.02, 0.1e-3), (-0.4e-3, -0.05, 0.0)] {
        let z = p.locked_gap + x;
        let m = Measurement {
            relative_displacement: x,
            relative_velocity: v,
            top_gap: z,
            static_force: iso.static_force(),
            ..Default::default()
        };
        let i = fl.desired_current(&m, y);
        let total = p.force_model.force(z, i) + iso.air_spring().force(x, y) + p.friction.force(v);
        assert!((total - iso.static_force()).abs() < 1e-9 * iso.static_force());
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    for stacks in [0, 1, 17] {
        let e = Isolator::new(IsolatorParams {
            stacks,
            ..Default::default()
        });
        assert!(
            matches!(e, Err(DynamicsError::BadCount { name: "stacks", .. })),
            "{e:?}"
        );
    }
    let e = Isolator::new(IsolatorParams {
        stack_mass: -1.0,
        ..Default::default()
    });
    assert!(
        matches!(e, Err(DynamicsError::BadParameter { .. })),
        "{e:?}"
    );
    // 5 kg cannot compress Table 5.3's spring onto its falling branch at a positive gap... it
    // can; 500 kg needs more than the gap can give.
    let e = Isolator::new(IsolatorParams {
        load_mass: 500.0,
        ..Default::default()
    });
    assert!(matches!(e, Err(DynamicsError::NoEquilibrium(_))), "{e:?}");
    let iso = Isolator::new(IsolatorParams::default()).expect("isolator");
    assert!(iso
        .controller(ControllerKind::Pid, &Gains::default())
        .is_err());
    let bad = Gains {
        r1: 0.01,
        r2: 0.02,
        ..Gains::default()
    };
    let smc = iso
        .controller(ControllerKind::Smc, &bad)
        .expect("builds")
        .expect("on");
    assert!(matches!(
        check_controller(&iso, smc.as_dyn()),
        Err(DynamicsError::Unstable(_))
    ));
}

#[test]
fn sampled_loop_agrees_with_the_scipy_peer() {
    // scripts/reference_isolator_sampled.py: the same equations integrated by DOP853 at
    // rtol 1e-10 between samples, after 6 s of settling.
    let path = format!(
        "{}/../../tests/data/isolator_sampled_scipy.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut reader = csv::Reader::from_path(&path).expect("peer table");
    let gains = Gains::default();
    let mut rows = 0;
    for record in reader.records() {
        let r = record.expect("row");
        let case = match &r[0] {
            "accel" => Case::Acceleration,
            _ => Case::Force,
        };
        let kind = match &r[1] {
            "off" => ControllerKind::Off,
            "pi" => ControllerKind::Pi,
            _ => ControllerKind::Pid,
        };
        let f: f64 = r[2].parse().expect("freq");
        let want: f64 = r[3].parse().expect("transmissibility");
        // The peer has a 0.5 ms current loop, the harder case for the integrator.
        let iso = Isolator::new(IsolatorParams {
            case,
            amplifier: Amplifier::new(1.0, 2.5, 0.5e-3).expect("amplifier"),
            ..Default::default()
        })
        .expect("isolator");
        let c = iso.controller(kind, &gains).expect("builds");
        let got = iso
            .harmonic_response(
                c.as_ref().map(|c| c.as_dyn()),
                HarmonicBase::new(0.5e-3, f).expect("stroke"),
                &HarmonicRunOptions::default(),
            )
            .expect("runs")
            .transmissibility;
        assert!(
            (got / want - 1.0).abs() < 1e-4,
            "{case:?} {} {f} Hz: hevis {got}, scipy {want}",
            kind.name()
        );
        rows += 1;
    }
    assert_eq!(rows, 6);
}

#[test]
fn every_configuration_runs_or_fails_with_a_typed_error() {
    // A grid over the structural choices: nothing may panic, every outcome is a number or an
    // error.
    let gains = Gains::default();
    for case in [Case::Acceleration, Case::Force] {
        for stacks in [2, 3, 5] {
            for tank in [true, false] {
                for tau in [0.0, 0.5e-3] {
                    let iso = Isolator::new(IsolatorParams {
                        case,
                        stacks,
                        tank,
                        amplifier: Amplifier::new(1.0, 2.5, tau).expect("amplifier"),
                        ..Default::default()
                    });
                    let Ok(iso) = iso else { continue };
                    for kind in ControllerKind::ALL {
                        let Ok(c) = iso.controller(kind, &gains) else {
                            continue;
                        };
                        let c = c.as_ref().map(|c| c.as_dyn());
                        if let Some(c) = c {
                            let _ = check_controller(&iso, c);
                        }
                        let options = HarmonicRunOptions {
                            max_settle_time: 0.5,
                            recorded_cycles: 1,
                            ..Default::default()
                        };
                        let r = iso.harmonic_response(
                            c,
                            HarmonicBase::new(0.3e-3, 7.0).expect("stroke"),
                            &options,
                        );
                        if let Ok(r) = r {
                            assert!(
                                r.transmissibility.is_finite(),
                                "{case:?} n {stacks} tank {tank} tau {tau} {}",
                                kind.name()
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn continuous_sliding_modes_remove_at_least_60_percent_of_t_f_at_the_passive_resonance() {
    // The default isolator's passive T_a peaks at 4.80 Hz (docs/dynamics.md); T_f is taken
    // there. The printed twisting law chatters at the sample rate and removes about 40 %; the
    // boundary layer and the super-twisting algorithm are continuous and remove far more.
    let iso = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })
    .expect("isolator");
    let ex = HarmonicBase::new(0.5e-3, 4.8).expect("stroke");
    let opts = HarmonicRunOptions::default();
    let off = iso.harmonic_response(None, ex, &opts).expect("off");
    let reduction = |kind: ControllerKind| {
        let c = iso
            .controller(kind, &Gains::default())
            .expect("builds")
            .expect("on");
        check_controller(&iso, c.as_dyn()).expect("default gains are stable");
        let on = iso
            .harmonic_response(Some(c.as_dyn()), ex, &opts)
            .expect("on");
        1.0 - on.transmissibility / off.transmissibility
    };
    let printed = reduction(ControllerKind::Smc);
    let layer = reduction(ControllerKind::SmcBl);
    let super_twisting = reduction(ControllerKind::SmcSt);
    assert!(printed < 0.6, "printed twisting {printed}");
    assert!(layer >= 0.6, "boundary layer {layer}");
    assert!(super_twisting >= 0.6, "super-twisting {super_twisting}");
}

#[test]
fn boundary_layer_never_leaving_its_layer_is_the_pi_of_gain_k_over_phi() {
    // Inside the layer V = -(k/phi)(e + lambda int e dt): eq 5.32's PID with k_P = k/phi,
    // k_I = lambda k/phi, k_D = 0. A layer far wider than any force error keeps it there.
    let iso = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })
    .expect("isolator");
    let (kp, lambda, width) = (1e-3, 2000.0, 1e9);
    let layer = ForceBoundaryLayer {
        lambda,
        gain: kp * width,
        width,
    };
    let pi = ForcePid {
        kp,
        ki: lambda * kp,
        kd: 0.0,
    };
    let a = closed_loop_stability(&iso, &layer).expect("analysis");
    let b = closed_loop_stability(&iso, &pi).expect("analysis");
    assert!(
        (a.spectral_radius - b.spectral_radius).abs() < 1e-9,
        "{} against {}",
        a.spectral_radius,
        b.spectral_radius
    );
    let ex = HarmonicBase::new(0.5e-3, 7.0).expect("stroke");
    let opts = HarmonicRunOptions::default();
    let t_layer = iso
        .harmonic_response(Some(&layer), ex, &opts)
        .expect("layer")
        .transmissibility;
    let t_pi = iso
        .harmonic_response(Some(&pi), ex, &opts)
        .expect("pi")
        .transmissibility;
    assert!(
        (t_layer - t_pi).abs() < 1e-9 * t_pi,
        "{t_layer} against {t_pi}"
    );
}
