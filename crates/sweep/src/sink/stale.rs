//! Temporary files: their names, and removing those that a dead run left behind.
//!
//! A file is written as `.NAME.HOST.PID-STAMP.tmp` beside its target `NAME` (hidden, so that
//! `shard-*.csv` globs never see one) and renamed over the target when complete. A run that
//! stops in an orderly way removes its own; one killed outright (`kill -9`, a node lost) cannot.
//! Two ways to tell that a temporary file is stale:
//! - [`remove_dead`]: its writer's process is gone. Only files written on this host (the name
//!   carries the host) are judged, and only where `/proc` tells whether a process exists:
//!   on a file system shared between machines a process of another host is never judged dead,
//!   and without `/proc` nothing is removed.
//! - [`remove_for`]: every temporary file of one target, for a caller that holds the target's
//!   lock (`crate::lock`): whoever wrote those files no longer holds it, wherever it ran.
//!
//! Names that do not parse as hevis temporary files are never touched.

use std::path::{Path, PathBuf};

/// A temporary file removed, and why it was stale.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Removed {
    /// The file.
    pub path: PathBuf,
    /// Why it was stale (`process 1234 is gone`).
    pub why: String,
}

impl std::fmt::Display for Removed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "removed the stale temporary file {} ({})",
            self.path.display(),
            self.why
        )
    }
}

/// This machine's name as it appears in temporary file names: letters, digits, `-` and `_`
/// (other characters, dots included, read as `_`).
pub fn host() -> String {
    let name = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_default();
    let name: String = name
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if name.is_empty() {
        "localhost".to_string()
    } else {
        name
    }
}

/// The temporary file name of target `name` for this process.
pub fn temporary_name(name: &str) -> String {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    format!(".{name}.{}.{}-{stamp}.tmp", host(), std::process::id())
}

/// A parsed temporary file name: its target, host and process.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TemporaryName {
    /// The target's file name.
    pub target: String,
    /// The writer's host.
    pub host: String,
    /// The writer's process id.
    pub pid: u32,
}

/// Parses `.NAME.HOST.PID-STAMP.tmp`; `None` for any other name.
pub fn parse(file_name: &str) -> Option<TemporaryName> {
    let inner = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (rest, pid_stamp) = inner.rsplit_once('.')?;
    let (pid, stamp) = pid_stamp.split_once('-')?;
    let (target, host) = rest.rsplit_once('.')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let host_ok = !host.is_empty()
        && host
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_');
    if target.is_empty() || !host_ok || !digits(pid) || !digits(stamp) {
        return None;
    }
    Some(TemporaryName {
        target: target.to_string(),
        host: host.to_string(),
        pid: pid.parse().ok()?,
    })
}

/// Whether process `pid` of this host is known to be gone (`false` when it cannot be told).
fn is_gone(pid: u32) -> bool {
    let proc = Path::new("/proc");
    proc.join("self").exists() && !proc.join(pid.to_string()).exists()
}

/// The hevis temporary files in `dir` with their parsed names (none if `dir` cannot be read).
fn temporaries(dir: &Path) -> Vec<(PathBuf, TemporaryName)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<(PathBuf, TemporaryName)> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| {
            let name = e.file_name().to_str().and_then(parse)?;
            Some((e.path(), name))
        })
        .collect();
    found.sort_by(|a, b| a.0.cmp(&b.0));
    found
}

fn remove(path: PathBuf, why: String) -> Option<Removed> {
    std::fs::remove_file(&path).ok()?;
    Some(Removed { path, why })
}

/// Removes the temporary files in `dir` whose writer ran on this host and is gone.
pub fn remove_dead(dir: &Path) -> Vec<Removed> {
    let here = host();
    temporaries(dir)
        .into_iter()
        .filter(|(_, name)| name.host == here && name.pid != std::process::id())
        .filter(|(_, name)| is_gone(name.pid))
        .filter_map(|(path, name)| remove(path, format!("process {} is gone", name.pid)))
        .collect()
}

/// Removes every temporary file in `dir` of the target named `target`, whoever wrote it: the
/// caller holds the target's lock. This process's own are kept.
pub fn remove_for(dir: &Path, target: &str) -> Vec<Removed> {
    let here = host();
    temporaries(dir)
        .into_iter()
        .filter(|(_, name)| name.target == target)
        .filter(|(_, name)| !(name.host == here && name.pid == std::process::id()))
        .filter_map(|(path, name)| {
            remove(
                path,
                format!(
                    "process {} on {} no longer holds its lock",
                    name.pid, name.host
                ),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let name = temporary_name("shard-0001-of-0004.csv");
        let parsed = parse(&name).unwrap();
        assert_eq!(parsed.target, "shard-0001-of-0004.csv");
        assert_eq!(parsed.host, host());
        assert_eq!(parsed.pid, std::process::id());
        let dotted = parse(".s.csv.manifest.json.node-7.42-123.tmp").unwrap();
        assert_eq!(dotted.target, "s.csv.manifest.json");
        assert_eq!((dotted.host.as_str(), dotted.pid), ("node-7", 42));
        for other in [
            "s.csv",
            ".s.csv.tmp",
            // (`.s.csv.42-1.tmp` parses as target `s` of a host `csv`: harmless, since only
            // files of this host's name are ever judged.)
            ".s.csv.h.x-1.tmp",
            ".s.csv.h.42-.tmp",
            "..h.42-1.tmp",
            ".s.csv.h!.42-1.tmp",
        ] {
            assert_eq!(parse(other), None, "{other}");
        }
    }

    #[test]
    fn only_dead_writers_of_this_host_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let here = host();
        // A pid above the kernel's limit (4194304) is never a live process.
        let dead = dir.path().join(format!(".a.csv.{here}.4999999-1.tmp"));
        let alive = dir.path().join(format!(".b.csv.{here}.1-1.tmp"));
        let mine = dir.path().join(temporary_name("c.csv"));
        let elsewhere = dir.path().join(".d.csv.some-other-host.4999999-1.tmp");
        let unrelated = dir.path().join(".e.csv.tmp");
        for p in [&dead, &alive, &mine, &elsewhere, &unrelated] {
            std::fs::write(p, b"x").unwrap();
        }
        let removed = remove_dead(dir.path());
        if Path::new("/proc/self").exists() {
            assert_eq!(removed.len(), 1, "{removed:?}");
            assert_eq!(removed[0].path, dead);
            assert!(removed[0].to_string().contains("process 4999999 is gone"));
        }
        for p in [&alive, &mine, &elsewhere, &unrelated] {
            assert!(p.exists(), "{}", p.display());
        }
        // With the lock held, every writer's temporary file of that target goes, but ours.
        let mine_b = dir.path().join(temporary_name("b.csv"));
        std::fs::write(&mine_b, b"x").unwrap();
        let removed = remove_for(dir.path(), "b.csv");
        assert_eq!(removed.len(), 1);
        assert_eq!(removed[0].path, alive);
        assert!(mine_b.exists());
    }
}
