//! The in-memory column sink against the CSV sink of the same run: the same cells, number for
//! number to the bit (an empty CSV cell is NaN), text for text, for any thread count; and a
//! run stopped through its flag.

use hevis_model::{model, Choice, Domain, Inputs, Outputs, Status, Study};
use hevis_sweep::engine::Run;
use hevis_sweep::sink::columns::{collect, is_interrupted, Column};
use hevis_sweep::{run, Destination, Plan, Request, RunOptions};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Shape {
    Round,
    Square,
}

/// A beam's deflection; fails for some points, notes others.
#[derive(Clone, Debug, Inputs)]
struct BeamInputs {
    /// length
    #[input(unit = "mm", default = "lin:10:990:300", domain = Domain::POSITIVE)]
    length: f64,
    /// section
    #[input(default = "list:round,square")]
    shape: Shape,
    /// load
    #[input(unit = "N", default = "log:0.1:1000:7")]
    load: f64,
}

#[derive(Debug, Outputs)]
struct BeamOutputs {
    /// deflection
    #[output(unit = "mm")]
    deflection: f64,
    /// a result only round beams have
    area: Option<f64>,
}

struct Beam;

impl Study for Beam {
    type Inputs = BeamInputs;
    type Outputs = BeamOutputs;
    fn name(&self) -> &'static str {
        "beam"
    }
    fn about(&self) -> &'static str {
        "a beam"
    }
    fn evaluate(&self, x: &BeamInputs, out: &mut BeamOutputs) -> Status {
        out.deflection = x.load * x.length.powi(3) / 3.0e-2;
        if x.shape == Shape::Round {
            out.area = Some(0.1 / x.length);
            Status::Ok
        } else if x.load > 100.0 {
            Status::Failed(format!("load {} N breaks it", x.load))
        } else {
            Status::Note("square")
        }
    }
}

fn plan() -> Plan {
    Plan::new(model(Beam), &Request::default()).unwrap()
}

fn collected(threads: usize, stop: Option<Arc<AtomicBool>>) -> hevis_sweep::Result<Vec<Column>> {
    let plan = plan();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let run = Run {
            model: plan.model.as_ref(),
            design: &plan.design,
            range: 0..plan.design.len(),
            progress: false,
            cancel: None,
        };
        collect(&run, &plan.layout, stop).map(|c| c.columns.columns)
    })
}

/// Whether two tables are the same, NaN for NaN, bit for bit.
fn same(a: &[Column], b: &[Column]) -> bool {
    let bits = |c: &Column| match c {
        Column::Numbers(v) => (
            v.iter().map(|x| x.to_bits()).collect(),
            Vec::new(),
            Vec::new(),
        ),
        Column::Text { codes, texts } => (Vec::new(), codes.clone(), texts.clone()),
    };
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| bits(x) == bits(y))
}

#[test]
fn columns_hold_the_csv_cells_to_the_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("beam.csv");
    let options = RunOptions {
        destination: Destination::File(path.clone()),
        format: None,
        shard: None,
        shards: None,
        threads: Some(1),
        progress: false,
        quiet: true,
        cancel: None,
    };
    run(&plan(), &options, &|_| None, &mut std::io::sink()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "length_mm,shape,load_N,deflection_mm,area,status"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 300 * 2 * 7);
    let one = collected(1, None).unwrap();
    assert!(same(&one, &collected(2, None).unwrap()), "thread count");
    assert_eq!(one.len(), 6);
    let mut texts = std::collections::BTreeSet::new();
    for (c, column) in one.iter().enumerate() {
        assert_eq!(column.len(), rows.len());
        for (r, row) in rows.iter().enumerate() {
            match column {
                Column::Numbers(values) => {
                    let want = if row[c].is_empty() {
                        f64::NAN
                    } else {
                        row[c].parse::<f64>().unwrap()
                    };
                    assert_eq!(values[r].to_bits(), want.to_bits(), "row {r} column {c}");
                }
                Column::Text { .. } => {
                    let got = column.text(r).unwrap();
                    assert_eq!(got, row[c], "row {r} column {c}");
                    texts.insert(got.to_string());
                }
            }
        }
    }
    assert!(texts.contains("square") && texts.contains("load 1000 N breaks it"));
}

#[test]
fn a_run_stops_at_the_next_block_once_its_flag_is_set() {
    let stop = Arc::new(AtomicBool::new(true));
    let error = collected(2, Some(stop)).unwrap_err();
    assert!(is_interrupted(&error), "{error}");
}
