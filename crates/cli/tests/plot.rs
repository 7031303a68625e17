//! `hevis plot`: the flags reach the library, pictures are written by extension, bad input is a
//! one-line error with exit status 2 and no output file.

mod common;
use common::{hevis, usage_error};

fn table(name: &str) -> String {
    format!("{}/../plot/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn heat_map_front_and_bode_written_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("map.png");
    let grid = table("stack_grid.csv");
    let out = hevis()
        .args([
            "plot",
            &grid,
            "--x",
            "b_over_a",
            "--y",
            "d_over_c",
            "--color",
            "force_variation_N",
            "--where",
            "e_mm=20",
            "--contour",
            "force0_N=600",
            "--width",
            "500",
            "--height",
            "400",
            "-o",
        ])
        .arg(&map)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(&map).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    // IHDR: width and height, big-endian, at bytes 16..24.
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 500);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 400);

    let front = dir.path().join("front.svg");
    let out = hevis()
        .args([
            "plot",
            &table("suspension_front.csv"),
            "--x",
            "ride_comfort",
            "--y",
            "road_holding",
            "--color",
            "power_W",
            "--highlight",
            "3",
            "5",
            "--title",
            "suspension front",
            "-o",
        ])
        .arg(&front)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&front).unwrap();
    for want in [
        "suspension front",
        "ride comfort",
        "power (W)",
        "row 3",
        "row 5",
    ] {
        assert!(svg.contains(want), "{want} missing");
    }

    let bode = dir.path().join("bode.svg");
    let out = hevis()
        .args([
            "plot",
            &table("isolator_freq.csv"),
            "--x",
            "freq_hz",
            "--y",
            "transmissibility",
            "--group",
            "controller",
            "--logx",
            "--logy",
            "-o",
        ])
        .arg(&bode)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&bode).unwrap();
    assert!(svg.contains("freq (Hz)") && svg.contains("controller = pi"));
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 3, "temporary files left");
}

#[test]
fn bad_input_exits_2_on_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.svg");
    let out_s = out.to_str().unwrap();
    let grid = table("stack_grid.csv");
    let heat = |extra: &[&str], needle: &str| {
        let mut args = vec![
            "plot", &grid, "--x", "b_over_a", "--y", "d_over_c", "-o", out_s,
        ];
        args.extend_from_slice(extra);
        usage_error(&args, needle);
        assert!(!out.exists(), "{extra:?} left an output");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    };
    heat(
        &["--color", "force_variaton_N", "--where", "e_mm=20"],
        "no column 'force_variaton_N' in the table (columns: b_over_a,d_over_c,e_mm",
    );
    heat(
        &["--color", "status", "--where", "e_mm=20"],
        "column 'status' is not numeric",
    );
    heat(
        &["--color", "force_variation_N", "--where", "e_mm=15"],
        "--where e_mm=15 leaves no rows (e_mm holds 10, 20)",
    );
    heat(&["--color", "force_variation_N"], "e_mm in {10, 20}");
    heat(
        &["--color", "force_variation_N", "--where", "e_mm"],
        "expected COL=VALUE",
    );
    heat(
        &[
            "--color",
            "force_variation_N",
            "--where",
            "e_mm=20",
            "--contour",
            "force0_N=x",
        ],
        "'x' is not a number",
    );
    usage_error(
        &[
            "plot",
            "/nonexistent/sweep.csv",
            "--x",
            "a",
            "--y",
            "b",
            "-o",
            out_s,
        ],
        "cannot read /nonexistent/sweep.csv",
    );
    usage_error(
        &[
            "plot", &grid, "--x", "b_over_a", "--y", "d_over_c", "-o", "map.jpg",
        ],
        ".svg or .png",
    );
    assert!(!std::path::Path::new("map.jpg").exists());
}

