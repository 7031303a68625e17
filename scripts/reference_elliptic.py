#!/usr/bin/env python3
"""Reference tables for the complete elliptic integrals (issue 2).

Writes, under ``tests/data/``:

* ``elliptic_cel.csv`` (``kc,p,c,s,value,scale,region``): Bulirsch's generalized complete
  elliptic integral cel(kc, p, c, s) (thesis eq 5.9), Cauchy principal value for p < 0.
* ``elliptic_legendre.csv`` (``m,n,K,E,Pi,pi_scale,region``): K(m), E(m), Pi(n|m) with the
  parameter m = k^2 and characteristic n, in mpmath's conventions (``ellipk(m)``, ``ellipe(m)``,
  ``ellippi(n, m)``; for n > 1 the real principal value).
* ``elliptic_legendre_kc.csv`` (``kc,n,K,E,Pi,pi_scale,region``): the same integrals with the
  complementary modulus kc = sqrt(1 - m) as the input, for callers near m -> 1.

How each value is computed
--------------------------
Every input is an IEEE double chosen here with a seeded ``random.Random`` and passed to mpmath
exactly (``mpf(float)`` is exact). Every value is computed with Carlson's symmetric integrals,
evaluated by the duplication algorithm written out in ``mp_elliptic.py`` (see its docstring for
the formulas and why ``mpmath.elliprj`` itself is not used), at 50 significant digits, and then
recomputed at 80 digits; the script stops if the two disagree by more than 1e-40 of the
row's scale, so every stored value is correct to far more than double precision. Outputs are
rounded to nearest double (explicitly: ``float(mpf)`` truncates) and written shortest
round-trip; infinite expected values are written ``inf`` / ``-inf``.

- cel, p > 0: cel = c RF(0, kc^2, 1) + (s - p c)/3 RJ(0, kc^2, 1, p), after the substitution
  phi -> pi/2 - phi when p > 1 (formulas (A) and (B) of ``mp_elliptic.py``).
- cel, p < 0: the principal value by formula (C) of ``mp_elliptic.py``, an algebraic
  rearrangement of DLMF 19.20.14 (Carlson's transformation of RJ with a negative fourth argument
  to a positive one, p' = kc^2 (1 - p)/(kc^2 - p)); no quadrature across the pole.
- cel, p = 0 and s = 0: c RF(0, kc^2, 1) = c K. kc = 0 and s = 0: the closed form
  c * int_0^1 du / (1 - (1 - p) u^2) (atanh, atan or log; principal value for p < 0).
  Divergent rows (kc = 0 or p = 0 with s != 0) hold signed infinities: kc = 0 gives
  sign(s) sign(p) inf (log divergence at phi = pi/2; p = 0 counted as positive), p = 0 gives
  sign(s) inf.
- K(m) = RF(0, 1 - m, 1); E(m) = RF(0, 1 - m, 1) - m/3 RD(0, 1 - m, 1) (RD = RJ(.,.,., z));
  Pi(n|m) = cel(kc, 1 - n, 1, 1) with kc^2 = 1 - m formed exactly in mpmath (never rounded to a
  double), so m = 1 - 2^-53 is handled exactly. m = 1: K = inf, E = 1, Pi = +inf (n < 1 and
  n = 1) or -inf (n > 1: the principal value diverges to minus infinity, since
  Pi(n|m) = K(m) - Pi(m/n|m) ~ -K(m)/(n - 1)).

Scales (what a test multiplies its tolerance by)
-------------------------------------------------
- ``scale`` in elliptic_cel.csv: for p > 0, max(|c cel(kc,p,1,0)|, |s cel(kc,p,0,1)|) (the c and
  s parts); for p < 0, the maximum of the c and s parts (each a principal value) and of the four
  products of formula (C): |c kc^2 RF|, |s RF|, |s X|, |p c X|, each over (kc^2 - p), with
  X = kc^2 (1 - kc^2) RJ(0, kc^2, 1, p') / (3 (kc^2 - p)); for p = 0, s = 0 and kc = 0, s = 0,
  |value|; for c = s = 0, 0.
- ``pi_scale`` in the Legendre tables: |Pi| for n <= 1 (a sum of positive parts); for n > 1,
  the maximum of |K(m)| and |Pi(m/n|m)| (the two sides of DLMF 19.6.5,
  Pi(n|m) = K(m) - Pi(m/n|m)) and of the cel scale above for cel(kc, 1 - n, 1, 1).

Independent checks run by this script (it stops with an AssertionError if one fails)
----------------------------------------------------------------------------------
1. The Carlson routines against ``mpmath.elliprf`` / ``elliprj`` / ``elliprc`` at moderate
   arguments and RF(0, y, 1) against pi / (2 agm(sqrt(y), 1)) at every kc used.
2. Identity (A)/(B) against direct tanh-sinh quadrature of the defining integral (p > 0).
3. Formula (C) against a symmetric-excision quadrature of the principal value: with pole t0,
   PV = int_0^{t0/2} f + int_0^{t0/2} [f(t0 + u) + f(t0 - u)] du + int_{3 t0/2}^inf f, where the
   middle integrand (w(t0 - u) - w(t0 + u)) / (sqrt(-p) u), w = f (1 - sqrt(-p) t), is regular
   and is integrated by Gauss-Legendre (no node on the pole).
   The kc = 0, s = 0 closed forms against quadrature (symmetric excision for p < 0).
4. Formula (C) against the real part of mpmath's complex ``elliprj`` for p < 0 at moderate
   arguments and 100 digits (mpmath continues RJ to negative p; its real part is the principal
   value, but it keeps only about 60% of the working digits).
5. K, E, Pi against ``mpmath.ellipk``, ``ellipe``, ``ellippi`` at 60 digits wherever mpmath
   returns a finite value (for n > 1, mpmath's complex ``ellippi``, whose real part is the
   principal value, takes seconds to minutes a call, so it is compared only at three fixed
   moderate points), and every n > 1 row against DLMF 19.6.5,
   Pi(n|m) = K(m) - Pi(m/n|m), with both terms from mpmath.
6. Every row at 50 and at 80 digits (see above).
8. In each hard region (kc tiny/huge/log-spread/near 1, p near 0 of either sign, near -1, near
   -kc^2, large of either sign, cancelling c and s), the two rows with the most extreme kc and p
   (up to 300 working digits) against a quadrature over decade-spaced breakpoints at a precision
   that covers the cancellation between far-apart scales (for p < 0 the principal value of
   (h - h_inf)/(1 - q t^2), see ``cel_by_wide_quadrature``), to 1e-20 of the scale; this is
   what confirms the rows at kc = 1e-160 or p = -1e159 independently of formula (C).
7. Forty stored cel rows with moderate kc and p, read back from the CSV, against direct
   quadrature (tanh-sinh for p > 0, the excision of check 3 for p < 0): the stored double is
   within half an ulp (plus 1e-25 of its scale for the quadrature's own error) of the
   quadrature value: it is the correctly rounded value.

Run: ``python3 scripts/reference_elliptic.py`` (rewrites the three CSVs; deterministic).
"""

