//! Eq 4.1's single circuit with the derived constants against the coil-by-coil time-domain
//! model of the damper (`DamperMethod::Dynamic`) driven by the same sinusoidal stroke: the
//! energy-equivalent damping `-mean(F v) / mean(v^2)` (the mean force per unit velocity) and
//! the mean load power agree within 1 %, for several machines.
//!
//! Regimes (see docs/codesign.md):
//! - small stroke, `A = 0.05 mm` against poles of 3-7 mm: the coil constants hardly change over
//!   the stroke, so the constants at the mean position (`--kv-amp-mm 0`) apply; at 1.5 Hz (the
//!   body mode of the thesis's car) and 10 Hz (near its wheel hop), where the inductance's lag
//!   is what is tested;
//! - large stroke, `A = 6 mm`, of the order of a pole and of the road's suspension travel, at
//!   1.5 Hz: the constants change along the stroke and the single circuit takes their
//!   velocity-weighted mean over the same amplitude (`--kv-amp-mm 6`).

use hevis_codesign::SingleCircuit;
use hevis_magnetics::tubular::{
    Connection, DamperMethod, DamperOutcome, DamperStudy, DynamicOptions, Excitation, FluxProfile,
    TubularDamper, Workspace,
};
use hevis_magnetics::winding::TurnsSpec;

fn designs() -> Vec<(&'static str, TubularDamper, Connection)> {
    let d = TubularDamper::default();
    vec![
        ("prototype, standard", d.clone(), Connection::Standard),
        (
            "6 poles, 3 coils/phase, AWG 24, scale 1.2, star",
            TubularDamper {
                poles: 6,
                coils_per_phase: 3,
                awg: 24.0,
                scale: 1.2,
                ..d.clone()
            },
            Connection::Star,
        ),
        (
            "8 poles, 6 coils/phase, AWG 30, scale 0.8, offset 2 mm, delta",
            TubularDamper {
                poles: 8,
                coils_per_phase: 6,
                awg: 30.0,
                scale: 0.8,
                armature_offset: 2e-3,
                ..d.clone()
            },
            Connection::Delta,
        ),
        (
            "3 poles, 2 coils/phase, tau_m/tau_i 1, tau 20 mm, 150 turns, smoothed, standard",
            TubularDamper {
                poles: 3,
                coils_per_phase: 2,
                magnet_to_pole_ratio: 1.0,
                pitch: 20e-3,
                turns: TurnsSpec::Given(150.0),
                flux_profile: FluxProfile::Smoothed {
                    half_width: 5.22e-3,
                },
                ..d.clone()
            },
            Connection::Standard,
        ),
        (
            "prototype, delta, offset 3 mm",
            TubularDamper {
                armature_offset: 3e-3,
                ..d.clone()
            },
            Connection::Delta,
        ),
        (
            "5 poles, 4 coils/phase, AWG 26, scale 1.5, smoothed, star",
            TubularDamper {
                poles: 5,
                coils_per_phase: 4,
                awg: 26.0,
                scale: 1.5,
                flux_profile: FluxProfile::Smoothed {
                    half_width: 5.22e-3,
                },
                ..d
            },
            Connection::Star,
        ),
    ]
}

/// `(damping, power)` of the dynamic model, then of the single circuit, at one stroke.
fn compare(
    design: &TubularDamper,
    connection: Connection,
    load_ratio: f64,
    frequency: f64,
    amplitude: f64,
    kv_amplitude: f64,
) -> ((f64, f64), (f64, f64)) {
    let machine = design.build().unwrap();
    let circuit = SingleCircuit::derive(&machine, connection, load_ratio, kv_amplitude).unwrap();
    let excitation = Excitation {
        frequency,
        amplitude,
        load_resistance: circuit.branch_load,
        connection,
    };
    let method = DamperMethod::Dynamic(DynamicOptions {
        steps_per_cycle: 4096,
        cycles: 1,
    });
    let outcome = DamperStudy::new()
        .analyse(design, &excitation, &method, &mut Workspace::default())
        .unwrap();
    let DamperOutcome::Evaluated(point) = outcome else {
        panic!("the winding fits")
    };
    let p = point.performance;
    let single = circuit.sinusoidal(core::f64::consts::TAU * frequency, amplitude);
    ((p.damping_energy, p.power_load_mean), single)
}

fn run(frequency: f64, amplitude: f64, kv_amplitude: f64) -> f64 {
    let mut worst = 0.0f64;
    for (label, design, connection) in designs() {
        for load_ratio in [0.3, 1.0] {
            let ((c_dyn, p_dyn), (c_one, p_one)) = compare(
                &design,
                connection,
                load_ratio,
                frequency,
                amplitude,
                kv_amplitude,
            );
            let (ec, ep) = ((c_one / c_dyn - 1.0), (p_one / p_dyn - 1.0));
            eprintln!(
                "{label}, R_l/R_c {load_ratio}, {frequency} Hz, {} mm: damping {c_dyn:.4} vs \
                 {c_one:.4} N s/m ({:+.4} %), power {p_dyn:.5e} vs {p_one:.5e} W ({:+.4} %)",
                amplitude * 1e3,
                100.0 * ec,
                100.0 * ep
            );
            assert!(ec.abs() < 0.01 && ep.abs() < 0.01, "{label}");
            worst = worst.max(ec.abs()).max(ep.abs());
        }
    }
    worst
}

#[test]
fn small_stroke_at_the_body_mode() {
    let worst = run(1.5, 0.05e-3, 0.0);
    eprintln!("worst relative error {worst:.2e}");
}

#[test]
fn small_stroke_near_the_wheel_hop() {
    let worst = run(10.0, 0.05e-3, 0.0);
    eprintln!("worst relative error {worst:.2e}");
}

#[test]
fn large_stroke_with_the_constants_averaged_over_it() {
    let worst = run(1.5, 6e-3, 6e-3);
    eprintln!("worst relative error {worst:.2e}");
}

#[test]
fn the_constants_at_the_mean_position_miss_a_large_stroke() {
    // Why --kv-amp-mm exists: at 6 mm the prototype's centred constants understate the damping
    // the coil-by-coil model gives by far more than 1 %.
    let d = TubularDamper::default();
    let ((c_dyn, _), (c_one, _)) = compare(&d, Connection::Standard, 0.3, 1.5, 6e-3, 0.0);
    eprintln!("centred constants at 6 mm: {c_one:.2} vs {c_dyn:.2} N s/m");
    assert!(c_one < 0.9 * c_dyn);
}
