#!/usr/bin/env python3
"""Reference self-inductances of coils with rectangular cross-section; writes inductance_reference.csv.

Columns: ri,ro,h,turns,L_H,method  (SI: radii and height in m, L in H; mu0 = 4 pi 1e-7 exactly, as in
the thesis and in hevis' magnetics crate). A coil is N turns spread uniformly over the rectangle
ri <= r <= ro, 0 <= z <= h; ri = ro is a thin current sheet (Lorenz's solenoid).

How each value is computed (none of it uses the cel closed forms W, U, V under test):

method "neumann_phi" (ri < ro): Neumann's formula for coaxial circular filaments of radii r1, r2
at heights z1, z2,
    M = (mu0/4pi) oint oint dl1.dl2/dist = (mu0/2) r1 r2 int_0^2pi cos(phi) / sqrt(rho^2 + (z1-z2)^2) dphi,
  averaged over both cross-sections, with the two z-integrals done analytically,
    int_0^h int_0^h dz1 dz2 / sqrt(rho^2 + (z1-z2)^2) = 2 [h asinh(h/rho) - sqrt(rho^2+h^2) + rho],
  rho^2 = r1^2 + r2^2 - 2 r1 r2 cos(phi), and the r2-integral done analytically (elementary
  antiderivative in x = r2 - r1 cos(phi), s = r1 sin(phi), see F_r2 below), which leaves
    L = mu0 N^2/(h^2 w^2) * 2 int_0^pi cos(phi) int_ri^ro r1 [F(ro) - F(ri)] dr1 dphi,   w = ro - ri,
  evaluated with mpmath's tanh-sinh quadrature at 25 significant digits, the r1-range split at
  r1 = ri/cos(phi) (where x = 0 at the lower r2 limit, a near-singularity for small phi) and the
  phi-range split at pi/6 and pi/2.
method "lorenz" (ri = ro = a): Lorenz's closed form for a current sheet, in Nagaoka's form
    L = mu0 pi a^2 N^2 K_N / h,  K_N = 4/(3 pi k') [ (k'^2/k^2)(K(k) - E(k)) + E(k) - k ],
    k = 2a/sqrt(4a^2 + h^2), k' = h/sqrt(4a^2 + h^2),
  with mpmath's K and E at 30 digits; cross-checked against the one-dimensional Neumann integral
  L = mu0 N^2 a^2/h^2 * int_0^2pi cos(phi) [h asinh(h/rho) - sqrt(rho^2+h^2) + rho] dphi.

Cross-checks (run with --cross-check, printed, not written): the Fourier-Bessel representation
  L = mu0 pi N^2/(h^2 w^2) int_0^inf S(k)^2 Z(k) dk  (L_over_mu0N2_bessel, IEEE double, numpy and
scipy), which agrees to <= 1.9e-13 for thick coils (1.2e-12 for the short ring coil, 1.2e-11 for
the 0.1 mm wall, whose S cancels; ~1e-9 for thin sheets, whose tail decays only like 1/K), and,
for the Brooks coil (square section c x c, mean radius a = 3c/2), the classical
figure L = 1.6994e-6 a N^2 H (a in m; Brooks and Turner 1912 as quoted in Grover, "Inductance
Calculations", 0.016994 a N^2 microhenry with a in cm; quoted here from memory), which the value
here, 1.69938e-6 a N^2, reproduces to its five figures.

Accuracy: the same computation at 33 digits changes the values by at most 2.1e-18 (printed by
--cross-check), and the independent Bessel route agrees to its own accuracy, so each L_H written
is within about 2e-18 relative of the exact value: the correctly rounded double or, rarely, its
neighbour. Runtime: about 3 minutes on one core
(about 8 with --cross-check).
"""
import argparse
import csv
import sys
import time

import mpmath as mp

DPS = 25
MU0 = 4 * mp.pi * mp.mpf(10) ** -7

COILS = [
    # ri, ro, h, turns, note
    ("0.015", "0.02", "0.01", 300, "hevis test coil"),
    ("0.02", "0.02", "0.01", 300, "thin sheet, short"),
    ("0.0175", "0.0175", "0.2", 1000, "thin sheet, long (h/a = 11.4)"),
    ("0.01", "0.02", "0.01", 100, "Brooks coil c = 10 mm"),
    ("0.01", "0.012", "0.2", 1000, "long thick solenoid"),
    ("0.005", "0.05", "0.002", 200, "flat pancake"),
    ("0.002", "0.03", "0.02", 500, "thick, small bore"),
    ("0", "0.01", "0.01", 100, "solid (no bore)"),
    ("0.038", "0.06", "0.027", 400, "thesis actuator stack coil (d+b = 38 mm, c = 60 mm, e = 27 mm)"),
    ("0.0204", "0.02427", "0.0084666666666666667", 245, "thesis damper coil (r_a = 20.4 mm, r_c, tau/3)"),
    ("0.02", "0.0201", "0.1", 500, "nearly thin wall (w/ri = 0.005)"),
    ("0.1", "0.105", "0.002", 50, "large short ring coil (h/ri = 0.02)"),
    ("0.01", "0.05", "0.0005", 100, "very flat pancake (h/w = 0.0125)"),
]


