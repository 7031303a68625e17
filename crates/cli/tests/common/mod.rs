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
