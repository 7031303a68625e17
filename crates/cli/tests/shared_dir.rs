//! Several processes on one `--out-dir`: a Kubernetes Indexed Job simulated by parallel
//! processes that each see their own `JOB_COMPLETION_INDEX`, and two local runs of every shard
//! started together, which share the work under the shards' locks. Either way the merged table
//! is the unsharded run's, byte for byte, and no temporary file is left.

mod common;

use common::hevis;
use std::path::Path;
use std::process::{Child, Command, Stdio};

const SWEEP: &[&str] = &[
    "sweep",
    "stack",
    "--b-over-a",
    "lin:0.05:0.95:40",
    "--d-over-c",
    "lin:0.05:0.9:40",
    "--e-mm",
    "lin:3:27:40",
    "-q",
];

fn spawn(dir: &Path, extra: &[&str], env: &[(&str, String)]) -> Child {
    let mut command = Command::new(assert_cmd::cargo::cargo_bin("hevis"));
    command
        .args(SWEEP)
        .args(extra)
        .current_dir(dir)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    for (k, v) in env {
        command.env(k, v);
    }
    command.spawn().expect("hevis starts")
}

/// Merges the `count` shards in `dir/run` and compares with the unsharded run.
fn merged_equals_whole(dir: &Path, count: u64, ext: &str) {
    let shards: Vec<String> = (0..count)
        .map(|k| format!("run/shard-{k:04}-of-{count:04}.{ext}"))
        .collect();
    let out = hevis()
        .args(["merge", "-o", &format!("merged.{ext}")])
        .args(&shards)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = hevis()
        .args(SWEEP)
        .args(["-o", &format!("whole.{ext}")])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let a = std::fs::read(dir.join(format!("merged.{ext}"))).unwrap();
    let b = std::fs::read(dir.join(format!("whole.{ext}"))).unwrap();
    assert!(a == b, "merged {} bytes, whole {} bytes", a.len(), b.len());
    let left: Vec<String> = std::fs::read_dir(dir.join("run"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_kubernetes_indexed_job_of_parallel_processes() {
    let dir = tempfile::tempdir().unwrap();
    let count = 4u64;
    let children: Vec<Child> = (0..count)
        .map(|k| {
            spawn(
                dir.path(),
                &["--out-dir", "run", "--shards", "4", "--threads", "1"],
                &[("JOB_COMPLETION_INDEX", k.to_string())],
            )
        })
        .collect();
    for child in children {
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    merged_equals_whole(dir.path(), count, "csv");
    // A task rerun (a Job's pod restarted) finds its shard complete and skips it.
    let out = hevis()
        .args(SWEEP)
        .args(["--out-dir", "run", "--shards", "4"])
        .env("JOB_COMPLETION_INDEX", "2")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("removed"), "{err}");
}

#[test]
fn two_runs_on_one_out_dir_share_the_shards() {
    let dir = tempfile::tempdir().unwrap();
    let both: Vec<Child> = (0..2)
        .map(|_| {
            spawn(
                dir.path(),
                &["--out-dir", "run", "--shards", "6", "--format", "mcap"],
                &[],
            )
        })
        .collect();
    for child in both {
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    merged_equals_whole(dir.path(), 6, "mcap");
}

#[test]
fn a_single_shard_another_process_holds_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("run")).unwrap();
    // Hold shard 1's lock as a writer would.
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(dir.path().join("run/.shard-0001-of-0003.csv.lock"))
        .unwrap();
    lock.lock().unwrap();
    std::fs::write(
        dir.path().join("run/.shard-0001-of-0003.csv.lock"),
        "process 4242 on elsewhere\n",
    )
    .unwrap();
    let out = hevis()
        .args(SWEEP)
        .args(["--out-dir", "run", "--shard", "1/3"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("shard-0001-of-0003.csv: being written by process 4242 on elsewhere"),
        "{err}"
    );
    assert!(!dir.path().join("run/shard-0001-of-0003.csv").exists());
    // Released, the same command writes it.
    drop(lock);
    let out = hevis()
        .args(SWEEP)
        .args(["--out-dir", "run", "--shard", "1/3"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.path().join("run/shard-0001-of-0003.csv").exists());
}
