//! The derive macros against hand-written expectations: columns, units, defaults, rows.

use hevis_model::{
    model, units, validate, Choice, DefaultSpec, Domain, InputKind, Inputs, Outputs, Status, Study,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Method {
    Lumped,
    #[choice(describe = "finite-element")]
    Fem,
    #[choice(name = "tr-bdf2")]
    TrBdf2,
}

fn library_gap() -> f64 {
    0.004
}

/// The test model's inputs.
#[derive(Clone, Debug, PartialEq, Inputs)]
#[inputs(method = method)]
struct TestInputs {
    /// a ratio
    #[input(default = "lin:0.1:0.9:5", domain = Domain::OPEN_UNIT)]
    ratio: f64,
    /// the gap
    #[input(unit = "mm", default = library_gap(), domain = Domain::POSITIVE, below = gap_max)]
    gap: f64,
    /// the largest gap
    #[input(unit = "mm", default = "50", domain = Domain::POSITIVE)]
    gap_max: f64,
    /// current
    #[input(unit = "A", default = "0")]
    current: f64,
    /// frequency
    #[input(unit = "Hz", default = "10", domain = Domain::POSITIVE)]
    freq: f64,
    /// damping
    #[input(unit = "N s/m", default = "1", name = "cs")]
    damping: f64,
    /// a count
    #[input(default = "4", domain = Domain::closed(1.0, 16.0).integers(), alias = "n")]
    count: usize,
    /// the method
    #[input(default = "lumped")]
    method: Method,
    /// a switch read by the finite elements only
    #[input(default = "on", methods = "fem")]
    estimate: bool,
}

/// The test model's results.
#[derive(Debug, PartialEq, Outputs)]
struct TestOutputs {
    /// a force
    #[output(unit = "N")]
    force: f64,
    /// a gap that may not exist
    #[output(unit = "mm")]
    equilibrium_gap: Option<f64>,
    /// Newton steps
    #[output(methods = "fem")]
    iterations: Option<usize>,
}

struct TestStudy;

impl Study for TestStudy {
    type Inputs = TestInputs;
    type Outputs = TestOutputs;
    fn name(&self) -> &'static str {
        "test"
    }
    fn about(&self) -> &'static str {
        "a model of the derive tests"
    }
    fn evaluate(&self, x: &TestInputs, out: &mut TestOutputs) -> Status {
        out.force = x.current * x.ratio;
        if x.method == Method::Fem {
            out.iterations = Some(x.count);
        }
        out.equilibrium_gap = (x.gap > 0.003).then_some(x.gap);
        Status::Ok
    }
}

#[test]
fn the_table_names_units_and_defaults() {
    let names: Vec<&str> = TestInputs::table().iter().map(|i| i.name).collect();
    assert_eq!(
        names,
        [
            "ratio",
            "gap_mm",
            "gap_max_mm",
            "current_A",
            "freq_hz",
            "cs",
            "count",
            "method",
            "estimate"
        ]
    );
    let gap = &TestInputs::table()[1];
    assert_eq!(gap.unit, units::MM);
    assert_eq!(gap.flag(), "--gap-mm");
    assert_eq!(gap.default_text(), "4.0");
    assert!(matches!(gap.default, DefaultSpec::Library(_)));
    assert_eq!(gap.below, Some("gap_max_mm"));
    assert_eq!(gap.help, "the gap");
    assert_eq!(TestInputs::table()[5].unit.label, "N s/m");
    assert_eq!(TestInputs::table()[6].aliases, ["n"]);
    assert_eq!(
        TestInputs::table()[7].kind,
        InputKind::Choice(&["lumped", "fem", "tr-bdf2"])
    );
    assert_eq!(
        Method::DESCRIPTIONS,
        ["lumped", "finite-element", "tr-bdf2"]
    );
    assert_eq!(TestInputs::table()[8].methods, ["fem"]);
    assert_eq!(TestInputs::METHOD, Some(7));
    let outputs: Vec<&str> = TestOutputs::TABLE.iter().map(|o| o.name).collect();
    assert_eq!(outputs, ["force_N", "equilibrium_gap_mm", "iterations"]);
    validate(model(TestStudy).as_ref()).unwrap();
}

#[test]
fn rows_convert_at_the_edge() {
    let row = [0.5, 5.0, 50.0, 2.0, 10.0, 1.0, 3.0, 1.0, 1.0];
    let x = TestInputs::from_row(&row);
    assert_eq!(x.gap, 5.0 * 1e-3);
    assert_eq!((x.count, x.method, x.estimate), (3, Method::Fem, true));
    let flags = TestInputs::flags(&row);
    assert_eq!(
        (flags.gap_mm, flags.method, flags.estimate),
        (5.0, "fem", "on")
    );
    let mut back = [0.0; 9];
    x.to_row(&mut back);
    assert_eq!(back, row);
    let mut out = [f64::NAN; 3];
    assert_eq!(model(TestStudy).evaluate(&row, &mut out), Status::Ok);
    assert_eq!(out, [1.0, 5.0 * 1e-3 / 1e-3, 3.0]);
    let empty = TestOutputs::default();
    assert!(empty.force.is_nan() && empty.equilibrium_gap.is_none());
    let mut written = [0.0; 3];
    empty.write_row(&mut written);
    assert!(written.iter().all(|v| v.is_nan()));
    assert_eq!(TestOutputs::from_row(&[1.0, 5.0, 3.0]).iterations, Some(3));
}

