"""Reads a hevis sweep's Parquet file with pyarrow and with polars and checks every cell against
the CSV of the same sweep: two independent readers must see the same table as the CSV reader.

Usage: python3 scripts/check_parquet_with_python.py [path/to/hevis] [SWEEP FLAGS...]
(needs `pip install pyarrow polars`; not part of the test suite, which reads Parquet with the
Rust parquet crate). Without flags it sweeps the stack model over 1e5 points (analytic) and over a few points of
both methods (so the finite-element outputs are empty on some rows), and prints the sizes and
times too.

A CSV cell and a Parquet cell are equal when: the CSV's empty field is a null; a number parses
to the same double (hevis writes the shortest text that round-trips); a choice or the status is
the same string (pyarrow reads choices as dictionary<int32, utf8>, polars as categoricals;
both are cast to strings first).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import time

import polars as pl
import pyarrow.parquet as pq

hevis = sys.argv[1] if len(sys.argv) > 1 else "target/release/hevis"
# Without flags: a 1e5-point analytic stack sweep (the `model` choice column, outputs empty where
# no equilibrium exists) and a small sweep over both methods (the finite-element columns empty
# on the analytic rows); finite elements take ~0.1 s a point, so that one stays small.
runs = [sys.argv[2:]] if len(sys.argv) > 2 else [
    ["stack", "--b-over-a", "lin:0.2:0.8:50", "--d-over-c", "lin:0.1:0.9:40", "--e-mm", "lin:5:30:50"],
    ["stack", "--b-over-a", "lin:0.3:0.7:3", "--d-over-c", "0.3", "--e-mm", "list:10,20",
     "--model", "list:analytic,fem"],
]


def same(text, value):
    if value is None:
        return text == ""
    if isinstance(value, str):
        return text == value
    if isinstance(value, bool):
        return text == str(value).lower()
    x = float(text) if text != "" else None
    if x is None:
        return False
    return x == value or (math.isnan(x) and math.isnan(value))


def check(flags):
    print("hevis sweep " + " ".join(flags))
    with tempfile.TemporaryDirectory() as tmp:
        csv_path, parquet_path = f"{tmp}/sweep.csv", f"{tmp}/sweep.parquet"
        times = {}
        for path in (csv_path, parquet_path):
            start = time.perf_counter()
            subprocess.run([hevis, "sweep", *flags, "-q", "-o", path], check=True)
            times[path] = time.perf_counter() - start
        sizes = {p: os.path.getsize(p) for p in (csv_path, parquet_path)}
        with open(csv_path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            rows = list(reader)
        arrow = pq.read_table(parquet_path)
        row_groups = pq.ParquetFile(parquet_path).num_row_groups
        # The run's metadata is the file's key-value metadata (pyarrow: ParquetFile.metadata;
        # polars: read_parquet_metadata), beside the ARROW:schema entry.
        file_metadata = pq.ParquetFile(parquet_path).metadata.metadata or {}
        metadata = {k.decode(): v.decode() for k, v in file_metadata.items()
                    if k != b"ARROW:schema"}
        polars_metadata = pl.read_parquet_metadata(parquet_path)
        arrow_columns = {}
        for name in arrow.column_names:
            column = arrow.column(name)
            if str(column.type).startswith("dictionary"):
                column = column.cast("string")
            arrow_columns[name] = column.to_pylist()
        frame = pl.read_parquet(parquet_path)
        polars_columns = {}
        for name in frame.columns:
            series = frame[name]
            if series.dtype in (pl.Categorical, pl.Enum):
                series = series.cast(pl.String)
            polars_columns[name] = series.to_list()

    failures = []
    wanted = {"hevis_version", "command_line", "spec", "spec_hash", "seed", "shard", "range_start",
              "range_end", "total"}
    if not wanted <= set(metadata):
        failures.append(f"metadata keys {sorted(metadata)} lack {sorted(wanted - set(metadata))}")
    if any(polars_metadata.get(k) != v for k, v in metadata.items()):
        failures.append("polars reads other metadata than pyarrow")
    if header != arrow.column_names:
        failures.append(f"pyarrow columns {arrow.column_names} != CSV header {header}")
    if header != frame.columns:
        failures.append(f"polars columns {frame.columns} != CSV header {header}")
    for reader, columns in (("pyarrow", arrow_columns), ("polars", polars_columns)):
        mismatches = 0
        for c, name in enumerate(header):
            values = columns.get(name)
            if values is None or len(values) != len(rows):
                failures.append(f"{reader}: column {name} missing or of the wrong length")
                continue
            for r, row in enumerate(rows):
                if not same(row[c], values[r]):
                    if mismatches < 5:
                        failures.append(f"{reader}: row {r + 1} column {name}: CSV '{row[c]}', Parquet {values[r]!r}")
                    mismatches += 1
        print(f"{reader}: {len(rows)} rows x {len(header)} columns, {mismatches} mismatching cells")
    nulls = sum(v is None for values in arrow_columns.values() for v in values)
    types = sorted({f"{f.name}:{f.type}" for f in arrow.schema if not str(f.type) == "double"})
    print(f"nulls: {nulls}; non-double columns: {', '.join(types)}")
    print(f"row groups: {row_groups}; metadata keys: {sorted(metadata)}")
    print(f"CSV {sizes[csv_path] / 1e6:.1f} MB in {times[csv_path]:.2f} s; Parquet "
          f"{sizes[parquet_path] / 1e6:.1f} MB in {times[parquet_path]:.2f} s; size ratio "
          f"{sizes[parquet_path] / sizes[csv_path]:.3f}")
    for failure in failures:
        print(failure, file=sys.stderr)
    return failures


all_failures = []
for flags in runs:
    all_failures += check(flags)
sys.exit(1 if all_failures else 0)
