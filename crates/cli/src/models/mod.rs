//! The models `hevis sweep` knows: one registration line each. A model is a study of a device
//! crate with its table of inputs and outputs (docs/architecture.md, "Adding a model").

use hevis_model::{model, Model};

/// Every sweepable model, in the order `hevis sweep --help` lists them.
pub fn all() -> Vec<Box<dyn Model>> {
    vec![
        model(hevis_magnetics::stack::StackStudy::new()),
        model(hevis_magnetics::tubular::DamperStudy::new()),
        model(hevis_suspension::table::SuspensionStudy),
        model(hevis_suspension::table::BodeStudy),
        model(hevis_dynamics::table::IsolatorStudy),
        model(hevis_codesign::CodesignStudy),
    ]
}

/// The model called `name`.
pub fn find(name: &str) -> Option<Box<dyn Model>> {
    all().into_iter().find(|m| m.name() == name)
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_table_is_consistent() {
        for model in super::all() {
            hevis_model::validate(model.as_ref()).unwrap();
        }
    }
}
