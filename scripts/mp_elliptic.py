"""High-precision complete elliptic integrals in mpmath, shared by the reference-data scripts.

Everything here is evaluated at the caller's current ``mp.dps``; nothing is cached, and nothing
comes from the Rust code. The building blocks are Carlson's symmetric integrals, evaluated by
Carlson's duplication algorithm (B. C. Carlson, "Numerical computation of real or complex
elliptic integrals", Numer. Algorithms 10 (1995) 13-26; DLMF 19.36.1 and 19.36.2 for the
truncated series, DLMF 19.26.18 and 19.26.20 for the duplication steps), written out here
rather than taken from ``mpmath.elliprj``: that routine returns ``inf`` or precision-dependent
values for complete integrals whose arguments span many decades (for example
``elliprj(0, 1e-600, 1, 1e-300)`` gives ``+inf`` at 50 digits and two different values at 80
and 200 digits), which is exactly the region the tables must cover. The duplication algorithm
has no such problem: every step shrinks the spread of the arguments by a factor of four, so
even ``RF(0, 1e-600, 1)`` converges in a few dozen steps, and the stopping rule is Carlson's
a-priori bound for the truncated series at the working precision.

Bulirsch's generalized complete elliptic integral (thesis eq 5.9),

    cel(kc, p, c, s) = int_0^{pi/2} (c cos^2 t + s sin^2 t)
                                    / ((cos^2 t + p sin^2 t) sqrt(cos^2 t + kc^2 sin^2 t)) dt,

is reduced to Carlson form. With t = tan(phi) the integral is
int_0^inf (c + s t^2) / ((1 + p t^2) sqrt((1 + t^2)(1 + kc^2 t^2))) dt, and for p > 0

    cel(kc, p, c, s) = c RF(0, kc^2, 1) + (s - p c)/3 RJ(0, kc^2, 1, p)          (A)

(the identity is checked against direct quadrature by ``reference_elliptic.py``). For p > 1
the same formula is applied after the substitution phi -> pi/2 - phi,

    cel(kc, p, c, s) = cel(1/kc, 1/p, s, c) / (p kc),                           (B)

because (A) with a large p is the difference of two nearly equal terms (RF - p RJ/3 loses
log10(sqrt(p)) digits), while after (B) the characteristic is below one and nothing cancels.

For p < 0 the integral is a Cauchy principal value (pole at t = 1/sqrt(-p)). It is obtained
from DLMF 19.20.14 (Carlson's transformation of RJ with a negative fourth argument to one with a
positive fourth argument), specialised to x = 0, y = kc^2, z = 1, q = -p. With x = 0 the RC
term of 19.20.14 vanishes, and substituting into (A) gives the closed rearrangement

    cel(kc, p, c, s) = [ (c kc^2 - s) RF(0, kc^2, 1)
                         + (s - p c) kc^2 (1 - kc^2) / (3 (kc^2 - p)) RJ(0, kc^2, 1, p') ]
                       / (kc^2 - p),      p' = kc^2 (1 - p) / (kc^2 - p) > 0.      (C)

This is purely algebraic (no quadrature across the pole); ``reference_elliptic.py`` checks it
against a symmetric-excision quadrature. It is a different route from Bulirsch's own p < 0
prelude (which maps to the characteristic (kc^2 - p)/(1 - p)), so an error in either shows.

Scales. ``cel_with_scale`` also returns the largest magnitude among contributions whose sum is
the value, so that a test can bound the error of a cancelling sum by a multiple of it:
- p > 0: max(|c cel(kc,p,1,0)|, |s cel(kc,p,0,1)|), the c and s parts;
- p < 0: the maximum of the c and s parts (each itself a principal value) and of the four
  products in (C): |c kc^2 RF|, |s RF|, |s X|, |p c X| (each divided by kc^2 - p), where
  X = kc^2 (1 - kc^2) RJ(0, kc^2, 1, p') / (3 (kc^2 - p)).
- p = 0, s = 0: |c K| (the value itself).
"""

from mpmath import mp, mpf, sqrt, atan, inf, pi, log, log1p, isinf


def rc(x, y):
    """Carlson's degenerate integral RC(x, y) for x >= 0, y > 0 (DLMF 19.2.17-19.2.19)."""
    x = mpf(x)
    y = mpf(y)
    if y <= 0:
        raise ValueError("rc: y must be positive")
    if x == 0:
        return pi / (2 * sqrt(y))
    d = (y - x) / x
    if abs(d) < mpf(10) ** (-8):
        # atan(sqrt(d))/sqrt(d) = atanh(sqrt(-d))/sqrt(-d) = sum (-d)^n / (2n + 1)
        total = mpf(0)
        term = mpf(1)
        n = 0
        eps = mpf(2) ** (-mp.prec - 10)
        while True:
            add = term / (2 * n + 1)
            total += add
            if abs(add) < eps * abs(total):
                break
            term *= -d
            n += 1
        return total / sqrt(x)
    if d > 0:
        return atan(sqrt(d)) / (sqrt(d) * sqrt(x))
    # y < x: atanh(u)/sqrt(x - y) with u = sqrt(1 - y/x); written as log((1 + u) sqrt(x/y))
    # because 1 - u = (y/x)/(1 + u) would round to zero when y << x.
    u = sqrt((x - y) / x)
    return log((1 + u) * sqrt(x / y)) / sqrt(x - y)


