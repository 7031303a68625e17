//! `cargo +nightly fuzz run body_spec`: the body is `hevis_cli::fuzzing::run("body_spec", ..)`, which
//! `crates/cli/tests/fuzz_props.rs` also runs on stable.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    hevis_cli::fuzzing::run("body_spec", data);
});