import csv
import math
import os
import random
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from mpmath import mp, mpf, sqrt, pi, quad, inf, agm, isinf, nstr  # noqa: E402
import mpmath  # noqa: E402

import mp_elliptic as me  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")

BASE_DPS = 50
CHECK_DPS = 80
AGREE = mpf(10) ** -40

# Rows whose value or scale would leave the normal double range are not stored: a test on a
# subnormal or overflowing double would measure the format, not the algorithm.
MAX_MAG = 1e300
MIN_SCALE = 1e-280


def cel_checked(kc, p, c, s):
    """(value, scale) of cel at BASE_DPS, verified against CHECK_DPS."""
    with mp.workdps(BASE_DPS):
        v1, s1 = me.cel_with_scale(kc, p, c, s)
    with mp.workdps(CHECK_DPS):
        v2, s2 = me.cel_with_scale(kc, p, c, s)
        if isinf(v2) or isinf(v1):
            assert v1 == v2, (kc, p, c, s, v1, v2)
            return v2, s2
        assert abs(v1 - v2) <= AGREE * max(abs(v2), s2), (kc, p, c, s, v1, v2)
        assert abs(s1 - s2) <= AGREE * s2, (kc, p, c, s, s1, s2)
        return +v2, +s2


def usable(value, scale):
    if isinf(value):
        return True
    if scale == 0:
        return value == 0
    return MIN_SCALE <= abs(scale) <= MAX_MAG and abs(value) <= MAX_MAG


# ---------------------------------------------------------------------------------------------
# Checks 1-4
# ---------------------------------------------------------------------------------------------


def check_carlson_routines():
    worst = mpf(0)
    with mp.workdps(50):
        for x, y, z in [(0, 0.3, 1), (0.2, 0.7, 3.0), (0, 4.0, 1), (1e-3, 1, 1e3)]:
            worst = max(worst, abs(me.rf(x, y, z) / mpmath.elliprf(x, y, z) - 1))
        for x, y, z, p in [(0, 0.3, 1, 0.7), (0.1, 0.3, 1, 2.5), (0, 0.3, 1, 1e-5), (0, 2, 1, 30)]:
            worst = max(worst, abs(me.rj(x, y, z, p) / mpmath.elliprj(x, y, z, p) - 1))
        for x, y in [(1, 0.5), (1, 3), (2, 2 * (1 + 1e-12)), (5, 1e-20)]:
            worst = max(worst, abs(me.rc(x, y) / mpmath.elliprc(x, y) - 1))
    assert worst < mpf(10) ** -45, worst
    return worst


def check_rf_agm(kcs):
    worst = mpf(0)
    with mp.workdps(60):
        for kc in kcs:
            if kc == 0 or not math.isfinite(kc):
                continue
            y = mpf(kc) ** 2
            worst = max(worst, abs(me.rf(0, y, 1) * 2 * agm(abs(mpf(kc)), 1) / pi - 1))
    assert worst < mpf(10) ** -50, worst
    return worst


def cel_by_quadrature(kc, p, c, s):
    """Direct quadrature of the t = tan(phi) form, for p > 0 (no pole)."""
    kc, p, c, s = mpf(kc), mpf(p), mpf(c), mpf(s)
    f = lambda t: (c + s * t * t) / ((1 + p * t * t) * sqrt((1 + t * t) * (1 + kc * kc * t * t)))
    pts = sorted({mpf(0), mpf(1), 1 / sqrt(p), 1 / kc})
    return quad(f, pts + [inf])


