//! Sharding: contiguous index ranges, the environment of batch schedulers, shard manifests, and
//! merging shards back into the table an unsharded run writes.
//!
//! Shard `K` of `N` (0-based) covers design indices `[K·T/N, (K+1)·T/N)` of a sweep of `T`
//! points. Each shard file `F` gets a manifest `F.manifest.json` with the spec hash, range, row
//! count, size and SHA-256 of `F`; merging and resuming trust a shard only if its manifest and
//! data agree.

use crate::error::{Result, SweepError};
use crate::sink::{AtomicFile, Format};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// One shard's position in a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard index.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The design indices of this shard in a sweep of `total` points.
    pub fn range(&self, total: u64) -> std::ops::Range<u64> {
        let at = |k: u64| ((k as u128 * total as u128) / self.count as u128) as u64;
        at(self.index)..at(self.index + 1)
    }

    /// The file name of this shard inside an output directory.
    pub fn file_name(&self, format: Format) -> String {
        let width = self.count.to_string().len().max(4);
        format!(
            "shard-{:0width$}-of-{:0width$}.{}",
            self.index,
            self.count,
            format.extension()
        )
    }

    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |why: &str| SweepError::Spec {
            flag: "--shard".to_string(),
            text: text.to_string(),
            why: why.to_string(),
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected K/N with 0 <= K < N"))?;
        let k: u64 = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n < 1 || k >= n {
            return Err(bad("expected K/N with 0 <= K < N"));
        }
        Ok(Shard { index: k, count: n })
    }
}

/// The shard this process should run: `--shard K/N`, else a Slurm array task
/// (`SLURM_ARRAY_TASK_ID` less `SLURM_ARRAY_TASK_MIN`, of `SLURM_ARRAY_TASK_COUNT`), else a
/// Kubernetes Indexed Job (`JOB_COMPLETION_INDEX` of `--shards N`); `None` when none applies.
pub fn resolve(
    flag: Option<&str>,
    shards: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<Shard>> {
    if let Some(text) = flag {
        let shard = Shard::parse(text)?;
        if let Some(n) = shards.filter(|&n| n != shard.count) {
            return Err(SweepError::Shard(format!(
                "--shard {text} disagrees with --shards {n}"
            )));
        }
        return Ok(Some(shard));
    }
    let number = |name: &str, value: String| -> Result<u64> {
        value
            .trim()
            .parse()
            .map_err(|_| SweepError::Shard(format!("{name}='{value}' is not a whole number")))
    };
    if let Some(id) = env("SLURM_ARRAY_TASK_ID") {
        let id = number("SLURM_ARRAY_TASK_ID", id)?;
        let count = env("SLURM_ARRAY_TASK_COUNT").ok_or_else(|| {
            SweepError::Shard(String::from(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not",
            ))
        })?;
        let count = number("SLURM_ARRAY_TASK_COUNT", count)?;
        let min = env("SLURM_ARRAY_TASK_MIN")
            .map(|v| number("SLURM_ARRAY_TASK_MIN", v))
            .transpose()?
            .unwrap_or(0);
        let index = id.checked_sub(min).filter(|&k| k < count).ok_or_else(|| {
            SweepError::Shard(format!(
                "Slurm array task {id} (min {min}) is outside a {count}-task array"
            ))
        })?;
        if let Some(n) = shards.filter(|&n| n != count) {
            return Err(SweepError::Shard(format!(
                "--shards {n} disagrees with SLURM_ARRAY_TASK_COUNT={count}"
            )));
        }
        return Ok(Some(Shard { index, count }));
    }
    if let Some(index) = env("JOB_COMPLETION_INDEX") {
        let index = number("JOB_COMPLETION_INDEX", index)?;
        let count = shards.ok_or_else(|| {
            SweepError::Shard(String::from(
                "JOB_COMPLETION_INDEX is set: give --shards N (the Job's completions)",
            ))
        })?;
        if index >= count {
            return Err(SweepError::Shard(format!(
                "JOB_COMPLETION_INDEX={index} is not below --shards {count}"
            )));
        }
        return Ok(Some(Shard { index, count }));
    }
    Ok(None)
}

/// What a shard file holds, written beside it as `FILE.manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The hevis version that wrote it.
    pub hevis_version: String,
    /// The model swept.
    pub model: String,
    /// SHA-256 of the canonical spec.
    pub spec_hash: String,
    /// The canonical spec.
    pub spec: String,
    /// `csv` or `mcap`.
    pub format: String,
    /// Design points in the whole sweep.
    pub total: u64,
    /// This shard's index.
    pub shard_index: u64,
    /// Number of shards.
    pub shard_count: u64,
    /// First design index.
    pub start: u64,
    /// One past the last design index.
    pub end: u64,
    /// Rows in the file.
    pub rows: u64,
    /// File size in bytes.
    pub bytes: u64,
    /// SHA-256 of the file.
    pub sha256: String,
}

/// The manifest path of a shard file.
pub fn manifest_path(data: &Path) -> PathBuf {
    let mut name = data.as_os_str().to_os_string();
    name.push(".manifest.json");
    PathBuf::from(name)
}

/// SHA-256 of a file, as lowercase hex, with its size.
pub fn file_digest(path: &Path) -> Result<(String, u64)> {
    use std::io::Read;
    let mut file = std::fs::File::open(path)
        .map_err(|e| SweepError::io(format!("reading {}", path.display()), e))?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 20];
    let mut bytes = 0u64;
    loop {
        let n = file
            .read(&mut buffer)
            .map_err(|e| SweepError::io(format!("reading {}", path.display()), e))?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
        bytes += n as u64;
    }
    Ok((hex(&hasher.finalize()), bytes))
}

