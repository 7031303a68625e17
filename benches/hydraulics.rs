//! Benchmarks of hevis-hydraulics. Goal (issue 6): one hydraulic cycle at 10 Hz in <= 5 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use hevis::hydraulics::harmonic::HarmonicOptions;
use hevis::hydraulics::pneumatic::{NishimuraSpring, PneumaticSpringParams};
use hevis::hydraulics::{Harmonic, TwinTubeDamper, TwinTubeParams};
use std::hint::black_box;

fn hydraulic_cycle(c: &mut Criterion) {
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).expect("default damper");
    let excitation = Harmonic::new(4e-3, 10.0).expect("stroke");
    let one_cycle = HarmonicOptions {
        settle_cycles: 0,
        recorded_cycles: 1,
        ..Default::default()
    };
    c.bench_function("twin_tube_one_cycle_10hz_4mm", |b| {
        b.iter(|| {
            damper
                .simulate_harmonic(black_box(excitation), &one_cycle)
                .expect("runs")
                .equivalent_damping()
        })
    });
    let settled = HarmonicOptions::default();
    c.bench_function("twin_tube_settled_response_10hz_4mm_4_cycles", |b| {
        b.iter(|| {
            damper
                .simulate_harmonic(black_box(excitation), &settled)
                .expect("runs")
                .equivalent_damping()
        })
    });
}

fn pneumatic(c: &mut Criterion) {
    let coefficients = PneumaticSpringParams::default()
        .nishimura()
        .expect("default spring");
    c.bench_function("nishimura_dynamic_stiffness_closed_form", |b| {
        b.iter(|| coefficients.dynamic_stiffness(black_box(18.85)))
    });
    let spring = NishimuraSpring { coefficients };
    let excitation = Harmonic::new(1e-3, 3.0).expect("stroke");
    let options = HarmonicOptions {
        settle_cycles: 2,
        ..Default::default()
    };
    c.bench_function("nishimura_time_domain_3_cycles_3hz", |b| {
        b.iter(|| {
            spring
                .simulate_harmonic(black_box(excitation), &options)
                .expect("runs")
                .dynamic_stiffness()
        })
    });
}

criterion_group!(benches, hydraulic_cycle, pneumatic);
criterion_main!(benches);
