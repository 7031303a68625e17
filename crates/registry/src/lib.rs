//! The models hevis can sweep: one registration line each. A model is a study of a device crate
//! with its table of inputs and outputs (docs/architecture.md, "Adding a model").
//!
//! The command line (`hevis sweep MODEL`, `hevis columns`) and the Python package
//! (`hevis.sweep`, `hevis.models()`) both list the models from here, so a model registered once
//! is a subcommand, a documented set of columns and a Python sweep at the same time.
#![deny(missing_docs)]

use hevis_model::{model, Model};

/// Every sweepable model, in the order `hevis sweep --help` lists them.
pub fn all() -> Vec<Box<dyn Model>> {
    vec![
        model(hevis_magnetics::stack::StackStudy::new()),
        model(hevis_magnetics::tubular::DamperStudy::new()),
        model(hevis_suspension::table::SuspensionStudy),
        model(hevis_suspension::table::BodeStudy),
        model(hevis_dynamics::table::IsolatorStudy),
        model(hevis_dynamics::road::table::RoadStudy),
        model(hevis_codesign::CodesignStudy),
        model(hevis_sensitivity::test_functions::IshigamiStudy),
        model(hevis_sensitivity::test_functions::GFunctionStudy),
    ]
}

/// The model called `name`.
pub fn find(name: &str) -> Option<Box<dyn Model>> {
    all().into_iter().find(|m| m.name() == name)
}

/// The names of every model, in registration order.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|m| m.name()).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_table_is_consistent() {
        for model in super::all() {
            hevis_model::validate(model.as_ref()).unwrap();
        }
    }

    #[test]
    fn names_are_unique_and_found() {
        let names = super::names();
        for (k, name) in names.iter().enumerate() {
            assert!(!names[..k].contains(name), "{name} registered twice");
            assert_eq!(super::find(name).map(|m| m.name()), Some(*name));
        }
        assert!(super::find("no-such-model").is_none());
    }
}