def cel_pv_by_excision(kc, p, c, s):
    """Symmetric-excision quadrature of the principal value for p < 0 (check 3)."""
    kc, p, c, s = mpf(kc), mpf(p), mpf(c), mpf(s)
    r = sqrt(-p)
    t0 = 1 / r

    def h(t):
        return (c + s * t * t) / sqrt((1 + t * t) * (1 + kc * kc * t * t))

    def f(t):
        return h(t) / ((1 - r * t) * (1 + r * t))

    def w(t):
        return h(t) / (1 + r * t)

    half = t0 / 2
    left_pts = sorted({mpf(0), t0 - half} | {x for x in (1 / kc, mpf(1)) if x < t0 - half})
    right_pts = [t0 + half] + sorted(x for x in {1 / kc, mpf(1), 2 * t0, 10 * t0} if x > t0 + half)
    i1 = quad(f, left_pts)
    i3 = quad(f, right_pts + [inf])
    i2 = quad(lambda u: (w(t0 - u) - w(t0 + u)) / (r * u), [0, half], method="gauss-legendre")
    return i1 + i2 + i3


def check_identity_positive():
    worst = mpf(0)
    cases = [
        (0.3, 0.01, 1.0, 0.0), (0.3, 0.01, 0.0, 1.0), (0.8, 0.5, 1.3, -0.4),
        (1.7, 2.0, -0.2, 0.9), (0.05, 100.0, 1.0, 1.0), (3.0, 7.5, 0.5, -2.0),
        (1.0, 1.0, 1.0, 1.0), (0.6, 1e4, -1.0, 3.0),
    ]
    with mp.workdps(40):
        for kc, p, c, s in cases:
            v, scale = me.cel_with_scale(kc, p, c, s)
            q = cel_by_quadrature(kc, p, c, s)
            worst = max(worst, abs(v - q) / scale)
    assert worst < mpf(10) ** -30, worst
    return worst


def check_pv_excision():
    worst = mpf(0)
    cases = [
        (0.3, -0.5, 1.0, 0.0), (0.3, -0.5, 0.0, 1.0), (0.8, -0.01, 1.3, -0.4),
        (1.7, -3.0, -0.2, 0.9), (0.5, -1.0, 1.0, 1.0), (2.5, -50.0, 0.5, -2.0),
        (0.9, -0.81, 1.0, 0.3), (0.2, -0.04000001, -0.7, 1.1),
    ]
    with mp.workdps(40):
        for kc, p, c, s in cases:
            v, scale = me.cel_with_scale(kc, p, c, s)
            q = cel_pv_by_excision(kc, p, c, s)
            worst = max(worst, abs(v - q) / scale)
    assert worst < mpf(10) ** -25, worst
    return worst


def check_kc_zero_closed_form():
    """cel(0, p, 1, 0) closed forms against quadrature of int_0^1 du / (1 - (1 - p) u^2)."""
    worst = mpf(0)
    with mp.workdps(40):
        for p in [0.25, 0.999, 1.5, 4.0, 1e-8, -0.5, -3.0, -1e-6]:
            p = mpf(p)
            f = lambda u: 1 / (1 - (1 - p) * u * u)
            if p > 0:
                q = quad(f, [0, 1])
            else:
                u0 = 1 / sqrt(1 - p)
                half = min(u0, 1 - u0) / 2
                q = (quad(f, [0, u0 - half]) + quad(f, [u0 + half, 1])
                     + quad(lambda v: f(u0 + v) + f(u0 - v), [0, half], method="gauss-legendre"))
            worst = max(worst, abs(me.cel_kc_zero_cos_part(p) / q - 1))
    assert worst < mpf(10) ** -30, worst
    return worst


def check_pv_mpmath_real_part():
    """cel(kc, p, 0, 1) = RJ(0, kc^2, 1, p)/3 for p < 0: compare with Re(mpmath.elliprj)."""
    # mpmath's continuation to negative p keeps only about 60% of the working digits, hence
    # the 100-digit working precision for a 1e-50 comparison.
    worst = mpf(0)
    with mp.workdps(100):
        for kc, p in [(0.3, -0.5), (0.8, -0.01), (1.7, -3.0), (0.5, -1.0), (2.5, -50.0)]:
            ours = 3 * me.cel(kc, p, 0.0, 1.0)
            theirs = mpmath.re(mpmath.elliprj(0, mpf(kc) ** 2, 1, p))
            worst = max(worst, abs(ours / theirs - 1))
    assert worst < mpf(10) ** -50, worst
    return worst


# ---------------------------------------------------------------------------------------------
# cel points
# ---------------------------------------------------------------------------------------------


def log_uniform(rng, lo, hi):
    return 10.0 ** rng.uniform(lo, hi)


def signed(rng, x):
    return x if rng.random() < 0.5 else -x


def random_cs(rng):
    """A (c, s) pair of mixed signs and kinds."""
    mode = rng.randrange(8)
    a = signed(rng, log_uniform(rng, -2, 2))
    b = signed(rng, log_uniform(rng, -2, 2))
    if mode == 0:
        return a, a
    if mode == 1:
        return 0.0, b
    if mode == 2:
        return a, 0.0
    if mode == 3:
        return a, -a
    if mode == 4:
        return 1.0, 1.0
    return a, b


