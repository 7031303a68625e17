//! Benchmarks of hevis-dynamics. Goal (issue 6): one isolator transmissibility point (a settled
//! harmonic response) in at most 5 ms; the assembled hybrid damper's cycle beside the
//! hydraulic damper's.
//!
//! Peer: `python3 scripts/reference_isolator_sampled.py --time` (the same sampled loop in
//! scipy) on the same machine; see the dynamics README draft for the ratio.

use criterion::{criterion_group, criterion_main, Criterion};
use hevis::dynamics::controller::{Amplifier, ControllerKind, Gains};
use hevis::dynamics::excitation::HarmonicBase;
use hevis::dynamics::hybrid_damper::{HybridDamper, HybridDamperParams};
use hevis::dynamics::isolator::{HarmonicRunOptions, Isolator, IsolatorParams};
use hevis::dynamics::Case;
use hevis::hydraulics::{Harmonic, HarmonicOptions};
use std::hint::black_box;

fn isolator_points(c: &mut Criterion) {
    let options = HarmonicRunOptions::default();
    let gains = Gains::default();
    let accel = Isolator::new(IsolatorParams::default()).expect("isolator");
    let force = Isolator::new(IsolatorParams {
        case: Case::Force,
        ..Default::default()
    })
    .expect("isolator");
    let resonance = HarmonicBase::new(0.5e-3, 5.0).expect("stroke");
    c.bench_function("isolator_point_off_5hz", |b| {
        b.iter(|| {
            accel
                .harmonic_response(None, black_box(resonance), &options)
                .expect("runs")
                .transmissibility
        })
    });
    let pi = accel
        .controller(ControllerKind::Pi, &gains)
        .expect("pi")
        .expect("on");
    c.bench_function("isolator_point_pi_5hz", |b| {
        b.iter(|| {
            accel
                .harmonic_response(Some(pi.as_dyn()), black_box(resonance), &options)
                .expect("runs")
                .transmissibility
        })
    });
    // The scipy peer's configuration: a 0.5 ms current loop.
    let lagged = Isolator::new(IsolatorParams {
        amplifier: Amplifier::new(1.0, 2.5, 0.5e-3).expect("amplifier"),
        ..Default::default()
    })
    .expect("isolator");
    let pi_lagged = lagged
        .controller(ControllerKind::Pi, &gains)
        .expect("pi")
        .expect("on");
    c.bench_function("isolator_point_pi_5hz_current_loop_0_5ms", |b| {
        b.iter(|| {
            lagged
                .harmonic_response(Some(pi_lagged.as_dyn()), black_box(resonance), &options)
                .expect("runs")
                .transmissibility
        })
    });
    let smc = accel
        .controller(ControllerKind::Smc, &gains)
        .expect("smc")
        .expect("on");
    c.bench_function("isolator_point_smc_5hz", |b| {
        b.iter(|| {
            accel
                .harmonic_response(Some(smc.as_dyn()), black_box(resonance), &options)
                .expect("runs")
                .transmissibility
        })
    });
    let pid = force
        .controller(ControllerKind::Pid, &gains)
        .expect("pid")
        .expect("on");
    let ten = HarmonicBase::new(0.5e-3, 10.0).expect("stroke");
    c.bench_function("isolator_point_force_pid_10hz", |b| {
        b.iter(|| {
            force
                .harmonic_response(Some(pid.as_dyn()), black_box(ten), &options)
                .expect("runs")
                .transmissibility
        })
    });
}

fn hybrid_damper(c: &mut Criterion) {
    let damper = HybridDamper::new(&HybridDamperParams::default()).expect("damper");
    let stroke = Harmonic::new(4e-3, 10.0).expect("stroke");
    let one = HarmonicOptions {
        settle_cycles: 0,
        recorded_cycles: 1,
        ..Default::default()
    };
    c.bench_function("hybrid_damper_one_cycle_10hz_4mm", |b| {
        b.iter(|| {
            damper
                .simulate_harmonic(black_box(stroke), &one)
                .expect("runs")
                .equivalent_damping()
        })
    });
}

criterion_group!(benches, isolator_points, hybrid_damper);
criterion_main!(benches);
