//! The command line as a user meets it: outputs, determinism, sharding, MCAP, and every bad input
//! giving a one-line error that names the flag and value, exit status 2, and no file left.

mod common;

use common::{hevis, stdout_of};
use std::path::Path;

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
        lines.len() <= 1 || err.contains("Usage:"),
        "{args:?}: more than one line: {err}"
    );
}

const SMALL: &[&str] = &[
    "sweep",
    "stack",
    "--b-over-a",
    "lin:0.3:0.7:5",
    "--d-over-c",
    "list:0.1,0.4",
    "--e-mm",
    "lin:10:25:4",
    "-q",
];

#[test]
fn kernel_commands() {
    let cel: f64 = stdout_of(&[
        "kernel", "cel", "--kc", "0.5", "--p", "-2", "--c", "1", "--s", "0.5",
    ])
    .trim()
    .parse()
    .unwrap();
    assert!((cel - 0.030_086_893_444_755_75).abs() < 1e-16);
    let ellip = stdout_of(&["kernel", "ellip", "--m", "0.9", "--n", "1.5"]);
    assert!(
        ellip.starts_with("m,n,K,E,Pi\n0.9,1.5,2.578092113348173,"),
        "{ellip}"
    );
    let field = stdout_of(&[
        "field",
        "--source",
        "magnet:ro_mm=10,h_mm=10,j_T=1.3",
        "--r-mm",
        "0",
        "--z-mm",
        "10",
    ]);
    // On the axis: B_z = (J/2)((z+b)/sqrt((z+b)^2+a^2) - (z-b)/sqrt((z-b)^2+a^2)), exact zero B_r.
    let want = 0.65 * (15.0 / (15.0f64 * 15.0 + 100.0).sqrt() - 5.0 / (25.0f64 + 100.0).sqrt());
    let row: Vec<f64> = field
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row[2], 0.0);
    assert!((row[3] - want).abs() < 1e-15, "{field}");
    let force = stdout_of(&[
        "force",
        "--lower",
        "magnet:ro_mm=10,h_mm=10,j_T=1.3",
        "--upper",
        "coil:ri_mm=12,ro_mm=20,h_mm=10,turns=300,current_A=2",
    ]);
    assert_eq!(
        force, "force_N\n0.0\n",
        "a coil around its own magnet, centred, feels no force"
    );
}

#[test]
fn field_points_file() {
    let dir = tempfile::tempdir().unwrap();
    let points = dir.path().join("p.csv");
    std::fs::write(&points, "r_mm,z_mm\n0,10\n5,7\n").unwrap();
    let out = stdout_of(&[
        "field",
        "--source",
        "coil:ri_mm=12,ro_mm=20,h_mm=10,turns=300,current_A=2",
        "--points",
        points.to_str().unwrap(),
    ]);
    assert_eq!(out.lines().count(), 3);
    usage_error(
        &[
            "field",
            "--source",
            "magnet:ro_mm=10,h_mm=10,j_T=1",
            "--points",
            "/nonexistent/p.csv",
        ],
        "cannot read",
    );
}

#[test]
fn kernel_and_body_errors() {
    usage_error(
        &[
            "force",
            "--lower",
            "magnet:ro_mm=10,h_mm=10,j_T=1.3",
            "--upper",
            "magnet:ro_mm=10,h_mm=10,z_mm=5,j_T=1.3",
        ],
        "intersect",
    );
    usage_error(
        &[
            "force",
            "--lower",
            "magnet:ro_mm=-10,h_mm=10,j_T=1.3",
            "--upper",
            "magnet:ro_mm=10,h_mm=10,z_mm=15,j_T=1",
        ],
        "ro_mm=-10 must be positive",
    );
    usage_error(
        &[
            "force",
            "--lower",
            "magnet:ro_mm=10,h_mm=10",
            "--upper",
            "magnet:ro_mm=10,h_mm=10,z_mm=15,j_T=1",
        ],
        "missing j_T",
    );
    usage_error(
        &[
            "force",
            "--lower",
            "rod:ro_mm=10",
            "--upper",
            "magnet:ro_mm=10,h_mm=10,z_mm=15,j_T=1",
        ],
        "unknown body kind 'rod'",
    );
    usage_error(
        &[
            "field",
            "--source",
            "magnet:ro_mm=10,h_mm=10,j_T=1",
            "--r-mm",
            "1",
            "--z-mm",
            "2",
            "--order",
            "0",
        ],
        "--order 0",
    );
    usage_error(&["kernel", "ellip", "--m", "1.5"], "must not exceed 1");
    usage_error(
        &[
            "kernel", "cel", "--kc", "NaN", "--p", "1", "--c", "1", "--s", "1",
        ],
        "--kc NaN is not a finite number",
    );
}

