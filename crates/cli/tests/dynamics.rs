//! The hydraulic damper, hybrid damper, isolator and stack-force fit as a user meets them:
//! the acceptance numbers, outputs and their formats, determinism, and every bad input giving a
//! one-line error naming the flag, exit status 2, and no file.

mod common;

use common::{hevis, stdout_of};
use std::path::Path;

/// Runs `args`, expects exit status 2 with a one-line error containing every needle.
fn usage_error(args: &[&str], needles: &[&str]) {
    let out = hevis().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "{args:?}: expected '{needle}' in: {err}"
        );
    }
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(lines.len() <= 1, "{args:?}: more than one line: {err}");
}

/// The one-row table as `(header, values)`.
fn row(text: &str) -> Vec<(String, String)> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let values: Vec<String> = lines
        .next()
        .expect("row")
        .split(',')
        .map(String::from)
        .collect();
    header.into_iter().zip(values).collect()
}

fn number(row: &[(String, String)], name: &str) -> f64 {
    row.iter()
        .find(|(h, _)| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .1
        .parse()
        .unwrap_or_else(|_| panic!("{name} is not a number"))
}

#[test]
fn hydraulic_damper_meets_the_thesis_damping() {
    let c = |f: &str| {
        number(
            &row(&stdout_of(&[
                "simulate",
                "hydraulic",
                "--freq-hz",
                f,
                "--amp-mm",
                "4",
            ])),
            "equivalent_damping_N_s_per_m",
        )
    };
    let c10 = c("10");
    assert!((c10 / 1300.0 - 1.0).abs() < 0.05, "10 Hz: {c10}");
    for f in ["5", "15"] {
        let cf = c(f);
        assert!((cf / c10 - 1.0).abs() < 0.15, "{f} Hz: {cf} against {c10}");
    }
}

#[test]
fn hydraulic_loop_files() {
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("loop.csv");
    let mcap = dir.path().join("loop.mcap");
    for path in [&csv, &mcap] {
        stdout_of(&[
            "simulate",
            "hydraulic",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "-o",
            path.to_str().expect("path"),
        ]);
    }
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,displacement_mm,velocity_m_per_s,force_N,pressure_b_Pa,pressure_c_Pa,pressure_d_Pa,pressure_e_Pa")
    );
    assert_eq!(lines.count(), 201);
    let bytes = std::fs::read(&mcap).expect("mcap");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has one");
    let stats = summary.stats.expect("stats");
    assert_eq!(stats.message_count, 201);
    // log_time is the simulated time: the recorded cycle follows three settling cycles.
    assert_eq!(stats.message_start_time, 300_000_000);
    assert_eq!(stats.message_end_time, 400_000_000);
    usage_error(
        &[
            "simulate",
            "hydraulic",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "--settle-cycles",
            "0",
            "-o",
            mcap.to_str().expect("path"),
        ],
        &["--settle-cycles 0", "log_time"],
    );
}

#[test]
fn hydraulic_bad_inputs_name_the_flag_and_leave_no_file() {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("loop.csv");
    let o = out.to_str().expect("path");
    let base = [
        "simulate",
        "hydraulic",
        "--freq-hz",
        "10",
        "--amp-mm",
        "4",
        "-o",
        o,
    ];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--gas-volume-cm3", "-1"],
            &["--gas-volume-cm3 -1", "gas_volume"],
        ),
        (
            &["--reservoir-lower-cm3", "-5"],
            &["--reservoir-lower-cm3 -5"],
        ),
        (
            &["--piston-orifice-mm2", "-1"],
            &["--piston-orifice-mm2 -1"],
        ),
        (
            &["--piston-diameter-mm", "-25"],
            &["--piston-diameter-mm -25"],
        ),
        (
            &["--gas-pressure-psi", "-5"],
            &["--gas-pressure-psi -5", "below atmospheric"],
        ),
        (
            &["--external-valve-opening", "2"],
            &["--external-valve-opening 2"],
        ),
        (&["--method", "euler"], &["--method euler"]),
    ];
    for (extra, needles) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        usage_error(&args, needles);
        assert!(!out.exists(), "{extra:?} left a file");
    }
    usage_error(
        &["simulate", "hydraulic", "--freq-hz", "-10", "--amp-mm", "4"],
        &["--freq-hz -10"],
    );
    usage_error(
        &[
            "simulate",
            "hydraulic",
            "--freq-hz",
            "10",
            "--amp-mm",
            "200",
        ],
        &["--amp-mm 200"],
    );
}

