//! `hevis sweep codesign` as a user meets it: with `--mass-convention none` its objectives are
//! `hevis sweep suspension`'s, cell for cell, at the `k_v`, `R_c`, `alpha` and load ratio it
//! derives; its columns are the damper's and the car's names; bad input is a one-line error
//! with exit status 2.

mod common;

use common::{stdout_of, usage_error};
use std::collections::HashMap;

/// The first data row of a CSV, column -> text.
fn first_row(text: &str) -> HashMap<String, String> {
    let mut lines = text.lines();
    let header = lines.next().expect("a header");
    let row = lines.next().expect("a row");
    header
        .split(',')
        .map(String::from)
        .zip(row.split(',').map(String::from))
        .collect()
}

#[test]
fn no_mass_gives_sweep_suspensions_cells() {
    for design in [
        &["--connection", "standard"][..],
        &[
            "--connection",
            "delta",
            "--offset-mm",
            "3",
            "--kv-amp-mm",
            "6",
        ][..],
        &[
            "--connection",
            "star",
            "--scale",
            "1.3",
            "--preset",
            "thesis-table-4-1",
        ][..],
    ] {
        let car = [
            "--ks", "13684.9", "--cs", "154.9", "--ms", "350", "--mu", "45", "--kt", "190000",
        ];
        let mut args = vec!["sweep", "codesign", "--mass-convention", "none", "-o", "-"];
        args.extend(design);
        args.extend(car);
        let co = first_row(&stdout_of(&args));
        assert_eq!(co["status"], "ok");
        let mut args = vec![
            "sweep",
            "suspension",
            "--kv",
            &co["kv_V_s_per_m"],
            "--rc",
            &co["rc_ohm"],
            "--alpha",
            &co["alpha_s"],
            "--rl-ratio",
            &co["rl_ratio_used"],
            "-o",
            "-",
        ];
        if design.contains(&"--preset") {
            args.extend(["--preset", "thesis-table-4-1"]);
        }
        args.extend(car);
        let su = first_row(&stdout_of(&args));
        for column in [
            "ride_comfort",
            "road_holding",
            "power_W",
            "ce_N_s_per_m",
            "road_gr_used_m",
        ] {
            assert_eq!(co[column], su[column], "{column} {design:?}");
        }
        assert_eq!(co["ms_used_kg"], "350.0");
    }
}

#[test]
fn the_damper_and_the_car_keep_their_names() {
    let co = first_row(&stdout_of(&["sweep", "codesign", "-o", "-"]));
    for column in [
        "tau_m_over_tau_i",
        "tau_mm",
        "awg",
        "scale",
        "connection",
        "turns_given",
        "fill_factor",
        "ks",
        "cs",
        "rl_ratio",
        "speed_m_s",
        "ride_comfort",
        "road_holding",
        "power_W",
        "kv_V_s_per_m",
        "rc_ohm",
        "alpha_s",
        "coil_resistance_ohm",
        "damper_mass_kg",
        "moving_mass_kg",
        "fixed_mass_kg",
        "damper_outer_diameter_mm",
        "damper_length_mm",
        "ms_used_kg",
        "mu_used_kg",
        "lc_H",
        "current_rms_A",
        "current_density_peak_A_per_mm2",
        "temperature_rise_K",
        "mass_convention",
    ] {
        assert!(co.contains_key(column), "{column}");
    }
    assert!(!co.contains_key("kv") && !co.contains_key("rc") && !co.contains_key("alpha"));
    assert_eq!(co["mass_convention"], "stator-unsprung");
    assert_eq!(co["damper_outer_diameter_mm"], "50.8");
}

#[test]
fn bad_input_is_one_line() {
    for (args, needle) in [
        (&["--mass-convention", "bogus"][..], "stator-unsprung"),
        (&["--awg", "50"][..], "awg"),
        (&["--rs-mm", "20"][..], "--rw-mm"),
        (&["--iron", "atan", "--mu-iron", "1"][..], "--mu-iron"),
        (&["--stroke-mm", "-1"][..], "stroke_mm"),
        (&["--kv-amp-mm", "-2"][..], "kv_amp_mm"),
        (
            &["--heat-transfer-W-per-m2-K", "0"][..],
            "heat_transfer_W_per_m2_K must be in (0, 1000000]",
        ),
        (&["--preset", "nope"][..], "thesis-table-4-1"),
    ] {
        let mut all = vec!["sweep", "codesign", "-o", "-"];
        all.extend(args);
        usage_error(&all, needle);
    }
}
