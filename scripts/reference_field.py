#!/usr/bin/env python3
"""Reference table for the field of an axially polarized solid cylinder (issue 2).

Writes ``tests/data/field_cylinder.csv`` with columns
``radius,height,polarization,r,z,br,bz,region`` (SI: m, m, T, m, m, T, T).

The body is a solid cylinder of radius a = ``radius`` and height h = 2b = ``height``, centred at
the origin, uniformly polarized along +z with polarization J = ``polarization`` (tesla, signed).
(br, bz) is the flux density B at the cylindrical point (r, z).

How each value is computed
--------------------------
Inputs are IEEE doubles chosen here with a seeded ``random.Random``, passed to mpmath exactly.
The field is the Derby-Olbert formula (N. Derby and S. Olbert, Am. J. Phys. 78 (2010) 229; thesis
eqs 5.1-5.8) with the factor a that the thesis's eq 5.2 drops restored:

    B0 = J / pi,  z+- = z +- b,  alpha+- = a / sqrt(z+-^2 + (r + a)^2),
    beta+- = z+- / sqrt(z+-^2 + (r + a)^2),  gamma = (a - r) / (a + r),
    k+-^2 = (z+-^2 + (a - r)^2) / (z+-^2 + (a + r)^2)          (k is cel's kc),
    B_r = B0 (alpha+ cel(k+, 1, 1, -1) - alpha- cel(k-, 1, 1, -1)),
    B_z = B0 a / (a + r) (beta+ cel(k+, gamma^2, 1, gamma) - beta- cel(k-, gamma^2, 1, gamma)).

cel is evaluated by the Carlson-form routines of ``mp_elliptic.py`` (independent of the Rust
iteration; see that module and ``reference_elliptic.py``), with kc^2 passed exactly as the ratio
above (no square root taken). Every row is computed at 60 significant digits and again at 90;
the script stops unless both components agree to 1e-40 of |B| (the far field at 1e4 radii
cancels about 12 digits between the two end faces, so 60 digits leave more than 40). Values are
rounded to nearest double and written shortest round-trip.

Special points:
- On the axis (r = 0 exactly) B_r is exactly zero by symmetry (the formula gives
  cel(1, 1, 1, -1) = 0) and is written 0.0.
- On the side surface (r = a exactly, |z| < b) gamma = 0, so cel(k, 0, 1, 0) = K(k) (p = 0 with
  s = 0): the value is the mean of the limits from inside and outside, because B_z jumps by J
  across the side surface (verified below).
- Points exactly on the edge circles (r = a, z = +-b) are not included: the field diverges there.
  Points 1e-6 a to 1e-3 a from the edge circle are included with region ``near_edge``.

Independent checks run by this script (it stops with an AssertionError if one fails)
----------------------------------------------------------------------------------
1. On the axis: B_z(0, z) = (J/2) ((z + b)/sqrt((z + b)^2 + a^2) - (z - b)/sqrt((z - b)^2 + a^2))
   at every r = 0 row (relative 1e-45); this check would fail with the thesis's printed 1/(a+r)
   instead of a/(a+r) for every a != 1 m.
2. Far field: against the point dipole m = J pi a^2 h / mu0 at the far-field rows beyond 1e3
   radii, |B - B_dip| <= 6 ((a^2 + b^2) / R^2) |B_dip| (the first correction is the octupole, of
   relative size (L/R)^2, on the axis (4 b^2 - 3 a^2 / 2) / z^2; the quadrupole vanishes by
   symmetry).
3. Side surface: B_z(a(1 - 1e-30), z) - B_z(a(1 + 1e-30), z) = J and the value at r = a is the mean
   of the two (relative 1e-25), for every on-side row; B_r is continuous there.
4. Off-axis, off-surface: against a direct magnetic-charge integral (the two faces carrying
   surface charge +-J/mu0; B = mu0 H + J inside the magnet), by two-dimensional tanh-sinh
   quadrature over the face disks at 30 digits, at 12 points (relative 1e-20 of |B|).
5. magpylib (``magpylib.magnet.Cylinder``, a peer implementation in double precision) at the
   generic points: reported, and required to agree within 1e-10 of |B| (it checks conventions
   and signs, not the last digits).

Run: ``python3 scripts/reference_field.py`` (rewrites the CSV; deterministic).
"""

import csv
import math
import os
import random
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from mpmath import mp, mpf, sqrt, pi, quad, cos, nstr  # noqa: E402

