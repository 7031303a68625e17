//! The suspension commands as a user meets them: `hevis sweep suspension` reproduces the
//! thesis's Tables 4.1 and 4.2 under its preset and agrees with scipy's quadrature under any
//! band; `hevis sweep suspension-bode` has the right limits; `hevis optimize suspension` is
//! deterministic whatever the thread count; `hevis simulate bump` gives scipy's energies; every
//! bad input is a one-line error with exit status 2 that leaves no file.

mod common;

use common::{hevis, stdout_of};
use std::collections::HashMap;
use std::path::Path;

/// A CSV table as rows of column -> text.
fn table(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    lines
        .map(|line| {
            header
                .iter()
                .cloned()
                .zip(line.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row.get(column)
        .unwrap_or_else(|| panic!("no column {column} in {row:?}"))
        .parse()
        .unwrap_or_else(|_| panic!("{column} = {:?} is not a number", row[column]))
}

/// Runs `args`, expects exit status 2 with a one-line error containing `needle`.
fn usage_error(args: &[&str], needle: &str) {
    let out = hevis().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        lines.len() == 1 || err.contains("Usage:"),
        "{args:?}: not one line: {err}"
    );
}

/// As [`usage_error`], with `-o FILE` appended; no file (nor temporary) may be left behind.
fn usage_error_no_file(args: &[&str], file: &str, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join(file);
    let mut all: Vec<&str> = args.to_vec();
    let t = target.to_str().unwrap().to_string();
    all.extend(["-o", &t]);
    usage_error(&all, needle);
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

/// (name, k_s, c_s, R_c, k_v, ride comfort, road holding, power or None for the conventional car).
type Row = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    f64,
    f64,
    Option<f64>,
);

/// Thesis Tables 4.1 and 4.2 as printed.
const ROWS: [Row; 6] = [
    (
        "conventional",
        "20053",
        "1388",
        "10",
        "0",
        1.0138,
        0.1916,
        None,
    ),
    (
        "not optimised",
        "20053",
        "955.3",
        "10",
        "75",
        1.0172,
        0.1903,
        Some(6.9599),
    ),
    (
        "case 1",
        "9808.5",
        "189.7",
        "23.12",
        "197.55",
        0.9947,
        0.1847,
        Some(19.643),
    ),
    (
        "case 2",
        "9161.1",
        "282.9",
        "31.60",
        "161.61",
        0.8060,
        0.2189,
        Some(15.563),
    ),
    (
        "case 3",
        "13684.9",
        "154.9",
        "12.71",
        "180.81",
        1.1758,
        0.1737,
        Some(20.851),
    ),
    (
        "case 4",
        "14032.8",
        "147.2",
        "13.28",
        "207.20",
        1.2902,
        0.1740,
        Some(21.196),
    ),
];

fn design_args<'a>(ks: &'a str, cs: &'a str, rc: &'a str, kv: &'a str) -> Vec<&'a str> {
    vec!["--ks", ks, "--cs", cs, "--rc", rc, "--kv", kv]
}

#[test]
fn tables_4_1_and_4_2_through_the_preset() {
    for (name, ks, cs, rc, kv, f1, f2, power) in ROWS {
        let mut args = vec!["sweep", "suspension", "--preset", "thesis-table-4-1"];
        args.extend(design_args(ks, cs, rc, kv));
        let rows = table(&stdout_of(&args));
        assert_eq!(rows.len(), 1);
        let row = &rows[0];
        for column in [
            "ks",
            "cs",
            "rc",
            "kv",
            "speed_m_s",
            "ride_comfort",
            "road_holding",
            "power_W",
            "ce_N_s_per_m",
        ] {
            assert!(row.contains_key(column), "no column {column}");
        }
        assert_eq!(number(row, "speed_m_s"), 26.8224);
        assert_eq!(number(row, "band_hi_rad_s"), 200.0);
        assert_eq!(row["status"], "ok");
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                (got / want - 1.0).abs() < 1e-3,
                "{name} {what}: {got} vs the thesis's {want}"
            );
        };
        close(number(row, "ride_comfort"), f1, "ride comfort");
        close(number(row, "road_holding"), f2, "road holding");
        match power {
            Some(p) => close(number(row, "power_W"), p, "power"),
            None => assert_eq!(number(row, "power_W"), 0.0),
        }
        // c_e = k_v^2 / ((1 + R_l/R_c) R_c), R_l/R_c = 0.3.
        let (kv, rc): (f64, f64) = (kv.parse().unwrap(), rc.parse().unwrap());
        let ce = number(row, "ce_N_s_per_m");
        assert!(
            (ce - kv * kv / (1.3 * rc)).abs() <= 1e-12 * ce.max(1.0),
            "{ce}"
        );
    }
    // The alias, and flags overriding the preset (a preset is a set of defaults).
    let alias = stdout_of(&["sweep", "suspension", "--preset", "thesis-table-4-2"]);
    let plain = stdout_of(&["sweep", "suspension", "--preset", "thesis-table-4-1"]);
    assert_eq!(alias, plain);
    let faster = table(&stdout_of(&[
        "sweep",
        "suspension",
        "--preset",
        "thesis-table-4-1",
        "--speed",
        "30",
    ]));
    assert_eq!(number(&faster[0], "speed_m_s"), 30.0);
    assert_eq!(number(&faster[0], "band_hi_rad_s"), 200.0);
}

