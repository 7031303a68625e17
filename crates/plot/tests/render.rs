//! Every plot kind drawn from small tables written by hevis (tests/data, see its README) to SVG
//! (structure: axes, labels with units, series, colour bar range, contour) and to PNG (size,
//! not blank); bad input errors before any file is written.

use hevis_plot::{format_value, render, write_plot, Best, Error, Format, Kind, PlotSpec, Table};
use std::path::{Path, PathBuf};

fn data(name: &str) -> Table {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    Table::read_csv(&p).unwrap()
}

fn svg(t: &Table, spec: &PlotSpec) -> String {
    String::from_utf8(render(t, spec, Format::Svg).unwrap().bytes).unwrap()
}

/// The text of every `<text>` element of an SVG document.
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let Some(open) = rest.find('>') else { break };
        let Some(close) = rest.find("</text>") else {
            break;
        };
        out.push(unescape(&rest[open + 1..close]));
        rest = &rest[close..];
    }
    out
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
}

fn count(svg: &str, tag: &str) -> usize {
    svg.matches(tag).count()
}

/// Polylines that are not black: the data's lines and contours (axes and ticks are black).
fn series_lines(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| {
            !p.split('>')
                .next()
                .unwrap_or("")
                .contains("stroke=\"#000000\"")
        })
        .count()
}

/// A CSV column read independently of the library (the csv crate is not used).
fn raw_column(name: &str, col: &str, filter: impl Fn(&[&str], &[&str]) -> bool) -> Vec<f64> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head.iter().position(|h| *h == col).unwrap();
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|cells| filter(&head, cells))
        .filter_map(|cells| cells[k].parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .collect()
}

fn heat_spec() -> PlotSpec {
    PlotSpec {
        x: "b_over_a".into(),
        y: vec!["d_over_c".into()],
        color: Some("force_variation_N".into()),
        wheres: vec![("e_mm".into(), "20".into())],
        contours: vec![("force0_N".into(), 600.0)],
        ..PlotSpec::default()
    }
}

fn trimmed(svg: &str) -> Vec<String> {
    texts(svg).iter().map(|t| t.trim().to_string()).collect()
}

fn has(tx: &[String], want: &str) -> bool {
    tx.iter().any(|t| t == want)
}

fn range(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// The colour bar's five labels: the last five numbers before the colour bar's title.
fn colour_bar_ends(tx: &[String], title: &str) -> (String, String) {
    let k = tx
        .iter()
        .rposition(|t| t == title)
        .expect("colour bar title");
    (tx[k - 5].clone(), tx[k - 1].clone())
}

#[test]
fn heat_map_of_a_grid_sweep() {
    let t = data("stack_grid.csv");
    let s = svg(&t, &heat_spec());
    let tx = trimmed(&s);
    // Axes labelled from the column names, the colour bar with its unit.
    for l in ["b/a", "d/c", "force variation (N)"] {
        assert!(has(&tx, l), "{l} missing from {tx:?}");
    }
    // The colour bar spans the data of the slice exactly (the file read without the library).
    let at_e20 = |h: &[&str], c: &[&str]| c[h.iter().position(|x| *x == "e_mm").unwrap()] == "20.0";
    let fv = raw_column("stack_grid.csv", "force_variation_N", at_e20);
    assert_eq!(fv.len(), 72);
    let (lo, hi) = range(&fv);
    assert_eq!(
        colour_bar_ends(&tx, "force variation (N)"),
        (format_value(lo), format_value(hi))
    );
    // One cell per grid point (9 x 8), a contour line with its legend, the best cell marked.
    assert!(count(&s, "<rect") >= 72 + 128);
    assert!(has(&tx, "force0 = 600 N"), "{tx:?}");
    assert!(series_lines(&s) >= 1, "no contour drawn");
    let best = format!("best: force variation = {} N", format_value(hi));
    assert!(tx.iter().any(|t| t.starts_with(&best)), "{tx:?}");
}

#[test]
fn heat_map_png_has_its_size_and_is_not_blank() {
    let t = data("stack_grid.csv");
    let spec = PlotSpec {
        width: 640,
        height: 480,
        dpi: 150.0,
        ..heat_spec()
    };
    let img = render(&t, &spec, Format::Png).unwrap();
    let (w, h, rgb) = decode(&img.bytes);
    assert_eq!((w, h), (640, 480));
    assert_not_blank(&rgb);
}

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn assert_not_blank(rgb: &[u8]) {
    let mut colours: Vec<[u8; 3]> = rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let white = colours.iter().filter(|c| **c == [255, 255, 255]).count();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 20, "only {} colours", colours.len());
    assert!(white < rgb.len() / 3 * 95 / 100, "almost all white");
}

