//! The assembled hybrid damper (eq 1.1) against its parts run by independent integrators: the
//! twin-tube damper alone (diffsol BDF), the tubular machine's exponential-propagator dynamic
//! model (`hevis_magnetics::tubular::dynamic`, checked there against scipy), and the friction's
//! energy per cycle by an independent quadrature here.

use hevis_dynamics::electromagnetic::{Load, TubularElement};
use hevis_dynamics::friction::Friction;
use hevis_dynamics::hybrid_damper::{HybridDamper, HybridDamperParams};
use hevis_hydraulics::harmonic::simulate_harmonic;
use hevis_hydraulics::{Harmonic, HarmonicOptions, TwinTubeDamper, TwinTubeParams};
use hevis_magnetics::tubular::{dynamic, Connection, DynamicOptions, TubularDamper, Workspace};

/// Friction energy per cycle over `X sin(w t)` by the composite Simpson rule on 20000 panels,
/// as equivalent damping.
fn friction_damping(f: &Friction, amplitude: f64, omega: f64) -> f64 {
    let n = 20_000;
    let period = core::f64::consts::TAU / omega;
    let h = period / n as f64;
    let power = |t: f64| {
        let v = amplitude * omega * (omega * t).cos();
        -f.force(v) * v
    };
    let mut sum = power(0.0) + power(period);
    for k in 1..n {
        sum += power(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    let energy = sum * h / 3.0;
    energy / (core::f64::consts::PI * omega * amplitude * amplitude)
}

fn machine_damping(design: &TubularDamper, connection: Connection, r: f64, ex: Harmonic) -> f64 {
    let machine = design.build().expect("machine");
    let options = DynamicOptions {
        steps_per_cycle: 8192,
        cycles: 1,
    };
    dynamic::simulate(
        &machine,
        connection,
        r,
        ex.frequency(),
        ex.amplitude(),
        &options,
        &mut Workspace::default(),
    )
    .expect("dynamic")
    .0
    .damping_energy
}

#[test]
fn machine_element_agrees_with_the_exponential_propagator() {
    let design = TubularDamper::built_prototype();
    for (connection, r, f, amp) in [
        (Connection::Standard, 0.0, 10.0, 4e-3),
        (Connection::Standard, 8.0, 15.0, 12.7e-3),
        (Connection::Star, 3.0, 5.0, 4e-3),
        (Connection::Delta, 10.0, 10.0, 8e-3),
    ] {
        let ex = Harmonic::new(amp, f).expect("stroke");
        let element = TubularElement::new(
            design.build().expect("machine"),
            connection,
            Load::resistance(r).expect("load"),
        )
        .expect("element");
        let options = HarmonicOptions {
            relative_tolerance: 1e-8,
            ..Default::default()
        };
        let got = simulate_harmonic(&element, ex, &options)
            .expect("runs")
            .equivalent_damping();
        let want = machine_damping(&design, connection, r, ex);
        assert!(
            (got / want - 1.0).abs() < 2e-4,
            "{connection:?} R {r} {f} Hz {amp} m: element {got}, propagator {want}"
        );
    }
}

#[test]
fn assembled_damping_is_the_sum_of_the_parts() {
    for (f, amp, r) in [(10.0, 4e-3, 0.0), (5.0, 4e-3, 8.0), (15.0, 3e-3, 2.0)] {
        let ex = Harmonic::new(amp, f).expect("stroke");
        let params = HybridDamperParams {
            load: Load::resistance(r).expect("load"),
            ..Default::default()
        };
        let damper = HybridDamper::new(&params).expect("damper");
        let options = HarmonicOptions {
            relative_tolerance: 1e-8,
            ..Default::default()
        };
        let total = damper.simulate_harmonic(ex, &options).expect("runs");
        let hydraulic = TwinTubeDamper::new(TwinTubeParams::default())
            .expect("hydraulic")
            .simulate_harmonic(ex, &options)
            .expect("runs")
            .equivalent_damping();
        let machine = machine_damping(&params.electromagnetic, params.connection, r, ex);
        let friction = friction_damping(&params.friction, amp, ex.angular_frequency());
        let want = hydraulic + machine + friction;
        let got = total.equivalent_damping();
        assert!(
            (got / want - 1.0).abs() < 5e-5,
            "{f} Hz, {amp} m, R {r}: assembled {got}, parts {hydraulic} + {machine} + {friction} = {want}"
        );
        // The sampled parts split the total the same way.
        let parts = total.damping_parts();
        assert!(
            (parts.hydraulic / hydraulic - 1.0).abs() < 1e-3,
            "{parts:?}"
        );
        assert!(
            (parts.electromagnetic / machine - 1.0).abs() < 2e-3,
            "{parts:?}"
        );
        assert!((parts.friction / friction - 1.0).abs() < 1e-3, "{parts:?}");
    }
}

#[test]
fn damping_falls_from_short_to_open_circuit() {
    let ex = Harmonic::new(4e-3, 10.0).expect("stroke");
    let damper = HybridDamper::new(&HybridDamperParams::default()).expect("damper");
    let options = HarmonicOptions::default();
    let range = damper.damping_range(ex, &options).expect("range");
    let mut previous = f64::INFINITY;
    for r in [0.0, 2.0, 8.0, 30.0, 1e3] {
        let c = damper
            .with_load(Load::resistance(r).expect("load"))
            .expect("damper")
            .simulate_harmonic(ex, &options)
            .expect("runs")
            .equivalent_damping();
        assert!(c < previous && c > range.open_circuit, "R {r}: {c}");
        previous = c;
    }
    let short = damper
        .simulate_harmonic(ex, &options)
        .expect("runs")
        .equivalent_damping();
    assert!(
        (short / range.short_circuit - 1.0).abs() < 2e-4,
        "{short} {range:?}"
    );
    // Open circuit: the coils carry nothing; hydraulics and friction are left.
    let hydraulic = TwinTubeDamper::new(TwinTubeParams::default())
        .expect("hydraulic")
        .simulate_harmonic(ex, &options)
        .expect("runs")
        .equivalent_damping();
    let friction = friction_damping(damper.friction(), 4e-3, ex.angular_frequency());
    assert!((range.open_circuit / (hydraulic + friction) - 1.0).abs() < 1e-5);
}

#[test]
fn friction_tends_to_the_sign_law() {
    let f = Friction::new(20.0, 10.0, 1e-5).expect("friction");
    let omega = core::f64::consts::TAU * 10.0;
    let exact = friction_damping(&f, 4e-3, omega);
    assert!((exact / f.equivalent_damping(4e-3, omega) - 1.0).abs() < 1e-6);
    assert!(Friction::new(-1.0, 0.0, 1e-3).is_err());
    assert!(Friction::new(0.0, 1.0, 0.0).is_err());
}

#[test]
fn bad_parts_are_typed_errors() {
    let mut params = HybridDamperParams::default();
    params.hydraulic.gas_volume = -1e-6;
    let e = HybridDamper::new(&params).expect_err("negative volume");
    assert!(e.to_string().contains("gas_volume"), "{e}");
    let mut params = HybridDamperParams::default();
    params.hydraulic.gas_pressure = 5e4;
    let e = HybridDamper::new(&params).expect_err("below atmospheric");
    assert!(e.to_string().contains("below atmospheric"), "{e}");
    assert!(Load::resistance(-1.0).is_err());
}
