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

/// The thermal flags both sweeps are run with: the defaults, spelled out.
const NETWORK_FLAGS: [&str; 8] = [
    "--heat-transfer-W-per-m2-K",
    "25",
    "--winding-conductivity-W-per-m-K",
    "0.8",
    "--ambient-C",
    "25",
    "--winding-limit-C",
    "155",
];

/// A sweep's CSV by column name.
struct Sweep {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Sweep {
    /// `hevis` with `args`, then `NETWORK_FLAGS` when `network`, and `-q`.
    fn run(args: &[&str], network: bool) -> Sweep {
        let mut all = args.to_vec();
        if network {
            all.extend_from_slice(&NETWORK_FLAGS);
        }
        all.push("-q");
        let (header, rows) = table(&stdout_of(&all));
        Sweep { header, rows }
    }

    fn cell<'a>(&self, row: &'a [String], name: &str) -> &'a str {
        &row[self.header.iter().position(|h| h == name).unwrap()]
    }

    fn num(&self, row: &[String], name: &str) -> f64 {
        self.cell(row, name).parse().unwrap()
    }
}

/// The network of an annular winding `ri..ro`, `l` long, of conductivity `k`, cooled at `h`
/// from the cylinder of radius `rc` over the same length: `(R_wh, R_ha)` by hand.
fn network(ri: f64, ro: f64, rc: f64, l: f64, k: f64, h: f64) -> (f64, f64) {
    let (a2, b2) = (ri * ri, ro * ro);
    let w = b2 - a2;
    let r_wh = (0.25 - a2 / (2.0 * w) + a2 * a2 * (ro / ri).ln() / (w * w))
        / (2.0 * core::f64::consts::PI * k * l);
    let r_ha = 1.0 / (h * 2.0 * core::f64::consts::PI * rc * l);
    (r_wh, r_ha)
}

