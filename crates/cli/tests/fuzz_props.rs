//! The fuzz targets of `fuzz/` as bounded property tests on the stable toolchain: each target's
//! body (`hevis_cli::fuzzing`) on every seed input kept in `fuzz/corpus/TARGET/` (the
//! regression inputs of crashes found, among them), then on random bytes and on random
//! mutations of those seeds, a fixed number of cases from a fixed seed, so a run is repeatable.
//! `HEVIS_FUZZ_CASES` raises the count (default 256 a target).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::PathBuf;

fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

fn cases() -> u32 {
    std::env::var("HEVIS_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// A seed with some bytes overwritten, some inserted and some removed.
fn mutated(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    (
        0..seeds.len(),
        prop::collection::vec((any::<usize>(), any::<u8>(), 0u8..3), 0..8),
    )
        .prop_map(move |(k, edits)| {
            let mut bytes = seeds[k].clone();
            for (at, byte, op) in edits {
                let at = if bytes.is_empty() {
                    0
                } else {
                    at % (bytes.len() + 1)
                };
                match op {
                    0 if at < bytes.len() => bytes[at] = byte,
                    1 => bytes.insert(at, byte),
                    _ if at < bytes.len() => {
                        bytes.remove(at);
                    }
                    _ => bytes.push(byte),
                }
            }
            bytes
        })
}

fn check(target: &str) {
    let seeds = corpus(target);
    assert!(!seeds.is_empty(), "fuzz/corpus/{target} holds no seed");
    for seed in &seeds {
        assert!(hevis_cli::fuzzing::run(target, seed));
    }
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[19; 32]);
    let mut runner = TestRunner::new_with_rng(config.clone(), rng);
    runner
        .run(&prop::collection::vec(any::<u8>(), 0..256), |bytes| {
            hevis_cli::fuzzing::run(target, &bytes);
            Ok(())
        })
        .unwrap();
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[20; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    runner
        .run(&mutated(seeds), |bytes| {
            hevis_cli::fuzzing::run(target, &bytes);
            Ok(())
        })
        .unwrap();
}

#[test]
fn every_target_has_a_test_and_a_libfuzzer_target() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/fuzz_targets");
    for target in hevis_cli::fuzzing::TARGETS {
        assert!(
            dir.join(format!("{target}.rs")).is_file(),
            "fuzz/fuzz_targets/{target}.rs"
        );
    }
    assert!(!hevis_cli::fuzzing::run("no such target", b""));
}

#[test]
fn sweep_spec() {
    check("sweep_spec");
}

#[test]
fn body_spec() {
    check("body_spec");
}

#[test]
fn constraint() {
    check("constraint");
}

#[test]
fn bh_table() {
    check("bh_table");
}

#[test]
fn points() {
    check("points");
}

#[test]
fn design() {
    check("design");
}

#[test]
fn manifest() {
    check("manifest");
}

#[test]
fn merge_csv() {
    check("merge_csv");
}

#[test]
fn merge_mcap() {
    check("merge_mcap");
}

#[test]
fn kernels() {
    check("kernels");
}
