//! What a run is: the specs of every input resolved, the design, the columns, and the canonical
//! text that identifies the run.
//!
//! An input's spec is the user's (by input name), else the one a model option supplies (a
//! preset, a shorthand such as `--band-rad-s LO:HI`), else the input's default. A flag
//! overrides a preset and conflicts with a shorthand. The specs so resolved, not the options,
//! go into the canonical spec and command line, so a table records exactly what was evaluated.
//!
//! A model with methods (`--model analytic|fem`) writes the columns of the methods its run uses:
//! an input that none of them reads is not a column, and giving it a value other than its
//! default is a usage error that says which method reads it. Such inputs keep their default on
//! every design point (the model never looks at them).

use crate::design::{Design, DesignKind, Sampler};
use crate::error::{Result, SweepError};
use crate::param::ParamSpec;
use crate::shard;
use crate::sink::Layout;
use hevis_model::{InputSpecs, Model, OptionRole};
use std::collections::BTreeMap;

/// What the user asked of a sweep, by input and option name, parsed by nobody yet.
#[derive(Clone, Debug, Default)]
pub struct Request {
    /// Specs by input name (`gap_mm` -> `lin:2:6:5`).
    pub specs: BTreeMap<String, String>,
    /// Model option values by option name (`preset` -> `thesis-table-4-1`).
    pub options: BTreeMap<String, String>,
    /// `lhs`, `halton` or `sobol` instead of the factorial grid.
    pub sample: Option<String>,
    /// Number of sampled points.
    pub samples: Option<u64>,
    /// Seed of the sampler.
    pub seed: Option<u64>,
    /// The columns to write (`A,B,...`), in that order.
    pub columns: Option<String>,
}

/// Everything a sweep needs, resolved.
pub struct Plan {
    /// The model.
    pub model: Box<dyn Model>,
    /// The design over every input of the model.
    pub design: Design,
    /// The columns written.
    pub layout: Layout,
    /// The names of the methods the run uses (empty for a model without methods).
    pub methods: Vec<&'static str>,
    /// The canonical spec: version, model, every written input's spec, design, columns.
    pub canonical: String,
    /// The command line that reproduces the run.
    pub command_line: String,
    /// SHA-256 of the canonical spec.
    pub spec_hash: String,
    /// The sampler's seed (empty for a factorial design).
    pub seed: String,
}

impl Plan {
    /// Resolves `request` for `model`.
    pub fn new(model: Box<dyn Model>, request: &Request) -> Result<Plan> {
        let name = model.name();
        let Resolved {
            specs,
            methods,
            written,
        } = resolve(
            model.as_ref(),
            &request.specs,
            &request.options,
            &Vec::new(),
        )?;
        let mut command_line = format!("hevis sweep {name}");
        let mut canonical = format!("hevis {};model={name}", env!("CARGO_PKG_VERSION"));
        for (k, spec) in &written {
            let input = &model.inputs()[*k];
            command_line.push_str(&format!(" {} {spec}", input.flag()));
            canonical.push_str(&format!(";{}={spec}", input.name));
        }
        let kind = match &request.sample {
            Some(method) => {
                let method = Sampler::parse(method)?;
                let samples = request
                    .samples
                    .ok_or_else(|| SweepError::Request("--sample needs --samples N".to_string()))?;
                DesignKind::Sampled {
                    method,
                    samples,
                    seed: request.seed.unwrap_or(0),
                }
            }
            None => {
                if request.samples.is_some() || request.seed.is_some() {
                    return Err(SweepError::Request(
                        "--samples and --seed go with --sample lhs|halton|sobol".to_string(),
                    ));
                }
                DesignKind::Factorial
            }
        };
        let design = Design::new(model.inputs(), specs, kind)?;
        let layout = match &request.columns {
            Some(selection) => Layout::select(model.as_ref(), &methods, selection)?,
            None => Layout::full(model.as_ref(), &methods),
        };
        if let DesignKind::Sampled {
            method,
            samples,
            seed,
        } = design.kind()
        {
            command_line.push_str(&format!(
                " --sample {} --samples {samples} --seed {seed}",
                method.name()
            ));
        }
        if let Some(selection) = &request.columns {
            command_line.push_str(&format!(" --columns {selection}"));
        }
        canonical.push_str(&format!(
            ";design={};columns={}",
            design.canonical(),
            layout.names.join(",")
        ));
        let spec_hash = shard::text_digest(&canonical);
        let seed = match design.kind() {
            DesignKind::Sampled { seed, .. } => seed.to_string(),
            DesignKind::Factorial => String::new(),
        };
        Ok(Plan {
            model,
            design,
            layout,
            methods,
            canonical,
            command_line,
            spec_hash,
            seed,
        })
    }
}

/// A request's specs, resolved for every input of a model.
pub(crate) struct Resolved {
    /// One spec per input, in table order.
    pub specs: Vec<ParamSpec>,
    /// The methods the specs of the method choice name (empty for a model without methods).
    pub methods: Vec<&'static str>,
    /// `(input index, canonical spec)` of every input those methods read, in table order.
    pub written: Vec<(usize, String)>,
}

