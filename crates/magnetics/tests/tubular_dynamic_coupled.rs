//! The coil-by-coil time-domain model with the full inductance matrix
//! ([`hevis_magnetics::tubular::dynamic_coupled`]): with the mutual terms zeroed it is the
//! uncoupled time-domain model of every connection, and at a small stroke it is the coupled
//! phasor closed form (a different method: complex Gaussian elimination, no time stepping).

use hevis_magnetics::tubular::coupled::{coil_coupling, inductance_matrix, small_stroke_at_mean};
use hevis_magnetics::tubular::dynamic::simulate;
use hevis_magnetics::tubular::dynamic_coupled::simulate_coupled;
use hevis_magnetics::tubular::{
    Connection, DynamicOptions, InductanceModel, Performance, TubularDamper, Workspace,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

fn agree(got: &Performance, want: &Performance, tol: f64, tag: &str) {
    for (name, g, w) in [
        ("force_max", got.force_max, want.force_max),
        ("damping_energy", got.damping_energy, want.damping_energy),
        ("power_load_mean", got.power_load_mean, want.power_load_mean),
        ("power_load_rms", got.power_load_rms, want.power_load_rms),
        (
            "power_copper_mean",
            got.power_copper_mean,
            want.power_copper_mean,
        ),
    ] {
        assert!(close(g, w, tol), "{tag}: {name} {g} against {w}");
    }
}

fn designs() -> [TubularDamper; 3] {
    [
        TubularDamper::default(),
        TubularDamper::built_prototype(),
        TubularDamper {
            inductance: InductanceModel::Alpha(0.00321),
            armature_offset: 2e-3,
            coils_per_phase: 3,
            ..TubularDamper::default()
        },
    ]
}

#[test]
fn zero_mutual_terms_give_the_uncoupled_time_domain_model() {
    let options = DynamicOptions::default();
    let mut ws = Workspace::default();
    for design in designs() {
        let machine = design.build().unwrap();
        let mut none = vec![0.0; machine.layout.coils()];
        none[0] = 1.0;
        let matrix = inductance_matrix(&machine, &none);
        for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
            for &r_ext in &[0.0, 3.0, 40.0] {
                for &(f, amp) in &[(1.0, 4e-3), (10.0, 4.03e-3), (100.0, 12e-3)] {
                    let (want, want_short) =
                        simulate(&machine, connection, r_ext, f, amp, &options, &mut ws).unwrap();
                    let (got, got_short) = simulate_coupled(
                        &machine, &matrix, connection, r_ext, f, amp, &options, &mut ws,
                    )
                    .unwrap();
                    let tag = format!("{connection:?} r_ext={r_ext} f={f}");
                    assert!(close(got_short, want_short, 1e-9), "{tag}: short");
                    agree(&got, &want, 1e-9, &tag);
                }
            }
        }
    }
}

#[test]
fn a_small_stroke_gives_the_coupled_closed_form() {
    // The closed form linearises the flux profile at the mean position. For the two centred
    // designs at 2 um the uncoupled time-domain model meets its own closed form to 1e-7; the
    // design 2 mm off centre sits where the profile's slope changes, and there even the
    // uncoupled models differ by 3e-4 (a property of the profile, not of the coupling), so it
    // is left out here (it is in the zero-coupling test above).
    let options = DynamicOptions {
        steps_per_cycle: 8192,
        cycles: 1,
    };
    let mut ws = Workspace::default();
    let amp = 2e-6;
    for design in &designs()[..2] {
        let machine = design.build().unwrap();
        let coupling = coil_coupling(&machine).unwrap();
        assert!(
            coupling[1] > 0.1,
            "adjacent coils share flux: {}",
            coupling[1]
        );
        let matrix = inductance_matrix(&machine, &coupling);
        for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
            for &r_ext in &[0.0, 3.0, 40.0] {
                for &f in &[10.0, 100.0] {
                    let omega = core::f64::consts::TAU * f;
                    let (want, want_short) =
                        small_stroke_at_mean(&machine, &matrix, connection, r_ext, omega, amp)
                            .unwrap();
                    let (got, got_short) = simulate_coupled(
                        &machine, &matrix, connection, r_ext, f, amp, &options, &mut ws,
                    )
                    .unwrap();
                    let tag = format!("{connection:?} r_ext={r_ext} f={f}");
                    assert!(
                        close(got_short, want_short, 1e-5),
                        "{tag}: short {got_short} against {want_short}"
                    );
                    // The RMS of the load power is not a phasor quantity in the same way for
                    // a sampled signal; force, damping and mean powers are.
                    for (name, g, w) in [
                        ("force_max", got.force_max, want.force_max),
                        ("damping_energy", got.damping_energy, want.damping_energy),
                        ("power_load_mean", got.power_load_mean, want.power_load_mean),
                        (
                            "power_copper_mean",
                            got.power_copper_mean,
                            want.power_copper_mean,
                        ),
                        ("power_load_rms", got.power_load_rms, want.power_load_rms),
                    ] {
                        if w == 0.0 {
                            assert!(g.abs() < 1e-12, "{tag}: {name} {g}");
                        } else {
                            assert!(close(g, w, 1e-5), "{tag}: {name} {g} against {w}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn a_singular_matrix_is_reported() {
    let machine = TubularDamper::default().build().unwrap();
    let coils = machine.layout.coils();
    // Every coupling 1: all coils share one flux, the matrix has rank one.
    let matrix = inductance_matrix(&machine, &vec![1.0; coils]);
    let mut ws = Workspace::default();
    let err = simulate_coupled(
        &machine,
        &matrix,
        Connection::Standard,
        3.0,
        10.0,
        4e-3,
        &DynamicOptions::default(),
        &mut ws,
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("positive on every mesh through a coil"),
        "{err}"
    );
}
