"""Side-by-side speed of one evaluation of the three suspension objectives (exact H2), for
notes/suspension-cli-README.md: the scipy peer (the 8-state cascade's Lyapunov equation by
scipy.linalg.solve_continuous_lyapunov, as in scripts/suspension_pymoo_compare.py) against
`hevis sweep suspension` over the same grid of designs, in one run on the same machine.

The grid: k_s over 40 values and c_s over 25 values in the thesis's bounds, k_v = 150,
R_c = 20 (1000 designs for scipy; hevis evaluates the same grid 100 times denser in c_s, 100 000
designs, so that process start is negligible), 60 mph, G_r = 64e-7. hevis writes the CSV to
/dev/null, so its time includes formatting every row. It also checks that both agree on a few
designs. Build first: cargo build --release -p hevis-cli. Run from the repository root:
python3 scripts/suspension_peer_timing.py
"""
import os
import resource
import subprocess
import time

import numpy as np
import scipy.linalg as sl

HEVIS = "target/release/hevis"
MS, MU, KT, G = 362.7, 40.0, 182087.0, 9.81
W = 2 * np.pi * 64e-7 * 26.8224
AW = np.array([[0, 1, 0], [0, 0, 1], [-5614.0, -2412.0, -78.92]])
BW = np.array([0, 0, 1.0])
CW = np.array([0.02108, 989.0, 80.03])


def objectives(ks, cs, rc, kv, alpha=0.0025, ratio=0.3):
    """(f1, f2, -power) by one 8-state Lyapunov equation (the same as the pymoo script's)."""
    L, rt, rl = alpha * rc, rc * (1 + ratio), ratio * rc
    A = np.array([[0, 1, 0, -1, 0], [-ks / MS, -cs / MS, 0, cs / MS, 1 / MS], [0, 0, 0, 1, 0],
                  [ks / MU, cs / MU, -KT / MU, -cs / MU, -1 / MU], [0, -kv**2 / L, 0, kv**2 / L, -rt / L]])
    B = np.array([0, 0, -1.0, 0, 0])
    AA = np.zeros((8, 8)); AA[:5, :5] = A; AA[5:, :5] = np.outer(BW, A[1]); AA[5:, 5:] = AW
    BB = np.zeros(8); BB[:5] = B
    P = sl.solve_continuous_lyapunov(AA, -np.outer(BB, BB))
    f1 = np.sqrt(W * CW @ P[5:, 5:] @ CW)
    f2 = KT / ((MS + MU) * G) * np.sqrt(W * P[2, 2])
    power = rl * W * P[4, 4] / kv**2
    return f1, f2, -power


def scipy_per_eval(ks, cs):
    """(wall, CPU) seconds per design."""
    start, cpu = time.perf_counter(), time.process_time()
    for k in ks:
        for c in cs:
            objectives(k, c, 20.0, 150.0)
    n = len(ks) * len(cs)
    return (time.perf_counter() - start) / n, (time.process_time() - cpu) / n


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def hevis_per_eval(threads, n_cs):
    """(wall, CPU) seconds per design of the whole process, CSV formatting included."""
    args = [HEVIS, "sweep", "suspension", "--ks", "lin:4000:30000:40", "--cs",
            f"lin:100:3000:{n_cs}", "--rc", "20", "--kv", "150", "--threads", str(threads), "-q"]
    start, cpu = time.perf_counter(), children_cpu()
    with open(os.devnull, "w") as sink:
        subprocess.run(args, check=True, stdout=sink)
    n = 40 * n_cs
    return (time.perf_counter() - start) / n, (children_cpu() - cpu) / n


def agreement():
    out = subprocess.run([HEVIS, "sweep", "suspension", "--ks", "list:4000,9808.5,30000", "--cs",
                          "list:100,189.7,3000", "--rc", "20", "--kv", "150",
                          "--columns", "ks,cs,ride_comfort,road_holding,power_W"],
                         check=True, capture_output=True, text=True).stdout.splitlines()[1:]
    worst = 0.0
    for line in out:
        ks, cs, f1, f2, p = map(float, line.split(","))
        g1, g2, g3 = objectives(ks, cs, 20.0, 150.0)
        worst = max(worst, abs(g1 / f1 - 1), abs(g2 / f2 - 1), abs(-g3 / p - 1))
    return worst


if __name__ == "__main__":
    ks = np.linspace(4000, 30000, 40)
    cs = np.linspace(100, 3000, 25)
    print(f"largest relative difference hevis/scipy on 9 designs: {agreement():.1e}")
    (w_scipy, c_scipy) = scipy_per_eval(ks, cs)
    print(f"scipy: {w_scipy * 1e6:.1f} us wall, {c_scipy * 1e6:.1f} us CPU per design (one thread)")
    for threads in (1, 2):
        w, c = hevis_per_eval(threads, 2500)
        print(f"hevis sweep, {threads} thread(s): {w * 1e6:.2f} us wall ({w_scipy / w:.0f}x), "
              f"{c * 1e6:.2f} us CPU ({c_scipy / c:.0f}x) per design")
    print(f"load average: {os.getloadavg()}")