#[test]
fn hybrid_damper_adds_its_parts() {
    let r = row(&stdout_of(&[
        "simulate",
        "hybrid-damper",
        "--freq-hz",
        "10",
        "--amp-mm",
        "4",
    ]));
    let total = number(&r, "equivalent_damping_N_s_per_m");
    let parts = number(&r, "hydraulic_damping_N_s_per_m")
        + number(&r, "electromagnetic_damping_N_s_per_m")
        + number(&r, "friction_damping_N_s_per_m");
    assert!((parts / total - 1.0).abs() < 1e-3, "{total} vs {parts}");
    let open = number(&r, "damping_open_circuit_N_s_per_m");
    let short = number(&r, "damping_short_circuit_N_s_per_m");
    assert!(
        open < short && (short / total - 1.0).abs() < 1e-3,
        "{open} {short} {total}"
    );
    let r = row(&stdout_of(&[
        "simulate",
        "hybrid-damper",
        "--freq-hz",
        "10",
        "--amp-mm",
        "4",
        "--open",
    ]));
    assert_eq!(number(&r, "electromagnetic_damping_N_s_per_m"), 0.0);
    assert!((number(&r, "equivalent_damping_N_s_per_m") / open - 1.0).abs() < 1e-9);
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("hybrid.csv");
    stdout_of(&[
        "simulate",
        "hybrid-damper",
        "--freq-hz",
        "10",
        "--amp-mm",
        "4",
        "--r-ext-ohm",
        "8",
        "--connection",
        "delta",
        "-o",
        path.to_str().expect("path"),
    ]);
    let text = std::fs::read_to_string(&path).expect("csv");
    assert!(text.starts_with(
        "time_s,displacement_mm,velocity_m_per_s,force_N,hydraulic_force_N,electromagnetic_force_N,friction_force_N\n"
    ));
    usage_error(
        &[
            "simulate",
            "hybrid-damper",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "--r-ext-ohm",
            "-3",
        ],
        &["--r-ext-ohm -3"],
    );
    usage_error(
        &[
            "simulate",
            "hybrid-damper",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "--connection",
            "wye",
        ],
        &["--connection wye"],
    );
    usage_error(
        &[
            "simulate",
            "hybrid-damper",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "--friction-coulomb-N",
            "-1",
        ],
        &["--friction-coulomb-N -1"],
    );
    usage_error(
        &[
            "simulate",
            "hybrid-damper",
            "--freq-hz",
            "10",
            "--amp-mm",
            "4",
            "--gas-volume-cm3",
            "-2",
        ],
        &["--gas-volume-cm3 -2"],
    );
}

const ISOLATOR_COLUMNS: &str = "freq_hz,controller,transmissibility,reduction_pct,status";

#[test]
fn isolator_sweep_rows_and_reductions() {
    let text = stdout_of(&[
        "sweep",
        "isolator",
        "--freq-hz",
        "list:5,10",
        "--controller",
        "list:off,pi,smc",
        "--columns",
        ISOLATOR_COLUMNS,
        "-q",
    ]);
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(text.lines().next(), Some(ISOLATOR_COLUMNS));
    assert_eq!(rows.len(), 6);
    for r in &rows {
        let reduction: f64 = r[3].parse().expect("number");
        if r[1] == "off" {
            assert_eq!(reduction, 0.0);
        } else if r[0] == "5.0" {
            assert!(reduction > 50.0, "{r:?}");
        }
        assert_eq!(r[4], "ok");
    }
    let text = stdout_of(&[
        "sweep",
        "isolator",
        "--case",
        "force",
        "--freq-hz",
        "5",
        "--controller",
        "list:pid,smc,fl",
        "--columns",
        ISOLATOR_COLUMNS,
        "-q",
    ]);
    for line in text.lines().skip(1) {
        let reduction: f64 = line
            .split(',')
            .nth(3)
            .expect("field")
            .parse()
            .expect("number");
        assert!(reduction > 30.0, "{line}");
    }
}

#[test]
fn isolator_sweep_is_byte_identical_for_any_thread_count() {
    let args = [
        "sweep",
        "isolator",
        "--freq-hz",
        "lin:4:8:5",
        "--controller",
        "list:pi,smc",
        "--ki-a",
        "list:3,6",
        "-q",
    ];
    let mut one = args.to_vec();
    one.extend(["--threads", "1"]);
    let mut two = args.to_vec();
    two.extend(["--threads", "2"]);
    assert_eq!(stdout_of(&one), stdout_of(&two));
}