def F_r2(r1, c, s, h, r2):
    """Antiderivative in r2 of r2 * [h asinh(h/rho) - sqrt(rho^2+h^2) + rho], rho^2 = x^2 + s^2,
    x = r2 - c r1, s = r1 sqrt(1-c^2); terms independent of r2 (they cancel between the limits) dropped,
    logarithms written as asinh(x/.) so that no sum of nearly opposite terms is formed."""
    x = r2 - c * r1
    r2sq = x * x + s * s
    rho = mp.sqrt(r2sq)
    R = mp.sqrt(r2sq + h * h)
    ash = mp.asinh(h / rho) if rho != 0 else mp.mpf(0)  # multiplied by rho^2 or x, which vanish there
    sh = mp.sqrt(s * s + h * h)
    t_x_asinh = h / 2 * (r2sq * ash + h * R)                     # h int x asinh(h/rho) dx
    t_asinh = h * c * r1 * (x * ash + h * mp.asinh(x / sh)       # h c r1 int asinh(h/rho) dx
                            - (s * mp.atan(h * x / (s * R)) if s != 0 else 0))
    t_x_R = -R ** 3 / 3                                           # -int x R dx
    t_R = -c * r1 * (x * R + (s * s + h * h) * mp.asinh(x / sh)) / 2  # -c r1 int R dx
    t_x_rho = rho ** 3 / 3                                        # int x rho dx
    t_rho = c * r1 * (x * rho + (s * s * mp.asinh(x / s) if s != 0 else 0)) / 2  # c r1 int rho dx
    return t_x_asinh + t_asinh + t_x_R + t_R + t_x_rho + t_rho


def L_over_mu0N2_neumann(ri, ro, h):
    ri, ro, h = mp.mpf(ri), mp.mpf(ro), mp.mpf(h)
    w = ro - ri

    def radial(phi):
        c, sn = mp.cos(phi), mp.sin(phi)

        def f(r1):
            s = r1 * sn
            return r1 * (F_r2(r1, c, s, h, ro) - F_r2(r1, c, s, h, ri))

        pts = [ri, ro]
        if c > 0 and ri < ri / c < ro:
            pts = [ri, ri / c, ro]
        return c * mp.quad(f, pts)

    return 2 * mp.quad(radial, [0, mp.pi / 6, mp.pi / 2, mp.pi]) / (h * h * w * w)


def L_over_mu0N2_lorenz(a, h):
    a, h = mp.mpf(a), mp.mpf(h)
    with mp.workdps(30):
        k2 = 4 * a * a / (4 * a * a + h * h)
        k, kp = mp.sqrt(k2), h / mp.sqrt(4 * a * a + h * h)
        K, E = mp.ellipk(k2), mp.ellipe(k2)
        KN = 4 / (3 * mp.pi * kp) * ((kp ** 2 / k2) * (K - E) + E - k)
        return mp.pi * a * a * KN / h


def L_over_mu0N2_sheet_neumann(a, h):
    a, h = mp.mpf(a), mp.mpf(h)

    def g(phi):
        rho = 2 * a * mp.sin(phi / 2)
        return mp.cos(phi) * (h * mp.asinh(h / rho) - mp.sqrt(rho * rho + h * h) + rho)

    return 2 * a * a * mp.quad(g, [0, mp.pi / 2, mp.pi]) / (h * h)


# ---------------------------------------------------------------- Fourier-Bessel cross-check (double)


def _T(x):
    import scipy.special as sc
    return -x * sc.j0(x) + sc.itj0y0(x)[0]


def _S_of_k(k, ri, ro):
    import numpy as np
    import scipy.special as sc
    out = np.empty_like(k)
    small = k * ro < 4.0
    if ri == ro:
        return ro * sc.j1(k * ro)  # S / w for a thin sheet
    # small k: direct Gauss-Legendre in rho (J1 smooth), avoids the cancellation in T(k ro) - T(k ri)
    x, wts = np.polynomial.legendre.leggauss(40)
    rho = 0.5 * (ro - ri) * x + 0.5 * (ro + ri)
    ks = k[small][:, None]
    out[small] = (0.5 * (ro - ri) * wts[None, :] * rho[None, :] * sc.j1(ks * rho[None, :])).sum(axis=1)
    kl = k[~small]
    out[~small] = (_T(kl * ro) - _T(kl * ri)) / kl ** 2
    return out


def _Z_of_k(k, h):
    import numpy as np
    kh = k * h
    z = np.where(kh < 1e-2, h * h * (1 - kh / 3 + kh ** 2 / 12 - kh ** 3 / 60 + kh ** 4 / 360),
                 2 * (kh - 1 + np.exp(-np.minimum(kh, 700))) / np.maximum(k, 1e-300) ** 2)
    return z


