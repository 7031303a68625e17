//! `hevis optimize MODEL` as a user meets it: every written row is what `hevis sweep MODEL`
//! gives for its inputs, digit for digit; constraints hold on every feasible row; whole-number
//! and list variables keep their kind; the stack example's front beats the non-dominated
//! subset of a 20 x 20 x 20 grid; a run resumed from its checkpoint (also after a kill) and a
//! run on any number of threads write the same bytes; bad input is a one-line error, exit 2.

mod common;

use common::{hevis, stdout_of, usage_error};
use std::path::Path;

/// A CSV table: its header and its rows, each as its fields' texts.
fn csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = ::csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header = reader
        .headers()
        .expect("a header")
        .iter()
        .map(String::from)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.expect("a record").iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn number(header: &[String], row: &[String], name: &str) -> f64 {
    let text = &row[column(header, name)];
    text.parse()
        .unwrap_or_else(|_| panic!("{name} = {text:?} is not a number"))
}

/// Runs each of the first `limit` rows of an optimisation's table through `hevis sweep MODEL`
/// with every input column as a constant flag; the sweep's row must be the optimiser's row
/// without its last three columns (rank, crowding, violation), byte for byte.
fn reevaluates_through_sweep(model: &str, text: &str, limit: usize) {
    let (header, rows) = csv(text);
    let n = header.len();
    assert_eq!(header[n - 3..], ["rank", "crowding", "violation"]);
    let inputs: Vec<&str> = hevis_cli::models::find(model)
        .expect("a model")
        .inputs()
        .iter()
        .map(|i| i.name)
        .collect();
    assert!(!rows.is_empty());
    for row in rows.iter().take(limit) {
        let mut args = vec!["sweep".to_string(), model.to_string(), "-q".to_string()];
        for (name, value) in header.iter().zip(row) {
            if inputs.contains(&name.as_str()) {
                args.push(format!("--{}", name.replace('_', "-")));
                args.push(value.clone());
            }
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (sweep_columns, sweep_rows) = csv(&stdout_of(&refs));
        assert_eq!(sweep_columns[..], header[..n - 3], "{model}: the columns");
        assert_eq!(sweep_rows.len(), 1);
        assert_eq!(sweep_rows[0][..], row[..n - 3], "{model}: {args:?}");
    }
}

#[test]
fn front_rows_are_what_sweep_gives_for_their_inputs() {
    let suspension = stdout_of(&[
        "optimize",
        "suspension",
        "--population",
        "16",
        "--generations",
        "6",
        "-q",
    ]);
    reevaluates_through_sweep("suspension", &suspension, 4);
    let stack = stdout_of(&[
        "optimize",
        "stack",
        "--maximize",
        "force_variation_per_kg_N_per_kg",
        "--minimize",
        "mass_kg",
        "--constraint",
        "force0_N>=600",
        "--population",
        "16",
        "--generations",
        "6",
        "-q",
    ]);
    reevaluates_through_sweep("stack", &stack, 4);
    let damper = stdout_of(&[
        "optimize",
        "damper",
        "--tau-m-over-tau-i",
        "lin:1:6:2",
        "--poles",
        "lin:3:8:2",
        "--coils-per-phase",
        "list:3,5",
        "--connection",
        "list:star,delta",
        "--r-ext-ohm",
        "10",
        "--maximize",
        "power_mean_W",
        "--minimize",
        "copper_loss_W",
        "--population",
        "16",
        "--generations",
        "6",
        "-q",
    ]);
    reevaluates_through_sweep("damper", &damper, 4);
    let (header, rows) = csv(&damper);
    for row in &rows {
        let poles = number(&header, row, "poles");
        assert!(
            poles.fract() == 0.0 && (3.0..=8.0).contains(&poles),
            "poles {poles}"
        );
        assert!([3.0, 5.0].contains(&number(&header, row, "coils_per_phase")));
        assert!(["star", "delta"].contains(&row[column(&header, "connection")].as_str()));
        let ratio = number(&header, row, "tau_m_over_tau_i");
        assert!((1.0..=6.0).contains(&ratio));
    }
    // The co-design with its defaults (chapter 4's objectives over the car and the machine),
    // whole coil counts searched, and limits on the damper's mass and heat.
    let codesign = stdout_of(&[
        "optimize",
        "codesign",
        "--coils-per-phase",
        "lin:2:8:2",
        "--constraint",
        "damper_mass_kg<=2",
        "--constraint",
        "temperature_rise_K<=100",
        "--population",
        "16",
        "--generations",
        "6",
        "-q",
    ]);
    reevaluates_through_sweep("codesign", &codesign, 4);
    let (header, rows) = csv(&codesign);
    for row in rows
        .iter()
        .filter(|r| r[column(&header, "violation")] == "0.0")
    {
        assert!(number(&header, row, "damper_mass_kg") <= 2.0);
        assert!(number(&header, row, "temperature_rise_K") <= 100.0);
        assert_eq!(number(&header, row, "coils_per_phase").fract(), 0.0);
    }
}

/// The stack example's flags: maximise the force variation per kilogram, minimise the mass,
/// carry the thesis's 600 N dead load at the design gap.
const STACK_EXAMPLE: [&str; 7] = [
    "stack",
    "--maximize",
    "force_variation_per_kg_N_per_kg",
    "--minimize",
    "mass_kg",
    "--constraint",
    "force0_N>=600",
];

fn optimize_into(dir: &Path, file: &str, flags: &[&str]) -> Vec<u8> {
    let path = dir.join(file);
    let mut args = vec!["optimize"];
    args.extend(flags);
    args.extend(["-q", "-o", path.to_str().unwrap()]);
    let out = hevis().args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read(path).unwrap()
}

#[test]
fn constraints_hold_on_every_feasible_row() {
    let mut flags = STACK_EXAMPLE.to_vec();
    flags.extend([
        "--constraint",
        "mass_kg<=2.5",
        "--population",
        "30",
        "--generations",
        "10",
        "--all",
    ]);
    let mut args = vec!["optimize"];
    args.extend(&flags);
    args.push("-q");
    let (header, rows) = csv(&stdout_of(&args));
    assert_eq!(rows.len(), 30);
    let mut feasible = 0;
    for row in &rows {
        let violation = &row[column(&header, "violation")];
        let force0 = row[column(&header, "force0_N")].parse::<f64>();
        let mass = number(&header, row, "mass_kg");
        let holds = force0.as_ref().is_ok_and(|f| *f >= 600.0) && mass <= 2.5;
        if violation == "0.0" {
            feasible += 1;
            assert!(holds, "a feasible row breaks a constraint: {row:?}");
        } else {
            assert!(!holds, "an infeasible row meets every constraint: {row:?}");
        }
    }
    assert!(feasible > 0);
}

#[test]
fn the_stack_front_beats_the_grid() {
    // Acceptance: NSGA-II at 100 x 100 against the non-dominated feasible subset of the
    // 20 x 20 x 20 grid over the same ranges (the stack's default b/a, d/c and e ranges), with
    // one reference point: 5 kg and 0 N/kg.
    let dir = tempfile::tempdir().unwrap();
    let mut flags = STACK_EXAMPLE.to_vec();
    flags.extend(["--population", "100", "--generations", "100"]);
    let front = optimize_into(dir.path(), "front.csv", &flags);
    let grid = stdout_of(&[
        "sweep",
        "stack",
        "--b-over-a",
        "lin:0.05:0.95:20",
        "--d-over-c",
        "lin:0.05:0.9:20",
        "--e-mm",
        "lin:3:27:20",
        "-q",
    ]);
    let points = |text: &str, feasible: &dyn Fn(&[String], &[String]) -> bool| -> Vec<f64> {
        let (header, rows) = csv(text);
        rows.iter()
            .filter(|row| feasible(&header, row))
            .flat_map(|row| {
                [
                    number(&header, row, "mass_kg"),
                    -number(&header, row, "force_variation_per_kg_N_per_kg"),
                ]
            })
            .collect()
    };
    let grid_points = points(&grid, &|h, r| {
        r[column(h, "force0_N")]
            .parse::<f64>()
            .is_ok_and(|f| f >= 600.0)
    });
    let front_points = points(std::str::from_utf8(&front).unwrap(), &|h, r| {
        r[column(h, "violation")] == "0.0"
    });
    let reference = [5.0, 0.0];
    // The hypervolume counts only non-dominated points, so the grid's feasible set is its
    // non-dominated subset's hypervolume.
    let grid_hv = hevis_optimize::hypervolume(&grid_points, &reference).unwrap();
    let front_hv = hevis_optimize::hypervolume(&front_points, &reference).unwrap();
    assert!(
        front_hv >= grid_hv,
        "optimiser {front_hv} below the grid's {grid_hv}"
    );
}

fn bytes(dir: &Path, files: &[&str]) -> Vec<Vec<u8>> {
    files
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect()
}

#[test]
fn a_resumed_run_and_any_thread_count_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut base = STACK_EXAMPLE.to_vec();
    base.extend([
        "--constraint",
        "mass_kg<=2",
        "--population",
        "24",
        "--seed",
        "3",
    ]);
    fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        let mut flags = base.to_vec();
        flags.extend(extra);
        flags
    }
    optimize_into(
        d,
        "straight.csv",
        &with(&base, &["--generations", "20", "--threads", "1"]),
    );
    optimize_into(
        d,
        "straight.mcap",
        &with(&base, &["--generations", "20", "--threads", "1"]),
    );
    optimize_into(
        d,
        "two.csv",
        &with(&base, &["--generations", "20", "--threads", "2"]),
    );
    optimize_into(
        d,
        "two.mcap",
        &with(&base, &["--generations", "20", "--threads", "2"]),
    );
    // Stopped at 10 (the checkpoint a 20-generation run writes at 10 is this one: the number
    // of generations is not part of the state), then resumed to 20.
    let checkpoint = d.join("run.json");
    let cp = checkpoint.to_str().unwrap();
    optimize_into(
        d,
        "first.csv",
        &with(&base, &["--generations", "10", "--checkpoint", cp]),
    );
    optimize_into(
        d,
        "resumed.csv",
        &with(&base, &["--generations", "20", "--resume", cp]),
    );
    optimize_into(
        d,
        "resumed.mcap",
        &with(&base, &["--generations", "20", "--resume", cp]),
    );
    let straight = bytes(
        d,
        &["straight.csv", "straight.hypervolume.csv", "straight.mcap"],
    );
    assert_eq!(
        straight,
        bytes(d, &["two.csv", "two.hypervolume.csv", "two.mcap"])
    );
    assert_eq!(
        straight,
        bytes(
            d,
            &["resumed.csv", "resumed.hypervolume.csv", "resumed.mcap"]
        )
    );
    assert_ne!(straight[0], bytes(d, &["first.csv"])[0]);
}