#[test]
fn isolator_random_excitation() {
    let base = [
        "sweep",
        "isolator",
        "--excitation",
        "random",
        "--duration-s",
        "2",
        "--settle-s",
        "1",
        "--columns",
        "controller,random_seed,transmissibility,transmissibility_off,reduction_pct",
        "-q",
    ];
    let mut args = base.to_vec();
    args.extend(["--controller", "smc", "--random-seed", "list:1,1,2"]);
    let text = stdout_of(&args);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows[0], rows[1], "same seed, same row");
    assert_ne!(rows[0], rows[2], "another seed, another draw");
}

#[test]
fn isolator_bad_inputs() {
    let sweep = |extra: &[&str], needles: &[&str]| {
        let mut args = vec!["sweep", "isolator", "-q"];
        args.extend_from_slice(extra);
        usage_error(&args, needles);
    };
    sweep(&["--stacks", "1"], &["--stacks"]);
    sweep(&["--spring-volume-l", "-1"], &["--spring-volume-l"]);
    sweep(&["--area-cm2", "-100"], &["--area-cm2"]);
    sweep(&["--tank-volume-l", "-0.5"], &["--tank-volume-l"]);
    sweep(
        &["--pressure-psi", "-3"],
        &["--pressure-psi -3", "below atmospheric"],
    );
    sweep(
        &["--controller", "pi", "--kp-a", "-0.5"],
        &["unstable gains", "--kp-a -0.5"],
    );
    sweep(
        &["--case", "force", "--controller", "pid", "--kd-f", "0.001"],
        &["unstable gains", "--kd-f 0.001"],
    );
    sweep(
        &["--controller", "smc", "--r1", "0.01", "--r2", "0.02"],
        &["unstable gains", "r1 > r2"],
    );
    sweep(
        &["--controller", "pid"],
        &["--controller pid", "not defined for acceleration"],
    );
    sweep(
        &["--case", "force", "--controller", "smc-bl", "--phi-bl", "0"],
        &["unstable gains", "--phi-bl 0", "phi_bl"],
    );
    sweep(
        &[
            "--case",
            "force",
            "--controller",
            "smc-st",
            "--beta-st",
            "-1",
        ],
        &["unstable gains", "--beta-st -1"],
    );
    sweep(
        &["--controller", "smc-st"],
        &["--controller smc-st", "not defined for acceleration"],
    );
    sweep(
        &["--load-kg", "500"],
        &["--load-kg 500", "no static equilibrium"],
    );
    // simulate takes the same flags, constants only, and leaves no file on an error.
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("run.mcap");
    let o = out.to_str().expect("path");
    usage_error(
        &["simulate", "isolator", "--stacks", "1", "-o", o],
        &["--stacks"],
    );
    usage_error(
        &["simulate", "isolator", "--freq-hz", "lin:4:8:5", "-o", o],
        &["--freq-hz", "one value"],
    );
    usage_error(
        &[
            "simulate",
            "isolator",
            "--controller",
            "pi",
            "--kp-a",
            "-0.5",
            "-o",
            o,
        ],
        &["unstable gains"],
    );
    assert!(!Path::new(&out).exists());
}

#[test]
fn isolator_time_series_in_mcap_uses_simulated_time() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("run.mcap");
    let text = stdout_of(&[
        "simulate",
        "isolator",
        "--controller",
        "pi",
        "--duration-s",
        "1.5",
        "--controller-start-s",
        "0.5",
        "-o",
        path.to_str().expect("path"),
    ]);
    let r = row(&text);
    assert!(number(&r, "reduction_pct") > 50.0);
    let bytes = std::fs::read(&path).expect("mcap");
    let mut times = Vec::new();
    let mut currents = Vec::new();
    for message in mcap::MessageStream::new(&bytes).expect("stream") {
        let message = message.expect("message");
        assert_eq!(message.channel.topic, "/hevis/simulate/isolator");
        let value: serde_json::Value = serde_json::from_slice(&message.data).expect("json");
        let t = value["time_s"].as_f64().expect("time");
        assert_eq!(message.log_time, (t * 1e9).round() as u64);
        times.push(t);
        currents.push(value["current_A"].as_f64().expect("current"));
    }
    assert_eq!(times.len(), 1500);
    assert!(times.windows(2).all(|w| w[1] > w[0]) && times[0] > 0.0);
    // Passive until the controller starts at 0.5 s.
    assert!(currents[..499].iter().all(|&i| i == 0.0));
    assert!(currents[600..].iter().any(|&i| i != 0.0));
}

