//! The isolator's coils as a user meets them: `--current-loop coils` runs exactly the loop of
//! `--amp-tau-ms` set to the printed `coil_time_constant_ms`, and `hevis simulate isolator -o`
//! writes the coil's temperatures, integrated from the ambient, with the resistance following.

mod common;

use common::stdout_of;
use std::collections::HashMap;

/// The rows of a CSV text by column name.
fn rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn number(row: &HashMap<String, String>, name: &str) -> f64 {
    row[name]
        .parse()
        .unwrap_or_else(|_| panic!("{name}: {}", row[name]))
}

#[test]
fn the_coils_current_loop_is_the_printed_time_constant() {
    let coils = rows(&stdout_of(&[
        "sweep",
        "isolator",
        "--controller",
        "pi",
        "--freq-hz",
        "4.8",
        "--current-loop",
        "coils",
        "-q",
    ]));
    let tau_ms = number(&coils[0], "coil_time_constant_ms");
    assert!(tau_ms > 3.0 && tau_ms < 5.2, "{tau_ms}");
    let given = rows(&stdout_of(&[
        "sweep",
        "isolator",
        "--controller",
        "pi",
        "--freq-hz",
        "4.8",
        "--amp-tau-ms",
        &coils[0]["coil_time_constant_ms"],
        "-q",
    ]));
    assert_eq!(coils[0]["transmissibility"], given[0]["transmissibility"]);
    assert_eq!(coils[0]["current_rms_A"], given[0]["current_rms_A"]);
    let k = number(&coils[0], "coupling_adjacent");
    assert!(k > 0.3 && k < 0.5, "{k}");
}

#[test]
fn the_series_carries_the_coil_temperatures() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("run.csv");
    let summary = rows(&stdout_of(&[
        "simulate",
        "isolator",
        "--case",
        "force",
        "--controller",
        "pid",
        "--amp-mm",
        "1",
        "--duration-s",
        "2",
        "--every",
        "100",
        "-o",
        path.to_str().expect("path"),
    ]));
    let r20 = number(&summary[0], "coil_resistance_ohm");
    let series = rows(&std::fs::read_to_string(&path).expect("series"));
    assert!(series.len() >= 10);
    let mut last = 25.0;
    for s in &series {
        let (w, h) = (
            number(s, "coil_temperature_C"),
            number(s, "housing_temperature_C"),
        );
        assert!(w > last && h > 25.0 && h < w, "{w} {h}");
        last = w;
        let r = number(s, "coil_resistance_ohm");
        let want = r20 * (1.0 + 0.00393 * (w - 20.0));
        assert!((r / want - 1.0).abs() < 1e-12, "{r} {want}");
    }
    // Minutes-long time constants: two seconds warm the winding by tens of millikelvins.
    assert!(last - 25.0 < 0.1, "{last}");
}
