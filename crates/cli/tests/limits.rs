//! `hevis inductance` (the matrix of coaxial coils as CSV, bad specs as usage errors) and the
//! stack sweep's thermal columns: a sweep of the current in which the winding temperature,
//! the hot resistance and the hot force variation follow the coil's thermal network
//! (`hevis_magnetics::thermal`), recomputed here from the printed cold figures.

mod common;

use common::{stdout_of, usage_error};

const ALPHA: f64 = 0.00393;
const BETA: f64 = -0.0012;

fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn a_current_sweep_follows_the_thermal_network() {
    let out = stdout_of(&[
        "sweep",
        "stack",
        "--b-over-a",
        "0.6",
        "--d-over-c",
        "0.0833333333333",
        "--e-mm",
        "25",
        "--imax-A",
        "list:0.05,0.1,0.2,0.25,1",
        "--heat-transfer-W-per-m2-K",
        "25",
        "--winding-conductivity-W-per-m-K",
        "0.8",
        "--ambient-C",
        "25",
        "--winding-limit-C",
        "155",
        "-q",
    ]);
    let (header, rows) = table(&out);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let f = |row: &[String], name: &str| row[col(name)].parse::<f64>().unwrap();
    // The network's resistances from the geometry: c = 60 mm, d = 5 mm, b = 0.6 (c - d).
    let (c, e): (f64, f64) = (0.06, 0.025);
    let ri = 0.06 / 12.0 + 0.6 * (0.06 - 0.06 / 12.0);
    let (a2, b2) = (ri * ri, c * c);
    let w = b2 - a2;
    let r_wh = (0.25 - a2 / (2.0 * w) + a2 * a2 * (c / ri).ln() / (w * w))
        / (2.0 * core::f64::consts::PI * 0.8 * e);
    let r_ha = 1.0 / (25.0 * 2.0 * core::f64::consts::PI * c * e);
    let mut last = 0.0;
    for row in &rows {
        let (i, r20) = (f(row, "imax_A"), f(row, "coil_resistance_ohm"));
        let k1_cold = f(row, "force_variation_N") / (2.0 * i);
        let ic = f(row, "continuous_current_A");
        // At the continuous current the winding sits at the limit.
        let p = ic * ic * r20 * (1.0 + ALPHA * (155.0 - 20.0));
        assert!((25.0 + p * (r_wh + r_ha) - 155.0).abs() < 1e-6);
        let hot = &row[col("coil_temperature_C")];
        if i > ic {
            assert!(
                hot.is_empty() || hot.parse::<f64>().unwrap() > 155.0,
                "{i} A"
            );
            continue;
        }
        let t = hot.parse::<f64>().unwrap();
        // Fixed point: T = T_a + I² R(T) R_th.
        let r_hot = r20 * (1.0 + ALPHA * (t - 20.0));
        let loss = i * i * r_hot;
        assert!(
            (25.0 + loss * (r_wh + r_ha) - t).abs() < 1e-9,
            "{i} A: {t} C"
        );
        assert!((f(row, "coil_resistance_hot_ohm") / r_hot - 1.0).abs() < 1e-12);
        let housing = 25.0 + loss * r_ha;
        let want = 2.0 * k1_cold * (1.0 + BETA * (housing - 20.0)) * i;
        assert!((f(row, "force_variation_hot_N") / want - 1.0).abs() < 1e-12);
        assert!(t > last, "temperature rises with the current");
        last = t;
    }
    // 1 A is past thermal runaway for this coil in free air: no steady state.
    assert!(rows.last().unwrap()[col("coil_temperature_C")].is_empty());
}

const COIL: &str = "coil:ri_mm=20.4,ro_mm=24.27,h_mm=8.466666666666667,turns=245";

#[test]
fn inductance_prints_every_pair_once_with_its_coupling() {
    let second = format!("{COIL},z_mm=8.466666666666667");
    let third = format!("{COIL},z_mm=16.933333333333334,current_A=3");
    let out = stdout_of(&[
        "inductance",
        "--coil",
        COIL,
        "--coil",
        &second,
        "--coil",
        &third,
    ]);
    let (header, rows) = table(&out);
    assert_eq!(header, ["i", "j", "inductance_H", "coupling"]);
    let pairs: Vec<(&str, &str)> = rows.iter().map(|r| (&*r[0], &*r[1])).collect();
    assert_eq!(
        pairs,
        [
            ("0", "0"),
            ("0", "1"),
            ("0", "2"),
            ("1", "1"),
            ("1", "2"),
            ("2", "2")
        ]
    );
    let value = |k: usize, c: usize| rows[k][c].parse::<f64>().unwrap();
    // Adjacent coils: Neumann's formula in mpmath gives 2.02912620644592e-3 H for the
    // reference geometry (tests/data/mutual_inductance_reference.csv); the millimetre spec
    // rounds the length by an ulp or so.
    assert!((value(1, 2) / 2.02912620644592e-3 - 1.0).abs() < 1e-9);
    assert!((value(1, 3) - value(1, 2) / value(0, 2)).abs() < 1e-12);
    assert_eq!(value(0, 3), 1.0);
    assert_eq!(value(0, 2), value(3, 2));
}

#[test]
fn inductance_rejects_bad_coils_with_one_line() {
    usage_error(
        &[
            "inductance",
            "--coil",
            "coil:ri_mm=30,ro_mm=20,h_mm=5,turns=10",
        ],
        "ri_mm=30 must not exceed ro_mm=20",
    );
    usage_error(
        &["inductance", "--coil", "magnet:ro_mm=20,h_mm=5,j_T=1"],
        "expected coil:",
    );
    usage_error(
        &["inductance", "--coil", "coil:ro_mm=20,h_mm=5,turns=0"],
        "turns=0 must be positive",
    );
    usage_error(&["inductance", "--coil", COIL, "--order", "0"], "--order 0");
}
