//! Interrupted and failing runs leave nothing behind: SIGINT, SIGTERM and SIGHUP during a CSV,
//! an MCAP and an `--out-dir` sweep (exit 130, 143, 129; no temporary file; one line on what is
//! complete), a rerun completing an interrupted `--out-dir` sweep byte for byte as an
//! uninterrupted one, the temporary files of a run killed outright removed by the next run,
//! and a full disk (`/dev/full`, and a full tmpfs where the test may mount one) as one line with
//! exit 1 and no partial output. The signals are sent by `kill(1)`.

mod common;

use common::hevis;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A stack sweep of `points` thousand points (about a second per million on two cores).
fn big_sweep(thousands: u32) -> Vec<String> {
    let n = (thousands as f64 * 1000.0).cbrt().round() as u32;
    [
        "sweep",
        "stack",
        "--b-over-a",
        &format!("lin:0.05:0.95:{n}"),
        "--d-over-c",
        &format!("lin:0.05:0.9:{n}"),
        "--e-mm",
        &format!("lin:3:27:{n}"),
        "-q",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn spawn(args: &[String], dir: &Path) -> Child {
    Command::new(assert_cmd::cargo::cargo_bin("hevis"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("hevis starts")
}

/// Files in `dir` (recursively) whose name ends with `.tmp`.
fn temporaries(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            found.extend(temporaries(&path));
        } else if path.to_string_lossy().ends_with(".tmp") {
            found.push(path);
        }
    }
    found
}

/// Waits (up to a minute) until `ready` holds.
fn wait_for(what: &str, ready: impl Fn() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Waits until a temporary file in `dir` has data, then sends `signal` to the child.
fn interrupt_when_writing(child: &Child, dir: &Path, signal: &str) {
    wait_for("a temporary file with data", || {
        temporaries(dir)
            .iter()
            .any(|p| std::fs::metadata(p).is_ok_and(|m| m.len() > 0))
    });
    send(child, signal);
}

fn send(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

fn one_line(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "expected one line on stderr: {err}");
    lines[0].to_string()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    names
}

#[test]
fn a_signal_during_a_file_run_leaves_no_file() {
    for (file, signal, code) in [
        ("s.csv", "INT", 130),
        ("t.csv", "TERM", 143),
        ("s.mcap", "TERM", 143),
        ("i.mcap", "INT", 130),
        ("p.parquet", "TERM", 143),
        ("h.csv", "HUP", 129),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let mut args = big_sweep(8000);
        args.extend(["-o".to_string(), file.to_string()]);
        let child = spawn(&args, dir.path());
        interrupt_when_writing(&child, dir.path(), signal);
        let out = child.wait_with_output().unwrap();
        let line = one_line(&out);
        assert_eq!(out.status.code(), Some(code), "{file} SIG{signal}: {line}");
        assert!(
            line.starts_with(&format!("interrupted by SIG{signal}: {file} not written")),
            "{line}"
        );
        assert!(
            entries(dir.path()).is_empty(),
            "{file}: left {:?}",
            entries(dir.path())
        );
    }
}

#[test]
fn an_interrupted_out_dir_run_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = big_sweep(2000);
    args.extend(["--out-dir", "run", "--shards", "4"].map(String::from));
    let run = dir.path().join("run");
    let child = spawn(&args, dir.path());
    // Stop it while it writes the second shard, the first complete.
    wait_for("the first shard's manifest", || {
        run.join("shard-0000-of-0004.csv.manifest.json").exists()
    });
    interrupt_when_writing(&child, &run, "TERM");
    let out = child.wait_with_output().unwrap();
    let line = one_line(&out);
    assert_eq!(out.status.code(), Some(143), "{line}");
    assert!(line.starts_with("interrupted by SIGTERM: "), "{line}");
    assert!(line.contains("complete and valid (shards 0"), "{line}");
    assert!(line.contains("rerun the same command to resume"), "{line}");
    assert!(temporaries(&run).is_empty(), "{:?}", entries(&run));
    // The rerun skips what is complete and finishes; merged, it is the unsharded table.
    let out = hevis()
        .args(&args)
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shards: Vec<String> = (0..4)
        .map(|k| format!("run/shard-{k:04}-of-0004.csv"))
        .collect();
    let merged = hevis()
        .args(["merge", "-o", "merged.csv"])
        .args(&shards)
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(merged.status.success());
    let mut whole = big_sweep(2000);
    whole.extend(["-o", "whole.csv"].map(String::from));
    assert!(hevis()
        .args(&whole)
        .current_dir(dir.path())
        .output()
        .unwrap()
        .status
        .success());
    let a = std::fs::read(dir.path().join("merged.csv")).unwrap();
    let b = std::fs::read(dir.path().join("whole.csv")).unwrap();
    assert!(a == b, "merged {} bytes, whole {} bytes", a.len(), b.len());
}

#[test]
fn an_interrupted_out_dir_run_says_when_nothing_is_complete() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = big_sweep(8000);
    args.extend(["--out-dir", "run", "--shards", "2", "--format", "mcap"].map(String::from));
    let child = spawn(&args, dir.path());
    wait_for("the output directory", || dir.path().join("run").is_dir());
    interrupt_when_writing(&child, &dir.path().join("run"), "INT");
    let out = child.wait_with_output().unwrap();
    let line = one_line(&out);
    assert_eq!(out.status.code(), Some(130), "{line}");
    assert!(
        line.contains("0 of 2 shards in run complete and valid; no partial file left"),
        "{line}"
    );
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn a_killed_runs_temporary_files_are_removed_by_the_next_run() {
    for destination in [&["-o", "s.csv"][..], &["--out-dir", ".", "--shards", "2"]] {
        let dir = tempfile::tempdir().unwrap();
        let mut args = big_sweep(8000);
        args.extend(destination.iter().map(|s| s.to_string()));
        let child = spawn(&args, dir.path());
        interrupt_when_writing(&child, dir.path(), "KILL");
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), None, "killed");
        let left = temporaries(dir.path());
        assert_eq!(left.len(), 1, "{destination:?}: {left:?}");
        // A small sweep into the same directory removes it and says so.
        let out = hevis()
            .args(["sweep", "stack", "--b-over-a", "0.5", "--d-over-c", "0.5"])
            .args(["--e-mm", "10", "-q"])
            .args(destination)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        let name = left[0].file_name().unwrap().to_string_lossy().to_string();
        assert!(
            err.contains("removed the stale temporary file") && err.contains(&name),
            "{destination:?}: {err}"
        );
        assert!(temporaries(dir.path()).is_empty());
    }
}

