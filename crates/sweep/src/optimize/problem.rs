//! A model seen as an NSGA-II [`Problem`]: a genome's decision variables written into the
//! model's input row, the row checked and evaluated as a sweep evaluates it, the objectives and
//! constrained columns read from the row.

use super::plan::{minimised, Column, OptimizePlan};
use hevis_model::Status;
use hevis_optimize::{Problem, Violation};
use std::convert::Infallible;

/// The problem an [`OptimizePlan`] poses. Every failure of a design (the model's check refuses
/// it, its evaluation fails, an objective or a constrained column is empty) makes it
/// infeasible ([`Violation::FAILED`]) rather than stopping the run.
pub struct ModelProblem<'a> {
    plan: &'a OptimizePlan,
    lower: Vec<f64>,
    upper: Vec<f64>,
    whole: Vec<bool>,
}

/// One design as the model saw it.
pub struct Evaluated {
    /// The input row (flags' units).
    pub inputs: Vec<f64>,
    /// The output row (columns' units; NaN where empty).
    pub outputs: Vec<f64>,
    /// The model's status, or the check's refusal as a failure.
    pub status: Status,
}

impl<'a> ModelProblem<'a> {
    /// The problem of `plan`.
    pub fn new(plan: &'a OptimizePlan) -> ModelProblem<'a> {
        let lower = plan.variables.iter().map(|v| v.lower).collect();
        let upper = plan.variables.iter().map(|v| v.upper).collect();
        let whole = plan
            .variables
            .iter()
            .map(|v| {
                !matches!(
                    v.decision,
                    super::plan::Decision::Continuous | super::plan::Decision::Log
                )
            })
            .collect();
        ModelProblem {
            plan,
            lower,
            upper,
            whole,
        }
    }

    /// The model's input row of genome `x`.
    pub fn inputs(&self, x: &[f64]) -> Vec<f64> {
        let mut row = self.plan.base.clone();
        for (variable, &g) in self.plan.variables.iter().zip(x) {
            row[variable.input] = variable.value(g);
        }
        row
    }

    /// Evaluates genome `x` as a sweep evaluates a design point.
    pub fn evaluate_row(&self, x: &[f64]) -> Evaluated {
        let model = self.plan.model.as_ref();
        let inputs = self.inputs(x);
        let mut outputs = vec![f64::NAN; model.outputs().len()];
        let status = match model.check(&inputs) {
            Err(message) => Status::Failed(message),
            Ok(()) => model.evaluate(&inputs, &mut outputs),
        };
        Evaluated {
            inputs,
            outputs,
            status,
        }
    }

    /// The value of a column in an evaluated row.
    fn value(at: Column, row: &Evaluated) -> f64 {
        match at {
            Column::Input(i) => row.inputs[i],
            Column::Output(j) => row.outputs[j],
        }
    }
}

impl Problem for ModelProblem<'_> {
    type Error = Infallible;

    fn n_obj(&self) -> usize {
        self.plan.objectives.len()
    }

    fn lower_bounds(&self) -> &[f64] {
        &self.lower
    }

    fn upper_bounds(&self) -> &[f64] {
        &self.upper
    }

    fn integer_variables(&self) -> &[bool] {
        &self.whole
    }

    fn evaluate(&self, x: &[f64], f: &mut [f64]) -> Result<Violation, Infallible> {
        let row = self.evaluate_row(x);
        if matches!(row.status, Status::Failed(_)) {
            f.fill(f64::NAN);
            return Ok(Violation::FAILED);
        }
        for (f, objective) in f.iter_mut().zip(&self.plan.objectives) {
            *f = minimised(Self::value(objective.at, &row), objective.sense);
        }
        if f.iter().any(|v| v.is_nan()) {
            return Ok(Violation::FAILED);
        }
        let total: f64 = self
            .plan
            .constraints
            .iter()
            .map(|c| c.violation(Self::value(c.at, &row)))
            .fold(0.0, |total, v| total + v);
        Ok(Violation(total))
    }
}
