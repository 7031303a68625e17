"""The Python package's speed, side by side in one Python process (the README's "Python" rows).

1. ``hevis.cel`` on 1e6 values against the Rust ``cel_batch`` on the same arrays, timed in Rust
   inside this process (``hevis._hevis._time_cel_batch``: the kernel alone, no conversion,
   broadcasting or NaN scan). Inputs as in ``benches/kernels.rs``: kc in (0.01, 1], p of both
   signs (a quarter negative), c and s in [-1, 1].
2. ``hevis.cylinder_field`` against magpylib's ``getB`` on the same 1e6 points around one
   cylinder magnet (radius 10 mm, height 20 mm, polarization 1.3 T), and the largest difference
   of the two fields relative to |B|.
3. ``hevis.optimize("suspension")``, population 100, 200 generations, against pymoo's NSGA-II on
   the same problem written in Python (eq 4.18's objectives by scipy's Lyapunov solver, the same
   bounds), three seeds; both fronts scored by pymoo's HV at the reference (2.0, 0.4, 0.0) of
   (ride comfort, road holding, -power).

Every timing is the best (kernels) or the median (optimisation) of a few runs, single-threaded
for the kernels (as magpylib and cel_batch are) and with hevis's default threads for optimize.
Needs numpy, the package (``pip install ./python``), magpylib, pymoo and scipy. Usage, from the
repository root: ``python scripts/python_speed.py [--skip-pymoo]``.
"""
import os
import platform
import statistics
import sys
import time

import numpy as np

import hevis
from hevis import _hevis

N = 1_000_000

# The suspension problem in Python, as scripts/suspension_pymoo_compare.py writes it: the quarter
# car with the thesis's masses and road, exact H2 objectives from scipy's Lyapunov solver.
MS, MU, KT, G = 362.7, 40.0, 182087.0, 9.81
W = 2 * np.pi * 64e-7 * 26.8224
AW = np.array([[0, 1, 0], [0, 0, 1], [-5614.0, -2412.0, -78.92]])
BW = np.array([0, 0, 1.0])
CW = np.array([0.02108, 989.0, 80.03])


def objectives(ks, cs, rc, kv, alpha=0.0025, ratio=0.3):
    import scipy.linalg as sl

    L, rt, rl = alpha * rc, rc * (1 + ratio), ratio * rc
    A = np.array([[0, 1, 0, -1, 0], [-ks / MS, -cs / MS, 0, cs / MS, 1 / MS], [0, 0, 0, 1, 0],
                  [ks / MU, cs / MU, -KT / MU, -cs / MU, -1 / MU],
                  [0, -kv**2 / L, 0, kv**2 / L, -rt / L]])
    B = np.array([0, 0, -1.0, 0, 0])
    AA = np.zeros((8, 8))
    AA[:5, :5] = A
    AA[5:, :5] = np.outer(BW, A[1])
    AA[5:, 5:] = AW
    BB = np.zeros(8)
    BB[:5] = B
    P = sl.solve_continuous_lyapunov(AA, -np.outer(BB, BB))
    f1 = np.sqrt(W * CW @ P[5:, 5:] @ CW)
    f2 = KT / ((MS + MU) * G) * np.sqrt(W * P[2, 2])
    power = rl * W * P[4, 4] / kv**2
    return f1, f2, -power


def best_of(f, repeats):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def cpu_flags():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = line.split()
                    return [x for x in ("avx2", "fma", "avx512f") if x in flags]
    except OSError:
        pass
    return []


def cel_rows():
    rng = np.random.default_rng(0x5EED)
    kc = 10.0 ** rng.uniform(-2.0, 0.0, N)
    mag = 10.0 ** rng.uniform(-2.0, 2.0, N)
    p = np.where(np.arange(N) % 4 == 0, -mag, mag)
    c = rng.uniform(-1.0, 1.0, N)
    s = rng.uniform(-1.0, 1.0, N)
    hevis.cel(kc, p, c, s)  # warm up
    rust, python = [], []
    # alternate the two, so drift of this shared machine hits both alike
    for _ in range(25):
        rust.append(_hevis._time_cel_batch(kc, p, c, s, 1))
        python.append(best_of(lambda: hevis.cel(kc, p, c, s), 1))
    rust, python = min(rust), min(python)
    print(f"cel, 1e6 values: hevis.cel {python * 1e3:.2f} ms ({python / N * 1e9:.2f} ns/value); "
          f"Rust cel_batch in this process {rust * 1e3:.2f} ms ({rust / N * 1e9:.2f} ns/value); "
          f"ratio {python / rust:.3f}x (goal <= 1.3x)", flush=True)