#[test]
fn a_current_sweep_follows_the_thermal_network() {
    let sweep = Sweep::run(
        &[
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
        ],
        true,
    );
    let (rows, f) = (&sweep.rows, |row: &[String], name: &str| {
        sweep.num(row, name)
    });
    let col = |name: &str| sweep.header.iter().position(|h| h == name).unwrap();
    // The network's resistances from the geometry: c = 60 mm, d = 5 mm, b = 0.6 (c - d).
    let (c, e): (f64, f64) = (0.06, 0.025);
    let ri = 0.06 / 12.0 + 0.6 * (0.06 - 0.06 / 12.0);
    let (r_wh, r_ha) = network(ri, c, c, e, 0.8, 25.0);
    let mut last = 0.0;
    for row in rows {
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

#[test]
fn a_velocity_sweep_of_the_damper_follows_the_thermal_network() {
    // The prototype shorted at 15 Hz (standard connection, linear iron: the flux, so every
    // coil's EMF, is proportional to the remanence), stroke amplitudes 0.5-6 mm.
    let sweep = Sweep::run(
        &[
            "sweep",
            "damper",
            "--freq-hz",
            "15",
            "--amp-mm",
            "list:0.5,1,2,3.82,6",
        ],
        true,
    );
    let (rows, f) = (&sweep.rows, |row: &[String], name: &str| {
        sweep.num(row, name)
    });
    // One coil: r_a = 20.4, r_c = 24.27, r_p = 25.4 mm, tau / 3 = 8.4667 mm long.
    let (r_wh, r_ha) = network(20.4e-3, 24.27e-3, 25.4e-3, 25.4e-3 / 3.0, 0.8, 25.0);
    let omega = 2.0 * core::f64::consts::PI * 15.0;
    let (mut last_t, mut last_ratio) = (25.0, 1.0);
    assert_eq!(rows.len(), 5);
    for row in rows {
        assert_eq!(sweep.cell(row, "status"), "ok");
        let r20 = f(row, "coil_resistance_ohm");
        let x = omega * f(row, "coil_inductance_H");
        let z = |r: f64| r.hypot(x);
        let (i_cold, i) = (
            f(row, "coil_current_rms_A"),
            f(row, "coil_current_rms_hot_A"),
        );
        let t = f(row, "coil_temperature_C");
        // The network's closed form at the hot current: T = (T_a + g (1 - 20 a)) / (1 - g a).
        let g = i * i * r20 * (r_wh + r_ha);
        let want = (25.0 + g * (1.0 - 20.0 * ALPHA)) / (1.0 - g * ALPHA);
        assert!((t - want).abs() < 1e-9, "{t} vs {want}");
        let r_hot = r20 * (1.0 + ALPHA * (t - 20.0));
        assert!((f(row, "coil_resistance_hot_ohm") / r_hot - 1.0).abs() < 1e-12);
        let housing = 25.0 + i * i * r_hot * r_ha;
        assert!((f(row, "housing_temperature_C") - housing).abs() < 1e-9);
        // Shorted, every coil's current is b K v / |R(T) + j X| and the damping b² sum K² / |Z|:
        // both follow the temperatures from the cold figures.
        let b = 1.0 + BETA * (housing - 20.0);
        let ratio = b * z(r20) / z(r_hot);
        assert!((i / (i_cold * ratio) - 1.0).abs() < 1e-9);
        let damping = f(row, "damping_peak_N_s_per_m") * b * ratio;
        assert!((f(row, "damping_peak_hot_N_s_per_m") / damping - 1.0).abs() < 1e-9);
        let v = omega * f(row, "amp_mm") * 1e-3;
        assert!((f(row, "force_max_hot_N") / (damping * v) - 1.0).abs() < 1e-9);
        // Continuous rating: I_c heats the winding to the limit, and at the rated velocity the
        // most loaded coil, at the limit's temperatures, carries it.
        let ic = f(row, "continuous_current_A");
        let p = ic * ic * r20 * (1.0 + ALPHA * (155.0 - 20.0));
        assert!((25.0 + p * (r_wh + r_ha) - 155.0).abs() < 1e-6);
        let r_lim = r20 * (1.0 + ALPHA * (155.0 - 20.0));
        let b_lim = 1.0 + BETA * (25.0 + (155.0 - 25.0) * r_ha / (r_wh + r_ha) - 20.0);
        let vc = f(row, "velocity_continuous_m_per_s");
        let i_at_vc = i_cold / v * vc * b_lim * z(r20) / z(r_lim);
        assert!((i_at_vc / ic - 1.0).abs() < 1e-9);
        let force = f(row, "damping_peak_N_s_per_m") * b_lim * b_lim * z(r20) / z(r_lim) * vc;
        assert!((f(row, "force_continuous_N") / force - 1.0).abs() < 1e-9);
        // Larger strokes: hotter, and the damping coefficient falls.
        assert!(t > last_t && ratio < last_ratio, "{t} {ratio}");
        (last_t, last_ratio) = (t, ratio);
        // Demagnetisation is checked only when asked.
        assert_eq!(sweep.cell(row, "demag_margin_kA_per_m"), "");
    }
}

#[test]
fn a_damper_driven_past_the_knee_reports_a_negative_margin() {
    // A hard-cooled winding (so that it survives) at 100 Hz: 5 mm is a working stroke, 50 mm
    // drives the coils far past the magnets' knee.
    let driven = Sweep::run(
        &[
            "sweep",
            "damper",
            "--freq-hz",
            "100",
            "--amp-mm",
            "list:5,50",
            "--heat-transfer-W-per-m2-K",
            "1e5",
            "--winding-conductivity-W-per-m-K",
            "100",
            "--demag-samples",
            "6",
        ],
        false,
    );
    let margin = |k: usize| driven.num(&driven.rows[k], "demag_margin_kA_per_m");
    assert!(
        margin(0) > 0.0 && margin(1) < 0.0,
        "{} {}",
        margin(0),
        margin(1)
    );
    // A burning coil has no steady state: the row says so and carries no temperature.
    let burning = Sweep::run(
        &[
            "sweep",
            "damper",
            "--freq-hz",
            "100",
            "--amp-mm",
            "50",
            "--demag-samples",
            "6",
        ],
        false,
    );
    let row = &burning.rows[0];
    assert_eq!(burning.cell(row, "status"), "no_steady_temperature");
    assert_eq!(burning.cell(row, "coil_temperature_C"), "");
    assert_eq!(burning.cell(row, "demag_margin_kA_per_m"), "");
}

#[test]
fn bad_thermal_flags_of_the_damper_are_usage_errors() {
    for (flag, value, needle) in [
        (
            "--winding-conductivity-W-per-m-K",
            "-1",
            "winding_conductivity_W_per_m_K must be in (0, 1000000]",
        ),
        (
            "--heat-transfer-W-per-m2-K",
            "0",
            "heat_transfer_W_per_m2_K must be in (0, 1000000]",
        ),
        (
            "--ambient-C",
            "nan",
            "--ambient-C 'nan': value nan is not finite",
        ),
        ("--demag-samples", "65", "demag_samples"),
        ("--coercivity-kA-per-m", "-5", "coercivity_kA_per_m"),
    ] {
        usage_error(&["sweep", "damper", flag, value, "-q"], needle);
    }
    // The finite elements do not carry the thermal model.
    usage_error(
        &[
            "sweep",
            "damper",
            "--model",
            "fem",
            "--ambient-C",
            "30",
            "-q",
        ],
        "--ambient-C 30: only the",
    );
}