#[test]
fn line_plot_one_line_per_group_on_log_axes() {
    let t = data("isolator_freq.csv");
    let spec = PlotSpec {
        x: "freq_hz".into(),
        y: vec!["transmissibility".into()],
        group: Some("controller".into()),
        logx: true,
        logy: true,
        ..PlotSpec::default()
    };
    let s = svg(&t, &spec);
    let tx = trimmed(&s);
    for l in [
        "freq (Hz)",
        "transmissibility",
        "controller = off",
        "controller = pi",
    ] {
        assert!(has(&tx, l), "{l} missing from {tx:?}");
    }
    assert_eq!(series_lines(&s), 2);
    let (w, h, rgb) = decode(&render(&t, &spec, Format::Png).unwrap().bytes);
    assert_eq!((w, h), (800, 600));
    assert_not_blank(&rgb);
    // Two y columns of one slice: two lines, labelled by column.
    let spec = PlotSpec {
        y: vec!["transmissibility".into(), "transmissibility_off".into()],
        group: None,
        wheres: vec![("controller".into(), "pi".into())],
        ..spec
    };
    let s = svg(&t, &spec);
    assert_eq!(series_lines(&s), 2);
    assert!(has(&trimmed(&s), "transmissibility off"));
}

#[test]
fn a_line_over_rows_that_differ_elsewhere_is_ambiguous() {
    let t = data("isolator_freq.csv");
    let spec = PlotSpec {
        x: "freq_hz".into(),
        y: vec!["transmissibility".into()],
        ..PlotSpec::default()
    };
    let e = render(&t, &spec, Format::Svg).unwrap_err();
    assert!(matches!(e, Error::Ambiguous { .. }));
    let m = e.to_string();
    assert!(m.contains("controller in {off, pi}"), "{m}");
    assert!(!m.contains('\n'));
}

#[test]
fn scatter_of_sampled_designs() {
    let t = data("stack_lhs.csv");
    let spec = PlotSpec {
        x: "b_over_a".into(),
        y: vec!["d_over_c".into()],
        color: Some("force_variation_N".into()),
        ..PlotSpec::default()
    };
    let s = svg(&t, &spec);
    let tx = trimmed(&s);
    assert_eq!(count(&s, "<circle"), 30);
    let (lo, hi) = range(&raw_column("stack_lhs.csv", "force_variation_N", |_, _| {
        true
    }));
    assert_eq!(
        colour_bar_ends(&tx, "force variation (N)"),
        (format_value(lo), format_value(hi))
    );
    let spec = PlotSpec {
        kind: Kind::Scatter,
        color: None,
        ..spec
    };
    let s = svg(&t, &spec);
    assert_eq!(count(&s, "<circle"), 30);
    assert!(
        !has(&trimmed(&s), "force variation (N)"),
        "no colour bar without --color"
    );
}

#[test]
fn front_with_dominated_points_faint_and_a_highlight() {
    let t = data("suspension_front.csv");
    let spec = PlotSpec {
        x: "ride_comfort".into(),
        y: vec!["road_holding".into()],
        color: Some("power_W".into()),
        highlight: vec![3],
        ..PlotSpec::default()
    };
    let s = svg(&t, &spec);
    let tx = trimmed(&s);
    for l in [
        "ride comfort",
        "road holding",
        "power (W)",
        "row 3",
        "dominated (rank > 0)",
    ] {
        assert!(has(&tx, l), "{l} missing from {tx:?}");
    }
    let dominated = raw_column("suspension_front.csv", "rank", |_, _| true)
        .iter()
        .filter(|r| **r > 0.0)
        .count();
    assert_eq!(dominated, 23);
    // Faint points carry an opacity of a quarter; the legend's marker is one more.
    let faint = s
        .split("<circle")
        .filter(|c| {
            c.split('>')
                .next()
                .unwrap_or("")
                .contains("opacity=\"0.25\"")
        })
        .count();
    assert_eq!(faint, dominated + 1);
    let (lo, hi) = range(&raw_column("suspension_front.csv", "power_W", |_, _| true));
    assert_eq!(
        colour_bar_ends(&tx, "power (W)"),
        (format_value(lo), format_value(hi))
    );
    let (_, _, rgb) = decode(&render(&t, &spec, Format::Png).unwrap().bytes);
    assert_not_blank(&rgb);
    let bad = PlotSpec {
        highlight: vec![99],
        ..spec
    };
    assert!(render(&t, &bad, Format::Svg)
        .unwrap_err()
        .to_string()
        .contains("--highlight 99"));
}

