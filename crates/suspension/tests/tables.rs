//! Thesis Tables 4.1 and 4.2 (all six rows, three objectives) reproduced under the documented
//! preset `thesis-table-4-1`, to 0.1%. The published values are the reference.

use hevis_suspension::{appendix_a, evaluate, Conditions, Preset, QuarterCar};

/// (name, k_s, c_s, R_c, k_v, ride comfort, road holding, power) as printed.
pub const ROWS: [(&str, f64, f64, f64, f64, f64, f64, Option<f64>); 6] = [
    (
        "conventional",
        20053.0,
        1388.0,
        10.0,
        0.0,
        1.0138,
        0.1916,
        None,
    ),
    (
        "not-optimized",
        20053.0,
        955.3,
        10.0,
        75.0,
        1.0172,
        0.1903,
        Some(6.9599),
    ),
    (
        "case 1",
        9808.5,
        189.7,
        23.12,
        197.55,
        0.9947,
        0.1847,
        Some(19.643),
    ),
    (
        "case 2",
        9161.1,
        282.9,
        31.60,
        161.61,
        0.8060,
        0.2189,
        Some(15.563),
    ),
    (
        "case 3",
        13684.9,
        154.9,
        12.71,
        180.81,
        1.1758,
        0.1737,
        Some(20.851),
    ),
    (
        "case 4",
        14032.8,
        147.2,
        13.28,
        207.20,
        1.2902,
        0.1740,
        Some(21.196),
    ),
];

#[test]
fn tables_4_1_and_4_2_within_0_1_percent() {
    let conditions = Preset::ThesisTable41.conditions();
    let mut worst: f64 = 0.0;
    for (name, ks, cs, rc, kv, f1, f2, p) in ROWS {
        let car = QuarterCar::with_design(ks, cs, rc, kv);
        let o = evaluate(&car, &conditions).unwrap();
        let e1 = o.ride_comfort / f1 - 1.0;
        let e2 = o.road_holding / f2 - 1.0;
        let e3 = p.map(|p| o.power / p - 1.0).unwrap_or(0.0);
        if p.is_none() {
            assert_eq!(o.power, 0.0);
        }
        println!(
            "{name:14} f1 {:.5} ({:+.4}%)  f2 {:.5} ({:+.4}%)  P {:.4} ({:+.4}%)",
            o.ride_comfort,
            100.0 * e1,
            o.road_holding,
            100.0 * e2,
            o.power,
            100.0 * e3
        );
        for e in [e1, e2, e3] {
            worst = worst.max(e.abs());
            assert!(e.abs() < 1e-3, "{name}: relative error {e}");
        }
    }
    println!("worst relative error {worst:.2e}");
}

#[test]
fn exact_h2_against_appendix_a() {
    let conditions = Conditions::default();
    for (name, ks, cs, rc, kv, ..) in ROWS {
        let car = QuarterCar::with_design(ks, cs, rc, kv);
        let g = evaluate(&car, &conditions).unwrap();
        let a = appendix_a::objectives(&car, &conditions).unwrap();
        println!("{name:14} H2 {g:?}");
        for (x, y) in [
            (g.ride_comfort, a.ride_comfort),
            (g.road_holding, a.road_holding),
            (g.power, a.power),
        ] {
            let rel = if y == 0.0 {
                x.abs()
            } else {
                (x / y - 1.0).abs()
            };
            assert!(rel < 1e-9, "{name}: Gramian {x} vs Appendix A {y}: {rel:e}");
        }
    }
}