#[test]
fn constant_inputs_print_one_row() {
    let out = stdout_of(&[
        "sweep",
        "stack",
        "--b-over-a",
        "0.6",
        "--d-over-c",
        "0.0833333333",
        "--e-mm",
        "25",
        "--current-A",
        "1",
        "-q",
    ]);
    assert_eq!(out.lines().count(), 2, "{out}");
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    let first = [
        "b_over_a",
        "d_over_c",
        "e_mm",
        "f_over_e",
        "gap_mm",
        "current_A",
    ];
    assert_eq!(&header[..6], &first);
    for column in [
        "force_N",
        "force0_N",
        "k1_N_per_A",
        "k2_N_per_A2",
        "force_variation_N",
        "equilibrium_gap_mm",
        "stiffness_N_per_m",
        "natural_freq_hz",
        "turns",
        "coil_resistance_ohm",
        "coil_inductance_H",
        "time_constant_s",
        "mass_kg",
        "force_variation_per_kg_N_per_kg",
    ] {
        assert!(header.contains(&column), "{column}");
    }
}

#[test]
fn output_is_identical_for_any_thread_count() {
    let mut one = SMALL.to_vec();
    one.extend(["--threads", "1"]);
    let mut two = SMALL.to_vec();
    two.extend(["--threads", "2"]);
    let a = stdout_of(&one);
    assert_eq!(a.lines().count(), 41);
    assert_eq!(a, stdout_of(&two));
    let mut sampled = SMALL.to_vec();
    sampled.extend([
        "--sample",
        "sobol",
        "--samples",
        "37",
        "--seed",
        "9",
        "--threads",
        "1",
    ]);
    let s1 = stdout_of(&sampled);
    *sampled.last_mut().unwrap() = "2";
    assert_eq!(s1, stdout_of(&sampled));
}

fn run_to(args: &[&str], extra: &[&str]) {
    let mut all = args.to_vec();
    all.extend_from_slice(extra);
    let out = hevis().args(&all).output().unwrap();
    assert!(
        out.status.success(),
        "{all:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn shards_merge_to_the_unsharded_file_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    for ext in ["csv", "mcap"] {
        let whole = d(&format!("whole.{ext}"));
        run_to(SMALL, &["-o", &whole]);
        let mut shards = Vec::new();
        for k in 0..4 {
            let part = d(&format!("part{k}.{ext}"));
            run_to(SMALL, &["--shard", &format!("{k}/4"), "-o", &part]);
            assert!(Path::new(&format!("{part}.manifest.json")).exists());
            shards.push(part);
        }
        let merged = d(&format!("merged.{ext}"));
        let mut args = vec!["merge".to_string(), "-o".to_string(), merged.clone()];
        args.extend(shards.iter().rev().cloned());
        let out = hevis().args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            std::fs::read(&whole).unwrap(),
            std::fs::read(&merged).unwrap(),
            "{ext}"
        );
        // A missing shard is named.
        let mut partial = vec![
            "merge".to_string(),
            "-o".to_string(),
            d(&format!("bad.{ext}")),
        ];
        partial.extend(shards[..3].iter().cloned());
        let out = hevis().args(&partial).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains("are in no shard given"));
        assert!(!Path::new(&d(&format!("bad.{ext}"))).exists());
    }
}

#[test]
fn out_dir_runs_all_shards_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("run");
    let o = out_dir.to_str().unwrap();
    run_to(SMALL, &["--out-dir", o, "--shards", "3"]);
    let names: Vec<String> = (0..3)
        .map(|k| format!("{o}/shard-{k:04}-of-0003.csv"))
        .collect();
    let first = std::fs::metadata(&names[0]).unwrap().modified().unwrap();
    // Damage one shard: the rerun redoes only that one.
    std::fs::write(&names[1], "garbage").unwrap();
    let mut args = SMALL.to_vec();
    args.retain(|a| *a != "-q");
    args.extend(["--out-dir", o, "--shards", "3"]);
    let out = hevis().args(&args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("shard-0000-of-0003.csv: complete, skipped"),
        "{err}"
    );
    assert!(!err.contains("shard-0001-of-0003.csv: complete"), "{err}");
    assert_eq!(
        std::fs::metadata(&names[0]).unwrap().modified().unwrap(),
        first
    );
    let merged = dir.path().join("m.csv");
    let mut merge = vec![
        "merge".to_string(),
        "-o".to_string(),
        merged.to_str().unwrap().to_string(),
    ];
    merge.extend(names.iter().cloned());
    assert!(hevis().args(&merge).output().unwrap().status.success());
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), stdout_of(SMALL));
}