#[test]
fn stack_force_fit() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("residuals.csv");
    let r = row(&stdout_of(&[
        "fit",
        "stack-force",
        "--gaps",
        "8",
        "--currents",
        "5",
        "-o",
        path.to_str().expect("path"),
    ]));
    assert_eq!(number(&r, "points"), 40.0);
    assert!(number(&r, "r_squared") > 0.95);
    let text = std::fs::read_to_string(&path).expect("csv");
    assert!(text.starts_with("gap_mm,current_A,force_N,fitted_N,residual_N\n"));
    assert_eq!(text.lines().count(), 41);
    // The rms residual printed is the table's.
    let residuals: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .nth(4)
                .expect("residual")
                .parse()
                .expect("number")
        })
        .collect();
    let rms = (residuals.iter().map(|x| x * x).sum::<f64>() / residuals.len() as f64).sqrt();
    assert!((rms / number(&r, "rms_residual_N") - 1.0).abs() < 1e-12);
    usage_error(&["fit", "stack-force", "--gaps", "2"], &["--gaps 2"]);
    usage_error(
        &["fit", "stack-force", "--b-over-a", "1.5"],
        &["--b-over-a 1.5"],
    );
    usage_error(
        &[
            "fit",
            "stack-force",
            "--gap-min-mm",
            "5",
            "--gap-max-mm",
            "4",
        ],
        &["--gap-min-mm 5"],
    );
}

#[test]
fn isolator_flag_defaults_are_the_library_defaults() {
    use hevis_dynamics::table::IsolatorInputs;
    use hevis_model::Inputs;
    let values = hevis_model::default_row(IsolatorInputs::table()).expect("constant defaults");
    let p = IsolatorInputs::from_row(&values)
        .point(&IsolatorInputs::flags(&values))
        .expect("defaults are valid");
    let lib = hevis_dynamics::IsolatorParams::default();
    assert_eq!(p.gains, hevis_dynamics::controller::Gains::default());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    let (a, b) = (&p.params, &lib);
    assert_eq!((a.case, a.stacks, a.tank), (b.case, b.stacks, b.tank));
    for (x, y) in [
        (a.stack_mass, b.stack_mass),
        (a.load_mass, b.load_mass),
        (a.locked_gap, b.locked_gap),
        (a.sample_period, b.sample_period),
        (a.pneumatic.effective_area, b.pneumatic.effective_area),
        (a.pneumatic.initial_pressure, b.pneumatic.initial_pressure),
        (a.pneumatic.spring_volume, b.pneumatic.spring_volume),
        (a.pneumatic.tank_volume, b.pneumatic.tank_volume),
        (a.pneumatic.flow_resistance, b.pneumatic.flow_resistance),
        (a.friction.viscous(), b.friction.viscous()),
        (a.friction.coulomb(), b.friction.coulomb()),
        (a.friction.velocity_scale(), b.friction.velocity_scale()),
        (a.amplifier.gain(), b.amplifier.gain()),
        (a.amplifier.max_current(), b.amplifier.max_current()),
        (a.penalty.gain(), b.penalty.gain()),
        (a.penalty.limit(), b.penalty.limit()),
    ] {
        assert!(close(x, y), "{x} vs {y}");
    }
    assert_eq!(a.amplifier.time_constant(), b.amplifier.time_constant());
    for (x, y) in a
        .force_model
        .thesis_units()
        .iter()
        .zip(b.force_model.thesis_units())
    {
        assert!(close(*x, y));
    }
}

#[test]
fn isolator_force_case_without_tank_or_current_loop() {
    // Two stacks, top locked, no tank, ideal amplifier: a plant without states.
    let text = stdout_of(&[
        "sweep",
        "isolator",
        "--case",
        "force",
        "--tank-volume-l",
        "0",
        "--controller",
        "list:off,pid,smc,fl",
        "--freq-hz",
        "list:5,20",
        "--columns",
        ISOLATOR_COLUMNS,
        "-q",
    ]);
    assert_eq!(text.lines().count(), 9, "{text}");
    let text = stdout_of(&[
        "sweep",
        "isolator",
        "--stacks",
        "3",
        "--controller",
        "list:pi,smc",
        "--freq-hz",
        "5",
        "--columns",
        ISOLATOR_COLUMNS,
        "-q",
    ]);
    assert_eq!(text.lines().count(), 3, "{text}");
}
