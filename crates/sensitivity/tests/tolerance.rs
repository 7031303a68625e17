//! Tolerance studies against closed forms: the spread of a sum of scattered inputs, the yield
//! of a uniform input against a bound, and the errors of a bad study.

use hevis_model::{model, Choice, Domain, Inputs, Outputs, Status, Study};
use hevis_sensitivity::{tolerance, Evaluation, ToleranceRequest};
use hevis_sweep::Request;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Choice)]
enum Grade {
    Low,
    High,
}

/// y = x1 + 2 x2.
#[derive(Clone, Debug, Inputs)]
struct SumInputs {
    /// first
    #[input(unit = "mm", default = "10", domain = Domain::POSITIVE)]
    x1: f64,
    /// second
    #[input(default = "5")]
    x2: f64,
    /// grade
    #[input(default = "low")]
    grade: Grade,
    /// starts at
    #[input(default = "lin:0:1:3")]
    offset: f64,
}

#[derive(Debug, Outputs)]
struct SumOutputs {
    /// the sum
    y: f64,
}

struct Sum;

impl Study for Sum {
    type Inputs = SumInputs;
    type Outputs = SumOutputs;
    fn name(&self) -> &'static str {
        "sum"
    }
    fn about(&self) -> &'static str {
        "a sum"
    }
    fn evaluate(&self, x: &SumInputs, out: &mut SumOutputs) -> Status {
        out.y = x.x1 * 1e3 + 2.0 * x.x2 + x.offset;
        Status::Ok
    }
}

fn request(tols: &[&str], require: &[&str]) -> ToleranceRequest {
    ToleranceRequest {
        request: Request {
            specs: [("offset".to_string(), "0".to_string())].into(),
            ..Request::default()
        },
        tolerances: tols.iter().map(|t| t.to_string()).collect(),
        distribution: "normal".to_string(),
        samples: 20_000,
        seed: 3,
        requirements: require.iter().map(|t| t.to_string()).collect(),
        design: None,
        confidence: 0.95,
    }
}

fn run(req: &ToleranceRequest) -> hevis_sensitivity::Result<hevis_sensitivity::ToleranceResult> {
    tolerance(
        model(Sum),
        req,
        &Evaluation {
            threads: Some(2),
            ..Evaluation::default()
        },
    )
}

#[test]
fn a_sum_of_normal_scatters() {
    // x1 = 10 ± 3 % (sd 0.1 mm), x2 = 5 ± 0.6 (sd 0.2): y = 20 + N(0, sqrt(0.1^2 + 0.4^2))
    let result = run(&request(&["x1_mm=±3%", "x2=+-0.6"], &["y>=20"])).unwrap();
    let s = &result.spreads[0];
    assert_eq!((s.name, s.count), ("y", 20_000));
    assert_eq!(s.nominal, 20.0);
    let sd = (0.1f64.powi(2) + 0.4f64.powi(2)).sqrt();
    assert!(
        (s.mean - 20.0).abs() < 4.0 * sd / (20_000f64).sqrt(),
        "{}",
        s.mean
    );
    assert!((s.sd / sd - 1.0).abs() < 0.03, "{} vs {sd}", s.sd);
    // the median and the 95 % quantile: 20 and 20 + 1.6449 sd
    assert!((s.quantiles[2] - 20.0).abs() < 0.02);
    assert!((s.quantiles[3] - (20.0 + 1.6448536269514722 * sd)).abs() < 0.03);
    // half the builds meet y >= 20
    let (p, lo, hi) = result.yield_interval.unwrap();
    assert!(lo <= 0.5 && 0.5 <= hi, "{p} [{lo}, {hi}]");
    assert_eq!(result.passed, result.requirements[0].met);
}

#[test]
fn a_uniform_scatter_against_a_bound() {
    // x2 uniform on 5 ± 1: y >= 21 needs x2 >= 5.5, a quarter of the builds
    let result = run(&request(&["x2=±1:uniform"], &["y>=21", "y<30"])).unwrap();
    let (p, lo, hi) = result.yield_interval.unwrap();
    assert!(lo <= 0.25 && 0.25 <= hi, "{p} [{lo}, {hi}]");
    assert!((p - 0.25).abs() < 0.015);
    assert_eq!(result.requirements[1].met, 20_000);
    let s = &result.spreads[0];
    assert!(s.quantiles[0] >= 18.0 && s.quantiles[4] <= 22.0);
    // the same builds for the same seed, whatever the thread count
    let one = tolerance(
        model(Sum),
        &request(&["x2=±1:uniform"], &["y>=21"]),
        &Evaluation {
            threads: Some(1),
            ..Evaluation::default()
        },
    )
    .unwrap();
    assert_eq!(one.passed, result.passed);
}

#[test]
fn a_bad_study_is_a_one_line_usage_error() {
    let check = |req: ToleranceRequest, needle: &str| {
        let err = run(&req).err().unwrap();
        assert!(err.is_usage(), "{needle}");
        let text = err.to_string();
        assert!(text.contains(needle), "{text}");
        assert!(!text.contains('\n'));
    };
    check(
        request(&["grade=±1"], &[]),
        "--tol 'grade=±1': grade is a choice (low, high): it has no tolerance",
    );
    check(request(&["x1_mm=3%"], &[]), "expected ±X% or ±X (+- for ±)");
    check(request(&["x9=±1"], &[]), "the sum model has no input 'x9'");
    check(
        request(&["x1_mm=±200%"], &[]),
        "outside x1_mm's domain (> 0)",
    );
    check(
        request(&["x2=±1"], &["z>=1"]),
        "--require 'z>=1': no number column 'z'",
    );
    check(request(&["x2=±1"], &["y=1"]), "expected COL>=VALUE");
    let mut r = request(&["x2=±1"], &[]);
    r.samples = 50;
    check(
        r,
        "--samples 50: the 1 % and 99 % quantiles need at least 100 builds",
    );
    let mut r = request(&["x2=±1"], &[]);
    r.request.specs.clear();
    check(
        r,
        "--offset defaults to the range lin:0:1:3: give the nominal value",
    );
    check(request(&[], &[]), "give at least one --tol");
}
