//! The winding module against published wire tables and closed forms.

use hevis_magnetics::winding::*;

mod common;
use common::rel;

/// ASTM B258 / standard AWG table, bare diameters in mm (4 significant digits as published).
const AWG_TABLE_MM: [(f64, f64); 8] = [
    (0.0, 8.251),
    (4.0, 5.189),
    (10.0, 2.588),
    (20.0, 0.8118),
    (28.0, 0.3211),
    (30.0, 0.2546),
    (36.0, 0.1270),
    (40.0, 0.07987),
];

#[test]
fn awg_diameters_match_the_published_table() {
    for (gauge, mm) in AWG_TABLE_MM {
        let d = awg_diameter(gauge).expect("in range");
        assert!(
            rel(d, mm * 1e-3) < 6e-4,
            "AWG {gauge}: {d} m vs table {mm} mm"
        );
    }
    // The defining point of the law is exact.
    assert_eq!(awg_diameter(36.0).unwrap(), 0.127e-3);
}

#[test]
fn awg_outside_0_to_40_is_an_error() {
    for bad in [-1.0, 40.5, 41.0, f64::NAN, f64::INFINITY] {
        let err = awg_diameter(bad).unwrap_err();
        assert!(
            matches!(err, WindingError::AwgOutOfRange(_)),
            "{bad}: {err}"
        );
        assert!(err.to_string().contains("AWG"), "{err}");
    }
}

#[test]
fn resistance_per_metre_matches_the_wire_table() {
    // AWG 28 annealed copper at 100 % IACS (5.8001e7 S/m): 212.9 ohm/km in the AWG table.
    let window = CoilWindow::new(
        0.5 / core::f64::consts::TAU - 1e-4,
        0.5 / core::f64::consts::TAU + 1e-4,
        1e-2,
    )
    .unwrap();
    // One turn of mean length 0.5 m... use the pure wire formula through a one-turn winding.
    let d = awg_diameter(28.0).unwrap();
    let winding = Winding::new(window, d, TurnsSpec::Given(1.0), 5.8001e7).unwrap();
    assert!(rel(winding.wire_length(), 0.5) < 1e-12);
    let ohm_per_km = winding.resistance() / winding.wire_length() * 1e3;
    assert!(rel(ohm_per_km, 212.9) < 1e-3, "{ohm_per_km} ohm/km");
}

#[test]
fn turns_from_fill_floor_and_reported_fill() {
    let window = CoilWindow::new(20.4e-3, 24.27e-3, 25.4e-3 / 3.0).unwrap();
    let d = awg_diameter(28.0).unwrap();
    let w = Winding::new(window, d, TurnsSpec::FromFill(0.68), 5.96e7).unwrap();
    // 0.68 * 3.87 mm * 8.4667 mm / (pi/4 * 0.32108^2 mm^2) = 275.2 -> 275.
    assert_eq!(w.turns, 275.0);
    assert!(w.fill_factor() <= 0.68 && w.fill_factor() > 0.679);
    // Copper mass = density * copper volume.
    let volume = w.wire_area() * w.wire_length();
    assert!(rel(w.copper_mass(COPPER_DENSITY), 8960.0 * volume) < 1e-15);
    // alpha of eq 2.50 (corrected) is the long-solenoid L over R, exactly.
    assert!(rel(w.alpha(), w.long_solenoid_inductance() / w.resistance()) < 1e-12);
}

#[test]
fn bad_windings_are_typed_errors() {
    let window = CoilWindow::new(20.4e-3, 24.27e-3, 8.4e-3).unwrap();
    let d = awg_diameter(28.0).unwrap();
    assert!(matches!(
        Winding::new(window, d, TurnsSpec::Given(2.5), 5.96e7),
        Err(WindingError::BadTurns(_))
    ));
    assert!(matches!(
        Winding::new(window, d, TurnsSpec::Given(1000.0), 5.96e7),
        Err(WindingError::Overfilled { .. })
    ));
    assert!(matches!(
        Winding::new(window, d, TurnsSpec::FromFill(0.95), 5.96e7),
        Err(WindingError::BadFillFactor(_))
    ));
    assert!(matches!(
        Winding::new(window, d, TurnsSpec::FromFill(0.6), 0.0),
        Err(WindingError::NotPositive {
            name: "conductivity",
            ..
        })
    ));
    let tiny = CoilWindow::new(1e-3, 1.1e-3, 0.1e-3).unwrap();
    assert!(matches!(
        Winding::new(
            tiny,
            awg_diameter(10.0).unwrap(),
            TurnsSpec::FromFill(0.6),
            5.96e7
        ),
        Err(WindingError::WindowTooSmall { .. })
    ));
    assert!(matches!(
        CoilWindow::new(2e-3, 1e-3, 1e-3),
        Err(WindingError::InvertedRadii { .. })
    ));
}

#[test]
fn inductance_estimates_limits() {
    // Long-solenoid: mu0 N^2 pi r^2 / l by hand.
    let l = long_solenoid_inductance(100.0, 0.01, 0.5);
    assert!(
        rel(
            l,
            4e-7 * core::f64::consts::PI * 1e4 * core::f64::consts::PI * 1e-4 / 0.5
        ) < 1e-14
    );
    // Wheeler in inches: 0.8 a^2 N^2 / (6a + 9b + 10c) uH; a = 1 in, b = 1 in, c = 0.5 in, N = 100.
    let inch = 0.0254;
    let lw = wheeler_multilayer_inductance(100.0, inch, inch, 0.5 * inch);
    assert!(rel(lw, 0.8e-6 * 1e4 / 20.0) < 1e-12, "{lw}");
}
