//! Typed models and the row interface the sweep engine runs.
//!
//! A model is declared in three parts, each written once:
//! - an input struct with `#[derive(Inputs)]`: one field per input, SI values, choices as
//!   enums; the derive makes the table of [`Input`]s (flags, columns, units, defaults,
//!   domains), reads a design point's row into the struct and writes it back;
//! - an output struct with `#[derive(Outputs)]`: one field per result column, SI values,
//!   `Option` for a result that may not apply;
//! - a [`Study`]: checks a design point and evaluates it from the input struct into the output
//!   struct.
//!
//! [`Typed`] makes a [`Study`] a [`Model`], the untyped row interface (`&[f64]` in the flags'
//! units) that the sweep engine, the CLI and the bindings hold as `dyn Model`; the conversion
//! between rows and structs is generated, so no code indexes a row by hand.

use crate::objective::OptimizeDefaults;
use crate::status::Status;
use crate::table::{Input, InputKind, Output};

/// Design points per block of parallel work for models of microseconds a point.
pub const BLOCK_ROWS: u64 = 1024;

/// A model's input struct (`#[derive(Inputs)]`).
pub trait Inputs: Clone + Send + Sync + Sized + 'static {
    /// The number of inputs (columns of a row), nested tables included.
    const LEN: usize;
    /// The position of the method choice in [`Inputs::table`], if the model has methods.
    const METHOD: Option<usize>;
    /// The inputs, in column order (built once, on first use).
    fn table() -> &'static [Input];
    /// The same point in the flags' units, one field per column (for messages that quote what
    /// the user typed).
    type Flags: Send;
    /// Reads a row (flags' units, choices as indices) into SI values.
    fn from_row(row: &[f64]) -> Self;
    /// Writes the struct as a row (the inverse of [`Inputs::from_row`] up to rounding).
    fn to_row(&self, row: &mut [f64]);
    /// The row in the flags' units.
    fn flags(row: &[f64]) -> Self::Flags;
}

/// A model's output struct (`#[derive(Outputs)]`); [`Default`] leaves every result empty.
pub trait Outputs: Default + Send + Sized + 'static {
    /// The outputs, in column order.
    const TABLE: &'static [Output];
    /// Writes the results in the columns' units; an empty result is NaN.
    fn write_row(&self, row: &mut [f64]);
    /// Reads a row back.
    fn from_row(row: &[f64]) -> Self;
}

/// How a run-wide option's input specs combine with the inputs' own flags.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptionRole {
    /// A set of defaults (a preset): an input's own flag overrides it.
    Defaults,
    /// A shorthand for several inputs' flags (e.g. `--band-rad-s LO:HI` for a band's two
    /// edges): it overrides [`OptionRole::Defaults`] options, and giving one of its inputs'
    /// flags as well is a usage error.
    Shorthand,
}

/// `(input name, spec)` pairs that a [`ModelOption`] supplies.
pub type InputSpecs = Vec<(&'static str, String)>;

/// A run-wide flag of a model that is not a sweep axis: its value (one text, never a spec)
/// supplies the specs of some of the model's inputs. Presets and multi-input shorthands are
/// options; the expanded specs, not the option, go into a run's canonical spec and command
/// line, so a table records exactly what was evaluated.
#[derive(Clone, Copy, Debug)]
pub struct ModelOption {
    /// Option name; the flag is `--` plus the name with dashes.
    pub name: &'static str,
    /// Placeholder of the value in `--help` (e.g. `NAME`, `LO:HI`).
    pub value_name: &'static str,
    /// One-line help.
    pub help: &'static str,
    /// How it combines with the inputs' flags.
    pub role: OptionRole,
    /// Turns the value into `(input name, spec)` pairs, or says why it cannot.
    pub expand: fn(&str) -> Result<InputSpecs, String>,
}

impl ModelOption {
    /// The command-line flag, `--` plus the name with dashes.
    pub fn flag(&self) -> String {
        format!("--{}", self.name.replace('_', "-"))
    }
}

/// A summary of a run (the best designs, say) fed every row in index order.
pub trait Summary<I: Inputs, O: Outputs>: Send {
    /// One evaluated design point.
    fn observe(&mut self, index: u64, inputs: &I, flags: &I::Flags, outputs: &O, status: &Status);
    /// What to print once the run is complete.
    fn report(&self) -> String;
}

/// A model over typed inputs and outputs.
pub trait Study: Send + Sync + 'static {
    /// The input struct.
    type Inputs: Inputs;
    /// The output struct.
    type Outputs: Outputs;
    /// The model's name (`hevis sweep NAME`).
    fn name(&self) -> &'static str;
    /// One line on what the model is, for `--help`.
    fn about(&self) -> &'static str;
    /// Run-wide options (presets, shorthands); none by default.
    fn options(&self) -> &[ModelOption] {
        &[]
    }
    /// Checks a combination of inputs that per-input domains and `below` rules cannot, with a
    /// message naming the flags; called on every design point before anything is written.
    fn check(
        &self,
        inputs: &Self::Inputs,
        flags: &<Self::Inputs as Inputs>::Flags,
    ) -> Result<(), String> {
        let _ = (inputs, flags);
        Ok(())
    }
    /// Evaluates one design point into `outputs` (all empty on entry).
    fn evaluate(&self, inputs: &Self::Inputs, outputs: &mut Self::Outputs) -> Status;
    /// Design points per unit of parallel work at this point: [`BLOCK_ROWS`] for models of
    /// microseconds a point, fewer for slow ones, so a sweep of a few dozen slow points still
    /// uses every core. The numbers written do not depend on it.
    fn block_rows(&self, inputs: &Self::Inputs) -> u64 {
        let _ = inputs;
        BLOCK_ROWS
    }
    /// A summary of the run for stderr; none by default.
    fn summary(&self) -> Option<Box<dyn Summary<Self::Inputs, Self::Outputs>>> {
        None
    }
    /// Default objectives, search ranges and hypervolume reference for `hevis optimize`; none
    /// by default.
    fn optimization(&self) -> OptimizeDefaults {
        OptimizeDefaults::default()
    }
}