import mp_elliptic as me  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")

BASE_DPS = 60
CHECK_DPS = 90


def cylinder_field_mp(a, h, j, r, z):
    """(B_r, B_z) by Derby-Olbert at the current precision; all arguments exact."""
    a, h, j, r, z = mpf(a), mpf(h), mpf(j), mpf(r), mpf(z)
    b = h / 2
    b0 = j / pi
    gamma = (a - r) / (a + r)
    br = mpf(0)
    bz = mpf(0)
    for sign, zz in ((1, z + b), (-1, z - b)):
        den2 = zz * zz + (r + a) ** 2
        den = sqrt(den2)
        alpha = a / den
        beta = zz / den
        kc2 = (zz * zz + (a - r) ** 2) / den2
        c_r = me.cel_with_scale_kc2(kc2, 1, 1, -1)[0]
        c_z = me.cel_with_scale_kc2(kc2, gamma * gamma, 1, gamma)[0] if beta != 0 else mpf(0)
        br += sign * alpha * c_r
        bz += sign * beta * c_z
    br *= b0
    bz *= b0 * a / (a + r)
    if r == 0:
        br = mpf(0)  # exact by symmetry; the formula gives cel(1, 1, 1, -1) = 0 up to rounding
    return br, bz


def field_checked(a, h, j, r, z):
    with mp.workdps(BASE_DPS):
        br1, bz1 = cylinder_field_mp(a, h, j, r, z)
    with mp.workdps(CHECK_DPS):
        br2, bz2 = cylinder_field_mp(a, h, j, r, z)
        mag = sqrt(br2 ** 2 + bz2 ** 2)
        tol = mpf(10) ** -40 * mag
        assert abs(br1 - br2) <= tol and abs(bz1 - bz2) <= tol, (a, h, j, r, z, br1, br2, bz1, bz2)
        # and each component to 1e-40 of itself, so that tiny components (B_r 1e-9 a from the
        # axis) are stored to full relative precision
        assert abs(br1 - br2) <= mpf(10) ** -40 * abs(br2) or br2 == 0, (a, h, j, r, z)
        assert abs(bz1 - bz2) <= mpf(10) ** -40 * abs(bz2) or bz2 == 0, (a, h, j, r, z)
        return +br2, +bz2


# ---------------------------------------------------------------------------------------------
# Points
# ---------------------------------------------------------------------------------------------

RADII = [0.01, 1.0]
ASPECTS = [0.1, 0.5, 1.0, 2.0, 10.0]  # h / a
POLARIZATIONS = [1.3, -0.7]


def points():
    rng = random.Random(20250204)
    pts = []
    for a in RADII:
        for aspect in ASPECTS:
            for j in POLARIZATIONS:
                h = aspect * a
                b = h / 2

                def add(region, r, z):
                    pts.append((a, h, j, float(r), float(z), region))

                # on the axis: inside, on the faces, outside, far
                for z in [0.0, 0.3 * b, b, -b, 1.7 * b + 0.2 * a, -3.0 * a]:
                    add("on_axis", 0.0, z)
                # 1e-9 a from the axis
                for z in [0.0, 0.5 * b, -b, 1.3 * b + 0.5 * a, -2.0 * b - a]:
                    add("near_axis", 1e-9 * a, z)
                # 1e-6 a above / below each face plane, inside and outside the radius
                for zf in (b, -b):
                    for dz in (1e-6 * a, -1e-6 * a):
                        add("near_face_inside_radius", rng.uniform(0.0, 0.95) * a, zf + dz)
                        add("near_face_outside_radius", rng.uniform(1.05, 3.0) * a, zf + dz)
                # 1e-6 a inside and outside the side surface
                for _ in range(2):
                    z = rng.uniform(-0.95, 0.95) * b
                    add("near_side_inside", a * (1 - 1e-6), z)
                    add("near_side_outside", a * (1 + 1e-6), z)
                # exactly on the side surface (p = 0, s = 0 in cel)
                for z in [0.0, rng.uniform(-0.9, 0.9) * b, rng.uniform(-0.9, 0.9) * b]:
                    add("on_side", a, z)
                # exactly on a face plane: outside the radius, and on the face itself
                for zf in (b, -b):
                    add("on_face_plane_outside", rng.uniform(1.01, 4.0) * a, zf)
                    add("on_face", rng.uniform(0.05, 0.95) * a, zf)
                # near (not on) the edge circles
                for zf in (b, -b):
                    d = 10.0 ** rng.uniform(-6, -3) * a
                    ang = rng.uniform(0, 2 * math.pi)
                    add("near_edge", a + d * math.cos(ang), zf + d * math.sin(ang))
                # far field, out to 1e4 radii, on axis, midplane and oblique
                for dist in (10.0, 1e2, 1e3, 1e4):
                    big = dist * a
                    theta = rng.uniform(0.1, 1.4)
                    add("far_axis", 0.0, big if rng.random() < 0.5 else -big)
                    add("far_midplane", big, 0.0)
                    add("far_oblique", big * math.sin(theta), big * math.cos(theta) * (1 if rng.random() < 0.5 else -1))
                # generic near-field cloud
                for _ in range(10):
                    add("generic", rng.uniform(0.0, 3.0) * a, rng.uniform(-2.0, 2.0) * (b + a))
    return pts


