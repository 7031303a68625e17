//! The Gramian objectives (exact H2 and band-limited) against direct numerical frequency
//! integration by scipy (tests/data/suspension_quadrature.csv, made by
//! scripts/suspension_reference.py from the equations of motion), to 1e-9 relative; responses
//! against closed-form limits; bad input against typed errors.

use hevis_suspension::objectives::{unit_variances_band, UnitVariances};
use hevis_suspension::response::{bode, bump, Bump};
use hevis_suspension::{evaluate, Band, Conditions, QuarterCar, Road, RoadClass, SuspensionError};

fn rows() -> Vec<(String, QuarterCar, Band, [f64; 3])> {
    let text = std::fs::read_to_string(format!(
        "{}/../../tests/data/suspension_quadrature.csv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            let c: Vec<&str> = line.split(',').collect();
            let v = |i: usize| -> f64 { c[i].parse().unwrap() };
            let car = QuarterCar::with_design(v(1), v(2), v(3), v(4));
            (
                c[0].to_string(),
                car,
                Band { lo: v(5), hi: v(6) },
                [v(7), v(8), v(9)],
            )
        })
        .collect()
}

#[test]
fn gramians_match_numerical_integration() {
    let mut worst: f64 = 0.0;
    for (name, car, band, expected) in rows() {
        let got: UnitVariances = unit_variances_band(&car, &band).unwrap();
        for (g, e) in [
            (got.weighted_acceleration, expected[0]),
            (got.tyre_deflection, expected[1]),
            (got.force, expected[2]),
        ] {
            let rel = if e == 0.0 {
                g.abs()
            } else {
                (g / e - 1.0).abs()
            };
            worst = worst.max(rel);
            assert!(rel < 1e-9, "{name} {band:?}: {g} vs {e} ({rel:e})");
        }
    }
    println!("worst relative difference {worst:e}");
}

#[test]
fn band_effect_is_monotone_and_additive() {
    let car = QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55);
    let full = unit_variances_band(&car, &Band::FULL).unwrap();
    let low = unit_variances_band(&car, &Band { lo: 0.0, hi: 50.0 }).unwrap();
    let high = unit_variances_band(
        &car,
        &Band {
            lo: 50.0,
            hi: f64::INFINITY,
        },
    )
    .unwrap();
    for (f, l, h) in [
        (
            full.weighted_acceleration,
            low.weighted_acceleration,
            high.weighted_acceleration,
        ),
        (
            full.tyre_deflection,
            low.tyre_deflection,
            high.tyre_deflection,
        ),
        (full.force, low.force, high.force),
    ] {
        assert!(l < f && h < f);
        assert!(((l + h) / f - 1.0).abs() < 1e-11, "{l} + {h} vs {f}");
    }
}

#[test]
fn objectives_scale_with_road_and_speed() {
    let car = QuarterCar::with_design(20053.0, 955.3, 10.0, 75.0);
    let base = Conditions::default();
    let o1 = evaluate(&car, &base).unwrap();
    let o4 = evaluate(
        &car,
        &Conditions {
            speed: 4.0 * base.speed,
            ..base
        },
    )
    .unwrap();
    assert!((o4.ride_comfort / o1.ride_comfort - 2.0).abs() < 1e-12);
    assert!((o4.power / o1.power - 4.0).abs() < 1e-12);
    // ISO 8608 class C: G_r = pi * 256e-6 * 0.1^2.
    let c = Road::Iso8608(RoadClass::C).coefficient();
    assert!((c - core::f64::consts::PI * 2.56e-6).abs() < 1e-20);
    assert_eq!(RoadClass::parse("h").unwrap(), RoadClass::H);
}

#[test]
fn bode_limits() {
    // Conventional car: at low frequency Z1 -> -omega^2 (the body follows the road) and
    // Z2 -> 0; far above wheel hop Z2 -> -1 (the wheel stands still, deflection = -Y).
    let car = QuarterCar::default();
    let points = bode(&car, &[0.001, 1000.0]).unwrap();
    let w = 2.0 * core::f64::consts::PI * 0.001;
    assert!((points[0].z1.magnitude / (w * w) - 1.0).abs() < 1e-3);
    assert!(points[0].z2.magnitude < 1e-4);
    assert!((points[1].z2.magnitude - 1.0).abs() < 1e-2);
    assert_eq!(points[0].z3.magnitude, 0.0);
    assert!(bode(&car, &[-1.0]).is_err());
}

#[test]
fn bump_energies_and_step_independence() {
    // Thesis designs (not optimised, case 1, case 2) over the thesis's bump. Reference values
    // from scipy DOP853 at rtol 1e-11 on the displacement form of eq 4.2
    // (scripts/suspension_bump_reference.py): E_Rl = 65.128, 187.995, 159.804 J.
    let designs = [
        (QuarterCar::with_design(20053.0, 955.3, 10.0, 75.0), 65.128),
        (
            QuarterCar::with_design(9808.5, 189.7, 23.12, 197.55),
            187.995,
        ),
        (
            QuarterCar::with_design(9161.1, 282.9, 31.60, 161.61),
            159.804,
        ),
    ];
    for (car, e_rl) in designs {
        let r = bump(&car, &Bump::default()).unwrap();
        assert!(
            (r.energy_load / e_rl - 1.0).abs() < 1e-4,
            "{} vs {e_rl}",
            r.energy_load
        );
        assert!((r.energy_coil / r.energy_load - 1.0 / 0.3).abs() < 1e-12);
        assert_eq!(r.energy_total, r.energy_load + r.energy_coil);
        // Exact integration: a coarser output step gives the same states at shared times.
        let coarse = bump(
            &car,
            &Bump {
                time_step: 4e-3,
                ..Bump::default()
            },
        )
        .unwrap();
        for (k, &a) in coarse.sprung_acceleration.iter().enumerate().take(400) {
            let fine = r.sprung_acceleration[4 * k];
            assert!(
                (a - fine).abs() <= 1e-8 * (1.0 + fine.abs()),
                "{a} vs {fine}"
            );
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut car = QuarterCar::default();
    car.sprung_mass = -1.0;
    let e = evaluate(&car, &Conditions::default()).unwrap_err();
    assert!(e.to_string().contains("m_s") && e.to_string().contains("-1"));
    let undamped = QuarterCar::with_design(20000.0, 0.0, 10.0, 0.0);
    assert!(matches!(
        evaluate(&undamped, &Conditions::default()),
        Err(SuspensionError::Unstable { .. })
    ));
    assert!(Band::new(5.0, 2.0).is_err());
    assert!(Band::parse("0:200").is_ok());
    assert!(Band::parse("abc").is_err());
    let no_speed = Conditions {
        speed: 0.0,
        ..Conditions::default()
    };
    assert!(evaluate(&QuarterCar::default(), &no_speed).is_err());
}