/// Objectives from scipy's unit-intensity variances (tests/data/suspension_quadrature.csv, made
/// by scripts/suspension_reference.py from the equations of motion) at G_r = 6.4e-6, 60 mph.
fn from_variances(var: [f64; 3], rc: f64, kv: f64) -> [f64; 3] {
    let intensity = 2.0 * std::f64::consts::PI * 6.4e-6 * 26.8224;
    let static_load = (362.7 + 40.0) * 9.81;
    let power = if kv > 0.0 {
        0.3 * rc * intensity * var[2] / (kv * kv)
    } else {
        0.0
    };
    [
        (intensity * var[0]).sqrt(),
        182_087.0 / static_load * (intensity * var[1]).sqrt(),
        power,
    ]
}

#[test]
fn every_band_agrees_with_scipy_quadrature() {
    let text = std::fs::read_to_string(format!(
        "{}/../../tests/data/suspension_quadrature.csv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let mut worst: f64 = 0.0;
    for reference in table(&text) {
        let (ks, cs, rc, kv) = (
            reference["ks"].as_str(),
            reference["cs"].as_str(),
            reference["rc"].as_str(),
            reference["kv"].as_str(),
        );
        let band = format!("{}:{}", reference["lo_rad_s"], reference["hi_rad_s"]);
        let mut args = vec!["sweep", "suspension", "--band-rad-s", &band];
        args.extend(design_args(ks, cs, rc, kv));
        let row = &table(&stdout_of(&args))[0];
        let want = from_variances(
            [
                number(&reference, "var_weighted_accel"),
                number(&reference, "var_tyre_deflection"),
                number(&reference, "var_force"),
            ],
            number(&reference, "rc"),
            number(&reference, "kv"),
        );
        for (column, w) in ["ride_comfort", "road_holding", "power_W"].iter().zip(want) {
            let got = number(row, column);
            let rel = if w == 0.0 {
                got.abs()
            } else {
                (got / w - 1.0).abs()
            };
            worst = worst.max(rel);
            assert!(
                rel < 1e-9,
                "{} {band} {column}: {got} vs {w}",
                reference["design"]
            );
        }
    }
    println!("worst relative difference from scipy: {worst:e}");
    // The default is the exact H2 norm, the same as 0:inf and as the two edges given apart.
    let default = stdout_of(&["sweep", "suspension", "--kv", "75"]);
    assert_eq!(
        default,
        stdout_of(&["sweep", "suspension", "--kv", "75", "--band-rad-s", "0:inf"])
    );
    let split = stdout_of(&[
        "sweep",
        "suspension",
        "--kv",
        "75",
        "--band-lo-rad-s",
        "0",
        "--band-hi-rad-s",
        "200",
    ]);
    assert_eq!(
        split,
        stdout_of(&["sweep", "suspension", "--kv", "75", "--band-rad-s", "0:200"])
    );
    assert_eq!(table(&default)[0]["band_hi_rad_s"], "inf");
}

#[test]
fn mcap_writes_the_open_band_edge_as_null() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    let args = [
        "sweep",
        "suspension",
        "--band-hi-rad-s",
        "list:200,inf",
        "-q",
        "-o",
        path.to_str().unwrap(),
    ];
    assert!(hevis().args(args).output().unwrap().status.success());
    let bytes = std::fs::read(&path).unwrap();
    let edges: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m.channel.schema.as_ref().unwrap();
            let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
            assert_eq!(
                schema["properties"]["band_hi_rad_s"]["type"],
                serde_json::json!(["number", "null"])
            );
            assert_eq!(schema["properties"]["speed_m_s"]["type"], "number");
            let json: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            json["band_hi_rad_s"].clone()
        })
        .collect();
    assert_eq!(edges, [serde_json::json!(200.0), serde_json::Value::Null]);
}