def L_over_mu0N2_bessel(ri, ro, h, K_times_ro=3e4, nodes=16):
    """L / (mu0 N^2) by the Fourier-Bessel route in IEEE double (cross-check; see the module docstring):
    L/(mu0 N^2) = pi/(h^2 w^2) int_0^inf S(k)^2 Z(k) dk, S(k) = int_ri^ro rho J1(k rho) drho =
    [T(k ro) - T(k ri)]/k^2 with T(x) = -x J0(x) + int_0^x J0, Z(k) = 2 (k h - 1 + exp(-k h))/k^2;
    [0, K] by composite Gauss-Legendre on intervals of length pi/(2 ro) (1/h below k = 60/h), the tail from the
    non-oscillating asymptote S^2 ~ (ro+ri)/(pi k^3): 2h(ro+ri)/(3 pi K^3) - (ro+ri)/(2 pi K^4)."""
    import numpy as np
    w = ro - ri
    step = np.pi / (2 * ro)
    nint = int(np.ceil(K_times_ro / ro / step))
    K = nint * step
    x, wts = np.polynomial.legendre.leggauss(nodes)
    # panel edges: length pi/(2 ro), refined to 1/h where exp(-k h) still matters (long coils)
    fine = 1.0 / h
    edges = [0.0]
    while edges[-1] < K - 0.5 * step:
        e = edges[-1]
        edges.append(min(K, e + (min(step, fine) if e < 60.0 / h else step)))
    edges = np.array(edges)
    total = 0.0
    chunk = 20000
    for start in range(0, len(edges) - 1, chunk):
        a = edges[start:start + chunk + 1]
        lo, ln = a[:-1], np.diff(a)
        k = (lo[:, None] + 0.5 * ln[:, None] * (x[None, :] + 1)).ravel()
        wk = (0.5 * ln[:, None] * wts[None, :]).ravel()
        f = _S_of_k(k, ri, ro) ** 2 * _Z_of_k(k, h)
        total += np.dot(wk, f)  # float sum in order: deterministic
    if ri == ro:
        # S/w = a J1(ka): non-oscillating part of S^2/w^2 is a/(pi k); times 2h/k - 2/k^2 integrated
        tail = 2 * h * ro / (np.pi * K) - ro / (np.pi * K ** 2)
        return np.pi * (total + tail) / (h * h)
    tail = 2 * h * (ro + ri) / (3 * np.pi * K ** 3) - (ro + ri) / (2 * np.pi * K ** 4)
    return np.pi * (total + tail) / (h * h * w * w)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(__import__("pathlib").Path(__file__).resolve().parent.parent / "tests" / "data" / "inductance_reference.csv"))
    ap.add_argument("--cross-check", action="store_true", help="also run the Bessel route and the classical checks")
    args = ap.parse_args()
    mp.mp.dps = DPS
    rows = []
    for ri, ro, h, n, note in COILS:
        t0 = time.time()
        # compute for the doubles written to the CSV, so the reference is exact for what a test reads
        ri, ro, h = (mp.mpf(float(x)) for x in (ri, ro, h))
        if ri == ro:
            val = L_over_mu0N2_lorenz(ro, h)
            method = "lorenz"
            chk = L_over_mu0N2_sheet_neumann(ro, h)
            extra = f"1-D Neumann integral differs by {mp.nstr((chk - val) / val, 2)}"
        else:
            val = L_over_mu0N2_neumann(ri, ro, h)
            method = "neumann_phi"
            extra = ""
        L = MU0 * n * n * val
        rows.append((ri, ro, h, n, L, method))
        print(f"{note:70s} L = {mp.nstr(L, 20)} H  [{method}, {time.time() - t0:.0f} s] {extra}", file=sys.stderr)
        if args.cross_check:
            with mp.workdps(DPS + 8):
                again = L_over_mu0N2_lorenz(ro, h) if ri == ro else L_over_mu0N2_neumann(ri, ro, h)
            print(f"    same method at {DPS + 8} digits: relative difference {mp.nstr((again - val) / val, 2)}",
                  file=sys.stderr)
            b = L_over_mu0N2_bessel(float(ri), float(ro), float(h))
            print(f"    Bessel route (double): relative difference {float((b - val) / val):.2e}", file=sys.stderr)
            if note.startswith("Brooks"):
                a = (ri + ro) / 2
                grover = mp.mpf("1.6994e-6") * a * n * n
                print(f"    Brooks coil: L / (a N^2) = {mp.nstr(L / (a * n * n), 8)} H/m, Grover 1.6994e-6 "
                      f"(relative difference {mp.nstr((grover - L) / L, 2)})", file=sys.stderr)
    with open(args.out, "w", newline="") as fh:
        wr = csv.writer(fh, lineterminator="\n")
        wr.writerow(["ri", "ro", "h", "turns", "L_H", "method"])
        for ri, ro, h, n, L, method in rows:
            # inputs as the double nearest the decimal; L as the shortest round-trip double
            wr.writerow([repr(float(ri)), repr(float(ro)), repr(float(h)), n, repr(float(L)), method])


if __name__ == "__main__":
    main()
