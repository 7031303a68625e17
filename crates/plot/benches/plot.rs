//! Criterion bench: a 1e6-row grid sweep (1000 x 1000 cells) drawn to a PNG heat map, from the
//! table in memory and from its CSV file (read + draw), against the goal of 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
use hevis_plot::{render, Column, Format, PlotSpec, Table};
use std::hint::black_box;
use std::io::Write;

fn million() -> Table {
    let n = 1000usize;
    let (mut x, mut y, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            let (a, b) = (
                0.05 + 0.9 * i as f64 / 999.0,
                0.05 + 0.85 * j as f64 / 999.0,
            );
            x.push(a);
            y.push(b);
            c.push((a * 6.0).sin() * (b * 4.0).cos() * 700.0);
        }
    }
    Table::new(
        vec![
            "b_over_a".into(),
            "d_over_c".into(),
            "force_variation_N".into(),
        ],
        vec![Column::Numeric(x), Column::Numeric(y), Column::Numeric(c)],
    )
    .expect("columns of equal length")
}

fn spec() -> PlotSpec {
    PlotSpec {
        x: "b_over_a".into(),
        y: vec!["d_over_c".into()],
        color: Some("force_variation_N".into()),
        contours: vec![("force_variation_N".into(), 300.0)],
        ..PlotSpec::default()
    }
}

fn bench(c: &mut Criterion) {
    let t = million();
    let spec = spec();
    let mut g = c.benchmark_group("plot");
    g.sample_size(10);
    g.bench_function("heatmap_png_1e6_rows", |b| {
        b.iter(|| black_box(render(&t, &spec, Format::Png).expect("render")))
    });
    let path = std::env::temp_dir().join(format!("hevis-plot-bench-{}.csv", std::process::id()));
    {
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path).expect("temp file"));
        writeln!(f, "b_over_a,d_over_c,force_variation_N").expect("write");
        let cols: Vec<&[f64]> = ["b_over_a", "d_over_c", "force_variation_N"]
            .iter()
            .map(|n| t.numeric(n).expect("column"))
            .collect();
        for ((a, b), c) in cols[0].iter().zip(cols[1]).zip(cols[2]) {
            writeln!(f, "{a},{b},{c}").expect("write");
        }
    }
    g.bench_function("csv_read_and_heatmap_png_1e6_rows", |b| {
        b.iter(|| {
            let t = Table::read_csv(&path).expect("read");
            black_box(render(&t, &spec, Format::Png).expect("render"))
        })
    });
    g.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, bench);
criterion_main!(benches);
