//! The models `hevis sweep` knows, each an adapter from flag units to a library model.

pub mod isolator;
pub mod stack;

use crate::sweep::Model;

/// Every sweepable model, by name.
pub fn all() -> Vec<Box<dyn Model>> {
    vec![
        Box::new(stack::StackModel::new()),
        Box::new(isolator::IsolatorModel),
    ]
}

/// The model called `name`.
pub fn find(name: &str) -> Option<Box<dyn Model>> {
    all().into_iter().find(|m| m.name() == name)
}
