//! `hevis sensitivity`, `hevis tolerance`, `--design` and Parquet fronts, end to end through the
//! binary: Ishigami's indices against their closed forms, a tolerance study against the closed
//! form of its spread and yield, and every bad input a one-line usage error leaving no file.

mod common;

use common::{hevis, stdout_of, usage_error};
use hevis_sweep::sink::parquet_read::{numbers, read_table, strings};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

/// `output,factor` -> `(S1, S1_conf, ST, ST_conf)` of an indices CSV.
fn indices(csv: &str) -> BTreeMap<(String, String), [f64; 4]> {
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("output,factor,S1,S1_conf,ST,ST_conf"),
        "{csv}"
    );
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let n = |k: usize| cells[k].parse::<f64>().unwrap();
            (
                (cells[0].to_string(), cells[1].to_string()),
                [n(2), n(3), n(4), n(5)],
            )
        })
        .collect()
}

#[test]
fn ishigami_indices_match_their_closed_forms() {
    // Ishigami and Homma (1990); the variances as Sobol & Levitan (1999) give them.
    let (a, b) = (7.0_f64, 0.1_f64);
    let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    let expected = [
        ("x1", v1 / v, (v1 + v13) / v),
        ("x2", v2 / v, v2 / v),
        ("x3", 0.0, v13 / v),
    ];
    let out = stdout_of(&["sensitivity", "ishigami", "--samples", "16384", "-q"]);
    let got = indices(&out);
    assert_eq!(got.len(), 3);
    for (factor, s1, st) in expected {
        let [g1, c1, gt, ct] = got[&("y".to_string(), factor.to_string())];
        assert!((g1 - s1).abs() < 0.01, "S1 {factor}: {g1} vs {s1}");
        assert!((gt - st).abs() < 0.01, "ST {factor}: {gt} vs {st}");
        assert!(
            (g1 - s1).abs() <= c1,
            "S1 {factor}: {s1} outside {g1} ± {c1}"
        );
        assert!(
            (gt - st).abs() <= ct,
            "ST {factor}: {st} outside {gt} ± {ct}"
        );
    }
}

