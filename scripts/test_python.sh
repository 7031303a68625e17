#!/usr/bin/env bash
# The Python package's tests: a virtual environment under target/, numpy and pytest from pip's
# package index, the package built from python/ by `pip install ./python` (maturin, in the
# workspace's target/, so it reuses the dependencies `cargo test --workspace --release` built:
# only pyo3 and the extension are compiled again), then pytest on python/tests.
# sweep and optimize are compared with the `hevis` binary of `cargo test --workspace --release`
# (target/release/hevis; built here if it is missing; HEVIS_CLI overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
VENV="${HEVIS_VENV:-target/pyvenv}"
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet numpy pytest
"$VENV/bin/python" -m pip install --quiet --force-reinstall --no-deps ./python
"$VENV/bin/python" -m pytest -q python/tests "$@"
