//! The stack model's design point and the sweep engine: thread scaling and the CSV sink's share
//! of a sweep. Run with `cargo bench --bench sweep`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use hevis::magnetics::quadrature::GaussLegendre;
use hevis::magnetics::stack::StackStudy;
use hevis::magnetics::stack::{StackGeometry, StackMaterials, StackPair};
use hevis::model::{model, Model};
use hevis::sweep::design::{Design, DesignKind};
use hevis::sweep::engine::{execute, Run};
use hevis::sweep::param::ParamSpec;
use hevis::sweep::sink::csv::CsvEncoder;
use hevis::sweep::sink::{Block, BlockWriter, Encoder, Layout};
use std::hint::black_box;

/// The columns of an analytic stack sweep.
const ANALYTIC: &[&str] = &["analytic"];

/// One stack design point: F0, k1 and k2 at one gap, thick coils at the fixed order 8 and at
/// the orders the default tolerance chooses.
fn bench_design_point(c: &mut Criterion) {
    let rule = GaussLegendre::new(hevis::magnetics::force::DEFAULT_COIL_ORDER).unwrap();
    let pair = StackPair::new(StackGeometry::default(), StackMaterials::default(), &rule).unwrap();
    let mut group = c.benchmark_group("stack");
    group.bench_function("coefficients (F0, k1, k2) at 4 mm", |b| {
        b.iter(|| pair.coefficients(black_box(0.004)))
    });
    group.bench_function("full design point (report)", |b| {
        b.iter(|| pair.report(black_box(0.004), 1.0))
    });
    // The default quadrature: the coils' orders chosen for 1e-6 (13 and 11 points here).
    let tolerant = StackPair::with_tolerance(
        StackGeometry::default(),
        StackMaterials::default(),
        hevis::magnetics::stack::DEFAULT_COIL_TOLERANCE,
    )
    .unwrap();
    group.bench_function("coefficients (F0, k1, k2) at 4 mm, orders for 1e-6", |b| {
        b.iter(|| tolerant.coefficients(black_box(0.004)))
    });
    group.bench_function("full design point (report), orders for 1e-6", |b| {
        b.iter(|| tolerant.report(black_box(0.004), 1.0))
    });
    group.finish();
}

struct Discard;
impl BlockWriter<Vec<u8>> for Discard {
    fn write(&mut self, encoded: Vec<u8>) -> hevis::sweep::Result<()> {
        black_box(encoded);
        Ok(())
    }
    fn finish(self: Box<Self>) -> hevis::sweep::Result<()> {
        Ok(())
    }
}

fn design(model: &dyn Model, b_over_a: &str) -> Design {
    let specs = model
        .inputs()
        .iter()
        .map(|input| {
            let text = match input.name {
                "b_over_a" => b_over_a.to_string(),
                "d_over_c" => "lin:0.05:0.9:18".to_string(),
                "e_mm" => "lin:3:27:9".to_string(),
                _ => input.default_text(),
            };
            ParamSpec::parse(input, &text).unwrap()
        })
        .collect();
    Design::new(model.inputs(), specs, DesignKind::Factorial).unwrap()
}

/// A 16,200-point stack sweep to a discarding CSV sink on one and on two threads.
fn bench_threads(c: &mut Criterion) {
    let model = model(StackStudy::new());
    let design = design(model.as_ref(), "lin:0.05:0.95:100");
    let encoder = CsvEncoder::new(Layout::full(model.as_ref(), ANALYTIC));
    let mut group = c.benchmark_group("sweep threads");
    group.sample_size(10);
    group.throughput(Throughput::Elements(design.len()));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(BenchmarkId::new("stack 16200 points", threads), |b| {
            b.iter(|| {
                pool.install(|| {
                    let run = Run {
                        model: model.as_ref(),
                        design: &design,
                        range: 0..design.len(),
                        progress: false,
                        cancel: None,
                    };
                    execute(&run, &encoder, Box::new(Discard), None).unwrap()
                })
            })
        });
    }
    group.finish();
}

/// Evaluating a block of 1024 design points against encoding the same block as CSV.
fn bench_sink_share(c: &mut Criterion) {
    let model = model(StackStudy::new());
    let design = design(model.as_ref(), "lin:0.05:0.95:19");
    let encoder = CsvEncoder::new(Layout::full(model.as_ref(), ANALYTIC));
    let (ni, no) = (model.inputs().len(), model.outputs().len());
    let rows = 1024;
    let evaluate = || {
        let mut block = Block {
            first_index: 0,
            values: vec![f64::NAN; rows * (ni + no)],
            status: Vec::with_capacity(rows),
        };
        for r in 0..rows {
            let row = &mut block.values[r * (ni + no)..(r + 1) * (ni + no)];
            let (inputs, outputs) = row.split_at_mut(ni);
            design.point(r as u64, inputs);
            block.status.push(model.evaluate(inputs, outputs));
        }
        block
    };
    let block = evaluate();
    let mut group = c.benchmark_group("csv sink share");
    group.sample_size(10);
    group.throughput(Throughput::Elements(rows as u64));
    group.bench_function("evaluate 1024 stack points", |b| {
        b.iter(|| black_box(evaluate()))
    });
    group.bench_function("encode 1024 rows as CSV", |b| {
        b.iter(|| black_box(encoder.encode(black_box(&block))))
    });
    group.finish();
}

criterion_group!(benches, bench_design_point, bench_threads, bench_sink_share);
criterion_main!(benches);
