#!/usr/bin/env python3
"""Design files as other tools write them, for hevis's `--design FILE.parquet` reader.

pyarrow (and pandas and polars through it or alike) compress Parquet with snappy by default;
gzip, lz4 and zstd are the other common codecs, and pandas writes choices as dictionary
columns and whole numbers as int64. This writes the same three design points of the test
model in crates/sweep/tests/design_file.rs once per codec into tests/data/, so the test reads
files hevis did not write.

    python scripts/reference_design_parquet.py   # needs pyarrow
"""
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

OUT = Path(__file__).resolve().parent.parent / "tests" / "data"


def main() -> None:
    table = pa.table(
        {
            "material": pa.array(["aluminium", "steel", "steel"]).dictionary_encode(),
            "length_mm": pa.array([300.0, 100.0, 250.5], pa.float64()),
            "segments": pa.array([4, 2, 7], pa.int64()),
        }
    )
    for codec in ["snappy", "gzip", "lz4", "zstd", "none"]:
        path = OUT / f"design_pyarrow_{codec}.parquet"
        pq.write_table(table, path, compression=codec)
        print(path.relative_to(OUT.parent.parent), path.stat().st_size, "bytes")


if __name__ == "__main__":
    main()
