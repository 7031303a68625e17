"""Side-by-side timing of the cylinder field: magpylib's getB against hevis's cylinder_field.

Generates 1e6 random points (seeded) around a cylinder magnet (radius 10 mm, height 20 mm,
polarization 1.3 T along z) and times, in one sitting on one machine:
  * magpylib: magpy.magnet.Cylinder(...).getB(points), one vectorized call, best of 3;
  * hevis: the Rust example `field_timing`, which reads the same points and times
    hevis_magnetics::field::cylinder_field_batch (the batch API, like getB) and the
    point-by-point cylinder_field over them, best of 3 each, and reports the largest difference
    to magpylib's values (relative to |B|).
Prints the per-point times and their ratio. Usage (from the repository root):
    python3 scripts/peer_magpylib_field.py [--simd portable|avx2|avx512]
--simd forces hevis's SIMD path (it sets HEVIS_SIMD for the Rust example, which prints the path
it ran on); without it hevis takes the best path the CPU has. HEVIS_FIELD_TIMING=PATH runs a
field_timing binary built beforehand instead of `cargo run`.
Needs numpy and magpylib (pip install magpylib); builds the example with cargo.
"""
import os
import subprocess
import sys
import tempfile
import time
import argparse

import magpylib as magpy
import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--simd", choices=["portable", "avx2", "avx512"], help="force hevis's SIMD path")
args = parser.parse_args()

N = 1_000_000
rng = np.random.default_rng(20261212)
# Cylindrical points: r in [0, 40) mm, z in [-40, 40) mm, random azimuth, mixed near/far.
r = rng.uniform(0.0, 0.04, N)
z = rng.uniform(-0.04, 0.04, N)
phi = rng.uniform(0.0, 2 * np.pi, N)
points = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])

magnet = magpy.magnet.Cylinder(polarization=(0, 0, 1.3), dimension=(0.02, 0.02))
best = float("inf")
for _ in range(3):
    t = time.perf_counter()
    b = magnet.getB(points)
    best = min(best, time.perf_counter() - t)
mag_ns = best / N * 1e9
br = (b[:, 0] * np.cos(phi) + b[:, 1] * np.sin(phi))
bz = b[:, 2]
print(f"magpylib {magpy.__version__}: getB on {N} points: {best:.3f} s, {mag_ns:.1f} ns per point")

with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "points.f64")
    np.column_stack([r, z, br, bz]).astype("<f8").tofile(path)
    prebuilt = os.environ.get("HEVIS_FIELD_TIMING")  # a field_timing binary built beforehand
    command = [prebuilt] if prebuilt else [
        "cargo", "run", "--release", "-q", "-p", "hevis-magnetics", "--example", "field_timing", "--"]
    out = subprocess.run(
        command + [path],
        check=True, capture_output=True, text=True,
        env=dict(os.environ, **({"HEVIS_SIMD": args.simd} if args.simd else {})),
    ).stdout
print(out.strip())
lines = [line for line in out.strip().splitlines() if "ns per point" in line]
point_ns = float(lines[0].split("ns per point")[0].split()[-1])
batch_ns = float(lines[1].split("ns per point")[0].split()[-1])
print(f"ratio magpylib / hevis per point: {mag_ns / batch_ns:.1f}x (batch), {mag_ns / point_ns:.1f}x (point by point)")
sys.exit(0)
