//! The SIMD path a user forces with `HEVIS_SIMD`: every path this CPU has gives the same sweep,
//! byte for byte (the sweep kernels contain no path-dependent operation), and a path that is not
//! one, or that the CPU lacks, is a one-line usage error.

mod common;

use common::hevis;

const SMALL: &[&str] = &[
    "sweep",
    "stack",
    "--b-over-a",
    "lin:0.3:0.7:5",
    "--d-over-c",
    "list:0.1,0.4",
    "--e-mm",
    "lin:10:25:4",
    "-q",
];

#[test]
fn every_path_gives_the_same_sweep_and_bad_paths_are_refused() {
    let default = hevis().args(SMALL).output().expect("runs");
    assert!(default.status.success());
    let mut ran = 0;
    for path in ["portable", "avx2", "avx512"] {
        let out = hevis()
            .env("HEVIS_SIMD", path)
            .args(SMALL)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() == Some(2) {
            assert!(err.contains("not supported by this CPU"), "{path}: {err}");
            assert_eq!(err.lines().count(), 1, "{path}: {err}");
            continue;
        }
        assert!(out.status.success(), "{path}: {err}");
        assert_eq!(out.stdout, default.stdout, "{path}: the sweep differs");
        ran += 1;
    }
    assert!(ran >= 1, "the portable path always runs");
    let out = hevis()
        .env("HEVIS_SIMD", "sse9")
        .args(SMALL)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("unknown SIMD path \"sse9\""), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
