//! The optimiser's typed errors: settings, bounds and reference points it cannot use, and
//! evaluation failures that carry the problem's own error.

use hevis_optimize::test_problems::{Zdt, ZdtProblem};
use hevis_optimize::{
    hypervolume, nsga2, HypervolumeReference, Nsga2Config, OptimizeError, Problem, Violation,
};

/// A problem's own error type, as a model crate would define it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the model cannot evaluate x0 = {0}")]
struct ModelError(f64);

/// Two objectives on `[0, 1]^2`; fails (or returns NaN) for `x0 > 0.5`.
struct Failing {
    nan: bool,
}

impl Problem for Failing {
    type Error = ModelError;
    fn n_obj(&self) -> usize {
        2
    }
    fn lower_bounds(&self) -> &[f64] {
        &[0.0, 0.0]
    }
    fn upper_bounds(&self) -> &[f64] {
        &[1.0, 1.0]
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, ModelError> {
        if x[0] > 0.5 && !self.nan {
            return Err(ModelError(x[0]));
        }
        f[0] = x[0];
        f[1] = if x[0] > 0.5 { f64::NAN } else { 1.0 - x[1] };
        Ok(Violation::NONE)
    }
}

/// ZDT1 with its bounds replaced.
struct Bounds(Vec<f64>, Vec<f64>);

impl Problem for Bounds {
    type Error = std::convert::Infallible;
    fn n_obj(&self) -> usize {
        2
    }
    fn lower_bounds(&self) -> &[f64] {
        &self.0
    }
    fn upper_bounds(&self) -> &[f64] {
        &self.1
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Self::Error> {
        ZdtProblem::new(Zdt::One, x.len()).evaluate(x, f)
    }
}

fn small() -> Nsga2Config {
    Nsga2Config {
        population: 8,
        generations: 3,
        ..Nsga2Config::default()
    }
}

#[test]
fn settings_errors_name_the_setting() {
    let problem = ZdtProblem::new(Zdt::One, 5);
    let population = nsga2(
        &problem,
        &Nsga2Config {
            population: 3,
            ..small()
        },
    )
    .unwrap_err();
    assert_eq!(
        population,
        OptimizeError::BadSetting {
            name: "population",
            requirement: "at least 4",
            value: 3.0
        }
    );
    assert_eq!(
        population.to_string(),
        "population must be at least 4, got 3"
    );
    let mut config = small();
    config.crossover.probability = 1.5;
    assert!(matches!(
        nsga2(&problem, &config),
        Err(OptimizeError::BadSetting {
            name: "crossover probability",
            ..
        })
    ));
    let mut config = small();
    config.mutation.eta = 0.0;
    assert!(matches!(
        nsga2(&problem, &config),
        Err(OptimizeError::BadSetting { name: "PM eta", .. })
    ));
}

#[test]
fn reference_point_and_bounds_errors() {
    let problem = ZdtProblem::new(Zdt::One, 5);
    let config = Nsga2Config {
        hypervolume_reference: Some(HypervolumeReference::Point(vec![1.1; 3])),
        ..small()
    };
    assert_eq!(
        nsga2(&problem, &config).unwrap_err(),
        OptimizeError::LengthMismatch {
            name: "hypervolume reference point",
            expected: 2,
            got: 3
        }
    );
    let reversed = Bounds(vec![0.0, 1.0], vec![1.0, 0.5]);
    assert_eq!(
        nsga2(&reversed, &small()).unwrap_err().to_string(),
        "bound 1: lower bound 1 must be below upper bound 0.5"
    );
    let short = Bounds(vec![0.0, 0.0], vec![1.0]);
    assert!(matches!(
        nsga2(&short, &small()),
        Err(OptimizeError::LengthMismatch {
            name: "upper bounds",
            expected: 2,
            got: 1
        })
    ));
}

#[test]
fn evaluation_failures_carry_the_problem_s_error() {
    let error = nsga2(&Failing { nan: false }, &small()).unwrap_err();
    let OptimizeError::Evaluation(ModelError(x0)) = error else {
        panic!("expected an evaluation error, got {error:?}");
    };
    assert!(x0 > 0.5);
    // The message is the problem's own, unchanged.
    assert_eq!(error.to_string(), ModelError(x0).to_string());
    let nan = nsga2(&Failing { nan: true }, &small()).unwrap_err();
    assert_eq!(
        nan,
        OptimizeError::NotANumber {
            name: "objective value"
        }
    );
    assert_eq!(nan.to_string(), "objective value must be not NaN, got NaN");
}

#[test]
fn hypervolume_errors() {
    assert_eq!(
        hypervolume(&[0.5], &[1.0]).unwrap_err().to_string(),
        "hypervolume reference point (at least 2 objectives): expected length 2, got 1"
    );
    assert!(matches!(
        hypervolume(&[0.5, 0.5, 0.5], &[1.0, 1.0]),
        Err(OptimizeError::LengthMismatch { got: 1, .. })
    ));
    assert_eq!(
        hypervolume(&[0.5, f64::NAN], &[1.0, 1.0]),
        Err(OptimizeError::NotANumber {
            name: "hypervolume coordinate"
        })
    );
    // An indicator's error joins any problem's run error.
    let wide: OptimizeError<ModelError> = hypervolume(&[0.5], &[1.0]).unwrap_err().widen();
    assert!(matches!(wide, OptimizeError::LengthMismatch { .. }));
}