#[test]
fn speed_and_road_scale_as_eq_4_8_says() {
    // Intensity 2 pi G_r V: f1 and f2 grow as sqrt(G_r V), the power as G_r V.
    let rows = table(&stdout_of(&[
        "sweep",
        "suspension",
        "--kv",
        "197.55",
        "--cs",
        "189.7",
        "--speed",
        "list:10,40",
        "--road-class",
        "list:none,C",
    ]));
    assert_eq!(rows.len(), 4);
    let by = |speed: f64, class: &str| {
        rows.iter()
            .find(|r| number(r, "speed_m_s") == speed && r["road_class"] == class)
            .unwrap()
    };
    let class_c = std::f64::consts::PI * 256e-6 * 0.1 * 0.1;
    assert!((number(by(10.0, "C"), "road_gr_used_m") / class_c - 1.0).abs() < 1e-15);
    assert_eq!(number(by(10.0, "none"), "road_gr_used_m"), 6.4e-6);
    let base = by(10.0, "none");
    for (row, factor) in [
        (by(40.0, "none"), 4.0),
        (by(10.0, "C"), class_c / 6.4e-6),
        (by(40.0, "C"), 4.0 * class_c / 6.4e-6),
    ] {
        for (column, power) in [
            ("ride_comfort", 0.5),
            ("road_holding", 0.5),
            ("power_W", 1.0),
        ] {
            let ratio = number(row, column) / number(base, column);
            let want = f64::powf(factor, power);
            assert!(
                (ratio / want - 1.0).abs() < 1e-12,
                "{column}: {ratio} vs {want}"
            );
        }
    }
}

#[test]
fn bode_limits_and_columns() {
    // Conventional car: far below the body mode the body follows the road (|Z1| -> omega^2,
    // Z2 -> 0); far above wheel hop the wheel stands still (Z2 -> -1, phase 180 degrees).
    let rows = table(&stdout_of(&[
        "sweep",
        "suspension-bode",
        "--freq-hz",
        "list:0.001,1000",
    ]));
    assert_eq!(rows.len(), 2);
    let w = 2.0 * std::f64::consts::PI * 0.001;
    assert!((number(&rows[0], "z1_mag_per_s2") / (w * w) - 1.0).abs() < 1e-3);
    assert!(number(&rows[0], "z2_mag") < 1e-4);
    assert!((number(&rows[1], "z2_mag") - 1.0).abs() < 1e-2);
    assert!((number(&rows[1], "z2_phase_deg").abs() - 180.0).abs() < 1.0);
    let db = number(&rows[1], "z2_db");
    assert!((db - 20.0 * number(&rows[1], "z2_mag").log10()).abs() < 1e-12);
    assert_eq!(rows[0]["z3_mag_sqrt_W_per_m"], "");
    assert_eq!(rows[0]["status"], "no_generator");
    // With a generator, Z3 = sqrt(R_l) F_e / (k_v Y): at low frequency the coil is a pure
    // resistance, F_e -> -k_v^2 s (X_s - X_u) / R_t, and the spring carries the body's inertia,
    // k_s (X_s - X_u) -> -m_s s^2 Y, so |Z3| -> sqrt(R_l) k_v m_s w^3 / (R_t k_s).
    let rows = table(&stdout_of(&[
        "sweep",
        "suspension-bode",
        "--kv",
        "75",
        "--freq-hz",
        "0.001",
    ]));
    let (r_c, k_v, k_s) = (10.0f64, 75.0, 20053.0);
    let want = (0.3 * r_c).sqrt() * k_v * 362.7 * w.powi(3) / (1.3 * r_c * k_s);
    let got = number(&rows[0], "z3_mag_sqrt_W_per_m");
    assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
    assert_eq!(rows[0]["status"], "ok");
}

fn optimize(dir: &Path, name: &str, threads: &str, extra: &[&str]) -> (Vec<u8>, Vec<u8>) {
    let path = dir.join(format!("{name}.csv"));
    let mut args = vec![
        "optimize",
        "suspension",
        "--population",
        "30",
        "--generations",
        "12",
        "--seed",
        "5",
        "--threads",
        threads,
        "-q",
        "-o",
        path.to_str().unwrap(),
    ];
    args.extend(extra);
    let out = hevis().args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sidecar = dir.join(format!("{name}.hypervolume.csv"));
    (
        std::fs::read(&path).unwrap(),
        std::fs::read(sidecar).unwrap(),
    )
}

