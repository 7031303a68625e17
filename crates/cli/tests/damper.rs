//! `hevis sweep damper` as a user meets it (issue 4): the acceptance sweep's argmax against the
//! independent optimum of the lumped circuit, the dynamic model through the command line against
//! the scipy peer, the ordering of the connections in thesis figure 3.11, the published numbers
//! of the prototype, determinism, and bad input giving a one-line error naming the flag, exit
//! status 2 and no file.

mod common;

use common::{hevis, usage_error};
use std::collections::HashMap;
use std::path::PathBuf;

/// A CSV table by column name.
struct Table {
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn parse(text: &str) -> Table {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let columns = reader
            .headers()
            .expect("a header")
            .iter()
            .enumerate()
            .map(|(i, name)| (name.to_string(), i))
            .collect();
        let rows = reader
            .records()
            .map(|r| r.expect("a record").iter().map(str::to_string).collect())
            .collect();
        Table { columns, rows }
    }

    fn read(name: &str) -> Table {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/data")
            .join(name);
        Table::parse(&std::fs::read_to_string(&path).expect("reference data"))
    }

    fn s<'a>(&self, row: &'a [String], column: &str) -> &'a str {
        let i = self
            .columns
            .get(column)
            .unwrap_or_else(|| panic!("{column}"));
        &row[*i]
    }

    fn f(&self, row: &[String], column: &str) -> f64 {
        let text = self.s(row, column);
        text.parse()
            .unwrap_or_else(|_| panic!("{column} = '{text}' is not a number"))
    }
}