#[test]
fn a_full_device_is_one_line_and_exit_1() {
    for extra in [&[][..], &["--format", "mcap"]] {
        let out = hevis()
            .args(["sweep", "stack", "--b-over-a", "lin:0.3:0.7:50", "-q"])
            .args(["-o", "/dev/full"])
            .args(extra)
            .output()
            .unwrap();
        let line = one_line(&out);
        assert_eq!(out.status.code(), Some(1), "{line}");
        assert!(line.contains("/dev/full"), "{line}");
        assert!(line.contains("No space left on device"), "{line}");
    }
    assert!(
        std::fs::metadata("/dev/full").is_ok_and(|m| !m.is_file()),
        "/dev/full is still the device"
    );
}

/// A tmpfs mounted for the test, unmounted when dropped.
struct Mounted(PathBuf);

impl Drop for Mounted {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_file_system_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"])
        .arg(dir.path())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("cannot mount a tmpfs here (not root?): /dev/full covers a full disk");
        return;
    }
    let _guard = Mounted(dir.path().to_path_buf());
    for (file, extra) in [
        ("s.csv", &[][..]),
        ("s.mcap", &[][..]),
        ("s.parquet", &[][..]),
        ("run", &["--shards", "3"][..]),
    ] {
        let target = if file == "run" { "--out-dir" } else { "-o" };
        let out = hevis()
            .args(["sweep", "stack", "--b-over-a", "lin:0.3:0.7:50", "-q"])
            .args([target, file])
            .args(extra)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let line = one_line(&out);
        assert_eq!(out.status.code(), Some(1), "{file}: {line}");
        assert!(line.contains("No space left on device"), "{line}");
        assert!(temporaries(dir.path()).is_empty(), "{file}");
        if file == "run" {
            // Shards written before the disk filled are complete; none is partial.
            for name in entries(&dir.path().join("run")) {
                assert!(!name.ends_with(".tmp"), "{name}");
            }
            std::fs::remove_dir_all(dir.path().join("run")).unwrap();
        } else {
            assert!(!dir.path().join(file).exists(), "{file} was written");
        }
    }
}

/// A sensitivity study of the stack with `base` Saltelli base points (7 x base runs).
fn big_sensitivity(base: u32) -> Vec<String> {
    [
        "sensitivity",
        "stack",
        "--b-over-a",
        "lin:0.2:0.8:2",
        "--d-over-c",
        "lin:0.1:0.8:2",
        "--e-mm",
        "lin:5:25:2",
        "--gap-mm",
        "lin:2:6:2",
        "--c-mm",
        "lin:40:80:2",
        "--samples",
        &base.to_string(),
        "-q",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

#[test]
fn a_signal_stops_a_study_with_nothing_written() {
    // With --samples-out the study writes while it evaluates: stopped while it writes, neither
    // that file nor the indices exist, and no temporary file is left.
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let dir = tempfile::tempdir().unwrap();
        let mut args = big_sensitivity(1 << 20);
        args.extend(["--samples-out", "points.csv", "-o", "indices.csv"].map(String::from));
        let child = spawn(&args, dir.path());
        interrupt_when_writing(&child, dir.path(), signal);
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(code), "{signal}");
        let line = one_line(&out);
        assert!(line.contains("the study was stopped"), "{line}");
        assert!(temporaries(dir.path()).is_empty(), "{signal}");
        assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
    }
    // A tolerance study keeps its builds in memory: stopped midway, it writes nothing.
    let dir = tempfile::tempdir().unwrap();
    let args: Vec<String> = [
        "tolerance",
        "damper",
        "--model",
        "dynamic",
        "--tol",
        "brem_T=+-2%",
        "--require",
        "damping_short_N_s_per_m>=100",
        "--samples",
        "1000000",
        "-q",
        "-o",
        "t.csv",
    ]
    .map(String::from)
    .to_vec();
    let child = spawn(&args, dir.path());
    std::thread::sleep(Duration::from_millis(1500));
    send(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let line = one_line(&out);
    assert_eq!(out.status.code(), Some(130), "{line}");
    assert!(line.contains("the study was stopped"), "{line}");
    assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
}