# ---------------------------------------------------------------------------------------------
# Checks
# ---------------------------------------------------------------------------------------------


def on_axis_closed_form(a, h, j, z):
    a, h, j, z = mpf(a), mpf(h), mpf(j), mpf(z)
    b = h / 2
    return j / 2 * ((z + b) / sqrt((z + b) ** 2 + a * a) - (z - b) / sqrt((z - b) ** 2 + a * a))


def dipole_field(a, h, j, r, z):
    """(B_r, B_z, |B| scale) of the point dipole mu0 m = J pi a^2 h at the origin."""
    a, h, j, r, z = mpf(a), mpf(h), mpf(j), mpf(r), mpf(z)
    mu0m = j * pi * a * a * h
    rr = sqrt(r * r + z * z)
    pref = mu0m / (4 * pi * rr ** 3)
    ct, st = z / rr, r / rr
    return pref * 3 * ct * st, pref * (3 * ct * ct - 1), abs(pref)


def charge_integral_field(a, h, j, r, z):
    """B by direct quadrature over the two charged face disks (check 4), 30 digits."""
    a, h, j, r, z = mpf(a), mpf(h), mpf(j), mpf(r), mpf(z)
    b = h / 2
    hr = mpf(0)
    hz = mpf(0)
    for sign, zf in ((1, b), (-1, -b)):
        dz = z - zf

        def kern_r(rho, phi):
            d2 = r * r + rho * rho - 2 * r * rho * cos(phi) + dz * dz
            return rho * (r - rho * cos(phi)) / d2 ** mpf(1.5)

        def kern_z(rho, phi):
            d2 = r * r + rho * rho - 2 * r * rho * cos(phi) + dz * dz
            return rho * dz / d2 ** mpf(1.5)

        rho_pts = [0, r, a] if 0 < r < a else [0, a]
        # phi from 0 to pi, doubled (the integrand is even in phi)
        hr += sign * 2 * quad(kern_r, rho_pts, [0, pi])
        hz += sign * 2 * quad(kern_z, rho_pts, [0, pi])
    br = j / (4 * pi) * hr
    bz = j / (4 * pi) * hz
    if r < a and abs(z) < b:
        bz += j  # B = mu0 H + J inside the magnet
    return br, bz