fn sweep(args: &[&str]) -> String {
    let mut all = vec!["sweep", "damper", "-q"];
    all.extend_from_slice(args);
    let out = hevis().args(&all).output().expect("runs");
    assert!(
        out.status.success(),
        "{all:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The built prototype (thesis section 3.1): 245 turns, copper measured at 5.3e7 S/m.
const BUILT: &[&str] = &["--turns", "245", "--conductivity", "5.3e7"];

#[test]
fn acceptance_sweep_finds_the_lumped_optimum() {
    // Thesis figure 2.6: the lumped circuit's phi/tau over tau_m/tau_i and tau. The reference
    // optimum is the mpmath circuit maximized by Nelder-Mead (scripts/reference_damper_lumped.py).
    let text = sweep(&[
        "--tau-m-over-tau-i",
        "lin:0.2:6:59",
        "--tau-mm",
        "lin:5:60:56",
    ]);
    let grid = Table::parse(&text);
    assert_eq!(grid.rows.len(), 59 * 56);
    assert!(grid.rows.iter().all(|r| grid.s(r, "status") == "ok"));
    let best = grid
        .rows
        .iter()
        .max_by(|a, b| {
            let (fa, fb) = (
                grid.f(a, "flux_per_pitch_Wb_per_m"),
                grid.f(b, "flux_per_pitch_Wb_per_m"),
            );
            fa.total_cmp(&fb)
        })
        .unwrap();
    let (ratio, tau, flux) = (
        grid.f(best, "tau_m_over_tau_i"),
        grid.f(best, "tau_mm"),
        grid.f(best, "flux_per_pitch_Wb_per_m"),
    );
    let reference = Table::read("damper_lumped_optimum.csv");
    let linear = reference
        .rows
        .iter()
        .find(|r| reference.f(r, "mu_r") == 1000.0)
        .expect("the mu_r = 1000 optimum");
    let ratio_opt = reference.f(linear, "ratio_opt");
    let tau_opt_mm = reference.f(linear, "tau_opt_m") * 1e3;
    let flux_opt = reference.f(linear, "flux_per_pitch_max_Wb_per_m");
    eprintln!(
        "grid argmax ({ratio}, {tau} mm) = {flux}; optimum ({ratio_opt:.4}, {tau_opt_mm:.3} mm) = {flux_opt}"
    );
    // The argmax is a corner of the grid cell (steps 0.1 and 1 mm) holding the optimum ...
    assert!((ratio - ratio_opt).abs() < 0.1 + 1e-9, "{ratio}");
    assert!((tau - tau_opt_mm).abs() < 1.0 + 1e-9, "{tau}");
    // ... and its value is just below the optimum's (the grid misses it by second order).
    assert!(flux <= flux_opt * (1.0 + 1e-12) && rel(flux, flux_opt) < 1e-3);
    // What the thesis reads off its figure: tau_m/tau_i = 1, tau = 24.7 mm.
    assert_eq!((ratio, tau), (1.0, 25.0));
}

#[test]
fn lumped_circuit_columns_match_the_mpmath_reference() {
    // Linear and saturating iron, with and without fringing and the outside return path; the
    // command line converts every length from mm.
    let reference = Table::read("damper_lumped.csv");
    let mut checked = 0;
    for row in &reference.rows {
        let iron = reference.s(row, "iron");
        if iron == "table" {
            continue; // tabulated B-H curves are a library option without a flag
        }
        let mm = |column: &str| format!("{}", reference.f(row, column) * 1e3);
        let (rs, rw, ra, rc, rp, tau, depth) = (
            mm("rs_m"),
            mm("rw_m"),
            mm("ra_m"),
            mm("rc_m"),
            mm("rp_m"),
            mm("tau_m"),
            mm("return_depth_m"),
        );
        let text = sweep(&[
            "--iron",
            iron,
            "--mu-iron",
            reference.s(row, "mu_r"),
            "--js-T",
            if iron == "atan" {
                reference.s(row, "js_T")
            } else {
                "2.1"
            },
            "--fringing",
            reference.s(row, "fringing"),
            "--rs-mm",
            &rs,
            "--rw-mm",
            &rw,
            "--ra-mm",
            &ra,
            "--rc-mm",
            &rc,
            "--rp-mm",
            &rp,
            "--tau-mm",
            &tau,
            "--tau-m-over-tau-i",
            reference.s(row, "ratio"),
            "--return-depth-mm",
            &depth,
            "--columns",
            "bm_T,flux_per_pitch_Wb_per_m,tube_flux_density_T,status",
        ]);
        let got = Table::parse(&text);
        let out = &got.rows[0];
        // mm -> m costs a rounding of each length; the atan law is solved iteratively.
        let tol = if iron == "linear" { 1e-12 } else { 1e-9 };
        for (column, want) in [
            ("bm_T", "bm_T"),
            ("flux_per_pitch_Wb_per_m", "flux_per_pitch_Wb_per_m"),
            ("tube_flux_density_T", "b_tube_T"),
        ] {
            let (g, w) = (got.f(out, column), reference.f(row, want));
            if w.is_nan() {
                continue; // the tube's density is not given where flux also returns outside
            }
            assert!(rel(g, w) < tol, "{column}: {g} vs {w} in {row:?}");
        }
        checked += 1;
    }
    assert!(checked > 40, "{checked}");
}

#[test]
fn dynamic_rows_match_the_scipy_peer() {
    // scripts/reference_damper_dynamic.py: scipy DOP853 at rtol 1e-11 on the same coil circuits
    // (standard, star by mesh currents, delta by nodal analysis), both flux profiles, offsets.
    let reference = Table::read("damper_dynamic.csv");
    assert_eq!(reference.rows.len(), 10);
    for row in &reference.rows {
        let mm = |column: &str| format!("{}", reference.f(row, column) * 1e3);
        let (smoothing, offset, amp) = (mm("half_width_m"), mm("offset_m"), mm("amp_m"));
        let mut args = vec![
            "--model",
            "dynamic",
            "--connection",
            reference.s(row, "connection"),
            "--smoothing-mm",
            &smoothing,
            "--offset-mm",
            &offset,
            "--freq-hz",
            reference.s(row, "freq_hz"),
            "--amp-mm",
            &amp,
            "--r-ext-ohm",
            reference.s(row, "r_ext_ohm"),
        ];
        if reference.f(row, "turns") == 245.0 {
            args.extend_from_slice(BUILT);
        }
        // The peer's long time constant (L = 2 H) is given to hevis as L / R.
        let time_constant;
        let inductance = reference.f(row, "coil_inductance_H");
        if inductance == 2.0 {
            time_constant = format!("{}", 2.0 / reference.f(row, "coil_resistance_ohm"));
            args.extend_from_slice(&[
                "--inductance",
                "alpha",
                "--coil-time-constant-s",
                &time_constant,
            ]);
        }
        let got = Table::parse(&sweep(&args));
        let out = &got.rows[0];
        assert_eq!(got.s(out, "status"), "ok");
        assert_eq!(got.f(out, "turns"), reference.f(row, "turns"));
        assert!(
            rel(
                got.f(out, "flux_per_pitch_Wb_per_m") * 25.4e-3,
                reference.f(row, "flux_Wb")
            ) < 1e-12
        );
        for (column, want, tol) in [
            ("coil_resistance_ohm", "coil_resistance_ohm", 1e-12),
            ("coil_inductance_H", "coil_inductance_H", 1e-12),
            ("force_max_N", "force_max_N", 2e-4),
            ("damping_energy_N_s_per_m", "damping_energy_N_s_per_m", 2e-4),
            ("power_mean_W", "power_load_mean_W", 2e-4),
            ("power_rms_W", "power_load_rms_W", 2e-4),
            ("copper_loss_W", "power_copper_mean_W", 2e-4),
        ] {
            let (g, w) = (got.f(out, column), reference.f(row, want));
            if w == 0.0 {
                assert_eq!(g, 0.0, "{column} in {row:?}");
            } else {
                assert!(
                    rel(g, w) < tol,
                    "{column}: {g} vs {w} ({:.1e}) in {row:?}",
                    rel(g, w)
                );
            }
        }
    }
}

#[test]
fn prototype_numbers_of_the_thesis() {
    // Designed winding: ~275 turns, 7.97 ohm (thesis section 2.4.1).
    let designed = Table::parse(&sweep(&[]));
    let row = &designed.rows[0];
    assert_eq!(designed.f(row, "turns"), 275.0);
    assert!(rel(designed.f(row, "coil_resistance_ohm"), 7.97) < 0.005);
    // Built machine, 10 Hz, 3.82 mm, coils shorted: measured ~200 N s/m (figures 3.8, 3.9),
    // designed for 238. Centred armature, square profile: within 5 % of the measurement.
    let mut args = vec!["--model", "dynamic"];
    args.extend_from_slice(BUILT);
    let built = Table::parse(&sweep(&args));
    let row = &built.rows[0];
    let damping = built.f(row, "damping_short_N_s_per_m");
    eprintln!("built, shorted, 10 Hz 3.82 mm: {damping} N s/m (measured ~200, designed 238)");
    assert!(rel(damping, 200.0) < 0.05, "{damping}");
    assert!(damping < 238.0);
    // Shorted, the loaded and the short-circuit damping are the same run.
    assert_eq!(damping, built.f(row, "damping_peak_N_s_per_m"));
    assert_eq!(built.f(row, "power_mean_W"), 0.0);
}

#[test]
fn connections_are_ordered_as_in_figure_3_11() {
    // Built machine, 4.03 mm, 10 Hz; r = R_ext / R_branch, R_branch = one coil (standard) or
    // the five coils of a phase (star, delta), as the thesis plots it.
    let base = ["--model", "dynamic", "--freq-hz", "10", "--amp-mm", "4.03"];
    let mut args = base.to_vec();
    args.extend_from_slice(BUILT);
    let probe = Table::parse(&sweep(&args));
    let r_coil = probe.f(&probe.rows[0], "coil_resistance_ohm");
    let ratios = [0.0, 1.0, 3.0];
    let run = |connection: &str| -> Vec<(f64, f64)> {
        let branch = if connection == "standard" {
            r_coil
        } else {
            5.0 * r_coil
        };
        let loads = format!(
            "list:{}",
            ratios
                .iter()
                .map(|r| format!("{}", r * branch))
                .collect::<Vec<_>>()
                .join(",")
        );
        let mut all = args.clone();
        all.extend_from_slice(&["--connection", connection, "--r-ext-ohm", &loads]);
        let t = Table::parse(&sweep(&all));
        t.rows
            .iter()
            .map(|r| {
                assert_eq!(t.s(r, "connection"), connection);
                (t.f(r, "force_max_N"), t.f(r, "power_mean_W"))
            })
            .collect()
    };
    let (standard, star, delta) = (run("standard"), run("star"), run("delta"));
    eprintln!("r = {ratios:?}: standard {standard:?}, star {star:?}, delta {delta:?}");
    // Short circuit: standard highest, delta above star.
    assert!(standard[0].0 > delta[0].0 && delta[0].0 > star[0].0);
    // Matched load: the standard connection harvests the most.
    assert!(standard[1].1 > delta[1].1 && standard[1].1 > star[1].1);
    // Delta above star in force at every load; its load power equals star's in this model
    // (the circulating current never reaches the load).
    for j in 0..ratios.len() {
        assert!(delta[j].0 > star[j].0, "r = {}", ratios[j]);
        if ratios[j] > 0.0 {
            assert!(rel(delta[j].1, star[j].1) < 1e-9);
        }
    }
    // Delta's force is the least sensitive to the load.
    let fall = |c: &[(f64, f64)]| c[2].0 / c[0].0;
    assert!(fall(&delta) > fall(&standard) && fall(&delta) > fall(&star));
}

#[test]
fn turns_flag_and_windings_that_do_not_fit() {
    let by_alias = sweep(&["--turns", "245"]);
    assert_eq!(by_alias, sweep(&["--turns-given", "245"]));
    let t = Table::parse(&by_alias);
    assert_eq!(t.f(&t.rows[0], "turns_given"), 245.0);
    assert_eq!(t.f(&t.rows[0], "turns"), 245.0);
    // 400 turns of AWG 28 exceed ideal packing of the prototype window (about 370): the row
    // keeps the magnetic circuit, leaves the winding's columns empty and says why.
    let t = Table::parse(&sweep(&["--turns", "list:245,400"]));
    let (fits, overfull) = (&t.rows[0], &t.rows[1]);
    assert_eq!(t.s(fits, "status"), "ok");
    assert_eq!(t.s(overfull, "status"), "winding_does_not_fit");
    assert_eq!(t.f(overfull, "bm_T"), t.f(fits, "bm_T"));
    assert_eq!(t.s(overfull, "coil_resistance_ohm"), "");
    assert_eq!(t.s(overfull, "force_max_N"), "");
}

#[test]
fn dynamic_output_is_identical_for_any_thread_count_and_order() {
    let grid = [
        "--model",
        "dynamic",
        "--tau-m-over-tau-i",
        "lin:1:5:5",
        "--connection",
        "list:standard,star,delta",
        "--r-ext-ohm",
        "list:0,8,40",
        "--smoothing-mm",
        "list:0,5.22",
        "--steps-per-cycle",
        "256",
    ];
    let mut one = grid.to_vec();
    one.extend(["--threads", "1"]);
    let mut two = grid.to_vec();
    two.extend(["--threads", "2"]);
    let a = sweep(&one);
    assert_eq!(a.lines().count(), 1 + 5 * 3 * 3 * 2);
    assert_eq!(a, sweep(&two));
    // A point evaluated alone equals the same point inside the sweep: the per-thread
    // workspace carries nothing from one evaluation to the next.
    let alone = sweep(&[
        "--model",
        "dynamic",
        "--tau-m-over-tau-i",
        "4",
        "--connection",
        "delta",
        "--r-ext-ohm",
        "8",
        "--smoothing-mm",
        "5.22",
        "--steps-per-cycle",
        "256",
    ]);
    let row = alone.lines().nth(1).unwrap();
    assert!(a.lines().any(|l| l == row), "{row}");
}

#[test]
fn bad_input_names_the_flag_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.csv");
    let t = target.to_str().unwrap().to_string();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--ra-mm", "25"],
            "--ra-mm 25 (coil inner radius r_a) must be below --rc-mm 24.27",
        ),
        (
            &["--ra-mm", "lin:20:26:4"],
            "design point 3: --ra-mm 26 (coil inner radius r_a) must be below --rc-mm 24.27",
        ),
        (
            &["--rw-mm", "21"],
            "--rw-mm 21 (magnet radius r_w) must be below --ra-mm 20.4",
        ),
        (
            &["--rs-mm", "19.05"],
            "--rs-mm 19.05 (shaft radius r_s) must be below --rw-mm",
        ),
        (
            &["--rp-mm", "24"],
            "--rc-mm 24.27 (tube inner radius r_c) must be below --rp-mm 24",
        ),
        (
            &["--awg", "41"],
            "--awg '41': 41 is out of range: awg must be in [0, 40]",
        ),
        (&["--awg", "-1"], "--awg '-1'"),
        (
            &["--freq-hz", "0"],
            "--freq-hz '0': 0 is out of range: freq_hz must be in (0, 1000000]",
        ),
        (&["--freq-hz", "list:10,-5"], "--freq-hz 'list:10,-5'"),
        (
            &["--amp-mm", "0"],
            "--amp-mm '0': 0 is out of range: amp_mm must be in (0, 10000]",
        ),
        (&["--amp-mm", "-3.82"], "--amp-mm '-3.82'"),
        (
            &["--r-ext-ohm", "-1"],
            "--r-ext-ohm '-1': -1 is out of range: r_ext_ohm must be in [0, 1000000000]",
        ),
        (
            &["--conductivity", "0"],
            "--conductivity '0': 0 is out of range",
        ),
        (&["--tau-mm", "0"], "--tau-mm '0'"),
        (&["--tau-m-over-tau-i", "-1"], "--tau-m-over-tau-i '-1'"),
        (&["--scale", "0"], "--scale '0'"),
        (&["--turns", "1.5"], "--turns-given '1.5'"),
        (&["--fill-factor", "0.95"], "--fill-factor '0.95'"),
        (
            &["--connection", "triangle"],
            "expected one of standard, star, delta",
        ),
        (
            &["--model", "comsol"],
            "expected one of lumped, dynamic, coupled, coupled-dynamic, fem",
        ),
        (
            &["--iron", "atan", "--mu-iron", "1"],
            "--mu-iron 1: --iron atan needs an initial permeability above 1",
        ),
        (&["--mu-iron", "0.5"], "--mu-iron '0.5'"),
        (&["--poles", "1"], "--poles '1'"),
        (
            &["--model", "dynamic", "--steps-per-cycle", "1022"],
            "--steps-per-cycle 1022: must be a multiple of 4",
        ),
        (&["--columns", "force_N"], "unknown column 'force_N'"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["sweep", "damper", "-o", &t];
        args.extend_from_slice(extra);
        usage_error(&args, needle);
        assert!(!target.exists(), "{extra:?} left a file");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(leftovers.is_empty(), "{extra:?} left {leftovers:?}");
    }
}