def random_p(rng):
    mode = rng.randrange(6)
    if mode == 0:
        return 1.0
    if mode in (1, 2):
        return log_uniform(rng, -6, 6)
    if mode in (3, 4):
        return -log_uniform(rng, -6, 6)
    return rng.uniform(-3.0, 3.0)


def cel_points():
    rng = random.Random(20250201)
    pts = []

    def add(region, kc, p, c, s):
        pts.append((float(kc), float(p), float(c), float(s), region))

    for _ in range(200):
        add("kc_tiny", log_uniform(rng, -300, -100), random_p(rng), *random_cs(rng))
    for _ in range(200):
        add("kc_huge", log_uniform(rng, 100, 300), random_p(rng), *random_cs(rng))
    for _ in range(200):
        add("kc_logspread", log_uniform(rng, -100, 100), random_p(rng), *random_cs(rng))
    for _ in range(160):
        kc = 1.0 + signed(rng, log_uniform(rng, -15, -6))
        add("kc_near_1", kc, random_p(rng), *random_cs(rng))
    for _ in range(120):
        add("p_near_0_pos", log_uniform(rng, -3, 3), log_uniform(rng, -300, -6), *random_cs(rng))
    for _ in range(120):
        add("p_near_0_neg", log_uniform(rng, -3, 3), -log_uniform(rng, -300, -6), *random_cs(rng))
    for _ in range(160):
        p = -1.0 + signed(rng, log_uniform(rng, -12, -3))
        add("p_near_minus1", log_uniform(rng, -4, 4), p, *random_cs(rng))
    for _ in range(160):
        kc = log_uniform(rng, -3, 3) if rng.random() < 0.8 else log_uniform(rng, -100, 100)
        p = -(kc * kc) * (1.0 + signed(rng, log_uniform(rng, -15, -3)))
        add("p_near_minus_kc2", kc, p, *random_cs(rng))
    for _ in range(140):
        kc = log_uniform(rng, -3, 3) if rng.random() < 0.7 else log_uniform(rng, -150, 150)
        add("p_large_neg", kc, -log_uniform(rng, 3, 300), *random_cs(rng))
    for _ in range(140):
        kc = log_uniform(rng, -3, 3) if rng.random() < 0.7 else log_uniform(rng, -150, 150)
        add("p_large_pos", kc, log_uniform(rng, 3, 300), *random_cs(rng))
    for _ in range(80):
        a = signed(rng, log_uniform(rng, -2, 2))
        add("c_equals_s", log_uniform(rng, -5, 5), random_p(rng), a, a)
    for _ in range(80):
        add("c_zero", log_uniform(rng, -5, 5), random_p(rng), 0.0, signed(rng, log_uniform(rng, -2, 2)))
    for _ in range(80):
        add("s_zero", log_uniform(rng, -5, 5), random_p(rng), signed(rng, log_uniform(rng, -2, 2)), 0.0)
    for _ in range(60):
        add("p_zero_s_zero", log_uniform(rng, -300, 300), 0.0, signed(rng, log_uniform(rng, -2, 2)), 0.0)
    for _ in range(60):
        kc = rng.uniform(0.05, 1.0) if rng.random() < 0.5 else log_uniform(rng, -3, 3)
        add("legendre", kc, 1.0, 1.0, 1.0 if rng.random() < 0.5 else kc * kc)
    for _ in range(250):
        add("generic", rng.uniform(1e-3, 2.0), rng.uniform(-5.0, 5.0), rng.uniform(-2, 2), rng.uniform(-2, 2))
    # Negative kc: the integral depends on kc^2 only.
    for _ in range(20):
        add("kc_negative", -log_uniform(rng, -5, 5), random_p(rng), *random_cs(rng))
    # kc = 0 with s = 0: the closed form c * int_0^1 du / (1 - (1 - p) u^2).
    for p in [0.25, 0.5, 0.999, 1.0, 1.5, 4.0, 1e6, 1e-8, -0.5, -1.0, -3.0, -1e-8, -1e8,
              -1e300, 1e300, 1e-300, -1e-300]:
        add("kc_zero_s_zero", 0.0, p, signed(rng, log_uniform(rng, -2, 2)), 0.0)
    # Divergent: kc = 0 with s != 0 (sign(s) sign(p) inf), p = 0 with s != 0 (sign(s) inf).
    for p in [0.5, 2.0, -0.5, -2.0, 0.0]:
        for s in [1.0, -0.5]:
            add("divergent_kc_zero", 0.0, p, 0.7, s)
    for kc in [0.5, 1.0, 3.0, 1e-200, 1e200]:
        for s in [1.0, -0.5]:
            add("divergent_p_zero", kc, 0.0, -0.3, s)
    for kc, p in [(0.5, 2.0), (1e-200, -3.0)]:
        add("c_s_zero", kc, p, 0.0, 0.0)
    return pts, rng


