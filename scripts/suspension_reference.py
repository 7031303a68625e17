"""Reference data for hevis-suspension's tests (run from the repository root):

- tests/data/suspension_quadrature.csv: unit-intensity variances of the three outputs of the
  quarter car (thesis eq 4.2, built here from the equations of motion, not from hevis) for the
  six rows of Tables 4.1/4.2, by adaptive scipy quadrature of |H(j w)|^2, over the full axis and
  over 0..200 rad/s. sigma^2 / W = (1/pi) int_lo^hi |H|^2 dw.
- tests/data/suspension_hv_sets.csv, tests/data/suspension_hv_values.csv: random point sets and
  their hypervolumes by pymoo's HV indicator (moocore), for testing hevis's hypervolume.
- tests/data/suspension_true_fronts.csv: hypervolume of each test problem's true Pareto front
  (ZDT1/2 and DTLZ2 analytic; ZDT3 from 2e6 points of its analytic front) with reference point 1.1.
"""
import numpy as np
from scipy.integrate import quad
from pymoo.indicators.hv import HV

ms, mu, kt = 362.7, 40.0, 182087.0
ROWS = [("conventional", 20053, 1388, 10, 0.0), ("not-optimized", 20053, 955.3, 10, 75),
        ("case 1", 9808.5, 189.7, 23.12, 197.55), ("case 2", 9161.1, 282.9, 31.60, 161.61),
        ("case 3", 13684.9, 154.9, 12.71, 180.81), ("case 4", 14032.8, 147.2, 13.28, 207.20)]
WN = [80.03, 989.0, 0.02108]
WD = [1.0, 78.92, 2412.0, 5614.0]


def responses(ks, cs, rc, kv, w, alpha=0.0025, ratio=0.3):
    """Responses to unit ground velocity at j w, solving eq 4.2 in the frequency domain."""
    s = 1j * w
    L, rt = alpha * rc, rc * (1 + ratio)
    k = ks + cs * s + kv**2 * s / (L * s + rt)   # total suspension impedance
    y = 1.0 / s                                   # ground displacement for unit velocity
    # [ms s^2 + k, -k; -k, mu s^2 + k + kt] [xs; xu] = [0; kt y]
    m = np.array([[ms * s**2 + k, -k], [-k, mu * s**2 + k + kt]])
    xs, xu = np.linalg.solve(m, np.array([0, kt * y]))
    acc = s**2 * xs * np.polyval(WN, s) / np.polyval(WD, s)
    fe = -kv**2 * s * (xs - xu) / (L * s + rt)
    return acc, xu - y, fe


def band_variance(row, which, lo, hi):
    f = lambda w: abs(responses(*row[1:], w)[which]) ** 2
    edges = [lo] + [e for e in np.geomspace(0.05, 5e4, 120) if lo < e < hi] + ([hi] if np.isfinite(hi) else [])
    total = sum(quad(f, a, b, limit=400, epsabs=0, epsrel=1e-13)[0] for a, b in zip(edges[:-1], edges[1:]))
    if not np.isfinite(hi):
        total += quad(f, edges[-1], np.inf, limit=400, epsabs=0, epsrel=1e-13)[0]
    return total / np.pi


with open("tests/data/suspension_quadrature.csv", "w") as out:
    out.write("design,ks,cs,rc,kv,lo_rad_s,hi_rad_s,var_weighted_accel,var_tyre_deflection,var_force\n")
    for row in ROWS:
        for lo, hi in [(0.0, np.inf), (0.0, 200.0), (2.0, 60.0)]:
            v = [band_variance(row, i, lo, hi) if (i < 2 or row[4] > 0) else 0.0 for i in range(3)]
            out.write(f"{row[0]},{row[1]},{row[2]},{row[3]},{row[4]},{lo!r},{hi!r},{v[0]!r},{v[1]!r},{v[2]!r}\n")

rng = np.random.default_rng(20261212)
with open("tests/data/suspension_hv_sets.csv", "w") as sets, open("tests/data/suspension_hv_values.csv", "w") as vals:
    sets.write("set,f1,f2,f3\n")
    vals.write("set,dim,r1,r2,r3,hv\n")
    for k in range(12):
        dim = 2 if k < 6 else 3
        n = [5, 20, 60, 200][k % 4]
        pts = rng.random((n, dim))
        if k % 3 == 0:  # points near a front plus dominated ones
            pts[: n // 2] /= np.linalg.norm(pts[: n // 2], axis=1)[:, None]
        ref = np.full(dim, 1.1)
        hv = HV(ref_point=ref)(pts)
        for p in pts:
            sets.write(f"{k}," + ",".join(repr(float(x)) for x in p) + ("" if dim == 3 else ",") + "\n")
        vals.write(f"{k},{dim},1.1,1.1,{'1.1' if dim == 3 else ''},{hv!r}\n")


def hv2d(f):
    # staircase area: sort by f1, running minimum of f2
    order = np.argsort(f[:, 0]); f = f[order]
    m = np.minimum.accumulate(f[:, 1])
    x = np.append(f[:, 0], 1.1)
    return float(np.sum((x[1:] - x[:-1]) * (1.1 - m)))


x = np.linspace(0, 1, 2_000_001)
zdt3 = np.stack([x, 1 - np.sqrt(x) - x * np.sin(10 * np.pi * x)], axis=1)
with open("tests/data/suspension_true_fronts.csv", "w") as out:
    out.write("problem,reference,hypervolume\n")
    out.write(f"zdt1,1.1,{0.1 + 2 / 3 + 0.11!r}\n")
    out.write(f"zdt2,1.1,{0.1 + 1 / 3 + 0.11!r}\n")
    out.write(f"zdt3,1.1,{hv2d(zdt3)!r}\n")
    out.write(f"dtlz2,1.1,{1.1**3 - np.pi / 6!r}\n")
print("written")
