//! Merging shards (`hevis merge -o OUT SHARD...`): checks that the shards belong to one sweep
//! and cover it exactly once, and writes the table an unsharded run writes, byte for byte (CSV,
//! MCAP and Parquet).

use crate::error::{Result, SweepError};
use crate::shard::{csv_body, load_shards, Manifest};
use crate::sink::mcap::{check_chunk_sizes, mcap_error, McapWriter, RunInfo};
use crate::sink::parquet::ParquetWriter;
use crate::sink::parquet_read::{chunk_of, read_table};
use crate::sink::{AtomicFile, Format};
use std::io::Write;
use std::path::{Path, PathBuf};

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| SweepError::io(format!("reading {}", path.display()), e))
}

/// Merges `shards` into `out`.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<()> {
    let shards = load_shards(shards)?;
    let format = Format::resolve(None, Some(out))?;
    let shard_format = &shards[0].1.format;
    if format.extension() != shard_format {
        return Err(SweepError::Shard(format!(
            "-o {}: the shards are {shard_format}, the output is {}",
            out.display(),
            format.extension()
        )));
    }
    let mut file = AtomicFile::create(out)?;
    match format {
        Format::Csv => {
            let target = out.display().to_string();
            let mut header: Option<Vec<u8>> = None;
            for (path, _) in &shards {
                let bytes = read(path)?;
                if header.is_none() {
                    let end = bytes
                        .iter()
                        .position(|&b| b == b'\n')
                        .map(|i| i + 1)
                        .unwrap_or(bytes.len());
                    let first = bytes[..end].to_vec();
                    file.file()
                        .write_all(&first)
                        .map_err(|e| SweepError::io(format!("writing {target}"), e))?;
                    header = Some(first);
                }
                let body = csv_body(path, &bytes, header.as_deref().unwrap_or_default())?;
                file.file()
                    .write_all(body)
                    .map_err(|e| SweepError::io(format!("writing {target}"), e))?;
            }
            file.commit()
        }
        Format::Mcap => {
            // Every shard's chunks are checked once, before any is streamed.
            let buffers: Vec<Vec<u8>> = shards
                .iter()
                .map(|(path, _)| {
                    let buffer = read(path)?;
                    check_chunk_sizes(&buffer)
                        .map_err(|e| SweepError::Shard(format!("{}: {e}", path.display())))?;
                    Ok(buffer)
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
                let reading = || format!("reading {}", path.display());
                for message in
                    mcap::MessageStream::new(buffer).map_err(|e| mcap_error(reading(), e))?
                {
                    let message = message.map_err(|e| mcap_error(reading(), e))?;
                    writer.message(index, &message.data)?;
                    index += 1;
                }
                if index != manifest.end {
                    return Err(SweepError::Shard(format!(
                        "{}: holds {} messages, its manifest says {}",
                        path.display(),
                        index - manifest.start,
                        manifest.rows
                    )));
                }
            }
            writer.close()
        }
        Format::Parquet => merge_parquet(file, &shards),
    }
}

/// Decodes every shard and writes its rows again with the unsharded file's chunking (row groups
/// counted from the first row), the first shard's schema and its metadata made whole.
fn merge_parquet(file: AtomicFile, shards: &[(PathBuf, Manifest)]) -> Result<()> {
    let mut file = Some(file);
    let mut writer = None;
    let mut first_schema = None;
    for (path, manifest) in shards {
        let table = read_table(path)?;
        let schema = match &first_schema {
            None => {
                let mut metadata = table.metadata.clone();
                metadata.insert("shard".to_string(), "whole".to_string());
                metadata.insert("range_start".to_string(), "0".to_string());
                metadata.insert("range_end".to_string(), manifest.total.to_string());
                let total = manifest.total;
                metadata.insert("total".to_string(), total.to_string());
                first_schema = Some(table.schema.clone());
                writer = Some(ParquetWriter::create(
                    file.take().expect("one output file"),
                    table.schema.clone(),
                    &[],
                    &metadata,
                )?);
                table.schema.clone()
            }
            Some(schema) => schema.clone(),
        };
        if table.schema != schema {
            return Err(SweepError::Shard(format!(
                "{}: its columns differ from the first shard's",
                path.display()
            )));
        }
        if table.rows as u64 != manifest.rows {
            return Err(SweepError::Shard(format!(
                "{}: holds {} rows, its manifest says {}",
                path.display(),
                table.rows,
                manifest.rows
            )));
        }
        let writer = writer.as_mut().expect("created with the first shard");
        for batch in &table.batches {
            let chunks = batch
                .columns()
                .iter()
                .zip(schema.fields())
                .map(|(array, field)| chunk_of(array.as_ref(), field.name()))
                .collect::<Result<Vec<_>>>()?;
            writer.append(chunks)?;
        }
    }
    writer
        .ok_or_else(|| SweepError::Shard("merge: no shard files given".to_string()))?
        .close()
}

type McapHeader = (
    String,
    String,
    String,
    std::collections::BTreeMap<String, String>,
);

/// The topic, schema name, schema text and `hevis` metadata of a shard whose chunks
/// [`check_chunk_sizes`] has passed.
fn mcap_header(path: &Path, buffer: &[u8]) -> Result<McapHeader> {
    let mut meta = None;
    let mut channel = None;
    let reading = || format!("reading {}", path.display());
    for record in mcap::read::LinearReader::new(buffer).map_err(|e| mcap_error(reading(), e))? {
        if let mcap::records::Record::Metadata(m) = record.map_err(|e| mcap_error(reading(), e))? {
            if m.name == "hevis" {
                meta = Some(m.metadata);
            }
        }
    }
    if let Some(message) = mcap::MessageStream::new(buffer)
        .map_err(|e| mcap_error(reading(), e))?
        .next()
    {
        channel = Some(message.map_err(|e| mcap_error(reading(), e))?.channel);
    }
    let meta = meta.ok_or_else(|| {
        SweepError::Shard(format!("{}: no hevis metadata record", path.display()))
    })?;
    let channel =
        channel.ok_or_else(|| SweepError::Shard(format!("{}: no messages", path.display())))?;
    let schema = channel.schema.as_ref().ok_or_else(|| {
        SweepError::Shard(format!("{}: the channel has no schema", path.display()))
    })?;
    Ok((
        channel.topic.clone(),
        schema.name.clone(),
        String::from_utf8_lossy(&schema.data).to_string(),
        meta,
    ))
}