#[test]
fn optimize_is_deterministic_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let one = optimize(dir.path(), "one", "1", &[]);
    let two = optimize(dir.path(), "two", "2", &[]);
    let three = optimize(dir.path(), "three", "3", &[]);
    assert_eq!(one, two);
    assert_eq!(one, three);
    let other_seed = {
        let path = dir.path().join("seed.csv");
        let args = [
            "optimize",
            "suspension",
            "--population",
            "30",
            "--generations",
            "12",
            "--seed",
            "6",
            "-q",
            "-o",
            path.to_str().unwrap(),
        ];
        assert!(hevis().args(args).output().unwrap().status.success());
        std::fs::read(path).unwrap()
    };
    assert_ne!(one.0, other_seed);
    // MCAP too, byte for byte.
    let mcap = |threads: &str| {
        let path = dir.path().join(format!("front-{threads}.mcap"));
        let args = [
            "optimize",
            "suspension",
            "--population",
            "30",
            "--generations",
            "12",
            "--seed",
            "5",
            "--threads",
            threads,
            "-q",
            "-o",
            path.to_str().unwrap(),
        ];
        assert!(hevis().args(args).output().unwrap().status.success());
        std::fs::read(path).unwrap()
    };
    assert_eq!(mcap("1"), mcap("2"));
}

#[test]
fn optimize_front_is_a_front_within_the_bounds() {
    let dir = tempfile::tempdir().unwrap();
    let (front, history) = optimize(dir.path(), "front", "2", &[]);
    let rows = table(&String::from_utf8(front).unwrap());
    assert!(!rows.is_empty());
    let lower = [4000.0, 100.0, 4.0, 18.0];
    let upper = [30000.0, 3000.0, 50.0, 300.0];
    let objectives: Vec<[f64; 3]> = rows
        .iter()
        .map(|r| {
            for (k, name) in ["ks", "cs", "rc", "kv"].iter().enumerate() {
                let v = number(r, name);
                assert!(lower[k] <= v && v <= upper[k], "{name} = {v}");
            }
            assert_eq!(r["rank"], "0");
            let (rc, kv) = (number(r, "rc"), number(r, "kv"));
            let ce = number(r, "ce_N_s_per_m");
            assert!((ce / (kv * kv / (1.3 * rc)) - 1.0).abs() < 1e-12);
            [
                number(r, "ride_comfort"),
                number(r, "road_holding"),
                -number(r, "power_W"),
            ]
        })
        .collect();
    for a in &objectives {
        for b in &objectives {
            let dominates = a.iter().zip(b).all(|(x, y)| x <= y)
                && a != b
                && a.iter().zip(b).any(|(x, y)| x < y);
            assert!(!dominates, "{a:?} dominates {b:?} in the written front");
        }
    }
    // The history has one row per generation plus the initial population, and its last value
    // is the hypervolume of the front written (hevis's indicator, tested against pymoo's).
    let history = table(&String::from_utf8(history).unwrap());
    assert_eq!(history.len(), 13);
    assert_eq!(history[0]["generation"], "0");
    assert_eq!(history[12]["evaluations"], "390");
    let flat: Vec<f64> = objectives.iter().flatten().copied().collect();
    let hv = hevis_optimize::hypervolume(&flat, &[2.0, 0.4, 0.0]).unwrap();
    assert_eq!(number(&history[12], "hypervolume"), hv);
    // --all writes the whole population; --archive the run's non-dominated set.
    let (all, _) = optimize(dir.path(), "all", "2", &["--all"]);
    assert_eq!(table(&String::from_utf8(all).unwrap()).len(), 30);
    let (archive, _) = optimize(dir.path(), "archive", "2", &["--archive"]);
    let archive = table(&String::from_utf8(archive).unwrap());
    let archive_flat: Vec<f64> = archive
        .iter()
        .flat_map(|r| {
            [
                number(r, "ride_comfort"),
                number(r, "road_holding"),
                -number(r, "power_W"),
            ]
        })
        .collect();
    let archive_hv = hevis_optimize::hypervolume(&archive_flat, &[2.0, 0.4, 0.0]).unwrap();
    assert!(archive_hv >= hv, "{archive_hv} < {hv}");
}