def cancellation_points(rng):
    """c, s with c cel(kc,p,1,0) + s cel(kc,p,0,1) ~ 0: s = -c cel10/cel01 rounded to a double."""
    pts = []
    while len(pts) < 160:
        neg = len(pts) % 2 == 1
        kc = log_uniform(rng, -3, 3) if rng.random() < 0.8 else log_uniform(rng, -100, 100)
        p = -log_uniform(rng, -4, 4) if neg else log_uniform(rng, -4, 4)
        c = signed(rng, log_uniform(rng, -1, 1))
        with mp.workdps(BASE_DPS):
            a = me.cel(kc, p, 1.0, 0.0)
            b = me.cel(kc, p, 0.0, 1.0)
            if b == 0:
                continue
            s = me.to_double(-mpf(c) * a / b)
        if s == 0.0 or not math.isfinite(s):
            continue
        pts.append((float(kc), float(p), c, s, "cancel_cs_pneg" if neg else "cancel_cs_ppos"))
    return pts


def write_cel(path):
    pts, rng = cel_points()
    pts += cancellation_points(rng)
    rows = []
    skipped = 0
    for kc, p, c, s, region in pts:
        v, scale = cel_checked(kc, p, c, s)
        if not usable(v, scale):
            skipped += 1
            continue
        rows.append([me.fmt(kc), me.fmt(p), me.fmt(c), me.fmt(s), me.fmt(v), me.fmt(scale), region])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["kc", "p", "c", "s", "value", "scale", "region"])
        w.writerows(rows)
    return len(rows), skipped, [r[0] for r in pts]


# ---------------------------------------------------------------------------------------------
# Legendre points
# ---------------------------------------------------------------------------------------------


def legendre_values(kc2, m, n):
    """(K, E, Pi, pi_scale) for kc^2 = 1 - m (both given exactly) and characteristic n."""
    kc2, m, n = mpf(kc2), mpf(m), mpf(n)
    if kc2 == 0:
        k_val, e_val = inf, mpf(1)
        pi_val = -inf if n > 1 else inf
        return k_val, e_val, pi_val, inf
    k_val = me.rf(0, kc2, 1)
    e_val = k_val - m * me.rj(0, kc2, 1, 1) / 3
    pi_val, cel_scale = me.cel_with_scale_kc2(kc2, 1 - n, 1, 1)
    if n > 1:
        other = me.cel_with_scale_kc2(kc2, 1 - m / n, 1, 1)[0]
        pi_scale = max(abs(k_val), abs(other), cel_scale)
    else:
        pi_scale = abs(pi_val)
    return k_val, e_val, pi_val, pi_scale


def legendre_checked(kc2_of, m, n):
    """Values at BASE_DPS checked against CHECK_DPS; kc2_of() builds kc^2 at the current precision."""
    with mp.workdps(BASE_DPS):
        a = legendre_values(kc2_of(), m, n)
    with mp.workdps(CHECK_DPS):
        b = legendre_values(kc2_of(), m, n)
        for x, y, sc in zip(a[:3], b[:3], [b[0], b[1], b[3]]):
            if isinf(y) or isinf(x):
                assert x == y, (m, n, a, b)
            else:
                assert abs(x - y) <= AGREE * abs(sc), (m, n, a, b)
        return tuple(+x for x in b)


def random_n(rng):
    """(n, region suffix) covering the characteristic's hard regions."""
    mode = rng.randrange(8)
    if mode == 0:
        return 0.0, "n_zero"
    if mode == 1:
        return rng.uniform(-1.0, 1.0), "n_generic"
    if mode == 2:
        return 1.0 - log_uniform(rng, -12, -3), "n_near_1_below"
    if mode == 3:
        return 1.0 + log_uniform(rng, -12, -3), "n_near_1_above"
    if mode == 4:
        return 1.0 + log_uniform(rng, -2, 10), "n_above_1"
    if mode == 5:
        return -log_uniform(rng, 10, 100), "n_below_minus1e10"
    if mode == 6:
        return -log_uniform(rng, 0, 10), "n_negative"
    return rng.uniform(1.0, 3.0), "n_above_1"


def legendre_points():
    rng = random.Random(20250202)
    pts = []
    for _ in range(130):
        pts.append((rng.uniform(0.0, 1.0), "m_generic"))
    for _ in range(90):
        pts.append((-log_uniform(rng, 0, 10), "m_negative_large"))
    for _ in range(50):
        pts.append((-log_uniform(rng, -10, 0), "m_negative_small"))
    pts.append((-1e10, "m_negative_large"))
    for _ in range(40):
        pts.append((log_uniform(rng, -300, -3), "m_tiny"))
    # m within 1e-15 of 1: m = 1 - j 2^-53 (exact doubles), and m = 1 - 2^-k.
    for j in range(1, 10):
        pts.append((1.0 - j * 2.0 ** -53, "m_near_1"))
    for k in range(1, 53):
        pts.append((1.0 - 2.0 ** -k, "m_near_1" if k >= 40 else "m_toward_1"))
    for _ in range(60):
        pts.append((1.0 - log_uniform(rng, -15, -6), "m_toward_1"))
    rows = []
    for m, mreg in pts:
        for _ in range(2):
            n, nreg = random_n(rng)
            rows.append((m, n, mreg + "/" + nreg))
        # always one n = 0 row (Pi = K) and one with n = m (Pi(m|m) = E/(1 - m))
    for m, mreg in pts[::5]:
        rows.append((m, 0.0, mreg + "/n_zero"))
        rows.append((m, m, mreg + "/n_equals_m"))
    for n in [0.0, 0.5, -3.0, 1.0, 2.0, 1.0 + 1e-12]:
        rows.append((1.0, n, "m_one"))
    for m in [0.0, 0.5, -2.0]:
        rows.append((m, 1.0, "n_one"))
    return rows


