//! What an optimisation is: its decision variables, objectives and constraints, resolved from
//! the flags given by input and column name, and the canonical texts that identify it.

use crate::error::{Result, SweepError};
use crate::param::ParamSpec;
use crate::plan::{resolve, Resolved};
use crate::shard;
use crate::sink::Layout;
use hevis_model::{format_float, InputKind, Model, Objective, Sense};
use hevis_optimize::{HypervolumeReference, Nsga2Config};
use std::collections::BTreeMap;

/// What the user asked of an optimisation, by input, option and column name.
#[derive(Clone, Debug)]
pub struct OptimizeRequest {
    /// Specs by input name (`ks` -> `lin:4000:30000:2`).
    pub specs: BTreeMap<String, String>,
    /// Model option values by option name.
    pub options: BTreeMap<String, String>,
    /// `--minimize` texts, each a comma-separated list of columns.
    pub minimize: Vec<String>,
    /// `--maximize` texts.
    pub maximize: Vec<String>,
    /// `--constraint` texts (`COL>=VALUE`, `COL<=VALUE`).
    pub constraints: Vec<String>,
    /// Population size.
    pub population: usize,
    /// Generations after the initial population.
    pub generations: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// `--hv-reference` text: one value per objective, in the columns' values.
    pub hypervolume_reference: Option<String>,
    /// Which designs are written.
    pub selection: Selection,
}

impl Default for OptimizeRequest {
    fn default() -> Self {
        let config = Nsga2Config::default();
        OptimizeRequest {
            specs: BTreeMap::new(),
            options: BTreeMap::new(),
            minimize: Vec::new(),
            maximize: Vec::new(),
            constraints: Vec::new(),
            population: config.population,
            generations: config.generations,
            seed: config.seed,
            hypervolume_reference: None,
            selection: Selection::Front,
        }
    }
}

/// Which designs a run writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// The final population's first front.
    Front,
    /// The whole final population, every rank.
    All,
    /// The non-dominated set of every design the run evaluated.
    Archive,
}

impl Selection {
    fn flag(self) -> &'static str {
        match self {
            Selection::Front => "",
            Selection::All => " --all",
            Selection::Archive => " --archive",
        }
    }
}

/// How a decision variable's genome value becomes its input's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// The value itself, on `[lower, upper]`.
    Continuous,
    /// `exp` of the genome, searched on `[ln lower, ln upper]`.
    Log,
    /// A whole number on `[lower, upper]`.
    Whole,
    /// The value at the (whole) index searched on `[0, len - 1]`; choices hold their indices.
    List(Vec<f64>),
}

/// One decision variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The input's position in the model's table.
    pub input: usize,
    /// How its genome maps onto the input.
    pub decision: Decision,
    /// Lower bound of the genome.
    pub lower: f64,
    /// Upper bound of the genome.
    pub upper: f64,
}

impl Variable {
    /// The input value of genome value `g`.
    pub fn value(&self, g: f64) -> f64 {
        match &self.decision {
            Decision::Continuous | Decision::Whole => g,
            Decision::Log => g.exp().clamp(self.lower.exp(), self.upper.exp()),
            Decision::List(values) => values[(g as usize).min(values.len() - 1)],
        }
    }
}

/// A bound on one column.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// The column's name.
    pub column: &'static str,
    /// Where its value is in a row: input `i` or output `j`.
    pub at: Column,
    /// `true` for `>=`, `false` for `<=`.
    pub at_least: bool,
    /// The bound.
    pub value: f64,
}

impl Constraint {
    /// How far `v` is from meeting the constraint, relative to `|value|` (absolute when the
    /// bound is 0); infinite for an empty (NaN) value.
    pub fn violation(&self, v: f64) -> f64 {
        if v.is_nan() {
            return f64::INFINITY;
        }
        let short = if self.at_least {
            self.value - v
        } else {
            v - self.value
        };
        let scale = if self.value == 0.0 {
            1.0
        } else {
            self.value.abs()
        };
        (short / scale).max(0.0)
    }

