//! The columns of a model: one [`Input`] per flag and input column, one [`Output`] per result
//! column, each declared once by the model's `#[derive(Inputs)]`/`#[derive(Outputs)]` struct.

use crate::domain::Domain;
use crate::number::format_float;
use crate::units::Unit;

/// What values an input takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputKind {
    /// A real number within the domain (in the flag's unit).
    Number(Domain),
    /// One of a fixed set of names; a design point carries its index.
    Choice(&'static [&'static str]),
}

/// Where an input's default comes from.
#[derive(Clone, Copy)]
pub enum DefaultSpec {
    /// A spec in the flag's unit, as typed on the command line: a sweep's range
    /// (`lin:3:27:9`), a value the table itself owns, or a choice's name.
    Text(&'static str),
    /// One value the library owns (the thesis's design, a material's nominal property), in SI;
    /// shown and parsed in the flag's unit.
    Library(fn() -> f64),
    /// The name of the choice the library makes by default (an enum's `Default`).
    Name(fn() -> &'static str),
}

impl core::fmt::Debug for DefaultSpec {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DefaultSpec::Text(text) => write!(f, "Text({text:?})"),
            DefaultSpec::Library(value) => write!(f, "Library({})", value()),
            DefaultSpec::Name(name) => write!(f, "Name({})", name()),
        }
    }
}

/// One input of a model: a flag, a column, a unit, a default and the values it admits.
#[derive(Clone, Copy, Debug)]
pub struct Input {
    /// Column name, also the flag name with `_` read as `-` (`gap_mm` is `--gap-mm`).
    pub name: &'static str,
    /// One-line help.
    pub help: &'static str,
    /// The flag's unit; the typed input struct holds the SI value.
    pub unit: Unit,
    /// The spec used when the flag is not given.
    pub default: DefaultSpec,
    /// Admissible values.
    pub kind: InputKind,
    /// What each choice is, for messages (`finite-element` for `fem`); empty for a number.
    pub descriptions: &'static [&'static str],
    /// The methods (names of the model's method choice) that read this input; empty: every
    /// method. A row carries the column only when its run uses one of them.
    pub methods: &'static [&'static str],
    /// Extra spellings of the flag, without the dashes.
    pub aliases: &'static [&'static str],
    /// The input whose value this one must stay below, on every design point.
    pub below: Option<&'static str>,
    /// What the input is, for messages (`coil inner radius r_a`).
    pub what: Option<&'static str>,
}

impl Input {
    /// A dimensionless number input with a text default and nothing else (for tests and
    /// hand-made tables; models declare theirs with `#[derive(Inputs)]`).
    pub const fn number(name: &'static str, default: &'static str, domain: Domain) -> Input {
        Input {
            name,
            help: "",
            unit: crate::units::NONE,
            default: DefaultSpec::Text(default),
            kind: InputKind::Number(domain),
            descriptions: &[],
            methods: &[],
            aliases: &[],
            below: None,
            what: None,
        }
    }

    /// A choice input with a text default and nothing else.
    pub const fn choice(
        name: &'static str,
        default: &'static str,
        names: &'static [&'static str],
    ) -> Input {
        Input {
            kind: InputKind::Choice(names),
            descriptions: names,
            ..Input::number(name, default, Domain::ANY)
        }
    }

    /// The command-line flag, `--` plus the name with dashes.
    pub fn flag(&self) -> String {
        format!("--{}", self.name.replace('_', "-"))
    }

    /// The default spec's text in the flag's unit (a library value shortest-round-trip).
    pub fn default_text(&self) -> String {
        match self.default {
            DefaultSpec::Text(text) => text.to_string(),
            DefaultSpec::Library(value) => format_float(self.unit.from_si(value())),
            DefaultSpec::Name(name) => name().to_string(),
        }
    }

    /// The default as help and documentation show it: a library value in plain decimal
    /// (`28`, `0.0204` reads `20.4` for millimetres), a spec as written.
    pub fn default_shown(&self) -> String {
        match self.default {
            DefaultSpec::Library(value) => format!("{}", self.unit.from_si(value())),
            _ => self.default_text(),
        }
    }

    /// The default as one row value (the flag's unit; a choice's index), or `None` when the
    /// default is a range.
    pub fn default_value(&self) -> Option<f64> {
        let text = self.default_text();
        match self.kind {
            InputKind::Choice(names) => names.iter().position(|n| *n == text).map(|k| k as f64),
            InputKind::Number(_) => text.parse().ok(),
        }
    }

    /// Whether `method` (a name of the model's method choice) reads this input.
    pub fn read_by(&self, method: &str) -> bool {
        self.methods.is_empty() || self.methods.contains(&method)
    }

    /// What the choice `name` is, for messages (the name itself when the table says nothing).
    pub fn describe<'a>(&self, name: &'a str) -> &'a str {
        self.choices()
            .iter()
            .position(|n| *n == name)
            .and_then(|k| self.descriptions.get(k).copied())
            .unwrap_or(name)
    }

    /// The names of a choice input (empty for a number).
    pub fn choices(&self) -> &'static [&'static str] {
        match self.kind {
            InputKind::Choice(names) => names,
            InputKind::Number(_) => &[],
        }
    }
}

/// One output column of a model; its name carries the unit.
#[derive(Clone, Copy, Debug)]
pub struct Output {
    /// Column name.
    pub name: &'static str,
    /// One-line description.
    pub help: &'static str,
    /// The column's unit; the typed output struct holds the SI value.
    pub unit: Unit,
    /// The methods that give this output; empty: every method.
    pub methods: &'static [&'static str],
    /// Whether the model promises this output finite on every `ok` row of a method that gives
    /// it: `true` for a plain `f64` or whole-number field, `false` for an `Option`, which may
    /// be empty ([`crate::finite_or_said`] holds a model to it).
    pub finite: bool,
}

impl Output {
    /// Whether `method` gives this output.
    pub fn given_by(&self, method: &str) -> bool {
        self.methods.is_empty() || self.methods.contains(&method)
    }
}