/// Resolves the spec of every input of `model`: the user's (`specs`, by input name), else the
/// one an option supplies, else the one `search` supplies (an optimisation's default range),
/// else the input's default. An input no method of the run reads keeps its default, and giving
/// it another value is a usage error.
pub(crate) fn resolve(
    model: &dyn Model,
    specs: &BTreeMap<String, String>,
    options: &BTreeMap<String, String>,
    search: &InputSpecs,
) -> Result<Resolved> {
    let name = model.name();
    for given in specs.keys() {
        if !model.inputs().iter().any(|i| i.name == given.as_str()) {
            return Err(SweepError::Request(format!(
                "the {name} model has no input '{given}'"
            )));
        }
    }
    let from_options = option_specs(model, options)?;
    let mut texts = Vec::with_capacity(model.inputs().len());
    for input in model.inputs() {
        let searched = search.iter().find(|(n, _)| *n == input.name);
        let text = match (specs.get(input.name), from_options.get(input.name)) {
            (Some(_), Some((OptionRole::Shorthand, option, _))) => {
                return Err(SweepError::Request(format!(
                    "{option} and {} both set {}; give one of them",
                    input.flag(),
                    input.name
                )))
            }
            (Some(text), _) => text.clone(),
            (None, Some((_, _, text))) => text.clone(),
            (None, None) => match searched {
                Some((_, text)) => text.clone(),
                None => input.default_text(),
            },
        };
        texts.push(text);
    }
    let mut specs = texts
        .iter()
        .zip(model.inputs())
        .map(|(text, input)| ParamSpec::parse(input, text))
        .collect::<Result<Vec<_>>>()?;
    let methods = methods_used(model, &specs);
    let mut written = Vec::new();
    for (k, input) in model.inputs().iter().enumerate() {
        if methods.iter().any(|m| input.read_by(m)) || methods.is_empty() {
            written.push((k, specs[k].canonical(input)));
            continue;
        }
        let default = ParamSpec::parse(input, &input.default_text())?;
        if values(&specs[k]) != values(&default) {
            return Err(not_read(model, k, texts[k].trim()));
        }
        specs[k] = ParamSpec::Constant(default.value(0));
    }
    Ok(Resolved {
        specs,
        methods,
        written,
    })
}

/// Every value a spec names.
fn values(spec: &ParamSpec) -> Vec<u64> {
    (0..spec.count()).map(|i| spec.value(i).to_bits()).collect()
}

/// The names of the methods the specs of the model's method choice name, in choice order.
fn methods_used(model: &dyn Model, specs: &[ParamSpec]) -> Vec<&'static str> {
    let Some(m) = model.method_input() else {
        return Vec::new();
    };
    let names = model.inputs()[m].choices();
    let spec = &specs[m];
    let mut used: Vec<usize> = (0..spec.count()).map(|i| spec.value(i) as usize).collect();
    used.sort_unstable();
    used.dedup();
    used.into_iter().map(|i| names[i]).collect()
}

/// The error for a value given to input `k`, which no method of the run reads.
fn not_read(model: &dyn Model, k: usize, text: &str) -> SweepError {
    let input = &model.inputs()[k];
    let method = model.method_input().map(|m| &model.inputs()[m]);
    let (flag, names) = match method {
        Some(m) => (m.flag(), m.choices()),
        None => (String::new(), &[][..]),
    };
    let readers: Vec<&str> = names.iter().copied().filter(|n| input.read_by(n)).collect();
    let described: Vec<&str> = readers
        .iter()
        .map(|n| method.map_or(*n, |m| m.describe(n)))
        .collect();
    let (models, reads) = if readers.len() == 1 {
        ("model", "reads")
    } else {
        ("models", "read")
    };
    SweepError::Request(format!(
        "{} {text}: only the {} {models} {reads} it; add {flag} {}",
        input.flag(),
        described.join(" and "),
        readers.first().copied().unwrap_or_default()
    ))
}

/// The input specs the model's options supply, by input name, with the role and flag of the
/// option that set each. Shorthands override presets; two shorthands setting one input, or an
/// option naming an input the model does not have, are usage errors.
fn option_specs(
    model: &dyn Model,
    options: &BTreeMap<String, String>,
) -> Result<BTreeMap<&'static str, (OptionRole, String, String)>> {
    for given in options.keys() {
        if !model.options().iter().any(|o| o.name == given.as_str()) {
            return Err(SweepError::Request(format!(
                "the {} model has no option '{given}'",
                model.name()
            )));
        }
    }
    let mut specs: BTreeMap<&'static str, (OptionRole, String, String)> = BTreeMap::new();
    for role in [OptionRole::Defaults, OptionRole::Shorthand] {
        for option in model.options().iter().filter(|o| o.role == role) {
            let Some(value) = options.get(option.name) else {
                continue;
            };
            let flag = option.flag();
            let expanded = (option.expand)(value).map_err(|why| SweepError::Spec {
                flag: flag.clone(),
                text: value.clone(),
                why,
            })?;
            for (input, spec) in expanded {
                if !model.inputs().iter().any(|i| i.name == input) {
                    return Err(SweepError::Request(format!(
                        "{flag}: the {} model has no input '{input}'",
                        model.name()
                    )));
                }
                if let Some((OptionRole::Shorthand, other, _)) = specs.get(input) {
                    return Err(SweepError::Request(format!(
                        "{other} and {flag} both set {input}; give one of them"
                    )));
                }
                specs.insert(input, (role, flag.clone(), spec));
            }
        }
    }
    Ok(specs)
}
