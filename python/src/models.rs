//! The models hevis can sweep and optimise, described from the same tables as the CLI's flags
//! (`hevis_registry`): inputs with their units, defaults and domains, outputs, options and the
//! optimisation defaults, as plain Python dicts the Python layer wraps.

use hevis_model::{InputKind, Model, Sense};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The model called `name`, or `ValueError` listing the models.
pub fn find(name: &str) -> PyResult<Box<dyn Model>> {
    hevis_registry::find(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "unknown model '{name}' (models: {})",
            hevis_registry::names().join(", ")
        ))
    })
}

/// The names of the models, in the order `hevis sweep --help` lists them.
#[pyfunction]
pub fn models() -> Vec<&'static str> {
    hevis_registry::names()
}

/// Everything the tables say of model `name`.
#[pyfunction]
pub fn _describe<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let model = find(name)?;
    let d = PyDict::new(py);
    d.set_item("name", model.name())?;
    d.set_item("about", model.about())?;
    let method = model.method_input().map(|k| model.inputs()[k].name);
    d.set_item("method_input", method)?;
    let inputs = PyList::empty(py);
    for input in model.inputs() {
        let i = PyDict::new(py);
        i.set_item("name", input.name)?;
        i.set_item("flag", input.flag())?;
        i.set_item("help", input.help)?;
        i.set_item("unit", input.unit.label)?;
        i.set_item("si_unit", input.unit.si)?;
        i.set_item("default", input.default_shown())?;
        i.set_item("default_spec", input.default_text())?;
        match input.kind {
            InputKind::Number(domain) => {
                i.set_item("kind", "number")?;
                i.set_item("domain", domain.describe())?;
                i.set_item("whole", domain.integer)?;
                i.set_item("choices", None::<Vec<&str>>)?;
            }
            InputKind::Choice(names) => {
                i.set_item("kind", "choice")?;
                i.set_item("domain", format!("one of {}", names.join(", ")))?;
                i.set_item("whole", false)?;
                i.set_item("choices", names.to_vec())?;
            }
        }
        i.set_item("methods", input.methods.to_vec())?;
        i.set_item("aliases", input.aliases.to_vec())?;
        inputs.append(i)?;
    }
    d.set_item("inputs", inputs)?;
    let outputs = PyList::empty(py);
    for output in model.outputs() {
        let o = PyDict::new(py);
        o.set_item("name", output.name)?;
        o.set_item("help", output.help)?;
        o.set_item("unit", output.unit.label)?;
        o.set_item("methods", output.methods.to_vec())?;
        outputs.append(o)?;
    }
    d.set_item("outputs", outputs)?;
    let options = PyList::empty(py);
    for option in model.options() {
        let o = PyDict::new(py);
        o.set_item("name", option.name)?;
        o.set_item("flag", option.flag())?;
        o.set_item("help", option.help)?;
        o.set_item("value_name", option.value_name)?;
        options.append(o)?;
    }
    d.set_item("options", options)?;
    let defaults = model.optimization();
    let sense = |s: Sense| match s {
        Sense::Minimize => "minimize",
        Sense::Maximize => "maximize",
    };
    let objectives: Vec<(&str, &str)> = defaults
        .objectives
        .iter()
        .map(|o| (o.column, sense(o.sense)))
        .collect();
    let optimization = PyDict::new(py);
    optimization.set_item("objectives", objectives)?;
    optimization.set_item("search", defaults.search.clone())?;
    optimization.set_item("hv_reference", defaults.hypervolume_reference.clone())?;
    let config = hevis_optimize::Nsga2Config::default();
    optimization.set_item("population", config.population)?;
    optimization.set_item("generations", config.generations)?;
    optimization.set_item("seed", config.seed)?;
    d.set_item("optimization", optimization)?;
    Ok(d)
}
