//! Twin-tube damper against closed-form limits, invariants and the calibrated default.

use hevis_hydraulics::flow::transition_pressure;
use hevis_hydraulics::harmonic::{HarmonicOptions, Method};
use hevis_hydraulics::twin_tube::{ExternalValve, Orifice, ValveDirection};
use hevis_hydraulics::{Harmonic, HydraulicsError, TwinTubeDamper, TwinTubeParams};

fn run(
    params: TwinTubeParams,
    amplitude: f64,
    frequency: f64,
) -> hevis_hydraulics::HarmonicResponse {
    let damper = TwinTubeDamper::new(params).expect("valid parameters");
    damper
        .simulate_harmonic(
            Harmonic::new(amplitude, frequency).unwrap(),
            &HarmonicOptions::default(),
        )
        .expect("simulation runs")
}

/// Only the two laminar paths and a wide, short reservoir passage; every valve shut.
fn laminar_only() -> TwinTubeParams {
    let mut p = TwinTubeParams::default();
    p.piston_orifice.area = 0.0;
    p.piston_rebound_valve.max_area = 0.0;
    p.piston_compression_valve.max_area = 0.0;
    p.compression_valve.max_area = 0.0;
    p.intake_valve.max_area = 0.0;
    p.external_valve.opening = 0.0;
    p.reservoir_passage = Orifice {
        discharge_coefficient: 0.7,
        area: 1000e-6,
    };
    // wide enough that neither chamber D (extension) nor E (compression) cavitates
    p.piston_leakage = 2e-10;
    p.base_leakage = 1e-10;
    p
}

/// With incompressible oil and only laminar paths, continuity fixes every flow by the rod's
/// velocity: `q_DE = -A_E v` through the piston leakage and `q_DC = -A_r v` through the base
/// bleed, so `F = (P_gas(x) - P_at) A_r - (A_E^2 / G_p + A_r^2 / G_b) v` exactly: the damping
/// depends on neither frequency nor amplitude. The wide reservoir passage adds `A_r^2 / G_cb`
/// with its laminar conductance (about 1e-3 N s/m here), and a stiff oil (K = 1.5e10 Pa)
/// brings the model to the limit: the Maxwell correction `(w c / k)^2` is below 1e-7 and the
/// density ratios of eq 2.33-2.34 differ from one by `dP / K`, about 3e-6 (measured: the
/// residual is -3e-5 at K = 1.5e10 and -3e-6 at 1.5e11, converged in tolerance).
#[test]
fn laminar_limit_is_exact_closed_form() {
    let mut p = laminar_only();
    p.oil.bulk_modulus = 1.5e11;
    let damper = TwinTubeDamper::new(p).unwrap();
    let a_r = damper.rod_area();
    let passage = &p.reservoir_passage;
    let p_t = transition_pressure(
        p.oil.critical_reynolds,
        p.oil.dynamic_viscosity,
        p.oil.density,
        passage.discharge_coefficient,
        passage.area,
    );
    let g_passage =
        passage.discharge_coefficient * passage.area * (2.0 / p.oil.density).sqrt() / p_t.sqrt();
    let expected = damper.annulus_area().powi(2) / p.piston_leakage
        + a_r.powi(2) / p.base_leakage
        + a_r.powi(2) / g_passage;
    let options = HarmonicOptions {
        relative_tolerance: 1e-10,
        ..Default::default()
    };
    for (amplitude, frequency) in [(4e-3, 10.0), (1e-3, 5.0), (3e-3, 15.0)] {
        let r = damper
            .simulate_harmonic(Harmonic::new(amplitude, frequency).unwrap(), &options)
            .unwrap();
        let c = r.equivalent_damping();
        eprintln!(
            "laminar {amplitude} m {frequency} Hz: {c} vs {expected}: {:.2e}",
            c / expected - 1.0
        );
        assert!(
            (c / expected - 1.0).abs() < 1e-5,
            "{amplitude} m {frequency} Hz: {c} vs {expected}"
        );
    }
}