#[test]
fn results_beyond_floating_point_fail_the_point_not_silently() {
    // Lengths, frequencies and scales have upper bounds that keep the arithmetic finite: the
    // values that once overflowed on the way are usage errors naming the bound.
    for (flag, bound) in [
        ("--scale", "scale must be in (0, 1000000]"),
        ("--freq-hz", "freq_hz must be in (0, 1000000]"),
        ("--smoothing-mm", "smoothing_mm must be in [0, 10000]"),
    ] {
        let out = hevis()
            .args(["sweep", "damper", "-q", flag, "1e300"])
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains(bound), "{flag}: {err}");
    }
    // Inputs the domain checks accept (positive, finite) can still overflow on the way; the row
    // then says so in its status and carries no number, instead of an empty cell or "inf".
    for extra in [["--conductivity", "1e-300"]] {
        for model in ["lumped", "dynamic"] {
            let mut args = extra.to_vec();
            args.extend_from_slice(&["--model", model]);
            // Only the dynamic model steps in time (the lumped model refuses the flag).
            if model == "dynamic" {
                args.extend_from_slice(&["--steps-per-cycle", "64"]);
            }
            let text = sweep(&args);
            let t = Table::parse(&text);
            let row = &t.rows[0];
            let status = t.s(row, "status");
            assert!(status.contains("came out"), "{args:?}: {status}");
            let status_at = t.columns["status"];
            for (i, cell) in row.iter().enumerate() {
                assert!(
                    i == status_at || cell.parse::<f64>().map_or(true, f64::is_finite),
                    "{args:?}: {text}"
                );
            }
            assert_eq!(t.s(row, "force_max_N"), "");
            assert_eq!(t.s(row, "bm_T"), "");
        }
    }
}

