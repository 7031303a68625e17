//! Command-line flags made from the models' tables, so every flag's name, unit, help and
//! default is the one its table declares.
//!
//! - [`input_arg`]: a flag taking a spec (`hevis sweep`) or one value (`hevis simulate`);
//! - [`option_arg`]: a model's run-wide option (`--preset`, `--band-rad-s`);
//! - [`given`]: the texts the user gave, by input name, for the sweep engine to resolve;
//! - [`Numbers`]: some inputs of a table as plain numbers (the car of `simulate bump`),
//!   each checked against its domain.

use crate::UsageError;
use clap::{Arg, ArgMatches, Args, Command, FromArgMatches};
use hevis_model::{Input, InputKind, ModelOption};
use std::collections::BTreeMap;

/// The flag of `input`: `--name-with-dashes` (and its aliases), help with the default and,
/// for a number, the values its domain admits (`[allowed: in (0, 10000]]`; the upper bound of a
/// quantity with none in physics is one that keeps the arithmetic finite,
/// `hevis_model::bounds`).
pub fn input_arg(input: &Input, value_name: &'static str) -> Arg {
    let allowed = match input.kind {
        InputKind::Number(domain) if domain.describe() != "finite" => {
            format!(" [allowed: {}]", domain.describe())
        }
        _ => String::new(),
    };
    let mut arg = Arg::new(input.name)
        .long(input.flag().trim_start_matches("--").to_string())
        .value_name(value_name)
        .allow_hyphen_values(true)
        .help(format!(
            "{} [default: {}]{allowed}",
            input.help,
            input.default_shown()
        ));
    for alias in input.aliases {
        arg = arg.visible_alias(*alias);
    }
    arg
}

/// The flag of a model's option.
pub fn option_arg(option: &ModelOption) -> Arg {
    Arg::new(option.name)
        .long(option.flag().trim_start_matches("--").to_string())
        .value_name(option.value_name)
        .allow_hyphen_values(true)
        .help(option.help)
}

/// The texts given for `inputs`, by input name.
pub fn given(m: &ArgMatches, inputs: &[Input]) -> BTreeMap<String, String> {
    inputs
        .iter()
        .filter_map(|i| {
            m.get_one::<String>(i.name)
                .map(|v| (i.name.to_string(), v.clone()))
        })
        .collect()
}

/// The values given for a model's options, by option name.
pub fn options_given(m: &ArgMatches, options: &[ModelOption]) -> BTreeMap<String, String> {
    options
        .iter()
        .filter_map(|o| {
            m.get_one::<String>(o.name)
                .map(|v| (o.name.to_string(), v.clone()))
        })
        .collect()
}

/// Some numeric inputs of a table, taken as flags of one number each with the table's
/// defaults (the car of `simulate bump`).
pub trait NumberTable {
    /// The inputs, in flag order.
    fn inputs() -> Vec<&'static Input>;
}

/// The values of a [`NumberTable`]'s flags, in the order of its inputs.
#[derive(Clone, Debug)]
pub struct Numbers<T: NumberTable> {
    /// The values, in [`NumberTable::inputs`] order, each in its domain.
    values: Vec<(&'static Input, String)>,
    _table: std::marker::PhantomData<T>,
}

impl<T: NumberTable> Numbers<T> {
    /// The value of input `name` in the flag's unit, checked against its domain.
    pub fn get(&self, name: &str) -> Result<f64, UsageError> {
        let (input, text) = self
            .values
            .iter()
            .find(|(i, _)| i.name == name)
            .unwrap_or_else(|| panic!("{name} is not one of the table's flags"));
        let bad = |why: String| UsageError(format!("{} {text}: {why}", input.flag()));
        let value: f64 = text
            .trim()
            .parse()
            .map_err(|_| bad("is not a number".to_string()))?;
        match input.kind {
            InputKind::Number(domain) if !domain.contains(value) => {
                Err(bad(format!("must be {}", domain.describe())))
            }
            _ => Ok(value),
        }
    }
}

impl<T: NumberTable> FromArgMatches for Numbers<T> {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let values = T::inputs()
            .into_iter()
            .map(|input| {
                let text = m
                    .get_one::<String>(input.name)
                    .cloned()
                    .unwrap_or_else(|| input.default_text());
                (input, text)
            })
            .collect();
        Ok(Numbers {
            values,
            _table: std::marker::PhantomData,
        })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl<T: NumberTable> Args for Numbers<T> {
    fn augment_args(mut cmd: Command) -> Command {
        for input in T::inputs() {
            cmd = cmd.arg(input_arg(input, "VALUE"));
        }
        cmd
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}