/// Column `c` of `a` and `b` hold the same cells (NaN equal to NaN).
fn same_cells(a: &hevis_plot::Column, b: &hevis_plot::Column) -> bool {
    use hevis_plot::Column::{Numeric, Text};
    match (a, b) {
        (Numeric(x), Numeric(y)) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y)
                    .all(|(p, q)| p == q || (p.is_nan() && q.is_nan()))
        }
        (Text(x), Text(y)) => x == y,
        // The CSV reader reads a column of only empty cells as text (nothing to plot), where a
        // typed file has numbers that are all null: the same cells.
        (Text(t), Numeric(v)) | (Numeric(v), Text(t)) => {
            t.len() == v.len() && t.iter().all(String::is_empty) && v.iter().all(|x| x.is_nan())
        }
        _ => false,
    }
}

#[test]
fn parquet_and_mcap_read_as_the_csv_does_with_the_title_from_the_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = [
        "sweep",
        "stack",
        "--b-over-a",
        "lin:0.3:0.7:3",
        "--d-over-c",
        "list:0.1,0.4",
        "--e-mm",
        "list:10,20",
        "-q",
    ];
    let mut tables = Vec::new();
    for ext in ["csv", "parquet", "mcap"] {
        let path = dir.path().join(format!("sweep.{ext}"));
        let out = hevis().args(sweep).arg("-o").arg(&path).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        tables.push(hevis_plot::Table::read(&path).unwrap());
    }
    let csv = &tables[0];
    assert_eq!(csv.len(), 12);
    for (t, ext) in tables[1..].iter().zip(["parquet", "mcap"]) {
        assert_eq!(
            t.names(),
            csv.names(),
            "{ext}: columns or their order differ"
        );
        assert_eq!(t.len(), csv.len(), "{ext}");
        for name in csv.names() {
            assert!(
                same_cells(t.column(name).unwrap(), csv.column(name).unwrap()),
                "{ext}: column {name} differs"
            );
        }
        let title = t
            .title
            .as_deref()
            .unwrap_or_else(|| panic!("{ext}: no title"));
        assert!(
            title.contains("sweep stack") && title.contains("--e-mm"),
            "{ext}: title {title}"
        );
    }

    // The title reaches the picture, and --title overrides it.
    let svg = dir.path().join("map.svg");
    let plot = |extra: &[&str]| {
        let out = hevis()
            .arg("plot")
            .arg(dir.path().join("sweep.mcap"))
            .args([
                "--x",
                "b_over_a",
                "--y",
                "d_over_c",
                "--color",
                "force_variation_N",
                "--where",
                "e_mm=20",
                "-o",
            ])
            .arg(&svg)
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&svg).unwrap()
    };
    assert!(plot(&[]).contains("sweep stack"));
    let own = plot(&["--title", "my map"]);
    assert!(own.contains("my map") && !own.contains("sweep stack"));
}

#[test]
fn garbage_parquet_and_mcap_are_one_line_errors_with_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.svg");
    for ext in ["parquet", "mcap"] {
        let bad = dir.path().join(format!("bad.{ext}"));
        std::fs::write(&bad, b"b_over_a,d_over_c\n0.3,0.1\n").unwrap();
        usage_error(
            &[
                "plot",
                bad.to_str().unwrap(),
                "--x",
                "b_over_a",
                "--y",
                "d_over_c",
                "-o",
                out.to_str().unwrap(),
            ],
            bad.to_str().unwrap(),
        );
        assert!(!out.exists(), "{ext}: an output was left");
    }
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 2, "temporary files left: {names:?}");
}

#[test]
fn an_optimize_mcap_reads_its_front_not_its_hypervolume_channel() {
    // The docs' Table 4.2 front: rows on one channel, the hypervolume history on another.
    let path = format!(
        "{}/../../docs/suspension_front_table_4_2.mcap",
        env!("CARGO_MANIFEST_DIR")
    );
    let t = hevis_plot::Table::read(std::path::Path::new(&path)).unwrap();
    assert_eq!(t.len(), 100);
    assert!(t.names().iter().any(|n| n == "rank"));
    assert!(t.column("ride_comfort").is_ok() && t.column("power_W").is_ok());
    assert!(t.column("hypervolume").is_err() && t.column("generation").is_err());
    let title = t.title.as_deref().unwrap();
    assert!(title.contains("optimize suspension"), "{title}");
}
