//! Helpers shared by the CLI tests: run the built `hevis` binary.

#![allow(dead_code)]

use assert_cmd::Command;

/// The `hevis` binary of this build.
pub fn hevis() -> Command {
    Command::cargo_bin("hevis").expect("the hevis binary is built")
}

/// Runs `args`, expects success, returns stdout.
pub fn stdout_of(args: &[&str]) -> String {
    let out = hevis().args(args).output().expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// Runs `args`, expects exit status 2 and a one-line error containing `needle`.
pub fn usage_error(args: &[&str], needle: &str) {
    let out = hevis().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: more than one line: {err}");
}