# (n, m) with n > 1 at which mpmath's complex ellippi returns within a few seconds.
MPMATH_PV_POINTS = [(2.0, 0.3), (1.5, 0.7), (5.0, 0.5)]


def check_legendre_against_mpmath(rows_mp):
    """Check 5: compare with mpmath's own ellipk/ellipe/ellippi where they are finite."""
    worst_k = worst_e = worst_pi = worst_dlmf = mpf(0)
    compared = 0
    with mp.workdps(60):
        for n, m in MPMATH_PV_POINTS:
            k_val, e_val, pi_val, pi_scale = legendre_values(1 - mpf(m), m, n)
            worst_pi = max(worst_pi, abs(mpmath.re(mpmath.ellippi(n, m)) - pi_val) / pi_scale)
            compared += 1
        for m, n, k_val, e_val, pi_val, pi_scale in rows_mp:
            if isinf(k_val):
                continue
            mk = mpmath.ellipk(m)
            me_ = mpmath.ellipe(m)
            worst_k = max(worst_k, abs(mk - k_val) / abs(k_val))
            worst_e = max(worst_e, abs(me_ - e_val) / abs(e_val))
            if isinf(pi_val):
                continue
            # mpmath's ellippi for n > 1 goes through a complex continuation that takes from
            # one second to minutes a call; those rows are compared with DLMF 19.6.5 below, and
            # mpmath's own n > 1 value only at the fixed points of MPMATH_PV_POINTS.
            mp_pi = None if n > 1 else mpmath.ellippi(n, m)
            if mp_pi is not None and mpmath.isfinite(mp_pi):
                worst_pi = max(worst_pi, abs(mpmath.re(mp_pi) - pi_val) / pi_scale)
                compared += 1
            if n > 1:
                dl = mpmath.ellipk(m) - mpmath.ellippi(mpf(m) / n, m)
                worst_dlmf = max(worst_dlmf, abs(dl - pi_val) / pi_scale)
    return worst_k, worst_e, worst_pi, worst_dlmf, compared


def write_legendre(path):
    rows = []
    rows_mp = []
    for m, n, region in legendre_points():
        k_val, e_val, pi_val, pi_scale = legendre_checked(lambda: 1 - mpf(m), m, n)
        if not all(isinf(x) or abs(x) <= MAX_MAG for x in (k_val, e_val, pi_val)):
            continue
        rows_mp.append((m, n, k_val, e_val, pi_val, pi_scale))
        rows.append([me.fmt(m), me.fmt(n), me.fmt(k_val), me.fmt(e_val), me.fmt(pi_val),
                     me.fmt(pi_scale), region])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["m", "n", "K", "E", "Pi", "pi_scale", "region"])
        w.writerows(rows)
    return len(rows), rows_mp


def legendre_kc_points():
    rng = random.Random(20250203)
    kcs = []
    for _ in range(120):
        kcs.append((log_uniform(rng, -300, -20), "kc_tiny"))
    for _ in range(60):
        kcs.append((log_uniform(rng, -20, 0), "kc_small"))
    for k in range(1, 53, 3):
        kcs.append((1.0 - 2.0 ** -k, "kc_near_1"))
    kcs += [(1.0, "kc_one"), (2.0 ** -1074 * 2 ** 100, "kc_tiny"), (1e-300, "kc_tiny")]
    rows = []
    for kc, reg in kcs:
        for _ in range(2):
            n, nreg = random_n(rng)
            rows.append((kc, n, reg + "/" + nreg))
    for n in [0.0, 0.5, 2.0]:
        rows.append((0.0, n, "kc_zero"))
    return rows


def check_kc_against_mpmath(rows_mp):
    """K and E for kc input against mpmath.ellipk(1 - kc^2) at enough digits to hold 1 - kc^2."""
    worst = mpf(0)
    for kc, n, k_val, e_val, pi_val, pi_scale in rows_mp[::4]:
        if kc == 0 or kc < 1e-150:
            continue
        digits = int(2 * -math.log10(kc)) + 40 if kc < 1 else 40
        with mp.workdps(digits):
            m = 1 - mpf(kc) ** 2
            worst = max(worst, abs(mpmath.ellipk(m) / k_val - 1), abs(mpmath.ellipe(m) / e_val - 1))
    assert worst < mpf(10) ** -35, worst
    return worst


def write_legendre_kc(path):
    rows = []
    rows_mp = []
    for kc, n, region in legendre_kc_points():
        # m = 1 - kc^2 is formed inside mpmath, never rounded to a double.
        k_val, e_val, pi_val, pi_scale = legendre_checked_kc(kc, n)
        if not all(isinf(x) or abs(x) <= MAX_MAG for x in (k_val, e_val, pi_val)):
            continue
        rows_mp.append((kc, n, k_val, e_val, pi_val, pi_scale))
        rows.append([me.fmt(kc), me.fmt(n), me.fmt(k_val), me.fmt(e_val), me.fmt(pi_val),
                     me.fmt(pi_scale), region])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["kc", "n", "K", "E", "Pi", "pi_scale", "region"])
        w.writerows(rows)
    return len(rows), rows_mp


