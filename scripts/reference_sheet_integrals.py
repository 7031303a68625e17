#!/usr/bin/env python3
"""Reference values of W, U and U1(0) for coaxial current sheets; writes sheet_integrals_reference.csv.

Columns: R1_m, R2_m, d_m, W_m2, U_m3, U1_0_m3 (SI; the inputs are the doubles written).
Computed by mpmath quadrature (30 digits) of Maxwell's loop formula, independently of the cel
closed forms they test:
  Maxwell/mu0  m(t) = sqrt(R1 R2) [(2/k - k) K(k^2) - (2/k) E(k^2)],  k^2 = 4 R1 R2/((R1+R2)^2 + t^2)
               (K, E from Carlson's R_F, R_D with 1 - k^2 formed from the geometry),
  W(d)  = 2 int_0^d m(t) dt,
  U(d)  = int_0^d W = 2 int_0^d (d - t) m(t) dt,
  U1(0) = R1^2 R2^2 int_0^2pi sin^2(phi) / sqrt(R1^2 + R2^2 - 2 R1 R2 cos(phi)) dphi,
so that U1(d) = U(d) + U1(0) is the even antiderivative of W used in the face sums, and
(mu0 N1 N2 / h^2) U(h) is the mutual inductance of two coincident sheets of height h. The
t-range is split at |R1 - R2|/10, |R1 - R2| and 10 |R1 - R2| where those lie inside (0, d), the
scales on which m changes. The points cover equal, nearly equal (1e-12 relative) and very
different (1e-3) radii and d/R from 1e-6 to 1e4. Runtime: about two minutes.
"""
import csv
import mpmath as mp

mp.mp.dps = 30

POINTS = [  # R1, R2, d
    (0.02, 0.015, 0.01), (0.02, 0.015, 1e-6), (0.02, 0.015, 0.3), (0.02, 0.015, 200.0),
    (0.02, 0.02, 0.01), (0.02, 0.02, 1e-6), (0.02, 0.02, 2e-3), (0.02, 0.02, 0.5), (0.02, 0.02, 200.0),
    (0.02, 0.02 * (1 - 1e-12), 0.01), (0.02, 0.02 * (1 - 1e-8), 1e-5), (0.02, 0.0199, 1e-4),
    (0.05, 0.00005, 0.001), (0.05, 0.00005, 0.05), (0.00005, 0.05, 3.0),
    (0.06, 0.038, 0.027), (0.038, 0.06, 0.001), (0.005, 0.06, 0.0135),
    (0.1, 0.105, 0.002), (0.0204, 0.02427, 0.0084666666666666667),
]


def maxwell(R1, R2, t):
    d3s = (R1 + R2) ** 2 + t * t
    m = 4 * R1 * R2 / d3s
    m1 = ((R1 - R2) ** 2 + t * t) / d3s
    k = mp.sqrt(m)
    K = mp.elliprf(0, m1, 1)
    E = K - m / 3 * mp.elliprd(0, m1, 1)
    return mp.sqrt(R1 * R2) * ((2 / k - k) * K - 2 / k * E)


def breaks(R1, R2, d):
    g = abs(R1 - R2)
    return [mp.mpf(0)] + [x for x in (g / 10, g, 10 * g) if 0 < x < d] + [d]


def main():
    out = __import__("pathlib").Path(__file__).resolve().parent.parent / "tests" / "data" / "sheet_integrals_reference.csv"
    with open(out, "w", newline="") as fh:
        wr = csv.writer(fh, lineterminator="\n")
        wr.writerow(["R1_m", "R2_m", "d_m", "W_m2", "U_m3", "U1_0_m3"])
        for R1f, R2f, df in POINTS:
            R1f, R2f, df = float(R1f), float(R2f), float(df)
            R1, R2, d = mp.mpf(R1f), mp.mpf(R2f), mp.mpf(df)
            pts = breaks(R1, R2, d)
            W = 2 * mp.quad(lambda t: maxwell(R1, R2, t), pts)
            U = 2 * mp.quad(lambda t: (d - t) * maxwell(R1, R2, t), pts)
            # the integrand of U1(0) peaks at phi = 0 on a width |R1 - R2|/R: split there
            g = abs(R1 - R2) / max(R1, R2)
            phis = [mp.mpf(0)] + [x for x in (g, 10 * g) if 0 < x < mp.pi / 2] + [mp.pi / 2, mp.pi]
            U10 = 2 * R1 ** 2 * R2 ** 2 * mp.quad(
                lambda f: mp.sin(f) ** 2 / mp.sqrt((R1 - R2) ** 2 + 4 * R1 * R2 * mp.sin(f / 2) ** 2), phis)
            wr.writerow([repr(R1f), repr(R2f), repr(df), repr(float(W)), repr(float(U)), repr(float(U10))])


if __name__ == "__main__":
    main()
