"""Shared fixtures of the Python package's tests: the repository's reference data and the
command-line binary whose output ``hevis.sweep`` must reproduce."""
import csv
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"


def read_table(name):
    """``tests/data/NAME`` as (header, rows of texts)."""
    with open(DATA / name, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="session")
def hevis_cli():
    """The ``hevis`` binary: ``$HEVIS_CLI``, else the workspace's release build (built with
    cargo if it is missing, as ``cargo test --workspace --release`` leaves it)."""
    given = os.environ.get("HEVIS_CLI")
    if given:
        return given
    binary = ROOT / "target" / "release" / "hevis"
    if not binary.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.skip("no hevis binary and no cargo to build it (set HEVIS_CLI)")
        subprocess.run(
            [cargo, "build", "--release", "-p", "hevis-cli"], cwd=ROOT, check=True
        )
    return str(binary)
