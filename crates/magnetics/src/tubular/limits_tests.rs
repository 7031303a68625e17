use super::*;
use crate::demag::tests::coil_axis;
use crate::tubular::{Connection, DynamicOptions};

fn settings() -> ThermalSettings {
    ThermalSettings {
        ambient: thermal::DEFAULT_AMBIENT_C,
        winding_limit: thermal::DEFAULT_LIMIT_C,
        heat_transfer: thermal::DEFAULT_HEAT_TRANSFER,
        winding_conductivity: thermal::DEFAULT_WINDING_CONDUCTIVITY,
    }
}

/// The prototype at 15 Hz and 12.7 mm (the FEM design point), a load of `r_ext` ohm.
fn excitation(r_ext: f64, connection: Connection) -> Excitation {
    Excitation {
        frequency: 15.0,
        amplitude: 12.7e-3 / 4.0,
        load_resistance: r_ext,
        connection,
    }
}

/// The network from the geometry by hand: radial conduction `r_a..r_c` over `tau / 3`, then
/// convection from `2 pi r_p tau / 3`.
fn network_by_hand(s: &ThermalSettings) -> (f64, f64) {
    let d = TubularDamper::default();
    let (ri, ro, rp, l) = (
        d.coil_inner_radius,
        d.tube_inner_radius,
        d.tube_outer_radius,
        d.pitch / 3.0,
    );
    let (a2, b2) = (ri * ri, ro * ro);
    let w = b2 - a2;
    let r_wh = (0.25 - a2 / (2.0 * w) + a2 * a2 * (ro / ri).ln() / (w * w))
        / (2.0 * core::f64::consts::PI * s.winding_conductivity * l);
    let r_ha = 1.0 / (s.heat_transfer * 2.0 * core::f64::consts::PI * rp * l);
    (r_wh, r_ha)
}

#[test]
fn the_hot_point_is_the_networks_steady_state_at_its_own_current() {
    let s = settings();
    let (r_wh, r_ha) = network_by_hand(&s);
    let design = TubularDamper::default();
    let r20 = design.build().unwrap().coil_resistance;
    let mut ws = Workspace::default();
    for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
        for (model, r_ext) in [
            (Model::Lumped, 0.0),
            (Model::Lumped, 8.0),
            (Model::Lumped, 200.0),
            (Model::Coupled, 4.0),
            (Model::Dynamic(DynamicOptions::default()), 0.0),
            (Model::CoupledDynamic(DynamicOptions::default()), 2.0),
        ] {
            let e = excitation(r_ext, connection);
            let hot = hot_operating_point(&design, &e, model, &s, &mut ws)
                .unwrap()
                .unwrap();
            let i = hot.performance.coil_current_rms;
            // The closed form of the network at that current: T_w = (T_a + g (1 - 20 a)) /
            // (1 - g a), g = I² R_20 (R_wh + R_ha).
            let g = i * i * r20 * (r_wh + r_ha);
            let want = (s.ambient + g * (1.0 - 20.0 * 0.00393)) / (1.0 - g * 0.00393);
            assert!(
                (hot.winding - want).abs() < 1e-9,
                "{connection:?} {model:?} {r_ext}: {} vs {want}",
                hot.winding
            );
            let loss = i * i * r20 * (1.0 + 0.00393 * (want - 20.0));
            assert!((hot.housing - (s.ambient + loss * r_ha)).abs() < 1e-9);
            assert!(
                (hot.machine.coil_resistance / (r20 * (1.0 + 0.00393 * (hot.winding - 20.0)))
                    - 1.0)
                    .abs()
                    < 1e-12
            );
            assert!(hot.winding > s.ambient, "{}", hot.winding);
        }
    }
}

#[test]
fn the_continuous_current_heats_the_winding_to_the_limit() {
    let s = settings();
    let (r_wh, r_ha) = network_by_hand(&s);
    let design = TubularDamper::default();
    let r20 = design.build().unwrap().coil_resistance;
    let mut ws = Workspace::default();
    for limit in [100.0, 155.0, 180.0] {
        let s = ThermalSettings {
            winding_limit: limit,
            ..s
        };
        let e = excitation(0.0, Connection::Standard);
        let r = continuous_rating(&design, &e, Model::Lumped, &s, &mut ws)
            .unwrap()
            .unwrap();
        // The network's steady temperature at I_c, by the fixed point T -> T_a + I² R(T) R_th.
        let mut t = s.ambient;
        for _ in 0..500 {
            t = s.ambient
                + r.current * r.current * r20 * (1.0 + 0.00393 * (t - 20.0)) * (r_wh + r_ha);
        }
        assert!((t - limit).abs() < 1e-6, "{limit}: {t}");
        // At the rated velocity the hot design's most loaded coil carries I_c: a stroke of
        // that velocity amplitude evaluated directly.
        let at = Excitation {
            amplitude: r.velocity / e.omega(),
            ..e
        };
        let hot = design.at_temperature(r.state.machine.coil_inductance, limit, r.state.housing);
        let machine = hot.build().unwrap();
        let (p, _) = perform(&machine, &at, Model::Lumped, None, &mut ws).unwrap();
        assert!((p.coil_current_rms / r.current - 1.0).abs() < 1e-12);
        assert!((p.force_max / r.force - 1.0).abs() < 1e-12);
    }
}