def run_checks(rows_mp):
    results = {}
    # 1. on axis
    worst = mpf(0)
    with mp.workdps(BASE_DPS):
        for a, h, j, r, z, br, bz, region in rows_mp:
            if r == 0:
                ref = on_axis_closed_form(a, h, j, z)
                worst = max(worst, abs(bz - ref) / abs(ref))
                assert br == 0
    assert worst < mpf(10) ** -45, worst
    results["on_axis"] = worst
    # 2. dipole far field
    worst = mpf(0)
    with mp.workdps(BASE_DPS):
        for a, h, j, r, z, br, bz, region in rows_mp:
            rr = math.hypot(r, z)
            if region.startswith("far") and rr >= 999 * a:
                dbr, dbz, scale = dipole_field(a, h, j, r, z)
                bound = 6 * (mpf(a) ** 2 + (mpf(h) / 2) ** 2) / mpf(rr) ** 2
                err = sqrt((br - dbr) ** 2 + (bz - dbz) ** 2) / scale
                assert err <= bound, (a, h, j, r, z, err, bound)
                worst = max(worst, err / bound)
    results["dipole_err_over_bound"] = worst
    # 3. jump across the side surface
    worst = mpf(0)
    with mp.workdps(BASE_DPS):
        eps = mpf(10) ** -30
        for a, h, j, r, z, br, bz, region in rows_mp:
            if region != "on_side":
                continue
            bri, bzi = cylinder_field_mp(a, h, j, mpf(a) * (1 - eps), z)
            bro, bzo = cylinder_field_mp(a, h, j, mpf(a) * (1 + eps), z)
            jump = abs((bzi - bzo) / mpf(j) - 1)
            mean = abs((bzi + bzo) / 2 - bz) / abs(j)
            cont = abs(bri - bro) / abs(j)
            worst = max(worst, jump, mean, cont)
    assert worst < mpf(10) ** -25, worst
    results["side_jump"] = worst
    # 4. direct charge integral
    worst = mpf(0)
    with mp.workdps(30):
        probes = [
            (0.01, 0.01, 1.3, 0.005, 0.007), (0.01, 0.01, 1.3, 0.004, 0.002),
            (0.01, 0.001, -0.7, 0.013, 0.0004), (1.0, 2.0, 1.3, 1.6, -0.4),
            (1.0, 0.1, 1.3, 0.3, 0.2), (0.01, 0.1, -0.7, 0.02, 0.06),
            (1.0, 10.0, 1.3, 0.5, 3.0), (1.0, 1.0, -0.7, 2.5, 2.5),
            (0.01, 0.005, 1.3, 0.0099, 0.001), (1.0, 0.5, 1.3, 1.2, 0.0),
            (0.01, 0.02, 1.3, 0.002, -0.015), (1.0, 1.0, 1.3, 0.9, 0.3),
        ]
        for a, h, j, r, z in probes:
            cbr, cbz = charge_integral_field(a, h, j, r, z)
            dbr, dbz = cylinder_field_mp(a, h, j, r, z)
            mag = sqrt(dbr ** 2 + dbz ** 2)
            worst = max(worst, abs(cbr - dbr) / mag, abs(cbz - dbz) / mag)
    assert worst < mpf(10) ** -20, worst
    results["charge_integral"] = worst
    # 5. magpylib
    try:
        import numpy as np
        import magpylib
    except ImportError:
        results["magpylib"] = "not installed"
        return results
    worst = 0.0
    for a, h, j, r, z, br, bz, region in rows_mp:
        if region != "generic":
            continue
        cyl = magpylib.magnet.Cylinder(polarization=(0, 0, j), dimension=(2 * a, h))
        b = cyl.getB(np.array([r, 0.0, z]))
        mag = math.hypot(float(br), float(bz))
        worst = max(worst, abs(b[0] - float(br)) / mag, abs(b[2] - float(bz)) / mag)
    assert worst < 1e-10, worst
    results["magpylib"] = worst
    return results


def main():
    os.makedirs(DATA, exist_ok=True)
    t0 = time.time()
    rows = []
    rows_mp = []
    for a, h, j, r, z, region in points():
        br, bz = field_checked(a, h, j, r, z)
        rows_mp.append((a, h, j, r, z, br, bz, region))
        rows.append([me.fmt(a), me.fmt(h), me.fmt(j), me.fmt(r), me.fmt(z), me.fmt(br), me.fmt(bz), region])
    path = os.path.join(DATA, "field_cylinder.csv")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["radius", "height", "polarization", "r", "z", "br", "bz", "region"])
        w.writerows(rows)
    t1 = time.time()
    print(f"[{t1 - t0:.0f} s] field_cylinder.csv: {len(rows)} rows, each agreeing at 60 and 90 digits")
    res = run_checks(rows_mp)
    print("check 1 (on-axis closed form, rel):", nstr(res["on_axis"], 3))
    print("check 2 (dipole far field, worst err / (6 (a^2+b^2)/R^2 bound)):", nstr(res["dipole_err_over_bound"], 3))
    print("check 3 (side surface: jump = J, value = mean, B_r continuous; worst rel):", nstr(res["side_jump"], 3))
    print("check 4 (direct charge-integral quadrature, err / |B|):", nstr(res["charge_integral"], 3))
    m = res["magpylib"]
    print("check 5 (magpylib getB at generic points, err / |B|):", m if isinstance(m, str) else f"{m:.3g}")
    print(f"[{time.time() - t1:.0f} s] checks; total {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
