//! The coil-by-coil damper with the full inductance matrix ([`hevis_magnetics::tubular::coupled`]):
//! with the mutual terms zeroed it is today's uncoupled model, the air-core matrix is symmetric
//! and positive definite, and the figure 3.11 comparison of the connections with coupling
//! (printed with --nocapture; docs/damper.md quotes it).

use hevis_magnetics::inductance::is_positive_definite;
use hevis_magnetics::tubular::coupled::{coil_coupling, inductance_matrix, small_stroke_at_mean};
use hevis_magnetics::tubular::{
    evaluate, Connection, Excitation, InductanceModel, Model, TubularDamper,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn zero_mutual_terms_reduce_to_the_uncoupled_model() {
    for design in [
        TubularDamper::default(),
        TubularDamper::built_prototype(),
        TubularDamper {
            inductance: InductanceModel::Alpha(0.00321),
            armature_offset: 2e-3,
            coils_per_phase: 3,
            ..TubularDamper::default()
        },
    ] {
        let machine = design.build().unwrap();
        let mut none = vec![0.0; machine.layout.coils()];
        none[0] = 1.0;
        let matrix = inductance_matrix(&machine, &none);
        for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
            for &r_ext in &[0.0, 3.0, 40.0] {
                for &f in &[1.0, 10.0, 100.0] {
                    let omega = core::f64::consts::TAU * f;
                    let (want, want_short) =
                        machine.small_stroke(connection, r_ext, omega, 3.82e-3);
                    let (got, got_short) =
                        small_stroke_at_mean(&machine, &matrix, connection, r_ext, omega, 3.82e-3)
                            .unwrap();
                    let tag = format!("{connection:?} r_ext={r_ext} f={f}");
                    assert!(close(got_short, want_short, 1e-12), "{tag}: short");
                    assert!(close(got.force_max, want.force_max, 1e-12), "{tag}: force");
                    assert!(
                        close(got.damping_energy, want.damping_energy, 1e-12),
                        "{tag}"
                    );
                    assert!(
                        close(got.power_load_mean, want.power_load_mean, 1e-12),
                        "{tag}"
                    );
                    assert!(
                        close(got.power_load_rms, want.power_load_rms, 1e-12),
                        "{tag}"
                    );
                    assert!(
                        close(got.power_copper_mean, want.power_copper_mean, 1e-12),
                        "{tag}: copper {} {}",
                        got.power_copper_mean,
                        want.power_copper_mean
                    );
                }
            }
        }
    }
}

#[test]
fn the_damper_matrix_is_symmetric_and_positive_definite() {
    for design in [
        TubularDamper::default(),
        TubularDamper {
            inductance: InductanceModel::Wheeler,
            scale: 2.0,
            ..TubularDamper::default()
        },
        TubularDamper {
            inductance: InductanceModel::Alpha(0.00321),
            coils_per_phase: 16,
            ..TubularDamper::default()
        },
    ] {
        let machine = design.build().unwrap();
        let k = coil_coupling(&machine).unwrap();
        let n = machine.layout.coils();
        assert_eq!(k[0], 1.0);
        for d in 1..n {
            assert!(k[d] > 0.0 && k[d] < k[d - 1], "k[{d}] = {}", k[d]);
        }
        let m = inductance_matrix(&machine, &k);
        for i in 0..n {
            for j in 0..n {
                assert_eq!(m[i * n + j], m[j * n + i]);
            }
        }
        assert!(is_positive_definite(&m, n), "{n} coils");
        eprintln!(
            "coupling of the prototype's coils by distance: {:?}",
            &k[..5]
        );
    }
}

#[test]
fn coupling_lets_delta_load_power_depart_from_star() {
    // The built prototype at figure 3.11's 10 Hz, loads r = R_ext / (5 R_coil); a mean armature
    // position off centre so that the phase EMFs do not sum to zero.
    let built = TubularDamper::built_prototype();
    let r_coil = built.build().unwrap().coil_resistance;
    for &offset in &[0.0, 2e-3, 25.4e-3 / 6.0] {
        let design = TubularDamper {
            armature_offset: offset,
            ..built.clone()
        };
        for &r in &[0.0, 0.3, 1.0, 3.0] {
            let mut out = Vec::new();
            for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
                let branch = if connection == Connection::Standard {
                    r_coil
                } else {
                    5.0 * r_coil
                };
                let ex = Excitation {
                    frequency: 10.0,
                    amplitude: 4.03e-3,
                    load_resistance: r * branch,
                    connection,
                };
                let plain = evaluate(&design, &ex, Model::Lumped).unwrap();
                let coupled = evaluate(&design, &ex, Model::Coupled).unwrap();
                assert!(coupled.force_max_n.is_finite() && coupled.force_max_n > 0.0);
                out.push((plain, coupled));
            }
            eprintln!(
                "offset {:.2} mm r = {r}: F std {:.2}/{:.2} star {:.2}/{:.2} delta {:.2}/{:.2} N; \
                 P std {:.4}/{:.4} star {:.4}/{:.4} delta {:.4}/{:.4} W (uncoupled/coupled)",
                offset * 1e3,
                out[0].0.force_max_n,
                out[0].1.force_max_n,
                out[1].0.force_max_n,
                out[1].1.force_max_n,
                out[2].0.force_max_n,
                out[2].1.force_max_n,
                out[0].0.power_mean_w,
                out[0].1.power_mean_w,
                out[1].0.power_mean_w,
                out[1].1.power_mean_w,
                out[2].0.power_mean_w,
                out[2].1.power_mean_w,
            );
            if r > 0.0 {
                // Uncoupled, delta's load power is star's exactly.
                assert!(close(out[1].0.power_mean_w, out[2].0.power_mean_w, 1e-12));
            }
        }
    }
}
