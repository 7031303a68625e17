//! The indices against closed forms: Ishigami's function at N = 2^14 (the acceptance: within
//! 0.01 of the analytic values, each analytic value inside its 95 % interval) and Sobol's
//! g-function; the same numbers for any thread count; and the errors of a bad study.

use hevis_model::model;
use hevis_sensitivity::test_functions::{
    g_function_indices, ishigami_indices, GFunctionStudy, IshigamiStudy,
};
use hevis_sensitivity::{sensitivity, Evaluation, SensitivityRequest};
use hevis_sweep::Request;

fn request(samples: u64) -> SensitivityRequest {
    SensitivityRequest {
        request: Request::default(),
        design: None,
        distributions: Vec::new(),
        samples: Some(samples),
        seed: 0,
        second_order: false,
        bootstrap: 100,
        confidence: 0.95,
        outputs: None,
    }
}

fn threads(n: usize) -> Evaluation<'static> {
    Evaluation {
        threads: Some(n),
        ..Evaluation::default()
    }
}

#[test]
fn ishigami_at_two_to_the_fourteen() {
    let result = sensitivity(model(IshigamiStudy), &request(1 << 14), &threads(2)).unwrap();
    assert_eq!(result.design.rows(), (1 << 14) * 5);
    let names: Vec<&str> = result.factors.iter().map(|f| f.name).collect();
    assert_eq!(names, ["x1", "x2", "x3"]);
    let (s1, st) = ishigami_indices(7.0, 0.1);
    let (name, got) = &result.outputs[0];
    assert_eq!(*name, "y");
    for i in 0..3 {
        let line = format!(
            "x{}: S1 {:.4} ± {:.4} (analytic {:.4}), ST {:.4} ± {:.4} (analytic {:.4})",
            i + 1,
            got.s1[i],
            got.s1_conf[i],
            s1[i],
            got.st[i],
            got.st_conf[i],
            st[i]
        );
        assert!((got.s1[i] - s1[i]).abs() < 0.01, "{line}");
        assert!((got.st[i] - st[i]).abs() < 0.01, "{line}");
        assert!((got.s1[i] - s1[i]).abs() <= got.s1_conf[i], "{line}");
        assert!((got.st[i] - st[i]).abs() <= got.st_conf[i], "{line}");
        eprintln!("{line}");
    }
    // the variance of y: a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
    let pi = std::f64::consts::PI;
    let v = 49.0 / 8.0 + 0.1 * pi.powi(4) / 5.0 + 0.01 * pi.powi(8) / 18.0 + 0.5;
    assert!(
        (got.variance / v - 1.0).abs() < 0.02,
        "{} vs {v}",
        got.variance
    );
}

#[test]
fn second_order_indices_of_ishigami() {
    let mut req = request(1 << 12);
    req.second_order = true;
    let result = sensitivity(model(IshigamiStudy), &req, &threads(2)).unwrap();
    let got = &result.outputs[0].1;
    // only x1 and x3 interact: S13 = V13 / V, the others 0
    let (s1, st) = ishigami_indices(7.0, 0.1);
    let s13 = st[0] - s1[0];
    for &(i, j, s2, conf) in &got.s2 {
        let want = if (i, j) == (0, 2) { s13 } else { 0.0 };
        assert!(
            (s2 - want).abs() < 0.03,
            "S2({i},{j}) = {s2} ± {conf}, analytic {want}"
        );
        assert!(
            (s2 - want).abs() <= conf.max(0.01),
            "S2({i},{j}) = {s2} ± {conf}"
        );
    }
    assert_eq!(got.s2.len(), 3);
}

#[test]
fn g_function_and_any_thread_count() {
    let req = request(1 << 12);
    let one = sensitivity(model(GFunctionStudy), &req, &threads(1)).unwrap();
    let two = sensitivity(model(GFunctionStudy), &req, &threads(2)).unwrap();
    assert_eq!(
        one.outputs, two.outputs,
        "the same numbers for any thread count"
    );
    let (s1, st) = g_function_indices(&[0.0, 1.0, 4.5, 9.0, 99.0, 99.0]);
    let got = &one.outputs[0].1;
    for i in 0..6 {
        assert!(
            (got.s1[i] - s1[i]).abs() < 0.02,
            "x{}: S1 {} vs {}",
            i + 1,
            got.s1[i],
            s1[i]
        );
        assert!(
            (got.st[i] - st[i]).abs() < 0.02,
            "x{}: ST {} vs {}",
            i + 1,
            got.st[i],
            st[i]
        );
    }
}

#[test]
fn a_bad_study_is_a_one_line_usage_error() {
    let check = |req: SensitivityRequest, needle: &str| {
        let err = sensitivity(model(IshigamiStudy), &req, &threads(1))
            .err()
            .unwrap();
        assert!(err.is_usage(), "{needle}");
        let text = err.to_string();
        assert!(text.contains(needle), "{text}");
        assert!(!text.contains('\n'));
    };
    check(
        request(8),
        "--samples 8: the estimators need at least 16 base points (40 model runs here)",
    );
    let mut r = request(64);
    r.distributions = vec![("a".into(), "normal:7:1".into())];
    check(r, "--distribution a: not a factor (factors: x1, x2, x3)");
    let mut r = request(64);
    r.outputs = Some(vec!["z".into()]);
    check(
        r,
        "--outputs: unknown output 'z' for model ishigami (outputs: y)",
    );
    let mut r = request(64);
    r.request.specs = [
        ("x1".to_string(), "0".to_string()),
        ("x2".to_string(), "0".to_string()),
        ("x3".to_string(), "0".to_string()),
    ]
    .into();
    check(r, "no factor: give at least one input a range");
    let mut r = request(64);
    r.confidence = 1.5;
    check(r, "--confidence 1.5");
}
