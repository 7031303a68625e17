#!/usr/bin/env python3
"""Reference mutual inductances of coaxial thick coils; writes tests/data/mutual_inductance_reference.csv.

Columns: ri1,ro1,h1,z1,n1,ri2,ro2,h2,z2,n2,M_H  (SI: radii, heights and centre heights in m, M in
H; mu0 = 4 pi 1e-7 exactly). Coil k has n_k turns spread uniformly over the rectangle
ri_k <= r <= ro_k, |z - z_k| <= h_k / 2; positive current in both circulates the same way.

Method (none of it uses the cel closed forms under test): Neumann's double integral over the two
windings,
    M = (mu0/4pi) n1 n2 / (A1 A2) int_A1 int_A2 oint oint dl1.dl2 / dist,   A_k = h_k (ro_k - ri_k),
which for coaxial circular filaments of radii r1, r2 at heights z1, z2 is
    (mu0/2) r1 r2 int_0^2pi cos(phi) / sqrt(rho^2 + (z1 - z2)^2) dphi,   rho^2 = r1^2 + r2^2 - 2 r1 r2 cos(phi).
The two z-integrals are done analytically: with G(u) = u asinh(u/rho) - sqrt(rho^2 + u^2) (a second
antiderivative of 1/sqrt(rho^2 + u^2), even in u),
    int int dz1 dz2 / dist = G(t1 - b2) - G(t1 - t2) - G(b1 - b2) + G(b1 - t2)
(t = top, b = bottom), whose four coefficients sum to zero. The r2-integral is done analytically
with the antiderivative F_r2 of reference_inductance.py (it integrates r2 [G(u) + rho]; the rho parts
cancel because the coefficients sum to zero), which leaves
    M = mu0 n1 n2 / (A1 A2) int_0^pi cos(phi) int_ri1^ro1 r1 sum_i c_i [F(ro2; u_i) - F(ri2; u_i)] dr1 dphi,
evaluated with mpmath's tanh-sinh quadrature at 25 significant digits, the r1-range split at
ri2, ro2 and ri2/cos(phi), ro2/cos(phi) where they fall inside it (near-singular points for small
phi), the phi-range at pi/6 and pi/2.

Check (printed): a coil paired with itself reproduces the self-inductance that
reference_inductance.py writes (same formula with u = h, 0, 0, -h), and the same computation at
33 digits changes every value by less than 1e-18 relative (--cross-check). Runtime: a few minutes
on one core.
"""
import argparse
import csv
import pathlib
import sys
import time

import mpmath as mp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from reference_inductance import F_r2  # noqa: E402

DPS = 25
MU0 = 4 * mp.pi * mp.mpf(10) ** -7

DAMPER = ("0.0204", "0.02427", "0.0084666666666666667")
PAIRS = [
    # (ri, ro, h, z, turns) of coil 1, of coil 2, note
    ((*DAMPER, "0", 245), (*DAMPER, "0.0084666666666666667", 245), "thesis damper coils, adjacent (touching)"),
    ((*DAMPER, "0", 245), (*DAMPER, "0.016933333333333333", 245), "thesis damper coils, two apart"),
    ((*DAMPER, "0", 245), (*DAMPER, "0.11853333333333333", 245), "thesis damper coils, fourteen apart"),
    (("0.015", "0.02", "0.01", "0", 300), ("0.01", "0.025", "0.005", "0.0125", 200), "separated, different radii"),
    (("0.005", "0.01", "0.02", "0", 400), ("0.012", "0.02", "0.01", "0.002", 300), "nested radially, overlapping in z"),
    (("0.01", "0.02", "0.01", "0", 100), ("0.015", "0.03", "0.01", "0.004", 150), "overlapping in r and z"),
    (("0.038", "0.06", "0.027", "-0.0155", 400), ("0.038", "0.06", "0.027", "0.0155", 400), "thesis actuator coils across a 4 mm gap"),
    (("0.015", "0.02", "0.01", "0", 300), ("0.015", "0.02", "0.01", "0", 300), "a coil with itself (= its self-inductance)"),
    (("0.01", "0.02", "0.01", "0", 100), ("0.005", "0.015", "0.02", "0.3", 100), "far apart (dipole regime)"),
]


def m_over_mu0(c1, c2):
    ri1, ro1, h1, z1 = (mp.mpf(x) for x in c1[:4])
    ri2, ro2, h2, z2 = (mp.mpf(x) for x in c2[:4])
    t1, b1 = z1 + h1 / 2, z1 - h1 / 2
    t2, b2 = z2 + h2 / 2, z2 - h2 / 2
    terms = [(1, t1 - b2), (-1, t1 - t2), (-1, b1 - b2), (1, b1 - t2)]

    def radial(phi):
        c, sn = mp.cos(phi), mp.sin(phi)

        def f(r1):
            s = r1 * sn
            acc = mp.mpf(0)
            for coeff, u in terms:
                u = abs(u)
                if u == 0:
                    continue  # F_r2 with u = 0 is identically zero
                acc += coeff * (F_r2(r1, c, s, u, ro2) - F_r2(r1, c, s, u, ri2))
            return r1 * acc

        pts = {ri1, ro1}
        for p in (ri2, ro2):
            if ri1 < p < ro1:
                pts.add(p)
            if c > 0 and ri1 < p / c < ro1:
                pts.add(p / c)
        return c * mp.quad(f, sorted(pts))

    area = h1 * (ro1 - ri1) * h2 * (ro2 - ri2)
    return mp.quad(radial, [0, mp.pi / 6, mp.pi / 2, mp.pi]) / area


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parent.parent / "tests" / "data"
                                         / "mutual_inductance_reference.csv"))
    ap.add_argument("--cross-check", action="store_true", help="also recompute at 33 digits")
    args = ap.parse_args()
    mp.mp.dps = DPS
    rows = []
    for c1, c2, note in PAIRS:
        t0 = time.time()
        # compute for the doubles written to the CSV, so the reference is exact for what a test reads
        c1 = tuple(mp.mpf(float(x)) for x in c1[:4]) + (c1[4],)
        c2 = tuple(mp.mpf(float(x)) for x in c2[:4]) + (c2[4],)
        m = MU0 * c1[4] * c2[4] * m_over_mu0(c1, c2)
        print(f"{note:48s} M = {mp.nstr(m, 20)} H  [{time.time() - t0:.0f} s]", file=sys.stderr)
        if args.cross_check:
            with mp.workdps(DPS + 8):
                again = MU0 * c1[4] * c2[4] * m_over_mu0(c1, c2)
            print(f"    at {DPS + 8} digits: relative difference {mp.nstr((again - m) / m, 2)}", file=sys.stderr)
        rows.append((c1, c2, m))
    with open(args.out, "w", newline="") as fh:
        wr = csv.writer(fh, lineterminator="\n")
        wr.writerow(["ri1", "ro1", "h1", "z1", "n1", "ri2", "ro2", "h2", "z2", "n2", "M_H"])
        for c1, c2, m in rows:
            wr.writerow([repr(float(x)) for x in c1[:4]] + [c1[4]] + [repr(float(x)) for x in c2[:4]] + [c2[4]]
                        + [repr(float(m))])


if __name__ == "__main__":
    main()
