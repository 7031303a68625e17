"""Reads a hevis sweep's MCAP file with Python's `mcap` package and checks it against the CSV of
the same sweep: a second, independent reader must see the same rows.

Usage: python3 scripts/check_mcap_with_python.py [path/to/hevis]
(needs `pip install mcap`; not part of the test suite, which reads MCAP with the Rust mcap crate)
"""
import csv
import io
import json
import subprocess
import sys
import tempfile

from mcap.reader import make_reader

hevis = sys.argv[1] if len(sys.argv) > 1 else "target/release/hevis"
args = [hevis, "sweep", "stack", "--b-over-a", "lin:0.3:0.7:5", "--d-over-c", "list:0.1,0.4",
        "--e-mm", "lin:10:25:4", "-q"]
with tempfile.TemporaryDirectory() as tmp:
    path = f"{tmp}/sweep.mcap"
    subprocess.run(args + ["-o", path], check=True)
    rows = list(csv.DictReader(io.StringIO(subprocess.run(args, check=True, capture_output=True, text=True).stdout)))
    with open(path, "rb") as f:
        reader = make_reader(f)
        messages = [(m.log_time, json.loads(m.data)) for _, _, m in reader.iter_messages()]
        metadata = list(reader.iter_metadata())
mismatches = 0
for (_, message), row in zip(messages, rows):
    for key, text in row.items():
        value = message[key]
        same = text == "" if value is None else (value == text if isinstance(value, str) else float(text) == value)
        mismatches += not same
increasing = all(a[0] < b[0] for a, b in zip(messages, messages[1:]))
print(f"{len(messages)} messages, {len(rows)} CSV rows, {mismatches} mismatching cells, "
      f"log_time increasing: {increasing}, first log_time {messages[0][0]} ns")
print(f"metadata record '{metadata[0].name}': {sorted(metadata[0].metadata)}")
sys.exit(0 if mismatches == 0 and len(messages) == len(rows) and increasing else 1)