/// Sees every row of a run in index order.
pub trait Observer: Send {
    /// One evaluated design point (inputs in the flags' units, outputs in the columns').
    fn observe(&mut self, index: u64, inputs: &[f64], outputs: &[f64], status: &Status);
    /// What to print once the run is complete.
    fn report(&self) -> String;
}

/// A model as the sweep engine runs it: rows of numbers in the flags' and columns' units.
/// [`Typed`] makes any [`Study`] one.
pub trait Model: Send + Sync {
    /// The model's name.
    fn name(&self) -> &'static str;
    /// One line on what it is.
    fn about(&self) -> &'static str;
    /// The inputs, in column order.
    fn inputs(&self) -> &'static [Input];
    /// The outputs, in column order (after the inputs, before `status`).
    fn outputs(&self) -> &'static [Output];
    /// The position of the method choice among the inputs, if any.
    fn method_input(&self) -> Option<usize>;
    /// Run-wide options.
    fn options(&self) -> &[ModelOption];
    /// The `below` rules, then the model's own check, on one row.
    fn check(&self, inputs: &[f64]) -> Result<(), String>;
    /// Evaluates one row; `outputs` is pre-filled with NaN. [`Typed`] holds every row to the
    /// output table's promise (a non-finite promised result is a failed row naming it); a model
    /// written by hand should call [`crate::finite_or_said`] likewise.
    fn evaluate(&self, inputs: &[f64], outputs: &mut [f64]) -> Status;
    /// Design points per unit of parallel work at this row.
    fn block_rows(&self, inputs: &[f64]) -> u64;
    /// The run's summary, if the model has one.
    fn summary(&self) -> Option<Box<dyn Observer>>;
    /// Default objectives, search ranges and hypervolume reference for optimisation.
    fn optimization(&self) -> OptimizeDefaults;
}

/// Checks every input's `below` rule on a row (flags' units), in table order.
pub fn check_order(table: &[Input], row: &[f64]) -> Result<(), String> {
    for (i, input) in table.iter().enumerate() {
        let Some(upper) = input.below else { continue };
        let j = table
            .iter()
            .position(|other| other.name == upper)
            .unwrap_or_else(|| panic!("{}: below names no input '{upper}'", input.name));
        if row[i] >= row[j] {
            let what = |k: usize| table[k].what.map(|w| format!(" ({w})")).unwrap_or_default();
            return Err(format!(
                "{} {}{} must be below {} {}{}",
                input.flag(),
                row[i],
                what(i),
                table[j].flag(),
                row[j],
                what(j)
            ));
        }
    }
    Ok(())
}

/// A [`Study`] seen as a [`Model`].
pub struct Typed<S>(pub S);

/// A study as a boxed [`Model`], ready for a model registry.
pub fn model<S: Study>(study: S) -> Box<dyn Model> {
    Box::new(Typed(study))
}

