//! CSV: one header row, one row per design point, shortest round-trip numbers, empty fields for
//! outputs that do not apply.

use super::{cell, AtomicFile, Block, BlockWriter, Cell, Encoder, Layout};
use crate::error::{Result, SweepError};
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

    /// Writes the same bytes the csv crate writes (numbers through ryu, text quoted only when it
    /// holds a comma, a quote or a line break), directly into one buffer: formatting is most
    /// of a sink's cost, and a design's inputs repeat from row to row, so each column keeps its
    /// last number's text and reuses it when the value repeats.
    fn encode(&self, block: &Block) -> Vec<u8> {
        let columns = self.layout.names.len();
        let mut out = Vec::with_capacity(block.rows() * 20 * columns);
        let mut number = ryu::Buffer::new();
        let mut last: Vec<(u64, Vec<u8>)> = vec![(u64::MAX, Vec::new()); columns];
        for r in 0..block.rows() {
            for (c, cached) in last.iter_mut().enumerate() {
                if c > 0 {
                    out.push(b',');
                }
                match cell(&self.layout, block, r, c) {
                    Cell::Number(x) => {
                        let bits = x.to_bits();
                        if cached.0 != bits {
                            cached.0 = bits;
                            cached.1.clear();
                            cached.1.extend_from_slice(number.format(x).as_bytes());
                        }
                        out.extend_from_slice(&cached.1);
                    }
                    Cell::Text(t) => write_text(&mut out, t),
                    Cell::Whole(n) => out.extend_from_slice(n.to_string().as_bytes()),
                    // A lone empty field would read as an empty line: quote it, as csv does.
                    Cell::Empty if columns == 1 => out.extend_from_slice(b"\"\""),
                    Cell::Empty => {}
                }
            }
            out.push(b'\n');
        }
        out
    }
}

/// A text field, quoted (with quotes doubled) only when it needs to be.
fn write_text(out: &mut Vec<u8>, text: &str) {
    if text
        .bytes()
        .any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r'))
    {
        out.push(b'"');
        for b in text.bytes() {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(text.as_bytes());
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
        let target = file.target().display().to_string();
        file.file()
            .write_all(header)
            .map_err(|e| SweepError::io(format!("writing {target}"), e))?;
        Ok(CsvWriter {
            sink: Destination::File(file),
        })
    }

    /// A writer on standard output that starts with the header. A reader that stops reading
    /// (`| head`) ends the run with [`SweepError::BrokenPipe`].
    pub fn to_stdout(header: &[u8]) -> Result<CsvWriter> {
        let mut out = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout());
        out.write_all(header)
            .map_err(|e| SweepError::io("writing to standard output", e))?;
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
                    .map_err(|e| SweepError::io(format!("writing {target}"), e))
            }
            Destination::Stdout(out) => out
                .write_all(&encoded)
                .map_err(|e| SweepError::io("writing to standard output", e)),
        }
    }

    fn finish(self: Box<Self>) -> Result<()> {
        match self.sink {
            Destination::File(f) => f.commit(),
            Destination::Stdout(mut out) => out
                .flush()
                .map_err(|e| SweepError::io("writing to standard output", e)),
        }
    }
}
