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