#[test]
fn optimize_mcap_has_both_tables() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("front.mcap");
    let args = [
        "optimize",
        "suspension",
        "--population",
        "20",
        "--generations",
        "5",
        "-q",
        "-o",
        path.to_str().unwrap(),
    ];
    assert!(hevis().args(args).output().unwrap().status.success());
    let bytes = std::fs::read(&path).unwrap();
    let mut counts: HashMap<String, usize> = HashMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert!(message.log_time > 0);
        let json: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        if message.channel.topic.ends_with("/hypervolume") {
            assert!(json["hypervolume"].is_number());
        } else {
            assert!(json["ride_comfort"].is_number() && json["ce_N_s_per_m"].is_number());
        }
        *counts.entry(message.channel.topic.clone()).or_default() += 1;
    }
    assert_eq!(counts["/hevis/optimize/suspension/hypervolume"], 6);
    assert!(counts["/hevis/optimize/suspension/front"] >= 1);
    assert!(!dir.path().join("front.hypervolume.csv").exists());
}

#[test]
fn bump_energies_match_scipy() {
    // scipy DOP853 at rtol 1e-11 on the displacement form of eq 4.2
    // (scripts/suspension_bump_reference.py): E_Rl = 65.128, 187.995, 159.804 J for the thesis's
    // bump (10 cm, 1 m, 60 mph); E_Rc = E_Rl / 0.3.
    for ((_, ks, cs, rc, kv, ..), e_rl) in ROWS[1..4].iter().zip([65.128, 187.995, 159.804]) {
        let mut args = vec!["simulate", "bump"];
        args.extend(design_args(ks, cs, rc, kv));
        let rows = table(&stdout_of(&args));
        assert_eq!(rows.len(), 1);
        let row = &rows[0];
        let got = number(row, "energy_rl_J");
        assert!((got / e_rl - 1.0).abs() < 1e-4, "{got} vs {e_rl}");
        let coil = number(row, "energy_rc_J");
        assert!((coil * 0.3 / got - 1.0).abs() < 1e-12);
        assert_eq!(number(row, "energy_total_J"), got + coil);
        assert!(number(row, "peak_accel_m_s2") > 0.0);
        assert!(number(row, "peak_tyre_load_ratio") > 0.0);
    }
    // The conventional car harvests nothing.
    let row = &table(&stdout_of(&["simulate", "bump"]))[0];
    assert_eq!(number(row, "energy_total_J"), 0.0);
}

#[test]
fn bump_time_series_files() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bump.csv");
    let mcap_path = dir.path().join("bump.mcap");
    let base = [
        "simulate",
        "bump",
        "--ks",
        "9808.5",
        "--cs",
        "189.7",
        "--rc",
        "23.12",
        "--kv",
        "197.55",
        "--duration-s",
        "1",
        "--time-step-s",
        "0.002",
    ];
    let mut with_csv = base.to_vec();
    with_csv.extend(["-o", csv.to_str().unwrap()]);
    let printed = stdout_of(&with_csv);
    let mut with_mcap = base.to_vec();
    with_mcap.extend(["-o", mcap_path.to_str().unwrap()]);
    assert_eq!(stdout_of(&with_mcap), printed);
    let series = table(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!(series.len(), 501);
    assert_eq!(number(&series[0], "time_s"), 0.0);
    assert_eq!(number(&series[500], "time_s"), 1.0);
    let peak = series
        .iter()
        .map(|r| number(r, "sprung_accel_m_s2").abs())
        .fold(0.0, f64::max);
    assert_eq!(peak, number(&table(&printed)[0], "peak_accel_m_s2"));
    let bytes = std::fs::read(&mcap_path).unwrap();
    let mut count = 0;
    for (message, row) in mcap::MessageStream::new(&bytes).unwrap().zip(&series) {
        let message = message.unwrap();
        assert_eq!(message.channel.topic, "/hevis/simulate/bump");
        assert_eq!(
            message.log_time,
            (number(row, "time_s") * 1e9).round() as u64
        );
        let json: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        assert_eq!(json["power_W"].as_f64().unwrap(), number(row, "power_W"));
        count += 1;
    }
    assert_eq!(count, 501);
}

