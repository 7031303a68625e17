//! CSV: one header row, one row per design point, shortest round-trip numbers, empty fields for
//! outputs that do not apply.

use super::{cell, AtomicFile, Block, BlockWriter, Cell, Encoder, Layout};
use anyhow::{Context, Result};
use std::io::Write;

/// Encodes blocks of rows as CSV lines (no header).
pub struct CsvEncoder {
    layout: Layout,
}

impl CsvEncoder {
    /// An encoder for `layout`.
    pub fn new(layout: Layout) -> CsvEncoder {
        CsvEncoder { layout }
    }

    /// The header line.
    pub fn header(&self) -> Vec<u8> {
        let mut writer = ::csv::Writer::from_writer(Vec::new());
        // Writing to a Vec cannot fail.
        let _ = writer.write_record(&self.layout.names);
        writer.into_inner().unwrap_or_default()
    }
}

impl Encoder for CsvEncoder {
    type Encoded = Vec<u8>;

    fn encode(&self, block: &Block) -> Vec<u8> {
        let mut writer = ::csv::WriterBuilder::new().from_writer(Vec::with_capacity(
            block.rows() * 24 * self.layout.names.len(),
        ));
        let mut number = ryu::Buffer::new();
        for r in 0..block.rows() {
            for c in 0..self.layout.names.len() {
                // Writing to a Vec cannot fail.
                let _ = match cell(&self.layout, block, r, c) {
                    Cell::Number(x) => writer.write_field(number.format(x)),
                    Cell::Text(t) => writer.write_field(t),
                    Cell::Empty => writer.write_field(""),
                };
            }
            let _ = writer.write_record(None::<&[u8]>);
        }
        writer.into_inner().unwrap_or_default()
    }
}

/// Writes a CSV table to a file (atomically) or to standard output.
pub struct CsvWriter {
    sink: Destination,
}

enum Destination {
    File(AtomicFile),
    Stdout(std::io::BufWriter<std::io::Stdout>),
}

impl CsvWriter {
    /// A writer that starts `file` with the header.
    pub fn to_file(mut file: AtomicFile, header: &[u8]) -> Result<CsvWriter> {
        file.file()
            .write_all(header)
            .with_context(|| format!("writing {}", file.target().display()))?;
        Ok(CsvWriter {
            sink: Destination::File(file),
        })
    }

    /// A writer on standard output that starts with the header.
    pub fn to_stdout(header: &[u8]) -> Result<CsvWriter> {
        let mut out = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout());
        out.write_all(header)
            .context("writing to standard output")?;
        Ok(CsvWriter {
            sink: Destination::Stdout(out),
        })
    }
}

impl BlockWriter<Vec<u8>> for CsvWriter {
    fn write(&mut self, encoded: Vec<u8>) -> Result<()> {
        match &mut self.sink {
            Destination::File(f) => {
                let target = f.target().display().to_string();
                f.file()
                    .write_all(&encoded)
                    .with_context(|| format!("writing {target}"))
            }
            Destination::Stdout(out) => out
                .write_all(&encoded)
                .context("writing to standard output"),
        }
    }

    fn finish(self: Box<Self>) -> Result<()> {
        match self.sink {
            Destination::File(f) => f.commit(),
            Destination::Stdout(mut out) => out.flush().context("writing to standard output"),
        }
    }
}