#[test]
fn a_killed_run_resumes_from_its_last_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let checkpoint = d.join("run.json");
    let cp = checkpoint.to_str().unwrap().to_string();
    let mut flags: Vec<String> = STACK_EXAMPLE.iter().map(|s| s.to_string()).collect();
    flags.extend(["--population", "24", "--seed", "8"].map(String::from));
    let binary = assert_cmd::cargo::cargo_bin("hevis");
    let mut child = std::process::Command::new(&binary)
        .arg("optimize")
        .args(&flags)
        .args([
            "--generations",
            "100000000",
            "--checkpoint",
            &cp,
            "--checkpoint-every",
            "3",
            "-q",
        ])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while !checkpoint.exists() {
        assert!(start.elapsed().as_secs() < 60, "no checkpoint after 60 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(100));
    child.kill().unwrap();
    child.wait().unwrap();
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&checkpoint).unwrap()).expect("a whole checkpoint");
    let generation = state["state"]["generation"].as_u64().unwrap();
    assert!(
        generation >= 3 && generation % 3 == 0,
        "generation {generation}"
    );
    let until = (generation + 4).to_string();
    let run = |file: &str, extra: &[&str]| {
        let mut all: Vec<&str> = flags.iter().map(String::as_str).collect();
        all.extend(["--generations", &until]);
        all.extend(extra);
        optimize_into(d, file, &all)
    };
    let resumed = run("resumed.csv", &["--resume", &cp]);
    let straight = run("straight.csv", &[]);
    assert_eq!(resumed, straight);
}