/// At the real bulk modulus the oil columns are springs `k = K A^2 / V` in series with the
/// laminar dampers (Maxwell elements), which lowers the equivalent damping by about
/// `(w c / k)^2`; the check is that the model's drop has that size.
#[test]
fn compressibility_correction_has_maxwell_size() {
    let p = laminar_only();
    let damper = TwinTubeDamper::new(p).unwrap();
    let c_piston = damper.annulus_area().powi(2) / p.piston_leakage;
    let c_base = damper.rod_area().powi(2) / p.base_leakage;
    let w = 2.0 * std::f64::consts::PI * 10.0;
    // chamber E alone loads the piston leakage; D and C in series load both, so bound the
    // correction between the smallest and largest oil-column stiffness
    let k_e = p.oil.bulk_modulus * damper.annulus_area().powi(2) / p.extension_chamber_volume;
    let k_c = p.oil.bulk_modulus * damper.rod_area().powi(2) / p.reservoir_lower_volume;
    let upper = (w * c_piston / k_e).powi(2) + (w * c_base / k_c).powi(2) + 1e-4;
    let r = run(p, 4e-3, 10.0);
    let drop = 1.0 - r.equivalent_damping() / (c_piston + c_base);
    assert!(
        drop > 0.0 && drop < 4.0 * upper,
        "drop {drop} bound {upper}"
    );
}

#[test]
fn oil_mass_is_conserved() {
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).unwrap();
    let mass0 = damper.oil_mass(0.0, &damper.rest_state());
    let r = damper
        .simulate_harmonic(
            Harmonic::new(4e-3, 10.0).unwrap(),
            &HarmonicOptions {
                relative_tolerance: 1e-10,
                ..Default::default()
            },
        )
        .unwrap();
    let mut worst: f64 = 0.0;
    for (s, pressures) in r.samples.iter().zip(r.sample_states()) {
        worst = worst.max((damper.oil_mass(s.displacement, pressures) / mass0 - 1.0).abs());
    }
    // The mass-conserving form keeps the total to integration accuracy (measured 4e-11 at
    // rtol 1e-10 with BDF).
    eprintln!("oil mass drift {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn default_damper_meets_the_thesis_damping() {
    let c10 = run(TwinTubeParams::default(), 4e-3, 10.0).equivalent_damping();
    assert!((c10 / 1300.0 - 1.0).abs() < 0.05, "10 Hz: {c10}");
    for f in [5.0, 15.0] {
        let c = run(TwinTubeParams::default(), 4e-3, f).equivalent_damping();
        assert!((c / c10 - 1.0).abs() < 0.15, "{f} Hz: {c} against {c10}");
    }
}

#[test]
fn quadrature_energy_matches_loop_area() {
    let r = run(TwinTubeParams::default(), 4e-3, 10.0);
    let exact = r.dissipated_energy_per_cycle();
    let sampled = r.loop_area_energy();
    // trapezoid on 200 samples of a smooth loop
    assert!((sampled / exact - 1.0).abs() < 2e-3, "{sampled} vs {exact}");
    // the recorded cycle is settled: the last settling cycle agrees
    let before = r.cycles[r.settle_cycles - 1].dissipated_energy;
    assert!((before / exact - 1.0).abs() < 1e-4, "{before} vs {exact}");
}

#[test]
fn explicit_and_implicit_agree_and_explicit_needs_many_more_steps() {
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).unwrap();
    let ex = Harmonic::new(4e-3, 10.0).unwrap();
    let base = HarmonicOptions {
        settle_cycles: 1,
        relative_tolerance: 1e-7,
        ..Default::default()
    };
    let implicit = damper.simulate_harmonic(ex, &base).unwrap();
    let explicit = damper
        .simulate_harmonic(
            ex,
            &HarmonicOptions {
                method: Method::Tsit45,
                ..base
            },
        )
        .unwrap();
    let (ci, ce) = (implicit.equivalent_damping(), explicit.equivalent_damping());
    eprintln!(
        "implicit {ci} ({:?}) explicit {ce} ({:?})",
        implicit.stats, explicit.stats
    );
    assert!((ci / ce - 1.0).abs() < 1e-4, "{ci} vs {ce}");
    assert!(
        explicit.stats.steps > 20 * implicit.stats.steps,
        "{:?} vs {:?}",
        explicit.stats,
        implicit.stats
    );
}

#[test]
fn opening_the_external_valve_lowers_damping() {
    let mut last = f64::INFINITY;
    for opening in [0.0, 0.5, 1.0] {
        let mut p = TwinTubeParams::default();
        p.external_valve = ExternalValve {
            opening,
            direction: ValveDirection::Both,
            ..p.external_valve
        };
        let c = run(p, 4e-3, 10.0).equivalent_damping();
        assert!(c < last, "opening {opening}: {c} not below {last}");
        last = c;
    }
}

#[test]
fn static_force_is_gas_charge_on_rod() {
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).unwrap();
    let p = damper.params();
    let f = damper.force(&damper.rest_state());
    let expected = (p.gas_pressure - p.atmospheric_pressure) * damper.rod_area();
    assert!((f - expected).abs() < 1e-9 * expected);
}