    /// The constraint as typed, canonical (`force0_N>=600`).
    pub fn text(&self) -> String {
        format!(
            "{}{}{}",
            self.column,
            if self.at_least { ">=" } else { "<=" },
            format_float(self.value)
        )
    }
}

/// Where a column's value is in a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Input `i` (flags' units).
    Input(usize),
    /// Output `j` (columns' units).
    Output(usize),
}

/// An objective, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedObjective {
    /// The column.
    pub column: &'static str,
    /// Where its value is.
    pub at: Column,
    /// Its sense.
    pub sense: Sense,
}

/// Everything an optimisation needs, resolved.
pub struct OptimizePlan {
    /// The model.
    pub model: Box<dyn Model>,
    /// Every input's value on every design (flags' units; choices as indices); the decision
    /// variables' entries are overwritten per design.
    pub base: Vec<f64>,
    /// The decision variables, in table order.
    pub variables: Vec<Variable>,
    /// The objectives, `--minimize` columns first.
    pub objectives: Vec<ResolvedObjective>,
    /// The constraints, in the order given.
    pub constraints: Vec<Constraint>,
    /// The columns written (the model's, before `rank`, `crowding`, `violation`).
    pub layout: Layout,
    /// NSGA-II settings.
    pub config: Nsga2Config,
    /// Which designs are written.
    pub selection: Selection,
    /// What identifies the problem and the state of its run (everything but the number of
    /// generations and what is written): a checkpoint resumes only into the same.
    pub problem_spec: String,
    /// SHA-256 of `problem_spec`.
    pub problem_hash: String,
    /// The command line that reproduces the run.
    pub command_line: String,
}

