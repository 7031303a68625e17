//! `hevis merge -o OUT SHARD...`: checks that the shards belong to one sweep and cover it exactly
//! once, and writes the table an unsharded run writes, byte for byte.

use crate::sweep::shard::{csv_body, load_shards};
use crate::sweep::sink::mcap::{McapWriter, RunInfo};
use crate::sweep::sink::{AtomicFile, Format};
use crate::UsageError;
use anyhow::{anyhow, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Merges `shards` into `out`.
pub fn run(out: &Path, shards: &[PathBuf]) -> Result<()> {
    let shards = load_shards(shards)?;
    let format = Format::resolve(None, Some(out))?;
    let shard_format = &shards[0].1.format;
    if format.extension() != shard_format {
        return Err(UsageError(format!(
            "-o {}: the shards are {shard_format}, the output is {}",
            out.display(),
            format.extension()
        ))
        .into());
    }
    let mut file = AtomicFile::create(out)?;
    match format {
        Format::Csv => {
            let target = out.display().to_string();
            let mut header: Option<Vec<u8>> = None;
            for (path, _) in &shards {
                let bytes =
                    std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
                if header.is_none() {
                    let end = bytes
                        .iter()
                        .position(|&b| b == b'\n')
                        .map(|i| i + 1)
                        .unwrap_or(bytes.len());
                    let first = bytes[..end].to_vec();
                    file.file()
                        .write_all(&first)
                        .with_context(|| format!("writing {target}"))?;
                    header = Some(first);
                }
                let body = csv_body(path, &bytes, header.as_deref().unwrap_or_default())?;
                file.file()
                    .write_all(body)
                    .with_context(|| format!("writing {target}"))?;
            }
            file.commit()
        }
        Format::Mcap => {
            let buffers: Vec<Vec<u8>> = shards
                .iter()
                .map(|(path, _)| {
                    std::fs::read(path).with_context(|| format!("reading {}", path.display()))
                })
                .collect::<Result<_>>()?;
            let (topic, schema_name, schema, meta) = mcap_header(&shards[0].0, &buffers[0])?;
            let total = shards[0].1.total;
            let get = |k: &str| meta.get(k).cloned().unwrap_or_default();
            let info = RunInfo {
                command_line: get("command_line"),
                spec: get("spec"),
                spec_hash: get("spec_hash"),
                seed: get("seed"),
                shard: "whole".to_string(),
                start: 0,
                end: total,
                total,
            };
            let mut writer = McapWriter::create(file, &topic, &schema_name, &schema, &info)?;
            for ((path, manifest), buffer) in shards.iter().zip(&buffers) {
                let mut index = manifest.start;
                for message in mcap::MessageStream::new(buffer)
                    .with_context(|| format!("reading {}", path.display()))?
                {
                    let message = message.with_context(|| format!("reading {}", path.display()))?;
                    writer.message(index, &message.data)?;
                    index += 1;
                }
                if index != manifest.end {
                    return Err(anyhow!(
                        "{}: holds {} messages, its manifest says {}",
                        path.display(),
                        index - manifest.start,
                        manifest.rows
                    ));
                }
            }
            writer.close()
        }
    }
}

type McapHeader = (
    String,
    String,
    String,
    std::collections::BTreeMap<String, String>,
);

/// The topic, schema name, schema text and `hevis` metadata of a shard.
fn mcap_header(path: &Path, buffer: &[u8]) -> Result<McapHeader> {
    let mut meta = None;
    let mut channel = None;
    for record in mcap::read::LinearReader::new(buffer)
        .with_context(|| format!("reading {}", path.display()))?
    {
        if let mcap::records::Record::Metadata(m) =
            record.with_context(|| format!("reading {}", path.display()))?
        {
            if m.name == "hevis" {
                meta = Some(m.metadata);
            }
        }
    }
    if let Some(message) = mcap::MessageStream::new(buffer)
        .with_context(|| format!("reading {}", path.display()))?
        .next()
    {
        channel = Some(
            message
                .with_context(|| format!("reading {}", path.display()))?
                .channel,
        );
    }
    let meta =
        meta.ok_or_else(|| UsageError(format!("{}: no hevis metadata record", path.display())))?;
    let channel = channel.ok_or_else(|| UsageError(format!("{}: no messages", path.display())))?;
    let schema = channel
        .schema
        .as_ref()
        .ok_or_else(|| UsageError(format!("{}: the channel has no schema", path.display())))?;
    Ok((
        channel.topic.clone(),
        schema.name.clone(),
        String::from_utf8_lossy(&schema.data).to_string(),
        meta,
    ))
}
