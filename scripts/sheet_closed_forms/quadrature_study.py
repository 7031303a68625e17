"""Convergence of quadrature schemes for the thick-coil self-inductance
    L = mu0 N^2/(h^2 w^2) int int_[ri,ro]^2 V(r1, r2; h) dr1 dr2,   w = ro - ri,
with V evaluated in IEEE double by the cel closed form (coaxial_sheets.V_f64, the Rust kernel's
algorithm).

Part 1 compares schemes with n Gauss-Legendre nodes per direction (n^2 evaluations of V) against
inductance_reference.csv (independent Neumann-integral values):
  square     plain n x n Gauss-Legendre on the square (ignores the kink on the diagonal);
  triangle   2 int_ri^ro dr1 int_ri^r1 dr2  (inner integral split at r1, symmetry used);
  diag m=k   2 int_0^w du (w-u) int_0^1 V(s+u, s) dtau,  s = ri + (w-u) tau,  u = w t^k,
             Gauss-Legendre in t (n_u nodes) and in tau (n_s nodes).
Part 2 applies the recommended rule (diag m=3 with n_u, n_s, q chosen from h/w and w/ri, see
nodes_rule) to the reference coils and to 60 random coils checked against the independent
Fourier-Bessel route (reference_inductance.L_over_mu0N2_bessel, IEEE double, ~1e-13).

Run: python3 quadrature_study.py   (about a minute)
"""
import csv
import math
import random

import numpy as np

from coaxial_sheets import V_f64

MU0 = 4e-7 * math.pi


def gl01(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1), 0.5 * w


def square(ri, ro, h, n):
    t, w = gl01(n)
    wd = ro - ri
    r = ri + wd * t
    tot = 0.0
    for i in range(n):
        for j in range(i, n):
            tot += (1.0 if i == j else 2.0) * w[i] * w[j] * V_f64(r[i], r[j], h)
    return tot * wd * wd


def triangle(ri, ro, h, n):
    t, w = gl01(n)
    wd = ro - ri
    tot = 0.0
    for i in range(n):
        r1 = ri + wd * t[i]
        ell = r1 - ri
        tot += w[i] * ell * sum(w[j] * V_f64(r1, ri + ell * t[j], h) for j in range(n))
    return 2 * tot * wd


def diag(ri, ro, h, nu, ns, m=3, q=1):
    """Diagonal coordinates; u = w t^m; along the diagonal tau = sigma^q (q = 2 only for ri = 0)."""
    tu, wu = gl01(nu)
    ts, ws = gl01(ns)
    tau = ts ** q
    wtau = q * ts ** (q - 1) * ws
    wd = ro - ri
    tot = 0.0
    for i in range(nu):
        u = wd * tu[i] ** m
        du = wd * m * tu[i] ** (m - 1) * wu[i]
        ell = wd - u
        inner = 0.0
        for j in range(ns):
            s = ri + ell * tau[j]
            inner += wtau[j] * V_f64(s + u, s, h)
        tot += du * ell * inner
    return 2 * tot


def nodes_rule(ri, ro, h):
    """Node counts (n_u, n_s, q) for a relative error below 1e-10 (calibrated at 2e-11 by
    calibrate_rule.py): n_u from h/w, n_s and the map tau = sigma^q along the diagonal from w/ri."""
    wd = ro - ri
    nu = 12 if h >= wd else min(48, math.ceil(12 + 9 * math.log10(wd / h)))
    if ri == 0 or wd > 4 * ri:
        q = 2
        ns = 10 if wd <= 8 * ri else (12 if wd <= 16 * ri else 20)
    else:
        q = 1
        ns = next(n for lim, n in ((0.05, 3), (0.2, 4), (0.5, 5), (1.0, 6), (2.0, 7), (4.0, 10)) if wd <= lim * ri)
    return nu, ns, q