def legendre_checked_kc(kc, n):
    out = []
    for dps in (BASE_DPS, CHECK_DPS):
        with mp.workdps(dps):
            kc2 = mpf(kc) ** 2
            out.append(legendre_values(kc2, 1 - kc2, n))
    a, b = out
    with mp.workdps(CHECK_DPS):
        for x, y, sc in zip(a[:3], b[:3], [b[0], b[1], b[3]]):
            if isinf(y) or isinf(x):
                assert x == y, (kc, n, a, b)
            else:
                assert abs(x - y) <= AGREE * abs(sc), (kc, n, a, b)
    return b


def check_csv_by_quadrature(path, count=40):
    """Check 7: re-read the written CSV and recompute moderate rows by direct quadrature
    (tanh-sinh for p > 0, symmetric excision for p < 0), comparing with the stored doubles."""
    rng = random.Random(7)
    with open(path) as fh:
        rows = [r for r in csv.DictReader(fh)
                if r["value"] not in ("inf", "-inf")
                and 1e-2 <= abs(float(r["kc"])) <= 1e2
                and 1e-3 <= abs(float(r["p"])) <= 1e3
                and float(r["scale"]) > 0]
    worst = 0.0
    with mp.workdps(30):
        for r in rng.sample(rows, count):
            kc, p, c, s = (float(r[k]) for k in ("kc", "p", "c", "s"))
            ref = cel_by_quadrature(kc, p, c, s) if p > 0 else cel_pv_by_excision(kc, p, c, s)
            stored = float(r["value"])
            # in units of the stored double's ulp (correct rounding means <= 0.5), after
            # allowing the quadrature's own error (1e-25 of the scale; it matters only on the
            # rows where the c and s parts cancel to a value far below the scale)
            slack = mpf(10) ** -25 * mpf(r["scale"])
            worst = max(worst, float(max(abs(ref - mpf(stored)) - slack, 0)) / math.ulp(stored))
    assert worst <= 0.5 + 1e-9, worst
    return worst


def geometric_breakpoints(lo, hi, step=100):
    """lo, step lo, step^2 lo, ..., hi."""
    out = [lo]
    x = lo
    while x * step < hi:
        x *= step
        out.append(x)
    out.append(hi)
    return out


def cel_by_wide_quadrature(kc, p, c, s, norm=1):
    """Quadrature of the t = tan(phi) form for arguments spanning hundreds of decades (check 8).

    Breakpoints a factor 100 apart cover every scale of the integrand (1, 1/kc, 1/sqrt|p|).
    For p < 0 (pole at t0 = 1/sqrt(q), q = -p) the principal value is taken of
    (h(t) - h_ref)/(1 - q t^2), where h = (c + s t^2)/S, S = sqrt((1 + t^2)(1 + kc^2 t^2)), and
    h_ref is the value h approaches on the side of the pole: h(0) = c when t0 lies below both
    scales 1 and 1/kc, h(inf) = s/kc when it lies above both, and 0 otherwise. This changes
    nothing, because PV int_0^inf dt/(1 - q t^2) = 0, and it removes the cancellation between
    the two sides of the pole that would otherwise cost log10(t0) or log10(1/t0) digits.
    The differences are formed without cancellation:
    h - c = t^2 (s - c ((1 + kc^2) + kc^2 t^2)/(S + 1))/S and
    h - s/kc = (c - (s/kc)(1 + (1 + kc^2) t^2)/(S + kc t^2))/S.

    ``norm`` multiplies the integrand (and divides the result): mpmath.quad stops on an absolute
    error estimate, so an integral of size 1e-158 must be brought to order one first.
    """
    kc, p, c, s = mpf(kc), mpf(p), mpf(c), mpf(s)
    c, s = c * norm, s * norm

    def big_s(t):
        return sqrt((1 + t * t) * (1 + kc * kc * t * t))

    feats = [mpf(1), 1 / kc, 1 / sqrt(abs(p))]
    lo, hi = min(feats) / 1000, max(feats) * 1000
    grid = geometric_breakpoints(lo, hi)
    def with_tail(f, pts):
        # [pts[0], pts[-1]] directly, [pts[-1], inf) as int_0^{1/pts[-1]} f(1/u)/u^2 du
        return quad(f, pts) + quad(lambda u: f(1 / u) / (u * u), [0, 1 / pts[-1]])

    if p > 0:
        return with_tail(lambda t: (c + s * t * t) / ((1 + p * t * t) * big_s(t)), [0] + grid) / norm

    r = sqrt(-p)
    t0 = 1 / r
    if t0 < min(1, 1 / kc):
        def h(t):
            sq = big_s(t)
            return t * t * (s - c * ((1 + kc * kc) + kc * kc * t * t) / (sq + 1)) / sq
    elif t0 > max(1, 1 / kc):
        def h(t):
            sq = big_s(t)
            return (c - (s / kc) * (1 + (1 + kc * kc) * t * t) / (sq + kc * t * t)) / sq
    else:
        def h(t):
            return (c + s * t * t) / big_s(t)

    half = t0 / 2
    left = [0] + [x for x in grid if x < half] + [half]
    right = [3 * half] + [x for x in grid if x > 3 * half]
    f = lambda t: h(t) / ((1 - r * t) * (1 + r * t))
    w = lambda t: h(t) / (1 + r * t)
    middle = quad(lambda u: (w(t0 - u) - w(t0 + u)) / (r * u), [0, half / 4, half / 2, half],
                  method="gauss-legendre")
    if len(right) == 1:
        right.append(max(10 * right[0], hi))
    return (quad(f, left) + middle + with_tail(f, right)) / norm