impl<S: Study> Model for Typed<S> {
    fn name(&self) -> &'static str {
        self.0.name()
    }

    fn about(&self) -> &'static str {
        self.0.about()
    }

    fn inputs(&self) -> &'static [Input] {
        S::Inputs::table()
    }

    fn outputs(&self) -> &'static [Output] {
        S::Outputs::TABLE
    }

    fn method_input(&self) -> Option<usize> {
        S::Inputs::METHOD
    }

    fn options(&self) -> &[ModelOption] {
        self.0.options()
    }

    fn check(&self, inputs: &[f64]) -> Result<(), String> {
        check_order(S::Inputs::table(), inputs)?;
        self.0
            .check(&S::Inputs::from_row(inputs), &S::Inputs::flags(inputs))
    }

    /// Evaluates the study and holds the row to its output table's promise
    /// ([`crate::finite_or_said`]).
    fn evaluate(&self, inputs: &[f64], outputs: &mut [f64]) -> Status {
        let mut results = S::Outputs::default();
        let status = self.0.evaluate(&S::Inputs::from_row(inputs), &mut results);
        results.write_row(outputs);
        let method = S::Inputs::METHOD.map(|m| {
            let names = S::Inputs::table()[m].choices();
            names[(inputs[m] as usize).min(names.len() - 1)]
        });
        crate::finite::finite_or_said(S::Outputs::TABLE, method, outputs, status)
    }

    fn block_rows(&self, inputs: &[f64]) -> u64 {
        self.0.block_rows(&S::Inputs::from_row(inputs))
    }

    fn optimization(&self) -> OptimizeDefaults {
        self.0.optimization()
    }

    fn summary(&self) -> Option<Box<dyn Observer>> {
        self.0
            .summary()
            .map(|typed| Box::new(TypedObserver::<S> { typed }) as Box<dyn Observer>)
    }
}

/// A typed [`Summary`] seen through the row interface.
struct TypedObserver<S: Study> {
    typed: Box<dyn Summary<S::Inputs, S::Outputs>>,
}

impl<S: Study> Observer for TypedObserver<S> {
    fn observe(&mut self, index: u64, inputs: &[f64], outputs: &[f64], status: &Status) {
        self.typed.observe(
            index,
            &S::Inputs::from_row(inputs),
            &S::Inputs::flags(inputs),
            &S::Outputs::from_row(outputs),
            status,
        );
    }

    fn report(&self) -> String {
        self.typed.report()
    }
}

/// The row of a table's defaults, or `None` when a default is a range (a sweep's axis).
pub fn default_row(table: &[Input]) -> Option<Vec<f64>> {
    table.iter().map(Input::default_value).collect()
}

/// Checks a model's tables for what the derive macros cannot see: unique column names across
/// inputs and outputs, defaults that parse (choices by name, numbers in their domains), method
/// names that the method choice knows, `below` rules naming inputs, option expansions naming
/// inputs, optimisation defaults naming columns and inputs. Every model's tests call it.
pub fn validate(model: &dyn Model) -> Result<(), String> {
    let inputs = model.inputs();
    let outputs = model.outputs();
    let mut names: Vec<&str> = inputs.iter().map(|i| i.name).collect();
    names.extend(outputs.iter().map(|o| o.name));
    names.push("status");
    for (k, name) in names.iter().enumerate() {
        if names[..k].contains(name) {
            return Err(format!("{}: column {name} twice", model.name()));
        }
    }
    let methods: &[&str] = match model.method_input() {
        Some(m) => inputs[m].choices(),
        None => &[],
    };
    let known = |list: &[&str], what: &str| -> Result<(), String> {
        for method in list {
            if !methods.contains(method) {
                return Err(format!(
                    "{}: {what} names method '{method}', not one of {methods:?}",
                    model.name()
                ));
            }
        }
        Ok(())
    };
    for input in inputs {
        known(input.methods, input.name)?;
        let text = input.default_text();
        match input.kind {
            InputKind::Choice(names) => {
                if !text
                    .strip_prefix("list:")
                    .unwrap_or(&text)
                    .split(',')
                    .all(|n| names.contains(&n))
                {
                    return Err(format!("{}: default '{text}' is not a choice", input.name));
                }
            }
            InputKind::Number(domain) => {
                if let Ok(value) = text.parse::<f64>() {
                    if !domain.contains(value) {
                        return Err(format!(
                            "{}: default {value} is outside its domain {}",
                            input.name,
                            domain.describe()
                        ));
                    }
                }
            }
        }
        if let Some(upper) = input.below {
            if !inputs.iter().any(|i| i.name == upper) {
                return Err(format!("{}: below names no input '{upper}'", input.name));
            }
        }
    }
    for output in outputs {
        known(output.methods, output.name)?;
    }
    let defaults = model.optimization();
    for objective in &defaults.objectives {
        if !names.contains(&objective.column) {
            return Err(format!(
                "{}: default objective names no column '{}'",
                model.name(),
                objective.column
            ));
        }
    }
    let reference = defaults.hypervolume_reference.len();
    if reference != 0 && reference != defaults.objectives.len() {
        return Err(format!(
            "{}: {reference} hypervolume reference values for {} default objectives",
            model.name(),
            defaults.objectives.len()
        ));
    }
    for (input, _) in &defaults.search {
        if !inputs.iter().any(|i| i.name == *input) {
            return Err(format!(
                "{}: default search range names no input '{input}'",
                model.name()
            ));
        }
    }
    Ok(())
}
