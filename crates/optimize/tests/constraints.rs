//! Constraints, whole-valued variables and checkpoints: a constrained problem whose front is
//! known in closed form, designs that cannot be evaluated, integer variables that stay whole,
//! and a run resumed from its serialised state that ends where the uninterrupted run ends.

use hevis_optimize::{
    hypervolume, nsga2, HypervolumeReference, Nsga2, Nsga2Config, Nsga2State, Problem, Violation,
};
use std::convert::Infallible;

/// Minimise `(x, y)` on `[0, 1]^2` subject to `x + y >= 1`; designs with `x > 0.9` and
/// `y > 0.9` cannot be evaluated (the model "fails": NaN objectives, infinite violation).
/// The front is the segment `x + y = 1`, whose hypervolume to `(1.1, 1.1)` is
/// `1.1^2 - 1/2 = 0.71`.
struct Halfplane;

impl Problem for Halfplane {
    type Error = Infallible;
    fn n_obj(&self) -> usize {
        2
    }
    fn lower_bounds(&self) -> &[f64] {
        &[0.0, 0.0]
    }
    fn upper_bounds(&self) -> &[f64] {
        &[1.0, 1.0]
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Infallible> {
        if x[0] > 0.9 && x[1] > 0.9 {
            f.fill(f64::NAN);
            return Ok(Violation::FAILED);
        }
        f[0] = x[0];
        f[1] = x[1];
        Ok(Violation((1.0 - x[0] - x[1]).max(0.0)))
    }
}

/// Minimise `((n - 3)^2 + y, (n - 7)^2 + (1 - y))` with `n` a whole number in `[0, 10]`.
struct Whole;

impl Problem for Whole {
    type Error = Infallible;
    fn n_obj(&self) -> usize {
        2
    }
    fn lower_bounds(&self) -> &[f64] {
        &[0.0, 0.0]
    }
    fn upper_bounds(&self) -> &[f64] {
        &[10.0, 1.0]
    }
    fn integer_variables(&self) -> &[bool] {
        &[true, false]
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Infallible> {
        f[0] = (x[0] - 3.0).powi(2) + x[1];
        f[1] = (x[0] - 7.0).powi(2) + (1.0 - x[1]);
        Ok(Violation::NONE)
    }
}

fn config(generations: usize) -> Nsga2Config {
    Nsga2Config {
        population: 40,
        generations,
        seed: 11,
        hypervolume_reference: Some(HypervolumeReference::Point(vec![1.1, 1.1])),
        keep_archive: true,
        ..Nsga2Config::default()
    }
}

#[test]
fn the_constrained_front_is_feasible_and_reaches_the_closed_form() {
    let result = nsga2(&Halfplane, &config(100)).unwrap();
    let front = result.front();
    assert_eq!(
        front.len(),
        40,
        "every design ends feasible and non-dominated"
    );
    for design in &front {
        assert_eq!(design.violation, 0.0);
        assert!(design.x[0] + design.x[1] >= 1.0);
    }
    // 40 points on the segment can cover at most 0.71 - 1/78 (evenly spaced ends included,
    // the staircase misses 39 triangles of area 1/(2 * 39^2)).
    let best = 0.71 - 1.0 / 78.0;
    let hv = hypervolume(&result.front_objectives(), &[1.1, 1.1]).unwrap();
    assert!(
        hv >= 0.99 * best && hv <= best,
        "hypervolume {hv}, best {best}"
    );
    assert_eq!(result.hypervolume_history.len(), 101);
    assert_eq!(*result.hypervolume_history.last().unwrap(), hv);
    // The failed designs were evaluated (and kept in the archive) but never survive.
    let archive = result.archive.unwrap();
    assert!(archive.violation.iter().any(|v| v.is_infinite()));
}

#[test]
fn whole_variables_stay_whole_and_cover_the_trade_off() {
    let result = nsga2(&Whole, &config(30)).unwrap();
    let archive = result.archive.as_ref().unwrap();
    assert!(archive.x.chunks(2).all(|x| x[0].fract() == 0.0));
    let mut values: Vec<i64> = result.front().iter().map(|d| d.x[0] as i64).collect();
    values.sort_unstable();
    values.dedup();
    // The Pareto set is n in {3, ..., 7}.
    assert_eq!(values, vec![3, 4, 5, 6, 7]);
}

#[test]
fn a_resumed_run_ends_where_the_uninterrupted_one_ends() {
    for problem in [&Halfplane as &dyn Resumable, &Whole] {
        problem.check();
    }
}

/// The same check over problems of different types.
trait Resumable {
    fn check(&self);
}

impl<P: Problem> Resumable for P {
    fn check(&self) {
        let config = Nsga2Config {
            hypervolume_reference: Some(HypervolumeReference::InitialNadir),
            ..config(20)
        };
        let straight = nsga2(self, &config).unwrap();
        let mut first = Nsga2::start(self, &config).unwrap();
        for _ in 0..9 {
            first.step().unwrap();
        }
        let text = serde_json::to_string(first.state()).unwrap();
        drop(first);
        let state: Nsga2State = serde_json::from_str(&text).unwrap();
        assert_eq!(state.generation, 9);
        let resumed = Nsga2::resume(self, &config, state).unwrap().run().unwrap();
        // Debug text, not ==: the archive holds the failed designs' NaN objectives.
        assert_eq!(format!("{resumed:?}"), format!("{straight:?}"));
        // A checkpoint of another population size does not fit.
        let state: Nsga2State = serde_json::from_str(&text).unwrap();
        let other = Nsga2Config {
            population: 30,
            ..config.clone()
        };
        assert!(Nsga2::resume(self, &other, state).is_err());
    }
}
