//! `--design FILE`: a CSV or Parquet table of points, kept in its order, checked cell by cell,
//! sharded and merged like any design; and its errors, each naming the value.

use hevis_model::{model, Choice, Domain, Inputs, Outputs, Status, Study};
use hevis_sweep::merge::merge;
use hevis_sweep::sink::parquet::{write_fields, ColumnKind};
use hevis_sweep::sink::series::Field;
use hevis_sweep::sink::AtomicFile;
use hevis_sweep::{run, Destination, Plan, Points, Request, RunOptions};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Material {
    Steel,
    Aluminium,
}

/// A bar under a load.
#[derive(Clone, Debug, Inputs)]
struct BarInputs {
    /// length
    #[input(unit = "mm", default = "lin:100:500:5", domain = Domain::POSITIVE)]
    length: f64,
    /// load
    #[input(unit = "N", default = "1000")]
    load: f64,
    /// material
    #[input(default = "steel")]
    material: Material,
    /// segments
    #[input(default = "4", domain = Domain::closed(1.0, 10.0).integers())]
    segments: usize,
}

#[derive(Debug, Outputs)]
struct BarOutputs {
    /// stretch
    #[output(unit = "mm")]
    stretch: f64,
}

struct Bar;

impl Study for Bar {
    type Inputs = BarInputs;
    type Outputs = BarOutputs;
    fn name(&self) -> &'static str {
        "bar"
    }
    fn about(&self) -> &'static str {
        "a bar"
    }
    fn evaluate(&self, x: &BarInputs, out: &mut BarOutputs) -> Status {
        let modulus = match x.material {
            Material::Steel => 200e9,
            Material::Aluminium => 70e9,
        };
        out.stretch = x.load * x.length / (modulus * 1e-4) * x.segments as f64 / 4.0;
        Status::Ok
    }
}

struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Dir {
        let dir = std::env::temp_dir().join(format!("hevis-design-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Dir(dir)
    }
    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn file(&self, name: &str, text: &str) -> PathBuf {
        let path = self.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn request(design: &Path, specs: &[(&str, &str)]) -> Request {
    Request {
        specs: specs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        points: Some(Points::File(design.to_path_buf())),
        ..Request::default()
    }
}

fn write(plan: &Plan, path: &Path, shard: Option<&str>) {
    let options = RunOptions {
        destination: Destination::File(path.to_path_buf()),
        format: None,
        shard: shard.map(str::to_string),
        shards: None,
        threads: Some(2),
        progress: false,
        quiet: true,
        cancel: None,
    };
    run(plan, &options, &|_| None, &mut std::io::sink()).unwrap();
}

#[test]
fn rows_keep_the_files_order_and_other_inputs_their_flags() {
    let dir = Dir::new("order");
    let csv = dir.file(
        "d.csv",
        "material,length_mm\naluminium,300\nsteel,100\nsteel,250.5\n",
    );
    let plan = Plan::new(model(Bar), &request(&csv, &[("load_N", "2000")])).unwrap();
    assert_eq!(plan.design.len(), 3);
    assert!(plan
        .command_line
        .ends_with(&format!("--design {}", csv.display())));
    assert!(
        plan.canonical.contains(";length_mm=table;"),
        "{}",
        plan.canonical
    );
    write(&plan, &dir.join("out.csv"), None);
    let text = std::fs::read_to_string(dir.join("out.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "length_mm,load_N,material,segments,stretch_mm,status"
    );
    assert!(
        lines[1].starts_with("300.0,2000.0,aluminium,4.0,"),
        "{}",
        lines[1]
    );
    assert!(lines[2].starts_with("100.0,2000.0,steel,4.0,"));
    assert!(lines[3].starts_with("250.5,2000.0,steel,4.0,"));

    // the same points from Parquet (a dictionary column of names, doubles): the same table
    let parquet = dir.join("d.parquet");
    let rows: Vec<Vec<Field>> = [("aluminium", 300.0), ("steel", 100.0), ("steel", 250.5)]
        .iter()
        .map(|(m, l)| vec![Field::Text(m.to_string()), Field::Number(*l)])
        .collect();
    write_fields(
        AtomicFile::create(&parquet).unwrap(),
        &[
            ("material", ColumnKind::Category),
            ("length_mm", ColumnKind::Float),
        ],
        &rows,
        &Default::default(),
    )
    .unwrap();
    let from_parquet = Plan::new(model(Bar), &request(&parquet, &[("load_N", "2000")])).unwrap();
    assert_eq!(
        from_parquet.spec_hash, plan.spec_hash,
        "the same points, the same run"
    );
    write(&from_parquet, &dir.join("out2.csv"), None);
    assert_eq!(std::fs::read_to_string(dir.join("out2.csv")).unwrap(), text);
}

/// Parquet design files as pyarrow writes them (`scripts/reference_design_parquet.py`): snappy,
/// its default, and the other common codecs, with a dictionary column of names and int64 whole
/// numbers, all read as the same three points as the CSV file.
#[test]
fn parquet_design_files_of_other_writers_read_with_every_common_codec() {
    let dir = Dir::new("codecs");
    let csv = dir.file(
        "d.csv",
        "material,length_mm,segments\naluminium,300,4\nsteel,100,2\nsteel,250.5,7\n",
    );
    let expected = Plan::new(model(Bar), &request(&csv, &[])).unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    for codec in ["snappy", "gzip", "lz4", "zstd", "none"] {
        let file = data.join(format!("design_pyarrow_{codec}.parquet"));
        let plan =
            Plan::new(model(Bar), &request(&file, &[])).unwrap_or_else(|e| panic!("{codec}: {e}"));
        assert_eq!(plan.spec_hash, expected.spec_hash, "{codec}");
    }
}

#[test]
fn shards_of_a_design_file_merge_into_the_whole() {
    let dir = Dir::new("shards");
    let mut text = String::from("length_mm,segments\n");
    for r in 0..2500 {
        text.push_str(&format!("{},{}\n", 10.0 + r as f64 * 0.25, 1 + r % 10));
    }
    let csv = dir.file("d.csv", &text);
    let plan = Plan::new(model(Bar), &request(&csv, &[])).unwrap();
    write(&plan, &dir.join("whole.parquet"), None);
    write(&plan, &dir.join("a.parquet"), Some("0/2"));
    write(&plan, &dir.join("b.parquet"), Some("1/2"));
    merge(
        &dir.join("merged.parquet"),
        &[dir.join("b.parquet"), dir.join("a.parquet")],
    )
    .unwrap();
    assert!(
        std::fs::read(dir.join("merged.parquet")).unwrap()
            == std::fs::read(dir.join("whole.parquet")).unwrap()
    );
}

/// A bad design file: its name, its text, the flags given beside it, and the expected error.
type BadCase<'a> = (&'a str, &'a str, &'a [(&'a str, &'a str)], &'a str);

#[test]
fn bad_design_files_name_the_value() {
    let dir = Dir::new("bad");
    let cases: [BadCase; 9] = [
        (
            "unknown.csv",
            "length_mm,colour\n1,red\n",
            &[],
            "unknown column 'colour': the bar model's inputs are length_mm, load_N, material, segments",
        ),
        (
            "missing.csv",
            "load_N\n5\n",
            &[],
            "has no column length_mm, and --length-mm defaults to the range lin:100:500:5; add the column or give --length-mm a constant",
        ),
        ("domain.csv", "length_mm\n5\n-3\n", &[], "row 2, column length_mm: -3 is out of range: length_mm must be > 0"),
        ("nan.csv", "length_mm\n5\n6\nabc\n", &[], "row 3, column length_mm: 'abc' is not a number"),
        ("empty.csv", "length_mm,load_N\n5,\n", &[], "row 1, column load_N: empty"),
        ("choice.csv", "length_mm,material\n5,wood\n", &[], "row 1, column material: unknown value 'wood' (expected one of steel, aluminium)"),
        ("whole.csv", "length_mm,segments\n5,2.5\n", &[], "row 1, column segments: 2.5 is out of range"),
        ("both.csv", "length_mm\n5\n", &[("length_mm", "7")], "--length-mm 7 and the column length_mm of"),
        ("range.csv", "length_mm\n5\n", &[("load_N", "lin:1:2:3")], "--load-N lin:1:2:3: a range, but"),
    ];
    for (name, text, specs, needle) in cases {
        let path = dir.file(name, text);
        let err = Plan::new(model(Bar), &request(&path, specs)).err().unwrap();
        assert!(err.is_usage(), "{name}");
        let message = err.to_string();
        assert!(message.contains(needle), "{name}: {message}");
        assert!(!message.contains('\n'), "{name}: one line");
    }
    let err = Plan::new(model(Bar), &request(&dir.join("none.csv"), &[]))
        .err()
        .unwrap();
    assert!(err.to_string().contains("no such file"), "{err}");
    let txt = dir.file("d.txt", "length_mm\n1\n");
    let err = Plan::new(model(Bar), &request(&txt, &[])).err().unwrap();
    assert!(
        err.to_string().contains("expected a .csv or .parquet file"),
        "{err}"
    );
    let sampled = Request {
        sample: Some("lhs".to_string()),
        samples: Some(4),
        ..request(&dir.file("ok.csv", "length_mm\n1\n"), &[])
    };
    let err = Plan::new(model(Bar), &sampled).err().unwrap();
    assert!(err.to_string().contains("leave out --sample"), "{err}");
}