#[test]
fn below_rules_name_both_flags() {
    let mut row = [0.5, 60.0, 50.0, 0.0, 10.0, 1.0, 3.0, 0.0, 1.0];
    let err = model(TestStudy).check(&row).unwrap_err();
    assert_eq!(err, "--gap-mm 60 must be below --gap-max-mm 50");
    row[1] = 5.0;
    model(TestStudy).check(&row).unwrap();
}

#[test]
fn the_derive_knows_every_converting_unit() {
    // One table field per converting unit: the derive must pick the converting constant.
    #[derive(Clone, Debug, Inputs)]
    struct Every {
        #[input(unit = "mm", default = "1")]
        a: f64,
        #[input(unit = "mm2", default = "1")]
        b: f64,
        #[input(unit = "cm2", default = "1")]
        c: f64,
        #[input(unit = "cm3", default = "1")]
        d: f64,
        #[input(unit = "l", default = "1")]
        e: f64,
        #[input(unit = "ms", default = "1")]
        f: f64,
        #[input(unit = "mm/s", default = "1")]
        g: f64,
        #[input(unit = "V/mm", default = "1")]
        h: f64,
        #[input(unit = "cm2/mm", default = "1")]
        i: f64,
        #[input(unit = "psi", default = "1")]
        j: f64,
        #[input(unit = "N/mm2", default = "1")]
        k: f64,
        #[input(unit = "N/mm", default = "1")]
        l: f64,
        #[input(unit = "N/(A mm)", default = "1")]
        m: f64,
        #[input(unit = "A/mm2", default = "1")]
        n: f64,
    }
    assert_eq!(Every::table().len(), units::CONVERTED.len());
    for (input, unit) in Every::table().iter().zip(units::CONVERTED) {
        assert_eq!(input.unit, *unit);
        assert!(input.unit.converts());
    }
    let names: Vec<&str> = Every::table().iter().map(|i| i.name).collect();
    assert_eq!(names[6], "g_mm_per_s");
    assert_eq!(names[12], "m_N_per_A_mm");
    assert_eq!(names[13], "n_A_per_mm2");
    let x = Every::from_row(&[2.0; 14]);
    assert_eq!(
        (x.a, x.h, x.j),
        (2.0 * 1e-3, 2.0 / 1e-3, 2.0 * units::PSI_IN_PA)
    );
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Choice)]
enum Order {
    #[choice(name = "p1")]
    Linear,
    #[default]
    #[choice(name = "p2")]
    Quadratic,
}

/// Options shared by two tables.
#[derive(Clone, Debug, PartialEq, Inputs)]
struct Shared {
    /// mesh density
    #[input(default = 1.0, domain = Domain::closed(0.25, 8.0))]
    density: f64,
    /// element order
    #[input(default = Order::default())]
    order: Order,
}

#[derive(Clone, Debug, PartialEq, Inputs)]
#[inputs(method = method)]
struct Outer {
    /// first
    #[input(unit = "mm", default = "1")]
    a: f64,
    /// shared options
    #[input(flatten, methods = "fem")]
    shared: Shared,
    /// the method
    #[input(default = "lumped")]
    method: Method,
}

#[test]
fn flattened_tables_splice_in_place() {
    assert_eq!(Outer::LEN, 4);
    assert_eq!(Outer::METHOD, Some(3));
    let names: Vec<&str> = Outer::table().iter().map(|i| i.name).collect();
    assert_eq!(names, ["a_mm", "density", "order", "method"]);
    assert_eq!(Outer::table()[1].methods, ["fem"]);
    assert_eq!(Shared::table()[0].methods, [] as [&str; 0]);
    assert_eq!(Outer::table()[2].default_text(), "p2");
    assert_eq!(Outer::table()[1].default_text(), "1.0");
    let row = [2.0, 0.5, 0.0, 1.0];
    let x = Outer::from_row(&row);
    assert_eq!(
        x.shared,
        Shared {
            density: 0.5,
            order: Order::Linear
        }
    );
    assert_eq!(x.method, Method::Fem);
    let flags = Outer::flags(&row);
    assert_eq!((flags.a_mm, flags.shared.order), (2.0, "p1"));
    let mut back = [0.0; 4];
    x.to_row(&mut back);
    assert_eq!(back, row);
}
