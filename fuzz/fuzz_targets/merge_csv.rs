//! `cargo +nightly fuzz run merge_csv`: the body is `hevis_cli::fuzzing::run("merge_csv", ..)`, which
//! `crates/cli/tests/fuzz_props.rs` also runs on stable.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    hevis_cli::fuzzing::run("merge_csv", data);
});