#[test]
fn bad_suspension_inputs_are_one_line_errors_leaving_no_file() {
    let sweep: &[(&[&str], &str)] = &[
        (&["--ms", "0"], "--ms '0': 0 is out of range"),
        (&["--mu", "-40"], "--mu '-40'"),
        (&["--kt", "-1"], "--kt '-1'"),
        (&["--ks", "0"], "--ks '0'"),
        (&["--cs", "0", "--kv", "0"], "not asymptotically stable"),
        (&["--band-rad-s", "5:2"], "--band-rad-s '5:2'"),
        (&["--band-rad-s", "200"], "expected LO:HI"),
        (
            &["--band-rad-s", "0:200", "--band-hi-rad-s", "300"],
            "--band-rad-s and --band-hi-rad-s both set band_hi_rad_s",
        ),
        (
            &["--band-lo-rad-s", "300", "--band-hi-rad-s", "200"],
            "--band-lo-rad-s 300 must be below --band-hi-rad-s 200",
        ),
        (
            &["--band-hi-rad-s", "lin:0:inf:3"],
            "a range needs finite ends",
        ),
        (&["--preset", "thesis"], "unknown preset \"thesis\""),
        (&["--road-class", "Z"], "unknown value 'Z'"),
        (&["--speed", "0"], "--speed-m-s '0'"),
    ];
    for (flags, needle) in sweep {
        let mut args = vec!["sweep", "suspension"];
        args.extend(*flags);
        usage_error_no_file(&args, "s.csv", needle);
    }
    usage_error_no_file(
        &["sweep", "suspension-bode", "--cs", "0"],
        "b.csv",
        "not asymptotically stable",
    );
    usage_error_no_file(
        &["sweep", "suspension-bode", "--freq-hz", "0"],
        "b.csv",
        "--freq-hz '0'",
    );
    // `hevis optimize suspension` is the generic optimiser on the suspension model: its flags
    // are the sweep's (`--ks lin:A:B:N`), its errors the sweep's and the optimiser's.
    let optimize: &[(&[&str], &str)] = &[
        (&["--lb", "4000,100,4,18"], "--lb/--ub are gone"),
        (&["--ks", "lin:-1:100:2"], "--ks 'lin:-1:100:2'"),
        (&["--population", "3"], "--population 3: must be at least 4"),
        (&["--ms", "0"], "--ms '0'"),
        (&["--kt", "-5"], "--kt '-5'"),
        (&["--threads", "0"], "--threads 0"),
        (&["--band-rad-s", "3:1"], "--band-rad-s '3:1'"),
        (&["--preset", "nope"], "--preset"),
        (&["--hv-reference", "2,0.4"], "--hv-reference"),
        (&["--minimize", "nope"], "'nope' is not a numeric column"),
        (
            &["--maximize", "status"],
            "'status' is not a numeric column",
        ),
        (
            &["--constraint", "ride_comfort=>1"],
            "expected COL>=VALUE or COL<=VALUE",
        ),
        (
            &["--constraint", "nope>=1"],
            "'nope' is not a numeric column",
        ),
        (
            &["--constraint", "power_W>=x"],
            "'x' is not a finite number",
        ),
        (
            &["--road-class", "lin:1:2:3"],
            "a choice is searched over list:",
        ),
        (
            &["--ks", "5000", "--cs", "1000", "--rc", "10", "--kv", "50"],
            "no decision variable",
        ),
        (&["--resume", "no-such-checkpoint.json"], "--resume"),
        (&["--checkpoint-every", "0"], "--checkpoint-every 0"),
    ];
    for (flags, needle) in optimize {
        let mut args = vec!["optimize", "suspension", "--generations", "2"];
        args.extend(*flags);
        usage_error_no_file(&args, "front.csv", needle);
        usage_error_no_file(&args, "front.mcap", needle);
    }
    let bump: &[(&[&str], &str)] = &[
        (&["--ms", "0"], "--ms 0"),
        (&["--ks", "-1"], "--ks -1"),
        (&["--cs", "0"], "not asymptotically stable"),
        (&["--bump-height-mm", "0"], "--bump-height-mm 0"),
        (&["--bump-length-m", "-1"], "--bump-length-m -1"),
        (&["--speed", "0"], "--speed 0"),
        (&["--time-step-s", "0"], "--time-step-s 0"),
        (
            &["--duration-s", "0.001", "--time-step-s", "0.01"],
            "gives 0 steps",
        ),
    ];
    for (flags, needle) in bump {
        let mut args = vec!["simulate", "bump"];
        args.extend(*flags);
        usage_error_no_file(&args, "bump.csv", needle);
    }
}