#[test]
fn coupled_dynamic_model_meets_the_coupled_closed_form_at_a_small_stroke() {
    // At 2 um the time domain with the full inductance matrix is the small-stroke phasor
    // solution of the same mesh equations (a different method); it is identical for any
    // thread count.
    let grid = |model: &str, threads: &str| {
        let mut args = vec![
            "--model",
            model,
            "--connection",
            "list:standard,star,delta",
            "--r-ext-ohm",
            "list:0,8,40",
            "--freq-hz",
            "list:10,100",
            "--amp-mm",
            "0.002",
            "--threads",
            threads,
        ];
        if model == "coupled-dynamic" {
            args.extend(["--steps-per-cycle", "8192"]);
        }
        sweep(&args)
    };
    let dynamic = grid("coupled-dynamic", "1");
    assert_eq!(dynamic, grid("coupled-dynamic", "2"));
    let closed = grid("coupled", "2");
    let column = |text: &str, name: &str| -> Vec<f64> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = header.iter().position(|h| *h == name).unwrap();
        lines
            .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
            .collect()
    };
    for name in ["force_max_N", "damping_energy_N_s_per_m", "power_mean_W"] {
        let (a, b) = (column(&dynamic, name), column(&closed, name));
        assert_eq!(a.len(), 18);
        for (x, y) in a.iter().zip(&b) {
            assert!(
                rel(*x, *y) < 1e-5 || (x.abs() < 1e-12 && y.abs() < 1e-12),
                "{name}: {x} against {y}"
            );
        }
    }
}