#[test]
fn scheduler_environment_selects_the_shard() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let o = out.to_str().unwrap();
    let mut args = SMALL.to_vec();
    args.extend(["-o", o]);
    let status = hevis()
        .args(&args)
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "4")
        .output()
        .unwrap();
    assert!(status.status.success());
    let shard = dir.path().join("t.shard-0001-of-0004.csv");
    let text = std::fs::read_to_string(&shard).unwrap();
    let whole = stdout_of(SMALL);
    let rows: Vec<&str> = whole.lines().skip(1).collect();
    assert_eq!(
        text.lines().skip(1).collect::<Vec<_>>(),
        rows[10..20].to_vec()
    );
    let status = hevis()
        .args(&args)
        .env("JOB_COMPLETION_INDEX", "3")
        .arg("--shards")
        .arg("4")
        .output()
        .unwrap();
    assert!(status.status.success());
    assert!(dir.path().join("t.shard-0003-of-0004.csv").exists());
}

#[test]
fn mcap_reads_back_the_csv_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    run_to(SMALL, &["-o", path.to_str().unwrap()]);
    let csv = stdout_of(SMALL);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let bytes = std::fs::read(&path).unwrap();
    let mut count = 0;
    let mut last_time = 0;
    for (message, line) in mcap::MessageStream::new(&bytes).unwrap().zip(lines) {
        let message = message.unwrap();
        assert!(message.log_time > last_time);
        last_time = message.log_time;
        let json: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        for (name, text) in header.iter().zip(line.split(',')) {
            match &json[*name] {
                serde_json::Value::Number(n) => {
                    assert_eq!(n.as_f64().unwrap(), text.parse::<f64>().unwrap(), "{name}")
                }
                serde_json::Value::Null => assert_eq!(text, "", "{name}"),
                serde_json::Value::String(s) => assert_eq!(s, text),
                other => panic!("{name}: {other:?}"),
            }
        }
        count += 1;
    }
    assert_eq!(count, 40);
    let mut meta = None;
    for record in mcap::read::LinearReader::new(&bytes).unwrap() {
        if let mcap::records::Record::Metadata(m) = record.unwrap() {
            meta = Some(m.metadata);
        }
    }
    let meta = meta.expect("a metadata record");
    for key in ["hevis_version", "command_line", "spec", "seed", "shard"] {
        assert!(meta.contains_key(key), "{key}");
    }
    assert!(meta["command_line"].starts_with("hevis sweep stack --b-over-a lin:0.3:0.7:5"));
}

#[test]
fn bad_sweep_inputs_name_the_flag_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.csv");
    let t = target.to_str().unwrap().to_string();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--b-over-a", "1.2"],
            "--b-over-a '1.2': 1.2 is out of range: b_over_a must be in (0, 1)",
        ),
        (&["--d-over-c", "0"], "--d-over-c '0'"),
        (&["--e-mm", "-5"], "--e-mm '-5'"),
        (&["--e-mm", "0"], "e_mm must be in (0, 10000]"),
        (&["--gap-mm", "0"], "--gap-mm '0'"),
        (&["--gap-mm", "lin:1:5:0"], "N = 0 must be at least 1"),
        (&["--c-mm", "lin:1:x:3"], "'x' is not a number"),
        (&["--b-over-a", "range:0.1"], "expected a number, lin:A:B:N"),
        (&["--f-over-e", "0.1"], "--f-over-e 0.1: configuration 2"),
        (&["--columns", "force_N,colour"], "unknown column 'colour'"),
        (&["--sample", "lhs"], "--sample needs --samples N"),
        (&["--sample", "grid", "--samples", "3"], "--sample 'grid'"),
        (&["--awg", "41"], "--awg '41'"),
        (
            &["--gap-min-mm", "5", "--gap-max-mm", "1"],
            "--gap-min-mm 5 must be below --gap-max-mm 1",
        ),
        (&["--threads", "0"], "--threads 0"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["sweep", "stack", "-o", &t];
        args.extend_from_slice(extra);
        usage_error(&args, needle);
        assert!(!target.exists(), "{extra:?} left a file");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(leftovers.is_empty(), "{extra:?} left {leftovers:?}");
    }
    usage_error(
        &["sweep", "stack", "-o", "/nonexistent-dir/out.csv"],
        "/nonexistent-dir/out.csv: cannot write",
    );
    usage_error(
        &["sweep", "stack", "-o", "out.xlsx"],
        "unknown extension '.xlsx'",
    );
    let out = hevis().args(["sweep", "beam"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unrecognized subcommand 'beam'"));
}
