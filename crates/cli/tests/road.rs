//! `hevis sweep road` and `hevis simulate road` as a user meets them: byte-identical sweeps for
//! any thread count and shard split, the time series, a measured road, and bad input (one-line
//! error, exit 2, nothing written).

mod common;

use common::{hevis, stdout_of, usage_error};
use std::path::Path;

const SWEEP: [&str; 8] = [
    "sweep",
    "road",
    "--controller",
    "list:fixed,skyhook-onoff,skyhook,groundhook,hybrid,max-power",
    "--road-seed",
    "list:1,2",
    "--duration-s",
    "3",
];

fn sweep_to(path: &str, extra: &[&str]) {
    let out = hevis()
        .args(SWEEP)
        .args(extra)
        .args(["-o", path])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn sweep_is_byte_identical_for_any_thread_count_and_shard_split() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    sweep_to(&d("t1.csv"), &["--threads", "1"]);
    sweep_to(&d("t2.csv"), &["--threads", "2"]);
    sweep_to(&d("t5.csv"), &["--threads", "5"]);
    let one = std::fs::read(d("t1.csv")).unwrap();
    assert_eq!(one, std::fs::read(d("t2.csv")).unwrap());
    assert_eq!(one, std::fs::read(d("t5.csv")).unwrap());
    let text = String::from_utf8(one.clone()).unwrap();
    assert_eq!(text.lines().count(), 13, "{text}");
    let mut parts = Vec::new();
    for k in 0..3 {
        let part = d(&format!("p{k}.csv"));
        sweep_to(&part, &["--shard", &format!("{k}/3")]);
        parts.push(part);
    }
    let merged = d("merged.csv");
    let mut args = vec!["merge".to_string(), "-o".to_string(), merged.clone()];
    args.extend(parts);
    let out = hevis().args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(one, std::fs::read(&merged).unwrap());
}

#[test]
fn simulate_writes_the_series_and_reads_a_measured_road() {
    let dir = tempfile::tempdir().unwrap();
    let series = dir.path().join("run.csv");
    let row = stdout_of(&[
        "simulate",
        "road",
        "--controller",
        "skyhook",
        "--duration-s",
        "2",
        "--every",
        "100",
        "-o",
        series.to_str().unwrap(),
    ]);
    assert!(row.starts_with("controller,hydraulic,road_class,ride_comfort,road_holding,power_W"));
    let text = std::fs::read_to_string(&series).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,road_height_m,body_accel_m_s2,tyre_load_ratio,travel_m,rl_ohm,current_A,power_W"
    );
    // 2 s at 60 mph over a 1 cm grid is 5364 steps: 53 samples.
    assert_eq!(lines.count(), 53);

    // A measured road: a 5 mm step every 10 m, 200 m.
    let road = dir.path().join("road.csv");
    let mut csv = String::from("distance_m,height_m\n");
    for k in 0..=2000 {
        let x = k as f64 * 0.1;
        csv.push_str(&format!(
            "{x},{}\n",
            if (x / 10.0).floor() as i64 % 2 == 0 {
                0.0
            } else {
                0.005
            }
        ));
    }
    std::fs::write(&road, csv).unwrap();
    let row = stdout_of(&[
        "simulate",
        "road",
        "--road-file",
        road.to_str().unwrap(),
        "--road-step-m",
        "0.05",
        "--duration-s",
        "5",
    ]);
    assert!(row.lines().nth(1).unwrap().starts_with("fixed,linear,C,"));
}

#[test]
fn bad_input_is_one_line_exit_2_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.csv");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "simulate",
                "road",
                "--r-min-ohm",
                "10",
                "--r-max-ohm",
                "1",
                "-o",
                o,
            ],
            "--r-min-ohm 10",
        ),
        (
            &[
                "sweep",
                "road",
                "--r-min-ohm",
                "10",
                "--r-max-ohm",
                "1",
                "-o",
                o,
            ],
            "--r-min-ohm 10",
        ),
        (&["simulate", "road", "--speed", "-5", "-o", o], "-5"),
        (&["sweep", "road", "--speed", "-5", "-o", o], "-5"),
        (
            &[
                "simulate",
                "road",
                "--road-file",
                "/no/such/road.csv",
                "-o",
                o,
            ],
            "/no/such/road.csv",
        ),
        (
            &[
                "sweep",
                "road",
                "--controller",
                "hybrid",
                "--hybrid-weight",
                "1.5",
                "-o",
                o,
            ],
            "1.5",
        ),
    ];
    for (args, needle) in cases {
        usage_error(args, needle);
        assert!(!Path::new(o).exists(), "{args:?} wrote {o}");
    }
    usage_error(&["sweep", "road", "--c-sky", "-100", "-o", o], "-100");
    assert!(!Path::new(o).exists());
}

/// `hevis optimize road`: the generic optimiser takes the road model like any other, its
/// designs' rows what `sweep road` gives for their inputs.
#[test]
fn optimize_road_runs_through_the_generic_optimiser() {
    let dir = tempfile::tempdir().unwrap();
    let front = dir.path().join("front.csv");
    let out = hevis()
        .args([
            "optimize",
            "road",
            "--controller",
            "skyhook",
            "--duration-s",
            "4",
        ])
        .args(["--c-sky", "lin:500:5000:2", "--rl-ohm", "lin:1:50:2"])
        .args([
            "--minimize",
            "ride_comfort,road_holding",
            "--maximize",
            "power_W",
        ])
        .args(["--population", "8", "--generations", "2", "-q", "-o"])
        .arg(&front)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&front).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(!rows.is_empty());
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // The first design again through the sweep: the same objectives.
    let row = &rows[0];
    let again = stdout_of(&[
        "sweep",
        "road",
        "--controller",
        "skyhook",
        "--duration-s",
        "4",
        "--c-sky",
        row[col("c_sky")],
        "--rl-ohm",
        row[col("rl_ohm")],
        "-q",
    ]);
    let swept: Vec<&str> = again.lines().nth(1).unwrap().split(',').collect();
    let sweep_header: Vec<&str> = again.lines().next().unwrap().split(',').collect();
    for name in ["ride_comfort", "road_holding", "power_W"] {
        let k = sweep_header.iter().position(|h| *h == name).unwrap();
        assert_eq!(swept[k], row[col(name)], "{name}");
    }
}