def field_rows():
    import magpylib as magpy

    rng = np.random.default_rng(20261212)
    r = rng.uniform(0.0, 0.04, N)
    z = rng.uniform(-0.04, 0.04, N)
    phi = rng.uniform(0.0, 2 * np.pi, N)
    points = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    magnet = magpy.magnet.Cylinder(polarization=(0, 0, 1.3), dimension=(0.02, 0.02))
    b = magnet.getB(points)
    hevis.cylinder_field(0.01, 0.02, 1.3, r, z)
    mag, ours = [], []
    for _ in range(3):
        mag.append(best_of(lambda: magnet.getB(points), 1))
        ours.append(best_of(lambda: hevis.cylinder_field(0.01, 0.02, 1.3, r, z), 1))
    mag, ours = min(mag), min(ours)
    br, bz = hevis.cylinder_field(0.01, 0.02, 1.3, r, z)
    mbr = b[:, 0] * np.cos(phi) + b[:, 1] * np.sin(phi)
    scale = np.hypot(b[:, 2], mbr)
    diff = np.max(np.hypot(br - mbr, bz - b[:, 2]) / scale)
    print(f"cylinder field, 1e6 points: hevis.cylinder_field {ours * 1e3:.1f} ms "
          f"({ours / N * 1e9:.1f} ns/point); magpylib {magpy.__version__} getB {mag * 1e3:.1f} ms "
          f"({mag / N * 1e9:.1f} ns/point); ratio {mag / ours:.1f}x (goal >= 15x); "
          f"largest difference {diff:.1e} of |B|", flush=True)


def optimize_rows():
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize
    import pymoo

    class Suspension(Problem):
        def __init__(self):
            super().__init__(n_var=4, n_obj=3, xl=np.array([4000, 100, 4, 18.0]),
                             xu=np.array([30000, 3000, 50, 300.0]))

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = np.array([objectives(*x) for x in X])

    hv = HV(ref_point=np.array([2.0, 0.4, 0.0]))
    runs = []
    for seed in (1, 2, 3):
        t = time.perf_counter()
        res = minimize(Suspension(), NSGA2(pop_size=100), ("n_gen", 200), seed=seed, verbose=False)
        t_pymoo = time.perf_counter() - t
        hv_pymoo = hv(res.F)
        t = time.perf_counter()
        front = hevis.optimize("suspension", population=100, generations=200, seed=seed)
        t_hevis = time.perf_counter() - t
        f = np.stack([front["ride_comfort"], front["road_holding"], -front["power_W"]], axis=1)
        hv_hevis = hv(f)
        runs.append((t_pymoo, t_hevis, hv_pymoo, hv_hevis))
        print(f"  seed {seed}: pymoo {t_pymoo:.2f} s HV {hv_pymoo:.4f}; hevis.optimize "
              f"{t_hevis:.3f} s HV {hv_hevis:.4f}", flush=True)
    med = [statistics.median(x) for x in zip(*runs)]
    print(f"optimize suspension 100 x 200, medians of 3 seeds: hevis.optimize {med[1]:.3f} s, "
          f"pymoo {getattr(pymoo, '__version__', '?')} NSGA-II {med[0]:.2f} s, ratio {med[0] / med[1]:.1f}x "
          f"(goal >= 10x); hypervolume hevis {med[3]:.4f} against pymoo {med[2]:.4f}", flush=True)


if __name__ == "__main__":
    print(f"CPU: {cpu_name()} ({', '.join(cpu_flags())}), {os.cpu_count()} cores; "
          f"Python {platform.python_version()}, numpy {np.__version__}, hevis {hevis.__version__}",
          flush=True)
    cel_rows()
    field_rows()
    if "--skip-pymoo" not in sys.argv:
        optimize_rows()