EXTREME_REGIONS = ["kc_tiny", "kc_huge", "kc_logspread", "kc_near_1", "p_near_0_pos",
                   "p_near_0_neg", "p_near_minus1", "p_near_minus_kc2", "p_large_neg",
                   "p_large_pos", "cancel_cs_pneg", "cancel_cs_ppos", "generic"]


def check_extremes_by_quadrature(path, per_region=2, max_dps=300):
    """Check 8: in each hard region, the rows with the most extreme kc and p (within a working
    precision of max_dps digits) recomputed by ``cel_by_wide_quadrature`` at a precision that
    covers the cancellation between the far-apart scales; agreement required to 1e-20 of scale."""
    with open(path) as fh:
        rows = [r for r in csv.DictReader(fh) if r["value"] not in ("inf", "-inf") and float(r["kc"]) > 0]

    def digits(r):
        # generous: the quadrature over far-apart scales loses digits that the formula does not
        kc, p = abs(float(r["kc"])), abs(float(r["p"]))
        return 60 + int(abs(math.log10(kc))) + int(abs(math.log10(p)) / 4 if p > 0 else 0)

    worst = mpf(0)
    count = 0
    for region in EXTREME_REGIONS:
        cands = sorted((r for r in rows if r["region"] == region and digits(r) <= max_dps),
                       key=lambda r: (-digits(r), r["kc"], r["p"]))
        for r in cands[:per_region]:
            kc, p, c, s = (float(r[k]) for k in ("kc", "p", "c", "s"))
            with mp.workdps(digits(r)):
                v, scale = me.cel_with_scale(kc, p, c, s)
                q = cel_by_wide_quadrature(kc, p, c, s, norm=1 / mpf(r["scale"]))
                err = abs(v - q) / scale
                assert err < mpf(10) ** -20, (r, v, q)
                assert me.to_double(v) == float(r["value"]), r
                worst = max(worst, err)
                count += 1
    return worst, count


def main():
    os.makedirs(DATA, exist_ok=True)
    t0 = time.time()
    print("check 1 (Carlson routines vs mpmath, moderate args): worst rel", nstr(check_carlson_routines(), 3))
    print("check 2 (identity A/B vs quadrature, p > 0): worst err/scale", nstr(check_identity_positive(), 3))
    print("check 3 (PV formula C vs symmetric excision): worst err/scale", nstr(check_pv_excision(), 3))
    print("check 3b (kc = 0, s = 0 closed forms vs quadrature): worst rel", nstr(check_kc_zero_closed_form(), 3))
    print("check 4 (PV formula C vs Re mpmath.elliprj): worst rel", nstr(check_pv_mpmath_real_part(), 3))

    t1 = time.time()
    n_cel, skipped, kcs = write_cel(os.path.join(DATA, "elliptic_cel.csv"))
    print(f"[{time.time() - t1:.0f} s] elliptic_cel.csv: {n_cel} rows ({skipped} candidates outside the double range skipped),"
          " every row agrees at 50 and 80 digits")
    print("check 1b (RF vs AGM at every kc): worst rel", nstr(check_rf_agm(kcs), 3))
    print("check 7 (40 stored rows vs quadrature, |err| in ulps of the stored double):",
          f"{check_csv_by_quadrature(os.path.join(DATA, 'elliptic_cel.csv')):.3g}")
    t1 = time.time()
    w8, n8 = check_extremes_by_quadrature(os.path.join(DATA, "elliptic_cel.csv"))
    print(f"[{time.time() - t1:.0f} s] check 8 ({n8} most extreme rows of the hard regions vs wide-range"
          f" quadrature at up to 300 digits, err/scale): {nstr(w8, 3)}")

    t1 = time.time()
    n_leg, rows_mp = write_legendre(os.path.join(DATA, "elliptic_legendre.csv"))
    t2 = time.time()
    wk, we, wp, wd, compared = check_legendre_against_mpmath(rows_mp)
    print(f"[{t2 - t1:.0f} s + {time.time() - t2:.0f} s check] elliptic_legendre.csv: {n_leg} rows; vs mpmath ellipk rel {nstr(wk, 3)}, ellipe rel "
          f"{nstr(we, 3)}, ellippi err/pi_scale {nstr(wp, 3)} ({compared} finite), "
          f"DLMF 19.6.5 err/pi_scale {nstr(wd, 3)}")
    assert wk < mpf(10) ** -40 and we < mpf(10) ** -40 and wd < mpf(10) ** -40
    assert wp < mpf(10) ** -30, wp

    t1 = time.time()
    n_kc, rows_kc = write_legendre_kc(os.path.join(DATA, "elliptic_legendre_kc.csv"))
    print(f"[{time.time() - t1:.0f} s] elliptic_legendre_kc.csv: {n_kc} rows; K, E vs mpmath at 1 - kc^2 held exactly: worst rel",
          nstr(check_kc_against_mpmath(rows_kc), 3))
    print(f"total time {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