#[test]
fn a_signal_stops_a_run_between_generations_with_its_checkpoint_written() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let checkpoint = d.join("run.json");
    let cp = checkpoint.to_str().unwrap().to_string();
    let mut flags: Vec<String> = STACK_EXAMPLE.iter().map(|s| s.to_string()).collect();
    flags.extend(["--population", "24", "--seed", "5"].map(String::from));
    let child = std::process::Command::new(assert_cmd::cargo::cargo_bin("hevis"))
        .arg("optimize")
        .args(&flags)
        .args(["--generations", "100000000", "--checkpoint", &cp])
        .args(["--checkpoint-every", "100000000", "-q", "-o"])
        .arg(d.join("front.csv"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let sent = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(&format!("--resume {cp}")), "{err}");
    assert!(!d.join("front.csv").exists(), "no designs are written");
    // The checkpoint the stop wrote resumes like one written on schedule.
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&checkpoint).unwrap()).expect("a whole checkpoint");
    let generation = state["state"]["generation"].as_u64().unwrap();
    assert!(generation >= 1, "generation {generation}");
    let until = (generation + 3).to_string();
    let run = |file: &str, extra: &[&str]| {
        let mut all: Vec<&str> = flags.iter().map(String::as_str).collect();
        all.extend(["--generations", &until]);
        all.extend(extra);
        optimize_into(d, file, &all)
    };
    assert_eq!(
        run("resumed.csv", &["--resume", &cp]),
        run("straight.csv", &[])
    );
}