def rf(x, y, z):
    """Carlson's RF(x, y, z), nonnegative arguments with at most one zero (DLMF 19.36.1)."""
    x0, y0, z0 = mpf(x), mpf(y), mpf(z)
    x, y, z = x0, y0, z0
    tol = mpf(2) ** (-mp.prec - 8)
    a0 = (x + y + z) / 3
    q = (3 * tol) ** (-mpf(1) / 6) * max(abs(a0 - x), abs(a0 - y), abs(a0 - z))
    a = a0
    scale = mpf(1)  # 4^-m
    while q * scale >= abs(a):
        sx, sy, sz = sqrt(x), sqrt(y), sqrt(z)
        lam = sx * sy + sx * sz + sy * sz
        x, y, z = (x + lam) / 4, (y + lam) / 4, (z + lam) / 4
        a = (a + lam) / 4
        scale /= 4
    xx = (a0 - x0) * scale / a
    yy = (a0 - y0) * scale / a
    zz = -(xx + yy)
    e2 = xx * yy - zz * zz
    e3 = xx * yy * zz
    series = 1 - e2 / 10 + e3 / 14 + e2 * e2 / 24 - 3 * e2 * e3 / 44
    return series / sqrt(a)



def rj(x, y, z, p):
    """Carlson's RJ(x, y, z, p) for x, y, z >= 0 (at most one zero) and p > 0.

    Duplication (DLMF 19.26.20 in the scaled form of Carlson 1995):
    RJ = 4^-M RJ(x_M, y_M, z_M, p_M) + 3 sum_m 4^-m RC(alpha_m^2, beta_m^2) with
    alpha_m = p_m (sqrt x_m + sqrt y_m + sqrt z_m) + sqrt(x_m y_m z_m),
    beta_m = sqrt(p_m) (p_m + lambda_m); the remainder by the series DLMF 19.36.2.
    """
    x0, y0, z0, p0 = mpf(x), mpf(y), mpf(z), mpf(p)
    if p0 <= 0:
        raise ValueError("rj: p must be positive (use the principal-value transformation)")
    x, y, z, pp = x0, y0, z0, p0
    tol = mpf(2) ** (-mp.prec - 8)
    a0 = (x + y + z + 2 * pp) / 5
    q = (tol / 4) ** (-mpf(1) / 6) * max(abs(a0 - x), abs(a0 - y), abs(a0 - z), abs(a0 - pp))
    a = a0
    scale = mpf(1)
    total = mpf(0)
    while q * scale >= abs(a):
        sx, sy, sz, sp = sqrt(x), sqrt(y), sqrt(z), sqrt(pp)
        lam = sx * sy + sx * sz + sy * sz
        alpha = pp * (sx + sy + sz) + sx * sy * sz
        beta = sp * (pp + lam)
        total += scale * rc(alpha * alpha, beta * beta)
        x, y, z, pp = (x + lam) / 4, (y + lam) / 4, (z + lam) / 4, (pp + lam) / 4
        a = (a + lam) / 4
        scale /= 4
    xx = (a0 - x0) * scale / a
    yy = (a0 - y0) * scale / a
    zz = (a0 - z0) * scale / a
    pq = -(xx + yy + zz) / 2
    e2 = xx * yy + xx * zz + yy * zz - 3 * pq * pq
    e3 = xx * yy * zz + 2 * e2 * pq + 4 * pq ** 3
    e4 = (2 * xx * yy * zz + e2 * pq + 3 * pq ** 3) * pq
    e5 = xx * yy * zz * pq * pq
    series = (
        1
        - 3 * e2 / 14
        + e3 / 6
        + 9 * e2 * e2 / 88
        - 3 * e4 / 22
        - 9 * e2 * e3 / 52
        + 3 * e5 / 26
    )
    return scale * series / (a * sqrt(a)) + 3 * total


def _cel_positive(kc2, p, c, s):
    """(value, c part, s part) of cel for p > 0 with kc2 = kc^2 > 0, by (A) or (B)+(A)."""
    if p > 1:
        # (B): cel(kc, p, c, s) = cel(1/kc, 1/p, s, c) / (p kc); the parts swap roles.
        kc = sqrt(kc2)
        v, c_part, s_part = _cel_positive(1 / kc2, 1 / p, s, c)
        f = 1 / (p * kc)
        return v * f, s_part * f, c_part * f
    f_int = rf(0, kc2, 1)
    j_int = rj(0, kc2, 1, p)
    c_part = c * (f_int - p * j_int / 3)
    s_part = s * j_int / 3
    return c_part + s_part, c_part, s_part