#[test]
fn bad_parameters_are_named() {
    let p = TwinTubeParams {
        gas_volume: -1e-6,
        ..Default::default()
    };
    assert!(matches!(
        TwinTubeDamper::new(p),
        Err(HydraulicsError::BadParameter {
            name: "gas_volume",
            ..
        })
    ));
    let p = TwinTubeParams {
        gas_pressure: 0.9e5,
        ..Default::default()
    };
    let e = TwinTubeDamper::new(p).unwrap_err();
    assert!(
        matches!(
            e,
            HydraulicsError::BelowAtmospheric {
                name: "gas_pressure",
                ..
            }
        ),
        "{e}"
    );
    let mut p = TwinTubeParams::default();
    p.compression_valve.max_area = -1e-6;
    let e = TwinTubeDamper::new(p).unwrap_err();
    assert!(e.to_string().contains("compression_valve.max_area"), "{e}");
    let mut p = TwinTubeParams::default();
    p.rod_diameter = p.piston_diameter;
    assert!(matches!(
        TwinTubeDamper::new(p),
        Err(HydraulicsError::Inconsistent(_))
    ));
    let damper = TwinTubeDamper::new(TwinTubeParams::default()).unwrap();
    let e = damper
        .simulate_harmonic(
            Harmonic::new(0.5, 10.0).unwrap(),
            &HarmonicOptions::default(),
        )
        .unwrap_err();
    assert!(e.to_string().contains("amplitude"), "{e}");
    assert!(Harmonic::new(4e-3, -1.0).is_err());
    assert!(Harmonic::new(f64::NAN, 1.0).is_err());
}

/// The damper against an independent implementation of the same equations in Python,
/// integrated by scipy's Radau IIA at rtol 1e-10 (scripts/reference_twin_tube.py).
#[test]
fn matches_scipy_peer() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/twin_tube_scipy.csv"
    );
    let mut reader = csv::Reader::from_path(path).expect("reference data");
    let mut count = 0;
    for row in reader.records() {
        let row = row.expect("row");
        let case = &row[0];
        let frequency: f64 = row[1].parse().unwrap();
        let amplitude: f64 = row[2].parse().unwrap();
        let c_ref: f64 = row[3].parse().unwrap();
        let mean_ref: f64 = row[4].parse().unwrap();
        let mut p = TwinTubeParams::default();
        match case {
            "default" => {}
            "external_valve_both_open" => {
                p.external_valve.direction = ValveDirection::Both;
                p.external_valve.opening = 1.0;
            }
            "gas_pressure_2e5" => p.gas_pressure = 2.0e5,
            other => panic!("unknown case {other}"),
        }
        let damper = TwinTubeDamper::new(p).unwrap();
        let options = HarmonicOptions {
            settle_cycles: 3,
            relative_tolerance: 1e-9,
            ..Default::default()
        };
        let r = damper
            .simulate_harmonic(Harmonic::new(amplitude, frequency).unwrap(), &options)
            .unwrap();
        let c = r.equivalent_damping();
        eprintln!(
            "scipy {case} {frequency} Hz: c_eq {c} vs {c_ref} ({:.1e}), mean force {} vs {mean_ref}",
            c / c_ref - 1.0,
            r.mean_force()
        );
        assert!(
            (c / c_ref - 1.0).abs() < 1e-5,
            "{case} {frequency}: {c} vs {c_ref}"
        );
        assert!(
            (r.mean_force() - mean_ref).abs() < 1e-3,
            "{case} {frequency}: mean {} vs {mean_ref}",
            r.mean_force()
        );
        count += 1;
    }
    assert_eq!(count, 5);
}

/// A damper whose bleeds are far too tight pulls chamber D below zero absolute pressure in
/// extension: the run reports that (or the integrator's failure on it), never numbers.
#[test]
fn cavitation_is_an_error_not_a_number() {
    let mut p = laminar_only();
    p.piston_leakage = 1e-12;
    p.base_leakage = 1e-12;
    let damper = TwinTubeDamper::new(p).unwrap();
    let e = damper
        .simulate_harmonic(
            Harmonic::new(4e-3, 10.0).unwrap(),
            &HarmonicOptions::default(),
        )
        .unwrap_err();
    eprintln!("{e}");
    assert!(
        matches!(
            e,
            HydraulicsError::Cavitation { .. } | HydraulicsError::Integration { .. }
        ),
        "{e}"
    );
}
