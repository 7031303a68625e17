//! `cargo +nightly fuzz run design`: the body is `hevis_cli::fuzzing::run("design", ..)`, which
//! `crates/cli/tests/fuzz_props.rs` also runs on stable.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    hevis_cli::fuzzing::run("design", data);
});
