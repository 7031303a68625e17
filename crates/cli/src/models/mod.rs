//! The models `hevis sweep` knows, from the registry the Python package shares
//! (`hevis_registry`, `crates/registry/src/lib.rs`: one registration line per model).

pub use hevis_registry::{all, find};