#[test]
fn bad_optimize_input_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let checkpoint = d.join("stack.json");
    let cp = checkpoint.to_str().unwrap();
    let mut flags = STACK_EXAMPLE.to_vec();
    flags.extend([
        "--population",
        "8",
        "--generations",
        "2",
        "--checkpoint",
        cp,
    ]);
    optimize_into(d, "first.csv", &flags);
    let garbage = d.join("garbage.json");
    std::fs::write(&garbage, "{\"not\": \"a checkpoint\"}").unwrap();
    let g = garbage.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        // A checkpoint of another problem (another constraint), and one that is not a checkpoint.
        (
            &[
                "stack",
                "--maximize",
                "force_variation_per_kg_N_per_kg",
                "--minimize",
                "mass_kg",
                "--constraint",
                "force0_N>=500",
                "--population",
                "8",
                "--resume",
                cp,
            ],
            "a checkpoint of another problem",
        ),
        (
            &["stack", "--minimize", "mass_kg", "--resume", g],
            "not a hevis optimize checkpoint",
        ),
        (
            &["stack", "--minimize", "mass_kgg"],
            "'mass_kgg' is not a numeric column of stack",
        ),
        (
            &[
                "stack",
                "--minimize",
                "mass_kg",
                "--constraint",
                "force0>=600",
            ],
            "'force0' is not a numeric column",
        ),
        (
            &[
                "stack",
                "--minimize",
                "mass_kg",
                "--constraint",
                "force0_N>600",
            ],
            "expected COL>=VALUE or COL<=VALUE",
        ),
        (
            &[
                "stack",
                "--minimize",
                "mass_kg",
                "--constraint",
                "force0_N>=inf",
            ],
            "is not a finite number",
        ),
        (
            &["stack", "--minimize", "mass_kg", "--model", "lin:0:1:2"],
            "a choice is searched over list:",
        ),
        (
            &["stack", "--minimize", "mass_kg", "--minimize", "mass_kg"],
            "already an objective",
        ),
        (
            &["stack"],
            "no objective; give --minimize COL or --maximize COL",
        ),
        (
            &["stack", "--minimize", "mass_kg", "--hv-reference", "1,2"],
            "one per objective",
        ),
        (
            &[
                "stack",
                "--minimize",
                "mass_kg",
                "--b-over-a",
                "lin:0.5:1.5:2",
            ],
            "--b-over-a 'lin:0.5:1.5:2'",
        ),
        (&["nosuchmodel"], "nosuchmodel"),
    ];
    for (args, needle) in cases {
        let target = d.join("out.csv");
        let mut all = vec!["optimize"];
        all.extend(*args);
        if *needle != "nosuchmodel" {
            all.extend(["-o", target.to_str().unwrap()]);
            usage_error(&all, needle);
            assert!(!target.exists(), "{args:?} left a file");
        } else {
            let out = hevis().args(&all).output().unwrap();
            assert_eq!(out.status.code(), Some(2));
        }
    }
}