def L_rule(ri, ro, h):
    """L / (mu0 N^2) by the recommended rule, and the number of V evaluations."""
    if ri == ro:
        return V_f64(ro, ro, h) / (h * h), 1
    nu, ns, q = nodes_rule(ri, ro, h)
    return diag(ri, ro, h, nu, ns, 3, q) / (h * h * (ro - ri) ** 2), nu * ns


def main():
    rows = list(csv.DictReader(open("inductance_reference.csv")))
    ns = [4, 6, 8, 12, 16, 24]
    print("Part 1: relative error against n (n^2 evaluations of V; diag uses n_u = n_s = n)")
    for row in rows:
        ri, ro, h, N = float(row["ri"]), float(row["ro"]), float(row["h"]), int(row["turns"])
        if ri == ro:
            continue
        ref = float(row["L_H"]) / (MU0 * N * N) * h * h * (ro - ri) ** 2  # = int int V
        wr = (ro - ri) / ri if ri else math.inf
        print(f"\ncoil ri={ri} ro={ro} h={h}   (w/ri = {wr:.3g}, h/w = {h/(ro-ri):.3g})")
        print("n              " + " ".join(f"{n:>9d}" for n in ns))
        schemes = [("square", lambda n: square(ri, ro, h, n)), ("triangle", lambda n: triangle(ri, ro, h, n))]
        for m in (1, 2, 3):
            schemes.append((f"diag m={m}", lambda n, m=m: diag(ri, ro, h, n, n, m)))
        for name, f in schemes:
            print(f"{name:14s} " + " ".join(f"{abs(f(n) - ref) / ref:9.1e}" for n in ns))
        print("diag m=3, n_u = 32, n_s = 2, 3, 4, 6, 8, 12:",
              " ".join(f"{abs(diag(ri, ro, h, 32, n) - ref) / ref:8.1e}" for n in (2, 3, 4, 6, 8, 12)))

    print("\nPart 2: the recommended rule (diag m=3, n_u and n_s from nodes_rule)")
    print(f"{'ri':>8s} {'ro':>8s} {'h':>9s} {'h/w':>7s} {'w/ri':>7s} {'n_u':>4s} {'n_s':>4s} {'q':>2s} {'evals':>5s} {'rel.err':>9s}  reference")
    worst = 0.0
    for row in rows:
        ri, ro, h, N = float(row["ri"]), float(row["ro"]), float(row["h"]), int(row["turns"])
        ref = float(row["L_H"]) / (MU0 * N * N)
        val, ne = L_rule(ri, ro, h)
        e = abs(val - ref) / ref
        worst = max(worst, e)
        nu, nsn, q = nodes_rule(ri, ro, h) if ri != ro else (0, 0, 0)
        wr = (ro - ri) / ri if ri else math.inf
        hw = h / (ro - ri) if ro != ri else math.inf
        print(f"{ri:8.4g} {ro:8.4g} {h:9.4g} {hw:7.3g} {wr:7.3g} {nu:4d} {nsn:4d} {q:2d} {ne:5d} {e:9.1e}  csv ({row['method']})")
    from reference_inductance import L_over_mu0N2_bessel
    rnd = random.Random(7)
    for _ in range(60):
        ri = rnd.choice([0.0, rnd.uniform(0.001, 0.05), rnd.uniform(0.001, 0.05), rnd.uniform(0.001, 0.05)])
        wd = (ri if ri else 0.01) * 10 ** rnd.uniform(-1.3, 1.3)
        ro = ri + wd
        h = wd * 10 ** rnd.uniform(-1.6, 2)
        ref = L_over_mu0N2_bessel(ri, ro, h)
        val, ne = L_rule(ri, ro, h)
        e = abs(val - ref) / ref
        worst = max(worst, e)
        nu, nsn, q = nodes_rule(ri, ro, h)
        wr = wd / ri if ri else math.inf
        print(f"{ri:8.4g} {ro:8.4g} {h:9.4g} {h/wd:7.3g} {wr:7.3g} {nu:4d} {nsn:4d} {q:2d} {ne:5d} {e:9.1e}  Bessel route")
    print(f"worst relative error of the rule: {worst:.2e}")


if __name__ == "__main__":
    main()
