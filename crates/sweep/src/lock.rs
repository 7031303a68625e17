//! One writer per shard: an advisory lock file beside each shard of an output directory.
//!
//! Before it looks at shard file `F` in a directory, a run takes the lock of `.F.lock` there
//! (`flock`, through [`std::fs::File::try_lock`]) and holds it until the shard and its manifest
//! are written or found complete. Two runs given one `--out-dir` therefore never write one
//! shard at once, and a run never judges a shard while another is between renaming the data
//! and writing the manifest. The lock file holds the holder's process id and host, for the
//! message of a run that finds it taken. The kernel releases a lock when its process ends,
//! however it ends, so a killed run leaves no lock held; lock files stay in the directory
//! (hidden, and empty of meaning once released), since removing one could let two runs lock
//! two different files of the same name.
//!
//! Where the file system cannot lock (some network file systems), a run goes on without the
//! lock and says so once.

use crate::error::{Result, SweepError};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// A held lock; dropping it releases the lock.
#[derive(Debug)]
pub struct ShardLock {
    _file: Option<File>,
}

/// The outcome of trying a lock.
#[derive(Debug)]
pub enum Attempt {
    /// Taken (or not supported by the file system, then [`ShardLock`] holds nothing and the
    /// reason is given).
    Held(ShardLock, Option<String>),
    /// Another process holds it; its description (`process 1234 on node7`).
    Busy(String),
}

/// The lock file of target file `target`: `.NAME.lock` beside it.
pub fn lock_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.lock"))
}

/// Tries to take the lock of `target` without waiting.
pub fn try_lock(target: &Path) -> Result<Attempt> {
    let path = lock_path(target);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| SweepError::Destination {
            path: path.clone(),
            why: format!("cannot create the lock file: {e}"),
        })?;
    match file.try_lock() {
        Ok(()) => {
            let holder = format!(
                "process {} on {}\n",
                std::process::id(),
                crate::sink::stale::host()
            );
            // Best effort: the description only serves messages.
            let _ = file
                .set_len(0)
                .and_then(|_| file.rewind())
                .and_then(|_| file.write_all(holder.as_bytes()));
            Ok(Attempt::Held(ShardLock { _file: Some(file) }, None))
        }
        Err(TryLockError::WouldBlock) => {
            let mut text = String::new();
            let _ = file.read_to_string(&mut text);
            let holder = text.trim();
            Ok(Attempt::Busy(if holder.is_empty() {
                "another process".to_string()
            } else {
                holder.to_string()
            }))
        }
        Err(TryLockError::Error(e)) => Ok(Attempt::Held(
            ShardLock { _file: None },
            Some(format!(
                "{}: the file system cannot lock ({e}); going on without the lock",
                path.display()
            )),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_is_held_once_and_released_on_drop() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("shard-0000-of-0002.csv");
        assert_eq!(
            lock_path(&target),
            dir.path().join(".shard-0000-of-0002.csv.lock")
        );
        let Attempt::Held(first, None) = try_lock(&target).unwrap() else {
            panic!("the first lock is taken")
        };
        // A second open file description is refused while the first holds the lock, even in
        // the same process (flock locks belong to the open file).
        match try_lock(&target).unwrap() {
            Attempt::Busy(holder) => {
                assert!(holder.contains(&format!("process {}", std::process::id())))
            }
            other => panic!("{other:?}"),
        }
        drop(first);
        assert!(matches!(try_lock(&target).unwrap(), Attempt::Held(_, None)));
    }
}