#[test]
fn title_from_the_command_line() {
    let t = data("stack_grid.csv");
    let spec = PlotSpec {
        title: Some("figure 5.2".into()),
        best: Best::None,
        ..heat_spec()
    };
    let tx = trimmed(&svg(&t, &spec));
    assert!(has(&tx, "figure 5.2"));
    assert!(!tx.iter().any(|t| t.starts_with("best")));
}

#[test]
fn bad_input_is_a_one_line_error() {
    let t = data("stack_grid.csv");
    let one_line = |e: Error| {
        let m = e.to_string();
        assert!(!m.contains('\n'), "{m}");
        m
    };
    // A grid with another input varying: the slice is ambiguous and its values are listed.
    let spec = PlotSpec {
        wheres: vec![],
        ..heat_spec()
    };
    let m = one_line(render(&t, &spec, Format::Svg).unwrap_err());
    assert!(m.contains("e_mm in {10, 20}"), "{m}");
    // A missing column: the columns present are listed.
    let spec = PlotSpec {
        color: Some("force_variaton_N".into()),
        ..heat_spec()
    };
    let m = one_line(render(&t, &spec, Format::Svg).unwrap_err());
    assert!(
        m.contains("'force_variaton_N'") && m.contains("b_over_a,d_over_c,e_mm"),
        "{m}"
    );
    // A text colour column.
    let spec = PlotSpec {
        color: Some("status".into()),
        ..heat_spec()
    };
    let m = one_line(render(&t, &spec, Format::Svg).unwrap_err());
    assert!(m.contains("'status' is not numeric"), "{m}");
    // A slice that leaves no rows: the values present are listed.
    let spec = PlotSpec {
        wheres: vec![("e_mm".into(), "15".into())],
        ..heat_spec()
    };
    let m = one_line(render(&t, &spec, Format::Svg).unwrap_err());
    assert!(m.contains("leaves no rows") && m.contains("10, 20"), "{m}");
    // An unreadable file.
    let m = one_line(Table::read_csv(Path::new("/nonexistent/x.csv")).unwrap_err());
    assert!(m.contains("/nonexistent/x.csv"), "{m}");
}

#[test]
fn write_plot_leaves_no_file_on_error_and_writes_by_extension() {
    let dir = std::env::temp_dir().join(format!("hevis-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let t = data("stack_grid.csv");
    let out: PathBuf = dir.join("map.png");
    let bad = PlotSpec {
        wheres: vec![("e_mm".into(), "15".into())],
        ..heat_spec()
    };
    assert!(write_plot(&t, &bad, &out).is_err());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "output left");
    write_plot(&t, &heat_spec(), &out).unwrap();
    let svg_out = dir.join("map.svg");
    write_plot(&t, &heat_spec(), &svg_out).unwrap();
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
    assert!(std::fs::read_to_string(&svg_out).unwrap().contains("<svg"));
    assert!(write_plot(&t, &heat_spec(), &dir.join("map.jpg"))
        .unwrap_err()
        .to_string()
        .contains(".svg or .png"));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_force_loop_is_a_path_in_file_order() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/hydraulic_loop_10hz_4mm.csv");
    let t = Table::read_csv(&p).unwrap();
    let spec = PlotSpec {
        x: "displacement_mm".into(),
        y: vec!["force_N".into()],
        ..PlotSpec::default()
    };
    let spec = PlotSpec {
        kind: Kind::Path,
        ..spec
    };
    let s = svg(&t, &spec);
    assert_eq!(series_lines(&s), 1);
    let tx = trimmed(&s);
    assert!(has(&tx, "displacement (mm)") && has(&tx, "force (N)"));
}
