//! The Parquet sink read back: every cell against the CSV of the same sweep, the types (nulls,
//! dictionary choices, strings), the metadata, the row groups, and shards merged byte for byte
//! whatever their boundaries.

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::Array;
use arrow_schema::DataType;
use hevis_model::{model, Choice, Domain, Inputs, Outputs, Status, Study};
use hevis_sweep::merge::merge;
use hevis_sweep::sink::parquet::{write_fields, ColumnKind, ROW_GROUP_ROWS};
use hevis_sweep::sink::parquet_read::{numbers, read_table, strings};
use hevis_sweep::sink::series::Field;
use hevis_sweep::sink::AtomicFile;
use hevis_sweep::{run, Destination, Plan, Request, RunOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Shape {
    Round,
    Square,
    Hexagonal,
}

/// A plate's area and, for round plates only, its circumference.
#[derive(Clone, Debug, Inputs)]
struct PlateInputs {
    /// size
    #[input(unit = "mm", default = "lin:1:100:1000", domain = Domain::POSITIVE)]
    size: f64,
    /// shape
    #[input(default = "list:round,square,hexagonal")]
    shape: Shape,
    /// thickness
    #[input(unit = "mm", default = "lin:0.5:3:41", domain = Domain::POSITIVE)]
    thickness: f64,
}

#[derive(Debug, Outputs)]
struct PlateOutputs {
    /// area
    #[output(unit = "mm2")]
    area: f64,
    /// circumference of a round plate
    #[output(unit = "mm")]
    circumference: Option<f64>,
    /// volume
    #[output(unit = "mm3")]
    volume: f64,
}

struct Plate;

impl Study for Plate {
    type Inputs = PlateInputs;
    type Outputs = PlateOutputs;
    fn name(&self) -> &'static str {
        "plate"
    }
    fn about(&self) -> &'static str {
        "a plate"
    }
    fn evaluate(&self, x: &PlateInputs, out: &mut PlateOutputs) -> Status {
        let s = x.size * 1e3;
        out.area = match x.shape {
            Shape::Round => std::f64::consts::PI * s * s / 4.0,
            Shape::Square => s * s,
            Shape::Hexagonal => 1.5 * 3f64.sqrt() * s * s / 4.0,
        } * 1e-6;
        out.volume = out.area * x.thickness;
        if x.shape == Shape::Round {
            out.circumference = Some(std::f64::consts::PI * x.size);
            Status::Ok
        } else {
            Status::Note("not_round")
        }
    }
}

/// 1000 x 3 x 41 = 123,000 points: two row groups of 65,536 rows.
const TOTAL: usize = 123_000;

struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Dir {
        let dir = std::env::temp_dir().join(format!("hevis-parquet-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Dir(dir)
    }
    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn write(plan: &Plan, path: &Path, threads: usize, shard: Option<&str>) {
    let options = RunOptions {
        destination: Destination::File(path.to_path_buf()),
        format: None,
        shard: shard.map(str::to_string),
        shards: None,
        threads: Some(threads),
        progress: false,
        quiet: true,
        cancel: None,
    };
    run(plan, &options, &|_| None, &mut std::io::sink()).unwrap();
}

fn plan() -> Plan {
    Plan::new(model(Plate), &Request::default()).unwrap()
}

#[test]
fn every_cell_reads_back_as_the_csv_has_it() {
    let dir = Dir::new("cells");
    let plan = plan();
    assert_eq!(plan.design.len() as usize, TOTAL);
    write(&plan, &dir.join("p.parquet"), 2, None);
    write(&plan, &dir.join("p.csv"), 2, None);
    let table = read_table(&dir.join("p.parquet")).unwrap();
    assert_eq!(table.rows, TOTAL);
    assert_eq!(table.row_groups, [ROW_GROUP_ROWS, TOTAL - ROW_GROUP_ROWS]);

    // types: doubles without nulls for inputs, nullable doubles for outputs, a dictionary for
    // the choice, a string status; descriptions as field metadata
    let schema = &table.schema;
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(
        names,
        [
            "size_mm",
            "shape",
            "thickness_mm",
            "area_mm2",
            "circumference_mm",
            "volume_mm3",
            "status"
        ]
    );
    let field = |n: &str| schema.field_with_name(n).unwrap();
    assert_eq!(field("size_mm").data_type(), &DataType::Float64);
    assert!(!field("size_mm").is_nullable());
    assert!(field("circumference_mm").is_nullable());
    assert_eq!(
        field("shape").data_type(),
        &DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
    );
    assert_eq!(field("status").data_type(), &DataType::Utf8);
    assert_eq!(
        field("circumference_mm")
            .metadata()
            .get("description")
            .map(String::as_str),
        Some("circumference of a round plate")
    );

    // metadata: what the MCAP record carries
    let meta = &table.metadata;
    assert_eq!(meta["spec_hash"], plan.spec_hash);
    assert_eq!(meta["spec"], plan.canonical);
    assert_eq!(meta["command_line"], plan.command_line);
    assert_eq!(meta["shard"], "whole");
    assert_eq!(meta["range_start"], "0");
    assert_eq!(meta["range_end"], TOTAL.to_string());
    assert_eq!(meta["total"], TOTAL.to_string());
    assert_eq!(meta["seed"], "");
    assert_eq!(meta["hevis_version"], env!("CARGO_PKG_VERSION"));

    // cells: the CSV's text parsed, against the Parquet values
    let mut columns: Vec<Vec<Option<String>>> = vec![Vec::new(); names.len()];
    for batch in &table.batches {
        for (c, array) in batch.columns().iter().enumerate() {
            let cells: Vec<Option<String>> = match array.data_type() {
                DataType::Float64 => {
                    let a = array.as_primitive::<Float64Type>();
                    (0..a.len())
                        .map(|r| a.is_valid(r).then(|| format!("{:?}", a.value(r))))
                        .collect()
                }
                _ => strings(array.as_ref(), names[c]).unwrap(),
            };
            columns[c].extend(cells);
        }
    }
    let csv = std::fs::read_to_string(dir.join("p.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap().split(',').collect::<Vec<_>>(), names);
    let mut nulls = 0;
    for (r, line) in lines.enumerate() {
        for (c, text) in line.split(',').enumerate() {
            let expected = if text.is_empty() {
                None
            } else if let Ok(x) = text.parse::<f64>() {
                Some(format!("{x:?}"))
            } else {
                Some(text.to_string())
            };
            nulls += usize::from(expected.is_none());
            assert_eq!(columns[c][r], expected, "row {r}, column {}", names[c]);
        }
    }
    assert_eq!(
        nulls,
        TOTAL * 2 / 3,
        "square and hexagonal plates have no circumference"
    );
}

#[test]
fn threads_and_shards_do_not_change_the_bytes() {
    let dir = Dir::new("shards");
    let plan = plan();
    let whole = dir.join("whole.parquet");
    write(&plan, &whole, 2, None);
    let one_thread = dir.join("one.parquet");
    write(&plan, &one_thread, 1, None);
    let bytes = std::fs::read(&whole).unwrap();
    assert_eq!(bytes, std::fs::read(&one_thread).unwrap());
    // 3 shards cut at 41,000 and 82,000 (inside row groups), then 2 shards and 7 shards
    for count in [3usize, 2, 7] {
        let shards: Vec<PathBuf> = (0..count)
            .map(|k| {
                let path = dir.join(&format!("s{k}-of-{count}.parquet"));
                write(&plan, &path, 2, Some(&format!("{k}/{count}")));
                path
            })
            .collect();
        let shard = read_table(&shards[1]).unwrap();
        assert_eq!(shard.metadata["shard"], format!("1/{count}"));
        let merged = dir.join(&format!("merged-{count}.parquet"));
        let mut reversed = shards.clone();
        reversed.reverse();
        merge(&merged, &reversed).unwrap();
        assert!(
            std::fs::read(&merged).unwrap() == bytes,
            "{count} shards merged differ from the unsharded file"
        );
    }
}

#[test]
fn a_merge_of_parquet_and_csv_shards_is_refused() {
    let dir = Dir::new("mixed");
    let plan = plan();
    write(&plan, &dir.join("a.parquet"), 2, Some("0/2"));
    write(&plan, &dir.join("b.csv"), 2, Some("1/2"));
    let err = merge(
        &dir.join("m.parquet"),
        &[dir.join("a.parquet"), dir.join("b.csv")],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("is csv but") || err.contains("is parquet but"),
        "{err}"
    );
    assert!(!dir.join("m.parquet").exists());
}

#[test]
fn parquet_cannot_stream_to_stdout() {
    let plan = plan();
    let options = RunOptions {
        destination: Destination::Stdout,
        format: Some("parquet".to_string()),
        shard: None,
        shards: None,
        threads: Some(1),
        progress: false,
        quiet: true,
        cancel: None,
    };
    let err = run(&plan, &options, &|_| None, &mut std::io::sink()).unwrap_err();
    assert!(err.is_usage());
    assert!(err.to_string().contains("-o FILE.parquet"), "{err}");
}

#[test]
fn small_tables_keep_their_types_and_nulls() {
    let dir = Dir::new("fields");
    let path = dir.join("t.parquet");
    let rows = vec![
        vec![
            Field::Text("x1".into()),
            Field::Number(0.5),
            Field::Text("3".into()),
            Field::Number(f64::INFINITY),
        ],
        vec![
            Field::Text("x2".into()),
            Field::Number(f64::NAN),
            Field::Number(4.0),
            Field::Empty,
        ],
    ];
    let columns = [
        ("factor", ColumnKind::Category),
        ("value", ColumnKind::Float),
        ("rank", ColumnKind::Whole),
        ("crowding", ColumnKind::Float),
    ];
    let info = BTreeMap::from([("seed".to_string(), "7".to_string())]);
    write_fields(AtomicFile::create(&path).unwrap(), &columns, &rows, &info).unwrap();
    let table = read_table(&path).unwrap();
    assert_eq!(table.metadata["seed"], "7");
    assert_eq!(table.metadata["hevis_version"], env!("CARGO_PKG_VERSION"));
    let batch = &table.batches[0];
    assert_eq!(
        strings(batch.column(0).as_ref(), "factor").unwrap(),
        [Some("x1".to_string()), Some("x2".to_string())]
    );
    assert_eq!(
        numbers(batch.column(1).as_ref(), "value").unwrap(),
        [Some(0.5), None]
    );
    assert_eq!(batch.column(2).data_type(), &DataType::Int64);
    assert_eq!(
        numbers(batch.column(2).as_ref(), "rank").unwrap(),
        [Some(3.0), Some(4.0)]
    );
    assert_eq!(
        numbers(batch.column(3).as_ref(), "crowding").unwrap(),
        [Some(f64::INFINITY), None]
    );
    let bad = vec![vec![
        Field::Text("a".into()),
        Field::Text("b".into()),
        Field::Empty,
        Field::Empty,
    ]];
    let err = write_fields(
        AtomicFile::create(&dir.join("bad.parquet")).unwrap(),
        &columns,
        &bad,
        &info,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("column value"), "{err}");
    assert!(!dir.join("bad.parquet").exists());
}
