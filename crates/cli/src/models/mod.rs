//! The models `hevis sweep` knows, each an adapter from flag units to a library model.

pub mod damper;
pub mod fem;
pub mod isolator;
pub mod stack;
pub mod suspension;

use crate::sweep::Model;

/// Every sweepable model, by name.
pub fn all() -> Vec<Box<dyn Model>> {
    vec![
        Box::new(stack::StackModel::new()),
        Box::new(damper::DamperSweep::new()),
        Box::new(suspension::SuspensionModel),
        Box::new(suspension::BodeModel),
        Box::new(isolator::IsolatorModel),
    ]
}

/// The model called `name`.
pub fn find(name: &str) -> Option<Box<dyn Model>> {
    all().into_iter().find(|m| m.name() == name)
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_column_name_is_unique() {
        for model in super::all() {
            let mut names: Vec<&str> = model.inputs().iter().map(|i| i.name).collect();
            names.extend(model.outputs().iter().map(|o| o.name));
            names.push("status");
            let mut sorted = names.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), names.len(), "{}: {names:?}", model.name());
        }
    }
}
