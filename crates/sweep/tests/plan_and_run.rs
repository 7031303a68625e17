//! The engine end to end on a small model: methods and columns, options, threads, shards.

use hevis_model::{
    model, Choice, Domain, InputSpecs, Inputs, ModelOption, OptionRole, Outputs, Status, Study,
};
use hevis_sweep::merge::merge;
use hevis_sweep::{run, Destination, Plan, Request, RunOptions, SweepError};
use std::collections::BTreeMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Method {
    Closed,
    #[choice(describe = "numerical")]
    Numeric,
}

/// A spring's deflection.
#[derive(Clone, Debug, Inputs)]
#[inputs(method = method)]
struct SpringInputs {
    /// stiffness
    #[input(unit = "N/m", name = "k", default = "lin:1000:5000:5", domain = Domain::POSITIVE)]
    stiffness: f64,
    /// load
    #[input(unit = "N", default = "100", below = limit)]
    load: f64,
    /// largest load
    #[input(unit = "N", default = "1000")]
    limit: f64,
    /// how
    #[input(default = "closed")]
    method: Method,
    /// steps of the numerical method
    #[input(default = "10", domain = Domain::closed(1.0, 100.0).integers(), methods = "numeric")]
    steps: usize,
}

#[derive(Debug, Outputs)]
struct SpringOutputs {
    /// deflection
    #[output(unit = "mm")]
    deflection: f64,
    /// steps taken
    #[output(methods = "numeric")]
    steps_taken: Option<usize>,
}

struct Spring;

fn expand_stiff(value: &str) -> Result<InputSpecs, String> {
    match value {
        "stiff" => Ok(vec![("k", "9000".to_string())]),
        other => Err(format!("unknown preset {other}")),
    }
}

const OPTIONS: &[ModelOption] = &[ModelOption {
    name: "preset",
    value_name: "NAME",
    help: "stiff",
    role: OptionRole::Defaults,
    expand: expand_stiff,
}];

impl Study for Spring {
    type Inputs = SpringInputs;
    type Outputs = SpringOutputs;
    fn name(&self) -> &'static str {
        "spring"
    }
    fn about(&self) -> &'static str {
        "a spring"
    }
    fn options(&self) -> &[ModelOption] {
        OPTIONS
    }
    fn evaluate(&self, x: &SpringInputs, out: &mut SpringOutputs) -> Status {
        out.deflection = x.load / x.stiffness;
        if x.method == Method::Numeric {
            out.steps_taken = Some(x.steps);
        }
        Status::Ok
    }
}

fn request(specs: &[(&str, &str)]) -> Request {
    Request {
        specs: specs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        ..Request::default()
    }
}

fn options(destination: Destination, threads: usize) -> RunOptions {
    RunOptions {
        destination,
        format: None,
        shard: None,
        shards: None,
        threads: Some(threads),
        progress: false,
        quiet: true,
        cancel: None,
    }
}

fn no_env(_: &str) -> Option<String> {
    None
}

#[test]
fn a_run_writes_the_columns_of_its_methods() {
    let plan = Plan::new(model(Spring), &request(&[])).unwrap();
    assert_eq!(
        plan.layout.names,
        [
            "k",
            "load_N",
            "limit_N",
            "method",
            "deflection_mm",
            "status"
        ]
    );
    assert_eq!(plan.design.len(), 5);
    let both = Plan::new(
        model(Spring),
        &request(&[("method", "list:closed,numeric")]),
    )
    .unwrap();
    assert_eq!(both.layout.names.len(), 8);
    assert!(both.command_line.contains("--steps 10"));
    assert!(!plan.command_line.contains("--steps"));
    let err = Plan::new(model(Spring), &request(&[("steps", "20")]))
        .err()
        .unwrap();
    assert_eq!(
        err.to_string(),
        "--steps 20: only the numerical model reads it; add --method numeric"
    );
    assert!(Plan::new(model(Spring), &request(&[("steps", "10")])).is_ok());
    let err = Plan::new(model(Spring), &request(&[("k", "0")]))
        .err()
        .unwrap();
    assert!(matches!(err, SweepError::Spec { .. }), "{err}");
}

#[test]
fn presets_yield_to_flags() {
    let mut r = request(&[]);
    r.options = BTreeMap::from([("preset".to_string(), "stiff".to_string())]);
    let plan = Plan::new(model(Spring), &r).unwrap();
    assert!(plan.canonical.contains(";k=9000.0;"), "{}", plan.canonical);
    r.specs.insert("k".to_string(), "1".to_string());
    let plan = Plan::new(model(Spring), &r).unwrap();
    assert!(plan.canonical.contains(";k=1.0;"), "{}", plan.canonical);
    r.options.insert("preset".to_string(), "soft".to_string());
    let err = Plan::new(model(Spring), &r).err().unwrap();
    assert_eq!(err.to_string(), "--preset 'soft': unknown preset soft");
}

#[test]
fn rows_are_the_same_bytes_for_any_thread_count_and_shards_merge_back() {
    let dir = tempfile::tempdir().unwrap();
    let r = request(&[
        ("k", "lin:1000:9000:3000"),
        ("method", "list:closed,numeric"),
    ]);
    let whole = dir.path().join("whole.csv");
    let mut err = Vec::new();
    for threads in [1, 2] {
        let plan = Plan::new(model(Spring), &r).unwrap();
        let path = dir.path().join(format!("t{threads}.csv"));
        run(
            &plan,
            &options(Destination::File(path), threads),
            &no_env,
            &mut err,
        )
        .unwrap();
    }
    let one = std::fs::read(dir.path().join("t1.csv")).unwrap();
    assert_eq!(one, std::fs::read(dir.path().join("t2.csv")).unwrap());
    assert_eq!(one.split(|&b| b == b'\n').count(), 6002);
    std::fs::rename(dir.path().join("t1.csv"), &whole).unwrap();
    let plan = Plan::new(model(Spring), &r).unwrap();
    let out = dir.path().join("shards");
    let mut o = options(Destination::OutDir(out.clone()), 2);
    o.shards = Some(3);
    run(&plan, &o, &no_env, &mut err).unwrap();
    let shards: Vec<_> = (0..3)
        .map(|k| out.join(format!("shard-{k:04}-of-0003.csv")))
        .collect();
    let merged = dir.path().join("merged.csv");
    merge(&merged, &shards).unwrap();
    assert_eq!(
        std::fs::read(&merged).unwrap(),
        std::fs::read(&whole).unwrap()
    );
}

#[test]
fn a_broken_rule_names_the_point_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    let plan = Plan::new(model(Spring), &request(&[("load_N", "list:10,2000")])).unwrap();
    let err = run(
        &plan,
        &options(Destination::File(path.clone()), 1),
        &no_env,
        &mut Vec::new(),
    )
    .err()
    .unwrap();
    assert_eq!(
        err.to_string(),
        "design point 1: --load-N 2000 must be below --limit-N 1000"
    );
    assert!(err.is_usage());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