impl OptimizePlan {
    /// Resolves `request` for `model`.
    pub fn new(model: Box<dyn Model>, request: &OptimizeRequest) -> Result<OptimizePlan> {
        let name = model.name();
        let defaults = model.optimization();
        for (input, text) in &request.specs {
            let found = model.inputs().iter().find(|i| i.name == input.as_str());
            if let Some(input) = found {
                let t = text.trim();
                if matches!(input.kind, InputKind::Choice(_))
                    && (t.starts_with("lin:") || t.starts_with("log:"))
                {
                    return Err(SweepError::Spec {
                        flag: input.flag(),
                        text: text.clone(),
                        why: format!(
                            "a choice is searched over list:NAME,NAME (one of {})",
                            input.choices().join(", ")
                        ),
                    });
                }
            }
        }
        let Resolved {
            specs,
            methods,
            written,
        } = resolve(
            model.as_ref(),
            &request.specs,
            &request.options,
            &defaults.search,
        )?;
        let mut base = Vec::with_capacity(specs.len());
        let mut variables = Vec::new();
        for (k, spec) in specs.iter().enumerate() {
            base.push(spec.value(0));
            if let Some(variable) = variable(model.as_ref(), k, spec)? {
                variables.push(variable);
            }
        }
        if variables.is_empty() {
            return Err(SweepError::Request(format!(
                "optimize {name}: no decision variable; give at least one input a range (lin:A:B:N, log:A:B:N or list:A,B,..)"
            )));
        }
        let layout = Layout::full(model.as_ref(), &methods);
        let column = |text: &str, flag: &str| -> Result<(&'static str, Column)> {
            let at = layout.names.iter().position(|n| *n == text);
            let source = at.map(|c| layout.sources[c]);
            match source {
                Some(crate::sink::Source::Input(i, InputKind::Number(_))) => {
                    Ok((layout.names[at.unwrap_or(0)], Column::Input(i)))
                }
                Some(crate::sink::Source::Output(j)) => {
                    Ok((layout.names[at.unwrap_or(0)], Column::Output(j)))
                }
                _ => Err(SweepError::Request(format!(
                    "{flag}: '{text}' is not a numeric column of {name} (columns: {})",
                    numeric_columns(&layout).join(",")
                ))),
            }
        };
        let mut objectives = Vec::new();
        for (texts, sense, flag) in [
            (&request.minimize, Sense::Minimize, "--minimize"),
            (&request.maximize, Sense::Maximize, "--maximize"),
        ] {
            for text in texts {
                for col in text.split(',').map(str::trim) {
                    let (column, at) = column(col, flag)?;
                    if objectives
                        .iter()
                        .any(|o: &ResolvedObjective| o.column == column)
                    {
                        return Err(SweepError::Request(format!(
                            "{flag} {col}: column '{col}' is already an objective"
                        )));
                    }
                    objectives.push(ResolvedObjective { column, at, sense });
                }
            }
        }
        let default_objectives = objectives.is_empty();
        if default_objectives {
            for Objective { column: col, sense } in &defaults.objectives {
                let (column, at) = column(col, "default objective")?;
                objectives.push(ResolvedObjective {
                    column,
                    at,
                    sense: *sense,
                });
            }
        }
        if objectives.is_empty() {
            return Err(SweepError::Request(format!(
                "optimize {name}: no objective; give --minimize COL or --maximize COL (columns: {})",
                numeric_columns(&layout).join(",")
            )));
        }
        let mut constraints = Vec::new();
        for text in &request.constraints {
            constraints.push(parse_constraint(text, &column)?);
        }
        let reference = match &request.hypervolume_reference {
            Some(text) => {
                let values = text
                    .split(',')
                    .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                    .collect::<Option<Vec<f64>>>();
                match values {
                    Some(v) if v.len() == objectives.len() => Some(v),
                    _ => {
                        return Err(SweepError::Request(format!(
                            "--hv-reference '{text}': expected {} finite comma-separated values, one per objective ({})",
                            objectives.len(),
                            objectives.iter().map(|o| o.column).collect::<Vec<_>>().join(",")
                        )))
                    }
                }
            }
            None if default_objectives && !defaults.hypervolume_reference.is_empty() => {
                Some(defaults.hypervolume_reference.clone())
            }
            None => None,
        };
        if request.population < 4 {
            return Err(SweepError::Request(format!(
                "--population {}: must be at least 4",
                request.population
            )));
        }
        let config = Nsga2Config {
            population: request.population,
            generations: request.generations,
            seed: request.seed,
            hypervolume_reference: Some(match &reference {
                Some(point) => HypervolumeReference::Point(
                    point
                        .iter()
                        .zip(&objectives)
                        .map(|(&v, o)| minimised(v, o.sense))
                        .collect(),
                ),
                None => HypervolumeReference::InitialNadir,
            }),
            keep_archive: request.selection == Selection::Archive,
            ..Nsga2Config::default()
        };
        let mut specs_text = String::new();
        for (k, spec) in &written {
            specs_text.push_str(&format!(" {} {spec}", model.inputs()[*k].flag()));
        }
        let minimize: Vec<&str> = objectives
            .iter()
            .filter(|o| o.sense == Sense::Minimize)
            .map(|o| o.column)
            .collect();
        let maximize: Vec<&str> = objectives
            .iter()
            .filter(|o| o.sense == Sense::Maximize)
            .map(|o| o.column)
            .collect();
        let mut goals = String::new();
        if !minimize.is_empty() {
            goals.push_str(&format!(" --minimize {}", minimize.join(",")));
        }
        if !maximize.is_empty() {
            goals.push_str(&format!(" --maximize {}", maximize.join(",")));
        }
        for c in &constraints {
            goals.push_str(&format!(" --constraint '{}'", c.text()));
        }
        let reference_text = match &reference {
            Some(point) => format!(
                " --hv-reference {}",
                point
                    .iter()
                    .map(|&v| format_float(v))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            None => String::new(),
        };
        let goals = goals + &reference_text;
        let problem_spec = format!(
            "hevis {};optimize={name};{};{};population={};seed={};archive={}",
            env!("CARGO_PKG_VERSION"),
            specs_text.trim(),
            goals.trim(),
            request.population,
            request.seed,
            config.keep_archive,
        );
        let problem_hash = shard::text_digest(&problem_spec);
        let command_line = format!(
            "hevis optimize {name} --population {} --generations {} --seed {}{specs_text}{goals}{}",
            request.population,
            request.generations,
            request.seed,
            request.selection.flag(),
        );
        Ok(OptimizePlan {
            model,
            base,
            variables,
            objectives,
            constraints,
            layout,
            config,
            selection: request.selection,
            problem_spec,
            problem_hash,
            command_line,
        })
    }

    /// The hypervolume reference in the objectives' column values (maximised ones un-negated),
    /// given the point in minimisation space the run used.
    pub fn reference_in_columns(&self, minimised_point: &[f64]) -> Vec<f64> {
        minimised_point
            .iter()
            .zip(&self.objectives)
            .map(|(&v, o)| minimised(v, o.sense))
            .collect()
    }
}

/// A column value as NSGA-II minimises it (maximised objectives negated; `0.0 - v` keeps a
/// zero positive). The map is its own inverse.
pub fn minimised(v: f64, sense: Sense) -> f64 {
    match sense {
        Sense::Minimize => v,
        Sense::Maximize => 0.0 - v,
    }
}

/// The numeric columns of a layout (objectives and constraints can name them).
fn numeric_columns(layout: &Layout) -> Vec<&'static str> {
    layout
        .names
        .iter()
        .zip(&layout.sources)
        .filter(|(_, s)| {
            matches!(
                s,
                crate::sink::Source::Input(_, InputKind::Number(_))
                    | crate::sink::Source::Output(_)
            )
        })
        .map(|(n, _)| *n)
        .collect()
}