#[test]
fn a_sensitivity_study_is_the_same_bytes_for_any_thread_count() {
    let run = |threads: &str| {
        stdout_of(&[
            "sensitivity",
            "ishigami",
            "--samples",
            "1024",
            "--threads",
            threads,
            "-q",
        ])
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn a_design_file_of_the_samples_gives_the_studys_own_indices() {
    // The study's own samples written with --samples-out, read back through --design: same
    // points, same indices (the bootstrap is seeded alike).
    let dir = tempfile::tempdir().unwrap();
    let samples = dir.path().join("samples.csv");
    let own = stdout_of(&[
        "sensitivity",
        "ishigami",
        "--samples",
        "512",
        "-q",
        "--samples-out",
        samples.to_str().unwrap(),
    ]);
    // keep only the factor columns: a design file names inputs
    let text = std::fs::read_to_string(&samples).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = ["x1", "x2", "x3"]
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    let mut design = String::from("x1,x2,x3\n");
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let row: Vec<&str> = keep.iter().map(|&k| cells[k]).collect();
        design.push_str(&row.join(","));
        design.push('\n');
    }
    let design_path = dir.path().join("design.csv");
    std::fs::write(&design_path, design).unwrap();
    let from_file = stdout_of(&[
        "sensitivity",
        "ishigami",
        "--design",
        design_path.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(indices(&own), indices(&from_file));
}

#[test]
fn tolerance_yield_and_spread_match_their_closed_forms() {
    // y = sin x1 with x1 normal about 0 (0.3 = 3 sigma): y >= 0 on half the builds, and
    // E[sin^2 x] = (1 - exp(-2 sigma^2)) / 2.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let builds = dir.path().join("builds.parquet");
    let run = hevis()
        .args([
            "tolerance",
            "ishigami",
            "--x1",
            "0",
            "--x2",
            "0",
            "--x3",
            "0",
            "--tol",
            "x1=+-0.3",
            "--samples",
            "20000",
            "--require",
            "y>=0",
            "-o",
            out.to_str().unwrap(),
            "--samples-out",
            builds.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("yield "))
        .expect("a yield line");
    // `yield P [LO, HI] (K of N builds ...)`: the interval is Wilson's score interval of K in N
    // (recomputed here from its formula), and K/N is within 4 binomial sigmas of 1/2 (a 95 %
    // interval misses the true yield on one seed in twenty, so the test does not ask for that).
    let inner = line.split(['[', ']']).nth(1).unwrap();
    let (lo, hi) = inner.split_once(", ").unwrap();
    let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
    let counts = line.split('(').nth(1).unwrap();
    let words: Vec<&str> = counts.split_whitespace().collect();
    let (k, n): (f64, f64) = (words[0].parse().unwrap(), words[2].parse().unwrap());
    assert_eq!(n, 20000.0, "{line}");
    let p = k / n;
    let z = 1.959_963_984_540_054_f64;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    assert!(
        (lo - (centre - half)).abs() <= 0.0005,
        "{line}: Wilson low {}",
        centre - half
    );
    assert!(
        (hi - (centre + half)).abs() <= 0.0005,
        "{line}: Wilson high {}",
        centre + half
    );
    assert!((p - 0.5).abs() <= 4.0 * (0.25 / n).sqrt(), "{line}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("output,nominal,mean,sd,p1,p5,p50,p95,p99,count,yield,yield_low,yield_high")
    );
    let row: Vec<&str> = lines
        .find(|l| l.starts_with("y,"))
        .unwrap()
        .split(',')
        .collect();
    let n = |k: usize| row[k].parse::<f64>().unwrap();
    let sigma = 0.1_f64;
    let sd = ((1.0 - (-2.0 * sigma * sigma).exp()) / 2.0).sqrt();
    assert!(n(2).abs() < 4.0 * sd / 20000f64.sqrt(), "mean {}", n(2));
    assert!((n(3) / sd - 1.0).abs() < 0.03, "sd {} vs {sd}", n(3));
    // the 1 % and 99 % quantiles of sin(N(0, 0.1)): sin(-+2.3263 sigma)
    let q99 = (2.326_347_874 * sigma).sin();
    assert!((n(8) - q99).abs() < 0.01, "p99 {} vs {q99}", n(8));
    assert!((n(4) + q99).abs() < 0.01, "p1 {} vs {}", n(4), -q99);
    assert_eq!(row[9], "20000");
    // --samples-out keeps every build: x1 scattered with sd 0.1, x2 and x3 at their nominal 0
    let table = read_table(&builds).unwrap();
    assert_eq!(table.rows, 20000);
    let column = |name: &str| -> Vec<f64> {
        let c = table.schema.index_of(name).unwrap();
        table
            .batches
            .iter()
            .flat_map(|b| numbers(b.column(c).as_ref(), name).unwrap())
            .map(|v| v.unwrap())
            .collect()
    };
    let x1 = column("x1");
    let m = x1.iter().sum::<f64>() / x1.len() as f64;
    let s1 = (x1.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (x1.len() - 1) as f64).sqrt();
    assert!((s1 / sigma - 1.0).abs() < 0.03, "x1 sd {s1}");
    assert!(column("x2").iter().all(|&x| x == 0.0));
    assert_eq!(n(10), p, "the yield column is the stderr line's");
    assert!((n(11) - (centre - half)).abs() < 1e-9 && (n(12) - (centre + half)).abs() < 1e-9);
}

fn assert_no_file(path: &Path) {
    assert!(!path.exists(), "{} was left behind", path.display());
    let dir = path.parent().unwrap();
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.contains(".tmp") || n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn bad_design_files_name_the_row_and_column_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let out_s = out.to_str().unwrap().to_string();
    let cases: [(&str, &str, &str); 5] = [
        ("b_over_a,bogus\n0.5,1\n", "bogus", "unknown column"),
        (
            "b_over_a,e_mm\n0.5,10\n",
            "d_over_c",
            "missing required column",
        ),
        (
            "b_over_a,d_over_c,e_mm\n0.5,0.5,10\n1.5,0.5,10\n",
            "row 2",
            "value out of domain",
        ),
        (
            "b_over_a,d_over_c,e_mm\n0.5,abc,10\n",
            "abc",
            "a non-number",
        ),
        (
            "b_over_a,d_over_c,e_mm\n0.5,abc,10\n",
            "d_over_c",
            "a non-number's column",
        ),
    ];
    for (k, (text, needle, what)) in cases.iter().enumerate() {
        let design = dir.path().join(format!("d{k}.csv"));
        std::fs::write(&design, text).unwrap();
        for command in ["sweep", "sensitivity"] {
            usage_error(
                &[
                    command,
                    "stack",
                    "--design",
                    design.to_str().unwrap(),
                    "-o",
                    &out_s,
                ],
                needle,
            );
            assert_no_file(&out);
            let _ = what;
        }
    }
    // the out-of-domain row names its column too
    let design = dir.path().join("d2.csv");
    usage_error(
        &["sweep", "stack", "--design", design.to_str().unwrap()],
        "b_over_a",
    );
}

#[test]
fn bad_study_inputs_are_usage_errors_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.parquet");
    let o = out.to_str().unwrap();
    // a tolerance on a choice input
    usage_error(
        &["tolerance", "stack", "--tol", "model=+-1%", "-o", o],
        "model",
    );
    assert_no_file(&out);
    // too few base points for the estimators
    usage_error(
        &["sensitivity", "ishigami", "--samples", "2", "-o", o],
        "--samples",
    );
    assert_no_file(&out);
    // a tolerance study needs a nominal design: no ranges left
    usage_error(
        &[
            "tolerance",
            "ishigami",
            "--x1",
            "1",
            "--tol",
            "x1=+-1%",
            "-o",
            o,
        ],
        "--x2",
    );
    // too few builds
    usage_error(
        &[
            "tolerance",
            "ishigami",
            "--x1",
            "1",
            "--x2",
            "1",
            "--x3",
            "1",
            "--tol",
            "x1=+-1%",
            "--samples",
            "5",
            "-o",
            o,
        ],
        "--samples 5",
    );
    assert_no_file(&out);
    assert_no_file(&out);
    // a malformed tolerance and requirement
    usage_error(
        &[
            "tolerance",
            "ishigami",
            "--x1",
            "1",
            "--x2",
            "1",
            "--x3",
            "1",
            "--tol",
            "x1=1%",
            "-o",
            o,
        ],
        "x1=1%",
    );
    usage_error(
        &[
            "tolerance",
            "ishigami",
            "--x1",
            "1",
            "--x2",
            "1",
            "--x3",
            "1",
            "--tol",
            "x1=+-1%",
            "--require",
            "nope>=1",
            "-o",
            o,
        ],
        "nope",
    );
    assert_no_file(&out);
}

#[test]
fn an_optimisation_front_reads_back_from_parquet_as_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let flags = [
        "optimize",
        "suspension",
        "--population",
        "16",
        "--generations",
        "4",
        "-q",
    ];
    let csv_path = dir.path().join("front.csv");
    let parquet_path = dir.path().join("front.parquet");
    for path in [&csv_path, &parquet_path] {
        let mut args = flags.to_vec();
        args.extend(["-o", path.to_str().unwrap()]);
        stdout_of(&args);
    }
    let table = read_table(&parquet_path).unwrap();
    let history = read_table(&dir.path().join("front.hypervolume.parquet")).unwrap();
    assert_eq!(history.rows, 5);
    assert_eq!(table.metadata["seed"], history.metadata["seed"]);
    assert!(table.metadata.contains_key("command_line"));
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let names: Vec<&str> = table
        .schema
        .fields()
        .iter()
        .map(|f| f.name().as_str())
        .collect();
    assert_eq!(names, header);
    let rank = table.schema.field_with_name("rank").unwrap();
    assert_eq!(format!("{:?}", rank.data_type()), "Int64");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(table.rows, rows.len());
    let batch = &table.batches[0];
    for (c, name) in names.iter().enumerate() {
        let column = batch.column(c);
        let cells: Vec<Option<String>> = match numbers(column.as_ref(), name) {
            Ok(values) => values
                .into_iter()
                .map(|v| v.map(|x| format!("{x:?}")))
                .collect(),
            Err(_) => strings(column.as_ref(), name).unwrap(),
        };
        for (r, row) in rows.iter().enumerate() {
            let text = row[c];
            let expected = if text.is_empty() {
                None
            } else if let Ok(x) = text.parse::<f64>() {
                Some(format!("{x:?}"))
            } else {
                Some(text.to_string())
            };
            assert_eq!(cells[r], expected, "row {r}, column {name}");
        }
    }
}