#[test]
fn the_most_loaded_coil_agrees_between_the_closed_form_and_the_time_domain() {
    // At a small stroke the dynamic model's sampled coil currents (the delta windings' sum of
    // differential and circulating currents formed in the time domain) tend to the phasors.
    let design = TubularDamper {
        armature_offset: 2e-3,
        ..TubularDamper::default()
    };
    let machine = design.build().unwrap();
    let mut ws = Workspace::default();
    for connection in [Connection::Standard, Connection::Star, Connection::Delta] {
        let e = Excitation {
            frequency: 40.0,
            amplitude: 1e-6,
            load_resistance: 3.0,
            connection,
        };
        let (lumped, _) = perform(&machine, &e, Model::Lumped, None, &mut ws).unwrap();
        let options = DynamicOptions {
            steps_per_cycle: 4096,
            cycles: 1,
        };
        let (dynamic, _) = perform(&machine, &e, Model::Dynamic(options), None, &mut ws).unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(
            rel(dynamic.coil_current_rms, lumped.coil_current_rms) < 1e-4,
            "{connection:?}: {} {}",
            dynamic.coil_current_rms,
            lumped.coil_current_rms
        );
        assert!(rel(dynamic.coil_current_peak, lumped.coil_current_peak) < 1e-4);
        // The same with the coils' mutual inductance: mesh currents mapped to the coils.
        let (coupled, _) = perform(&machine, &e, Model::Coupled, None, &mut ws).unwrap();
        let (coupled_dynamic, _) =
            perform(&machine, &e, Model::CoupledDynamic(options), None, &mut ws).unwrap();
        assert!(
            rel(coupled_dynamic.coil_current_rms, coupled.coil_current_rms) < 1e-4,
            "{connection:?}: {} {}",
            coupled_dynamic.coil_current_rms,
            coupled.coil_current_rms
        );
        assert!(rel(coupled_dynamic.coil_current_peak, coupled.coil_current_peak) < 1e-4);
    }
}

#[test]
fn the_coils_reverse_field_on_the_axis_matches_the_closed_form() {
    let design = TubularDamper {
        shaft_radius: 0.0,
        ..TubularDamper::default()
    };
    let machine = design.build().unwrap();
    let coils = coil_bodies(&machine, 2.5);
    assert_eq!(coils.len(), 15);
    let rule = GaussLegendre::new(24).unwrap();
    for (low, high, _) in magnet_spans(&machine) {
        for f in [0.01, 0.3, 0.5, 0.77, 0.99] {
            let z = low + f * (high - low);
            let want: f64 = coils
                .iter()
                .map(|b| match b {
                    Body::Coil(c) => coil_axis(c, z).abs(),
                    Body::Magnet(_) => unreachable!(),
                })
                .sum::<f64>()
                / MU0;
            let got = coil_reverse_field(&coils, 0.0, z, &rule);
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "z = {z}: {got} vs {want}"
            );
        }
    }
    // The magnets sit between the poles: three of them, 19.05 mm long, alternating.
    let spans = magnet_spans(&machine);
    assert_eq!(spans.len(), 3);
    let g = machine.geometry;
    assert!((spans[0].1 - spans[0].0 - g.magnet_length).abs() < 1e-15);
    assert!((spans[1].0 - spans[0].1 - g.pole_length).abs() < 1e-15);
    assert_eq!((spans[0].2, spans[1].2), (1.0, -1.0));
}

#[test]
fn a_damper_driven_past_the_knee_has_a_negative_margin() {
    let machine = TubularDamper::default().build().unwrap();
    let grade = MagnetGrade::n42();
    let rule = shared_rule(DEFAULT_COIL_ORDER);
    let own = -machine.circuit.magnet_field_strength;
    let cold = demag_margin(&machine, &grade, 20.0, 0.0, 6, rule);
    // No current: the circuit's own operating point alone.
    assert!((cold - (955e3 - own)).abs() < 1e-6, "{cold}");
    let working = demag_margin(&machine, &grade, 60.0, 5.0, 6, rule);
    let driven = demag_margin(&machine, &grade, 60.0, 500.0, 6, rule);
    eprintln!("margins: cold {cold}, 5 A at 60 C {working}, 500 A at 60 C {driven} A/m");
    assert!(cold > working && working > 0.0, "{working}");
    assert!(driven < 0.0, "{driven}");
    // The coils' share is linear in the current.
    let at = |i: f64| demag_margin(&machine, &grade, 60.0, i, 6, rule);
    let (m0, m1, m2) = (at(0.0), at(100.0), at(200.0));
    assert!(((m0 - m2) / (m0 - m1) - 2.0).abs() < 1e-12);
}

#[test]
fn no_steady_temperature_past_the_magnets_curie_point() {
    // A large load makes the coil's loss grow with its resistance; at 100 Hz and 0.5 m the
    // housing would pass 310 C before the loss balanced: no steady state.
    let design = TubularDamper::default();
    let mut ws = Workspace::default();
    let e = Excitation {
        frequency: 100.0,
        amplitude: 0.5,
        load_resistance: 100.0,
        connection: Connection::Standard,
    };
    let none = hot_operating_point(&design, &e, Model::Lumped, &settings(), &mut ws).unwrap();
    assert!(none.is_none(), "{none:?}");
    // Cooled hard enough, the same stroke settles.
    let cooled = ThermalSettings {
        heat_transfer: 1e6,
        winding_conductivity: 1e4,
        ..settings()
    };
    let hot = hot_operating_point(&design, &e, Model::Lumped, &cooled, &mut ws)
        .unwrap()
        .unwrap();
    assert!(
        hot.housing < 310.0 && hot.winding > cooled.ambient,
        "{hot:?}"
    );
}