/// SHA-256 of a string, as lowercase hex.
pub fn text_digest(text: &str) -> String {
    hex(&Sha256::digest(text.as_bytes()))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Writes the manifest of a completed shard file (atomically).
pub fn write_manifest(data: &Path, manifest: &Manifest) -> Result<()> {
    let path = manifest_path(data);
    let mut file = AtomicFile::create(&path)?;
    let text = serde_json::to_string_pretty(manifest)
        .map_err(|e| SweepError::Format(format!("encoding the manifest: {e}")))?;
    std::io::Write::write_all(file.file(), text.as_bytes())
        .map_err(|e| SweepError::io(format!("writing {}", path.display()), e))?;
    std::io::Write::write_all(file.file(), b"\n")
        .map_err(|e| SweepError::io(format!("writing {}", path.display()), e))?;
    file.commit()
}

/// Reads a shard's manifest and checks that the data file matches it.
pub fn read_verified(data: &Path) -> Result<Manifest> {
    let path = manifest_path(data);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        SweepError::Shard(format!(
            "{}: no readable manifest {} ({e}): not a complete hevis shard",
            data.display(),
            path.display()
        ))
    })?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| SweepError::Shard(format!("{}: malformed manifest: {e}", path.display())))?;
    let (sha, bytes) =
        file_digest(data).map_err(|e| SweepError::Shard(format!("{}: {e:#}", data.display())))?;
    if sha != manifest.sha256 || bytes != manifest.bytes {
        return Err(SweepError::Shard(format!(
            "{}: contents do not match its manifest (incomplete or modified)",
            data.display()
        )));
    }
    if manifest.end.checked_sub(manifest.start) != Some(manifest.rows) {
        return Err(SweepError::Shard(format!(
            "{}: manifest row count disagrees with its range",
            data.display()
        )));
    }
    Ok(manifest)
}

/// Whether `data` is a complete shard of the sweep with `spec_hash` covering `range`.
pub fn is_complete(data: &Path, spec_hash: &str, range: &std::ops::Range<u64>) -> bool {
    matches!(read_verified(data), Ok(m) if m.spec_hash == spec_hash && m.start == range.start && m.end == range.end)
}

/// Checks that `manifests` belong to one sweep and tile its index range exactly once; returns
/// them in index order.
pub fn check_cover(mut shards: Vec<(PathBuf, Manifest)>) -> Result<Vec<(PathBuf, Manifest)>> {
    let Some((first_path, first)) = shards.first().cloned() else {
        return Err(SweepError::Shard(String::from(
            "merge: no shard files given",
        )));
    };
    for (path, m) in &shards {
        if m.spec_hash != first.spec_hash {
            return Err(SweepError::Shard(format!(
                "{} belongs to a different sweep than {} (spec hash {} vs {})",
                path.display(),
                first_path.display(),
                &m.spec_hash[..12.min(m.spec_hash.len())],
                &first.spec_hash[..12.min(first.spec_hash.len())]
            )));
        }
        if m.format != first.format {
            return Err(SweepError::Shard(format!(
                "{} is {} but {} is {}",
                path.display(),
                m.format,
                first_path.display(),
                first.format
            )));
        }
    }
    shards.sort_by_key(|(_, m)| (m.start, m.end));
    let mut next = 0;
    for (path, m) in &shards {
        if m.start > next {
            return Err(SweepError::Shard(format!(
                "merge: design points {next}..{} are in no shard given",
                m.start
            )));
        }
        if m.start < next {
            return Err(SweepError::Shard(format!(
                "merge: {} overlaps the shards before it at design point {}",
                path.display(),
                m.start
            )));
        }
        next = m.end;
    }
    if next != first.total {
        return Err(SweepError::Shard(format!(
            "merge: design points {next}..{} are in no shard given",
            first.total
        )));
    }
    Ok(shards)
}

/// Reads and verifies every shard's manifest, then checks their cover.
pub fn load_shards(paths: &[PathBuf]) -> Result<Vec<(PathBuf, Manifest)>> {
    let mut shards = Vec::new();
    for path in paths {
        shards.push((path.clone(), read_verified(path)?));
    }
    check_cover(shards)
}

/// The bytes of a CSV shard after its header line, checking the header against `expected`.
pub fn csv_body<'a>(path: &Path, bytes: &'a [u8], expected_header: &[u8]) -> Result<&'a [u8]> {
    let end = bytes
        .iter()
        .position(|&b| b == b'\n')
        .map(|i| i + 1)
        .unwrap_or(bytes.len());
    if &bytes[..end] != expected_header {
        return Err(SweepError::Shard(format!(
            "{}: its header differs from the first shard's",
            path.display()
        )));
    }
    Ok(&bytes[end..])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_tile_the_sweep() {
        for total in [0u64, 1, 7, 1000, 1_000_003] {
            for count in [1u64, 2, 3, 4, 16] {
                let mut next = 0;
                for index in 0..count {
                    let r = Shard { index, count }.range(total);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
    }

    #[test]
    fn environment_fallbacks() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
        ]);
        assert_eq!(
            resolve(None, None, &slurm).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "2")]);
        assert_eq!(
            resolve(None, Some(8), &k8s).unwrap(),
            Some(Shard { index: 2, count: 8 })
        );
        assert!(resolve(None, None, &k8s).is_err());
        assert_eq!(
            resolve(Some("1/3"), None, &slurm).unwrap(),
            Some(Shard { index: 1, count: 3 })
        );
        assert!(resolve(Some("3/3"), None, &env(&[])).is_err());
        assert_eq!(resolve(None, None, &env(&[])).unwrap(), None);
    }
}