def _cel_negative_terms(kc2, p, c, s):
    """The four products of formula (C) for p < 0 (their sum is the principal value)."""
    d = kc2 - p
    pprime = kc2 * (1 - p) / d
    f_int = rf(0, kc2, 1)
    x = kc2 * (1 - kc2) * rj(0, kc2, 1, pprime) / (3 * d)
    return [c * kc2 * f_int / d, -s * f_int / d, s * x / d, -p * c * x / d]


def cel_with_scale(kc, p, c, s):
    """Return (cel(kc, p, c, s), scale) at the current precision; see the module docstring.

    Divergent cases give a signed infinity as value and scale: kc = 0 with s != 0 gives
    sign(s) sign(p) inf (p = 0 counted as positive); p = 0 with s != 0 gives sign(s) inf.
    """
    kc = mpf(kc)
    return cel_with_scale_kc2(kc * kc, p, c, s)


def cel_with_scale_kc2(kc2, p, c, s):
    """``cel_with_scale`` with kc^2 given directly (exact for callers that know 1 - m)."""
    kc2, p, c, s = mpf(kc2), mpf(p), mpf(c), mpf(s)
    kc = sqrt(kc2)
    if c == 0 and s == 0:
        return mpf(0), mpf(0)
    if kc == 0:
        if s != 0:
            sign = (1 if s > 0 else -1) * (-1 if p < 0 else 1)
            return sign * inf, inf
        v = c * cel_kc_zero_cos_part(p)
        return v, abs(v)
    if p == 0:
        if s != 0:
            return (inf if s > 0 else -inf), inf
        v = c * rf(0, kc2, 1)
        return v, abs(v)
    if p > 0:
        v, c_part, s_part = _cel_positive(kc2, p, c, s)
        return v, max(abs(c_part), abs(s_part))
    terms = _cel_negative_terms(kc2, p, c, s)
    v = sum(terms)
    c_part = terms[0] + terms[3]
    s_part = terms[1] + terms[2]
    return v, max([abs(t) for t in terms] + [abs(c_part), abs(s_part)])


def cel_kc_zero_cos_part(p):
    """int_0^{pi/2} cos(phi) / (cos^2 phi + p sin^2 phi) dphi = int_0^1 du / (1 - (1 - p) u^2).

    This is cel(0, p, 1, 0); principal value for p < 0 (pole at u = 1/sqrt(1 - p) < 1).
    Closed forms: atanh(a)/a with a = sqrt(1 - p) for 0 < p < 1, 1 for p = 1, atan(b)/b with
    b = sqrt(p - 1) for p > 1, and log((a + 1)/(a - 1))/(2 a) for p < 0.
    Checked against quadrature by ``reference_elliptic.py``.
    """
    p = mpf(p)
    if p == 1:
        return mpf(1)
    if p == 0:
        return inf
    if p > 1:
        b = sqrt(p - 1)
        return atan(b) / b
    # For 0 < p < 1 this is atanh(a)/a = log((1 + a)/|1 - a|)/(2a), a = sqrt(1 - p), and the
    # same expression is the principal value for p < 0 (a > 1). It is written as log1p of
    # (1 + a)/|1 - a| - 1 with |1 - a| = |p|/(1 + a), because both 1 - a (|p| tiny) and the
    # ratio itself (|p| huge, ratio -> 1) would cancel.
    a = sqrt(1 - p)
    if p > 0:
        return log1p(2 * a * (1 + a) / p) / (2 * a)
    return log1p(2 * (1 + a) / -p) / (2 * a)


def cel(kc, p, c, s):
    """cel(kc, p, c, s) at the current precision (value only)."""
    return cel_with_scale(kc, p, c, s)[0]


def to_double(v):
    """Correctly rounded conversion of an mpf to a Python float (round to nearest).

    ``float(mpf)`` in mpmath truncates toward zero, so the rounding is done explicitly, and
    cross-checked against Python's correctly rounded parse of a 45-digit decimal string.
    """
    from mpmath import libmp, nstr

    if isinf(v):
        return float("inf") if v > 0 else float("-inf")
    a = libmp.to_float(mpf(v)._mpf_, rnd="n")
    b = float(nstr(v, 45, strip_zeros=False, min_fixed=1, max_fixed=0))
    if a != b:
        raise AssertionError(f"rounding disagreement for {v}: {a!r} vs {b!r}")
    return a


def fmt(v):
    """Shortest round-trip text of a correctly rounded mpf (or float)."""
    if isinstance(v, float):
        return repr(v)
    return repr(to_double(v))