/// The decision variable that input `k`'s spec makes, if it names more than one value.
fn variable(model: &dyn Model, k: usize, spec: &ParamSpec) -> Result<Option<Variable>> {
    let input = &model.inputs()[k];
    let whole = matches!(input.kind, InputKind::Number(d) if d.integer);
    let (lo, hi) = spec.range();
    let variable = |decision, lower, upper| {
        Ok(Some(Variable {
            input: k,
            decision,
            lower,
            upper,
        }))
    };
    match spec {
        ParamSpec::Constant(_) => Ok(None),
        ParamSpec::List(values) => {
            let mut distinct: Vec<f64> = Vec::new();
            for &v in values {
                if !distinct.iter().any(|d| d.to_bits() == v.to_bits()) {
                    distinct.push(v);
                }
            }
            if distinct.len() < 2 {
                return Ok(None);
            }
            let last = (distinct.len() - 1) as f64;
            variable(Decision::List(distinct), 0.0, last)
        }
        _ if lo == hi => Ok(None),
        _ if whole => {
            let (lower, upper) = (lo.ceil(), hi.floor());
            if lower > upper {
                return Err(SweepError::Spec {
                    flag: input.flag(),
                    text: spec.canonical(input),
                    why: format!(
                        "{} takes whole numbers and [{lo}, {hi}] holds none",
                        input.name
                    ),
                });
            }
            if lower == upper {
                return Ok(None);
            }
            variable(Decision::Whole, lower, upper)
        }
        ParamSpec::Log { .. } => variable(Decision::Log, lo.ln(), hi.ln()),
        _ => variable(Decision::Continuous, lo, hi),
    }
}

/// Finds a numeric column by name for a flag: its name and where its value is.
type ColumnLookup<'a> = dyn Fn(&str, &str) -> Result<(&'static str, Column)> + 'a;

/// `COL>=VALUE` or `COL<=VALUE`.
fn parse_constraint(text: &str, column: &ColumnLookup) -> Result<Constraint> {
    let bad = |why: &str| SweepError::Request(format!("--constraint '{text}': {why}"));
    let (name, at_least, value) = if let Some((a, b)) = text.split_once(">=") {
        (a, true, b)
    } else if let Some((a, b)) = text.split_once("<=") {
        (a, false, b)
    } else {
        return Err(bad("expected COL>=VALUE or COL<=VALUE"));
    };
    let value: f64 = value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| bad(&format!("'{}' is not a finite number", value.trim())))?;
    let (column, at) = column(name.trim(), &format!("--constraint '{text}'"))?;
    Ok(Constraint {
        column,
        at,
        at_least,
        value,
    })
}
