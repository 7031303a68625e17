#!/usr/bin/env python3
"""Reference table for the axial force between coaxial magnets and coils.

Writes ``tests/data/force_pairs.csv`` with columns
``case,kind1,ri1,ro1,h1,z1,j1,kind2,ri2,ro2,h2,z2,j2,force_N,dipole_N,region,scale_N``.

Each row is a pair of coaxial bodies. ``kind`` is ``magnet`` (uniform axial polarization
``j`` in tesla, radii ``ri`` (0 for a solid magnet) to ``ro``) or ``coil`` (``j`` is the
equivalent polarization mu0 N I / h in tesla; ``ri = ro`` is a thin current sheet, ``ri < ro`` a
thick coil whose turns are spread uniformly over the radius). ``h`` is the height and ``z``
the centre (m). ``force_N`` is the z force on body 2 (newtons). ``dipole_N`` is the point-dipole
value -3 mu0 m1 m2 / (2 pi z^4) sign(z), z = z2 - z1, on the far-field rows (empty elsewhere),
with m = J V / mu0 (a thick coil's V uses the sheet-averaged area pi (ri^2 + ri ro + ro^2)/3).
``scale_N`` is the largest magnitude among the terms whose sum is ``force_N`` (the face-pair
contributions and the linkage term below): rows whose force is a small difference (far field,
symmetric nesting with force 0) should be tested against it.

This is NOT the Robertson closed form (thesis eqs 5.10-5.16) that the Rust code uses. It is the
magnetic-charge integral, evaluated by quadrature in mpmath (mu0 = 4 pi 1e-7 exactly).

The model
---------
A body with uniform axial polarization J carries surface magnetic charge +-J/mu0 on its top and
bottom faces (s = +1 top, -1 bottom). The force on body 2 is

    F = J1 J2 / (4 pi mu0) sum_{faces} s1 s2 I(f1, f2) + F_link,
    I(f1, f2) = iint_{f1} iint_{f2} (z2 - z1) / |x2 - x1|^3 dA1 dA2.

A thin coil is the equivalent cylinder: its faces are full disks of the sheet radius. A thick coil
is the average of thin sheets over its radius; by Fubini its face is a full disk of radius ro
whose charge density is weighted by w(rho) = min(1, (ro - rho)/(ro - ri)) (the fraction of sheets
enclosing rho). Thick coils appear only as body 2.

The face integral. For a point of face 2 at radius rho and a relative angle phi, the radial
integral over face 1 is elementary:

    int rho1 Z / Q^{3/2} drho1 = G(rho1) = Z (rho rho1 cos phi - rho^2 - Z^2) / (D sqrt Q),
    Q = rho1^2 - 2 rho1 rho cos phi + rho^2 + Z^2,  D = rho^2 sin^2 phi + Z^2,  Z = z2 - z1.

The phi integral of G, by the partial fractions D = (R - rho cos phi)(R + rho cos phi),
R = sqrt(rho^2 + Z^2), and phi = pi - 2v, is a pair of complete elliptic integrals:

    T(rho1) = int_0^pi G dphi = Z / sqrt(S) [ (rho1 - R)/(R + rho) cel(kc, p, 1, 1)
                                             - (rho1 + R)/(R - rho) cel(kc, 1/p, 1, 1) ],
    S = (rho1 + rho)^2 + Z^2,  kc^2 = ((rho1 - rho)^2 + Z^2) / S,  p = (R - rho)/(R + rho),

with R - rho = Z^2/(R + rho) formed without cancellation, and T(0) = -pi sign(Z). cel is the
Carlson-form mpmath routine of ``mp_elliptic.py`` (independent of the Rust iteration). Then

    I = 4 pi int_{face 2} rho w(rho) (T(b1) - T(a1)) drho

by tanh-sinh quadrature (mpmath.quad) at 30 digits, split at the singular points (the face-1
radii a1, b1 and, for thick coils, ri). Doing the phi integral in closed form instead of by a
second quadrature is what keeps the script to minutes; check 1 below verifies it against the
literal two-dimensional quadrature (elementary G, then phi and rho by tanh-sinh).

Coplanar faces and linkage. A face pair in one plane (Z = 0) contributes its symmetric value,
zero, to the sum, and the term

    F_link = (J1 J2 / mu0) sum_{faces f2 of body 2} s2 chi1(z_f2) A(f2 ∩ body 1)

restores what the charge picture misses, because the force on body 2's charges (or currents) is
set by B1 = mu0 H1 + J1 where body 2 overlaps body 1's magnetized cross-section (the material
annulus of a magnet, the full disk of a coil's equivalent cylinder): chi1 = 1 strictly inside body
1's z range, 1/2 on its face planes, 0 outside, and A is the area (for a thick coil the
sheet-averaged area) of body 2's face inside body 1's cross-section. Consequences:
- touching magnets (a face of body 2 on a face plane of body 1, overlap area A): the pair gives
  s2 (J1 J2 / 2 mu0) A, the same as the one-sided limit Z -> 0 of the charge integral
  (2 pi A from iint Z/r^3); coplanar faces that do not overlap (a ring around a magnet) give 0;
- a thin coil of radius rho_s around a magnet of radius r1 < rho_s (Lorentz force on the sheet):
  (J1 J2 / mu0) pi r1^2 (chi(z_top2) - chi(z_bot2)) on top of the full-disk charge integral, the
  flux of J1 through the coil (the coil links B, not mu0 H); verified by check 3;
- a magnet inside a coil (coil = body 1): the same term from the other side, so that Newton's
  third law holds (check 4).
Bodies whose volumes intersect are rejected.

Independent checks run by this script (it stops with an AssertionError if one fails)
----------------------------------------------------------------------------------
1. The closed-form phi integral: face-pair integrals against the literal 2-D tanh-sinh
   quadrature of the elementary G (6 face pairs, relative 1e-20).
2. Precision: every face pair's quadrature error estimate (mpmath's, conservative) below
   1e-16 of the row's scale_N, and every third row recomputed at 40 digits (1e-20 of scale_N).
3. Thin coil around a magnet: against the direct Lorentz force
   F_z = -(J2/mu0) 2 pi rho_s int B_r(rho_s, z) dz over the sheet, B_r from magnet 1's face
   charges by quadrature (its radial integral elementary, then phi and z by tanh-sinh), at
   three configurations (relative 1e-15).
4. Newton's third law: every row without a thick coil recomputed with the bodies swapped
   (a different quadrature: the other face is now the outer variable), |F12 + F21| <= 1e-20
   scale_N.
5. Far field: |F - F_dipole| <= 10 (L/z)^2 |F_dipole| (L the largest body dimension).
6. Thick coils: two rows (separated, and around a magnet) recomputed as the integral of
   thin-sheet forces over the sheet radius (16-point Gauss-Legendre per interval, 20 digits;
   relative 1e-12), which tests the Fubini weighting and the sheet-averaged linkage term.
7. The contact term of two touching equal magnets against -J1 J2 A / (2 mu0).

Run: ``python3 scripts/reference_force.py`` (rewrites the CSV; deterministic). mpmath uses gmpy2
for speed when it is installed; the values do not depend on it.
"""

import csv
import os
import sys
import time
from dataclasses import dataclass
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from mpmath import mp, mpf, sqrt, pi, quad, cos, sin, log, nstr  # noqa: E402

import mp_elliptic as me  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")

BASE_DPS = 30
CHECK_DPS = 40


def mu0():
    return 4 * pi * mpf("1e-7")


def to_mp(fr):
    """An exact Fraction (built from doubles) to mpf at the working precision."""
    return mpf(fr.numerator) / fr.denominator


@dataclass(frozen=True)
class Body:
    kind: str  # "magnet" or "coil"
    ri: float
    ro: float
    h: float
    z: float
    j: float

    def __post_init__(self):
        assert self.kind in ("magnet", "coil")
        assert 0 <= self.ri <= self.ro and self.h > 0
        if self.kind == "magnet":
            assert self.ri < self.ro

    @property
    def thick(self):
        return self.kind == "coil" and self.ri < self.ro

    def zrange(self):
        zc, hh = Fraction(self.z), Fraction(self.h) / 2
        return zc - hh, zc + hh

    def faces(self):
        """(s, plane, a, b, thick_ri) for the top and bottom faces; a coil's are full disks."""
        bottom, top = self.zrange()
        if self.kind == "magnet":
            a, b, w = self.ri, self.ro, None
        else:
            a, b, w = 0.0, self.ro, (self.ri if self.thick else None)
        return [(1, top, a, b, w), (-1, bottom, a, b, w)]

    def cross_section(self):
        """The radial extent of the magnetized region (material annulus, or a coil's disk)."""
        assert not self.thick
        return (self.ri, self.ro) if self.kind == "magnet" else (0.0, self.ro)

    def volume(self):
        if self.thick:
            ri, ro = mpf(self.ri), mpf(self.ro)
            return pi * mpf(self.h) * (ri * ri + ri * ro + ro * ro) / 3  # sheet-averaged area
        a, b = (mpf(x) for x in self.cross_section())
        return pi * (b * b - a * a) * mpf(self.h)


def intersects(b1, b2):
    """True if the two bodies' volumes overlap (a thin sheet has no volume but may not cut
    through a magnet)."""
    lo1, hi1 = b1.zrange()
    lo2, hi2 = b2.zrange()
    if not (lo1 < hi2 and lo2 < hi1):
        return False

    def radial(b):
        return (b.ri, b.ro)

    (a1, c1), (a2, c2) = radial(b1), radial(b2)
    if a1 == c1:  # thin sheet of body 1
        return a2 < a1 < c2
    if a2 == c2:
        return a1 < a2 < c1
    return a1 < c2 and a2 < c1


# ---------------------------------------------------------------------------------------------
# Face-pair integral
# ---------------------------------------------------------------------------------------------


def t_phi(rho1, rho, z):
    """T(rho1) = int_0^pi G(rho1; rho, phi) dphi in closed form (module docstring)."""
    if rho1 == 0:
        return -pi if z > 0 else pi
    rr = sqrt(rho * rho + z * z)
    r_plus = rr + rho
    r_minus = z * z / r_plus
    ss = (rho1 + rho) ** 2 + z * z
    kc2 = ((rho1 - rho) ** 2 + z * z) / ss
    p = r_minus / r_plus
    c1 = me.cel_with_scale_kc2(kc2, p, 1, 1)[0]
    c2 = me.cel_with_scale_kc2(kc2, 1 / p, 1, 1)[0]
    return z / sqrt(ss) * ((rho1 - rr) / r_plus * c1 - (rho1 + rr) / r_minus * c2)


def thick_weight(rho, ri, ro):
    return mpf(1) if rho <= ri else (ro - rho) / (ro - ri)


def face_pair(f1, f2, errors=None):
    """I(f1, f2) by 1-D tanh-sinh over face 2's radius of the closed-form phi integral."""
    _, plane1, a1, b1, w1 = f1
    _, plane2, a2, b2, w2 = f2
    assert w1 is None, "thick coils are supported as body 2 only"
    z = to_mp(plane2 - plane1)
    if z == 0:
        return mpf(0)
    a1, b1, a2, b2 = mpf(a1), mpf(b1), mpf(a2), mpf(b2)
    pts = {a2, b2} | {x for x in (a1, b1) if a2 < x < b2}
    if w2 is not None:
        ri2 = mpf(w2)
        if a2 < ri2 < b2:
            pts.add(ri2)

    def integrand(rho):
        v = t_phi(b1, rho, z) - (t_phi(a1, rho, z) if a1 > 0 else (-pi if z > 0 else pi))
        if w2 is not None:
            v *= thick_weight(rho, mpf(w2), b2)
        return rho * v

    val, err = quad(integrand, sorted(pts), error=True)
    if errors is not None:
        errors.append(4 * pi * err)
    return 4 * pi * val


def g_elementary(rho1, rho, c, s2, z):
    d = rho * rho * s2 + z * z
    q = rho1 * rho1 - 2 * rho1 * rho * c + rho * rho + z * z
    return z * (rho * c * rho1 - rho * rho - z * z) / (d * sqrt(q))


def face_pair_2d(f1, f2):
    """Check 1: the literal 2-D quadrature (phi and rho by tanh-sinh) of the elementary G."""
    _, plane1, a1, b1, _ = f1
    _, plane2, a2, b2, _ = f2
    z = to_mp(plane2 - plane1)
    a1, b1, a2, b2 = mpf(a1), mpf(b1), mpf(a2), mpf(b2)

    def inner(rho):
        def f(phi):
            c = cos(phi)
            s2 = sin(phi) ** 2
            v = g_elementary(b1, rho, c, s2, z)
            if a1 > 0:
                v -= g_elementary(a1, rho, c, s2, z)
            else:
                v += z * sqrt(rho * rho + z * z) / (rho * rho * s2 + z * z)
            return v

        return quad(f, [0, pi])

    pts = sorted({a2, b2} | {x for x in (a1, b1) if a2 < x < b2})
    return 4 * pi * quad(lambda rho: rho * inner(rho), pts)


# ---------------------------------------------------------------------------------------------
# Force
# ---------------------------------------------------------------------------------------------


def chi(zrange, plane):
    lo, hi = zrange
    if lo < plane < hi:
        return mpf(1)
    if plane == lo or plane == hi:
        return mpf(1) / 2
    return mpf(0)


def overlap_area(face2, section1):
    """Area of body 2's face inside body 1's magnetized cross-section (sheet-averaged for a
    thick coil face)."""
    _, _, a2, b2, w2 = face2
    lo, hi = (mpf(x) for x in section1)

    def area(a, b):
        inner_r = max(a, lo)
        outer_r = min(b, hi)
        return pi * (outer_r ** 2 - inner_r ** 2) if outer_r > inner_r else mpf(0)

    if w2 is None:
        return area(mpf(a2), mpf(b2))
    ri, ro = mpf(w2), mpf(b2)
    pts = sorted({ri, ro} | {x for x in (lo, hi) if ri < x < ro})
    return quad(lambda rs: area(mpf(0), rs), pts) / (ro - ri)


def force_terms(b1, b2, errors=None):
    """The list of terms whose sum is the z force on body 2 (newtons)."""
    assert not intersects(b1, b2), (b1, b2)
    j1, j2, m0 = mpf(b1.j), mpf(b2.j), mu0()
    pref = j1 * j2 / (4 * pi * m0)
    terms = []
    for f1 in b1.faces():
        for f2 in b2.faces():
            errs = []
            terms.append(pref * f1[0] * f2[0] * face_pair(f1, f2, errs))
            if errors is not None:
                errors.extend(abs(pref) * e for e in errs)  # in newtons
    link = mpf(0)
    section1 = b1.cross_section()
    for f2 in b2.faces():
        link += f2[0] * chi(b1.zrange(), f2[1]) * overlap_area(f2, section1)
    terms.append(j1 * j2 / m0 * link)
    return terms


def force(b1, b2, errors=None):
    terms = force_terms(b1, b2, errors)
    return sum(terms), max(abs(t) for t in terms)


def dipole_force(b1, b2):
    m0 = mu0()
    dz = to_mp(Fraction(b2.z) - Fraction(b1.z))
    # attraction of co-aligned dipoles pulls body 2 toward body 1: the sign follows dz
    return -3 * mpf(b1.j) * mpf(b2.j) * b1.volume() * b2.volume() / (2 * pi * m0 * dz ** 3 * abs(dz))


# ---------------------------------------------------------------------------------------------
# Check 3: direct Lorentz force on a thin sheet
# ---------------------------------------------------------------------------------------------


def br_from_charges(magnet, rho, z):
    """B_r of a magnet at (rho, z) from its face charges: elementary radial integral, phi by
    tanh-sinh. Valid outside the magnet (B = mu0 H there)."""
    j = mpf(magnet.j)
    total = mpf(0)
    for s, plane, a, b, _ in magnet.faces():
        zz = z - to_mp(plane)
        a, b = mpf(a), mpf(b)

        def h_rad(rho1, c, s2, d):
            u = rho1 - rho * c
            q = u * u + d
            sq = sqrt(q)
            # ln(u + sqrt(Q)) up to the additive ln(D), which cancels between the two limits
            # of the radial integral; the form depends on the sign of u to avoid cancellation.
            lg = log(u + sq) if u >= 0 else log(d) - log(sq - u)
            return -c * (lg - u / sq) - rho * (1 - 2 * c * c) / sq + rho * rho * c * s2 * u / (d * sq)

        def f(phi):
            c = cos(phi)
            s2 = sin(phi) ** 2
            d = rho * rho * s2 + zz * zz
            return h_rad(b, c, s2, d) - h_rad(a, c, s2, d)

        total += s * 2 * quad(f, [0, pi])
    return j / (4 * pi) * total


def lorentz_force_on_sheet(magnet, coil):
    """-(J2/mu0) 2 pi rho_s int B_r(rho_s, z) dz over the thin coil's height."""
    assert coil.kind == "coil" and not coil.thick
    rho_s = mpf(coil.ro)
    lo, hi = coil.zrange()
    mlo, mhi = magnet.zrange()
    pts = sorted({lo, hi} | {x for x in (mlo, mhi) if lo < x < hi})
    integral = quad(lambda zz: br_from_charges(magnet, rho_s, zz), [to_mp(x) for x in pts])
    return -mpf(coil.j) / mu0() * 2 * pi * rho_s * integral


# ---------------------------------------------------------------------------------------------
# Cases
# ---------------------------------------------------------------------------------------------

R = 0.01  # the radius scale (m)


def stacked(b1_kind, ri1, ro1, h1, j1, b2_kind, ri2, ro2, h2, j2, gap, z1=0.0):
    """Body 2 above body 1 with the given gap between body 1's top and body 2's bottom."""
    b1 = Body(b1_kind, ri1, ro1, h1, z1, j1)
    z2 = z1 + h1 / 2 + gap + h2 / 2
    return b1, Body(b2_kind, ri2, ro2, h2, z2, j2)


def touching(b1_kind, ri1, ro1, h1, j1, b2_kind, ri2, ro2, h2, j2):
    """Body 1 just below the plane z = 0, body 2 just above (halving a double is exact, so the
    two faces are exactly coplanar)."""
    b1 = Body(b1_kind, ri1, ro1, h1, -h1 / 2, j1)
    b2 = Body(b2_kind, ri2, ro2, h2, h2 / 2, j2)
    assert b2.zrange()[0] == b1.zrange()[1], "touching rows must be exactly coplanar"
    return b1, b2


def cases():
    out = []

    def add(name, region, pair, far=False):
        out.append((name, region, pair[0], pair[1], far))

    # separated magnets, equal radii, gaps 1e-4 .. 10 radii
    for g in (1e-4, 1e-3, 1e-2, 0.1, 1.0, 3.0, 10.0):
        add(f"sep_equal_g{g:g}", "sep_equal_radii",
            stacked("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R, R, 1.3, g * R))
    # different radii
    for g in (1e-4, 1e-2, 1.0, 10.0):
        add(f"sep_r2_0.6_g{g:g}", "sep_different_radii",
            stacked("magnet", 0.0, R, R, 1.3, "magnet", 0.0, 0.6 * R, 0.5 * R, -0.7, g * R))
    for g in (1e-3, 0.1, 2.0):
        add(f"sep_r2_1.5_g{g:g}", "sep_different_radii",
            stacked("magnet", 0.0, R, 0.8 * R, 1.3, "magnet", 0.0, 1.5 * R, R, 1.3, g * R))
    # radii within 1e-12 and 1e-6 (relative)
    for rel, tag in ((1e-12, "sep_radii_1e-12"), (1e-6, "sep_radii_1e-6")):
        for g in (1e-4, 1e-2, 1.0):
            add(f"{tag}_g{g:g}", tag,
                stacked("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R * (1 + rel), R, 1.3, g * R))
    add("sep_radii_minus1e-12_g0.01", "sep_radii_1e-12",
        stacked("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R * (1 - 1e-12), 0.5 * R, -1.3, 0.01 * R))
    # rings
    add("sep_ring_below_g1e-3", "sep_ring",
        stacked("magnet", 0.4 * R, R, R, 1.3, "magnet", 0.0, R, R, 1.3, 1e-3 * R))
    add("sep_ring_below_g0.1", "sep_ring",
        stacked("magnet", 0.4 * R, R, R, 1.3, "magnet", 0.0, R, R, 1.3, 0.1 * R))
    add("sep_ring_above_g1", "sep_ring",
        stacked("magnet", 0.0, R, R, 1.3, "magnet", 0.4 * R, R, 0.6 * R, -0.7, 1.0 * R))
    add("sep_ring_ring_g1e-2", "sep_ring",
        stacked("magnet", 0.5 * R, R, R, 1.3, "magnet", 0.3 * R, 0.8 * R, R, 1.3, 1e-2 * R))
    add("sep_ring_ring_g0.5", "sep_ring",
        stacked("magnet", 0.5 * R, R, R, 1.3, "magnet", 0.3 * R, 0.8 * R, R, 1.3, 0.5 * R))
    add("sep_ring_ring_same_g0.2", "sep_ring",
        stacked("magnet", 0.5 * R, R, 0.5 * R, 1.3, "magnet", 0.5 * R, R, 0.5 * R, -1.3, 0.2 * R))
    add("sep_ring_inner_edge_match_g1e-3", "sep_ring",
        stacked("magnet", 0.5 * R, R, 0.5 * R, 1.3, "magnet", 0.0, 0.5 * R, 0.5 * R, 1.3, 1e-3 * R))
    # magnets and thin coils, separated
    add("sep_magnet_coil_g1e-2", "sep_coil",
        stacked("magnet", 0.0, R, R, 1.3, "coil", 1.2 * R, 1.2 * R, 0.5 * R, 0.05, 1e-2 * R))
    add("sep_magnet_coil_g0.5", "sep_coil",
        stacked("magnet", 0.0, R, R, 1.3, "coil", 1.2 * R, 1.2 * R, 0.5 * R, -0.05, 0.5 * R))
    add("sep_coil_magnet_g0.3", "sep_coil",
        stacked("coil", 0.8 * R, 0.8 * R, R, 0.03, "magnet", 0.0, R, R, 1.3, 0.3 * R))
    add("sep_coil_coil_g0.2", "sep_coil",
        stacked("coil", R, R, R, 0.03, "coil", 1.5 * R, 1.5 * R, 0.5 * R, 0.02, 0.2 * R))
    add("sep_coil_coil_equal_g1e-3", "sep_coil",
        stacked("coil", R, R, R, 0.03, "coil", R, R, R, -0.02, 1e-3 * R))
    # touching (coplanar faces, volumes not intersecting)
    add("touch_equal", "touching", touching("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R, R, 1.3))
    add("touch_equal_repel", "touching", touching("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R, R, -1.3))
    add("touch_smaller_above", "touching",
        touching("magnet", 0.0, R, R, 1.3, "magnet", 0.0, 0.6 * R, 0.5 * R, 1.3))
    add("touch_larger_above", "touching",
        touching("magnet", 0.0, 0.6 * R, R, 1.3, "magnet", 0.0, R, 0.5 * R, 1.3))
    add("touch_ring_on_solid", "touching",
        touching("magnet", 0.0, R, R, 1.3, "magnet", 0.4 * R, R, 0.5 * R, 1.3))
    add("touch_ring_ring_partial", "touching",
        touching("magnet", 0.5 * R, R, 0.5 * R, 1.3, "magnet", 0.25 * R, 0.75 * R, 0.5 * R, -0.7))
    add("touch_radii_1e-12", "touching",
        touching("magnet", 0.0, R, R, 1.3, "magnet", 0.0, R * (1 + 1e-12), R, 1.3))
    add("touch_coil_on_magnet", "touching",
        touching("magnet", 0.0, R, R, 1.3, "coil", 0.8 * R, 0.8 * R, 0.5 * R, 0.05))
    # nested: a ring magnet around a solid magnet, overlapping z ranges
    for dz, tag in ((0.0, "coplanar_both"), (0.25, "offset_0.25"), (0.5, "offset_0.5"),
                    (1.0, "faces_coplanar"), (1.5, "offset_1.5"), (-0.5, "offset_-0.5")):
        add(f"nest_ring_r1_{tag}", "nested_ring",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("magnet", R, 2 * R, R, dz * R, -1.3)))
    for dz, tag in ((0.0, "coplanar_both"), (0.3, "offset_0.3"), (0.75, "offset_0.75")):
        add(f"nest_ring_r1.2_{tag}", "nested_ring",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("magnet", 1.2 * R, 2 * R, 0.5 * R, dz * R, 1.3)))
    add("nest_magnet_in_ring_offset_0.2", "nested_ring",
        (Body("magnet", 1.1 * R, 1.8 * R, R, 0.0, 1.3), Body("magnet", 0.0, R, 1.5 * R, 0.2 * R, 1.3)))
    # nested: a thin coil around a magnet (Lorentz force, with the linkage term)
    rs = 1.3 * R
    for name, h2, dz in (
        ("symmetric", R, 0.0),                 # same z range: force 0 by symmetry
        ("symmetric_enclosing", 2 * R, 0.0),   # encloses, centred: 0
        ("top_in_bottom_out", R, -0.3 * R),
        ("bottom_in_top_out", R, 0.4 * R),
        ("fully_inside", 0.5 * R, 0.1 * R),
        ("fully_enclosing", 2 * R, 0.2 * R),
        ("top_coplanar", 0.5 * R, 0.25 * R),   # coil top in the magnet's top plane
        ("bottom_coplanar", 0.6 * R, 0.8 * R),  # coil bottom in the magnet's top plane
    ):
        add(f"nest_coil_{name}", "nested_coil",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("coil", rs, rs, h2, dz, 0.04)))
    add("nest_coil_close_radius", "nested_coil",
        (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("coil", 1.001 * R, 1.001 * R, R, 0.3 * R, 0.04)))
    add("nest_coil_around_ring", "nested_coil",
        (Body("magnet", 0.3 * R, R, R, 0.0, 1.3), Body("coil", rs, rs, 0.8 * R, 0.35 * R, -0.04)))
    # a magnet inside a coil (the coil is body 1)
    add("nest_magnet_in_coil_offset", "nested_magnet_in_coil",
        (Body("coil", rs, rs, R, 0.0, 0.04), Body("magnet", 0.0, R, R, 0.3 * R, 1.3)))
    add("nest_magnet_in_coil_top_coplanar", "nested_magnet_in_coil",
        (Body("coil", rs, rs, R, 0.0, 0.04), Body("magnet", 0.0, R, 0.5 * R, 0.25 * R, 1.3)))
    # thick coils (body 2)
    add("thick_sep_above", "thick_coil",
        stacked("magnet", 0.0, R, R, 1.3, "coil", 0.5 * R, 1.5 * R, 0.8 * R, 0.05, 0.2 * R))
    add("thick_sep_full_radius", "thick_coil",
        stacked("magnet", 0.0, R, R, 1.3, "coil", 0.0, 0.8 * R, 0.6 * R, -0.05, 0.5 * R))
    for dz, tag in ((0.0, "centred"), (0.3, "offset_0.3"), (0.8, "offset_0.8"), (0.25, "top_coplanar")):
        h2 = 0.5 * R if tag == "top_coplanar" else R
        add(f"thick_around_{tag}", "thick_coil",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("coil", 1.2 * R, 2.0 * R, h2, dz * R, 0.05)))
    # far field: separations 10 .. 300 body sizes (size = diameter 2R)
    for k in (10, 30, 100, 300):
        zsep = k * 2 * R
        add(f"far_magnets_{k}", "far_field",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("magnet", 0.0, R, R, zsep, 1.3)), far=True)
    for k in (10, 100):
        zsep = k * 2 * R
        add(f"far_magnet_coil_{k}", "far_field",
            (Body("magnet", 0.0, R, R, 0.0, 1.3), Body("coil", 1.2 * R, 1.2 * R, 0.5 * R, zsep, 0.05)),
            far=True)
        add(f"far_ring_ring_{k}", "far_field",
            (Body("magnet", 0.5 * R, R, R, 0.0, 1.3), Body("magnet", 0.3 * R, 0.8 * R, R, -zsep, -0.7)),
            far=True)
    return out


SYMMETRIC_ZERO = {"nest_coil_symmetric", "nest_coil_symmetric_enclosing", "thick_around_centred"}


# ---------------------------------------------------------------------------------------------
# Main
# ---------------------------------------------------------------------------------------------


def main():
    os.makedirs(DATA, exist_ok=True)
    t0 = time.time()
    rows = []
    results = {}
    worst = {"quad_err": mpf(0), "precision": mpf(0), "newton": mpf(0), "dipole": mpf(0)}
    all_cases = cases()
    with mp.workdps(BASE_DPS):
        for idx, (name, region, b1, b2, far) in enumerate(all_cases):
            errs = []
            f, scale = force(b1, b2, errs)
            worst["quad_err"] = max([worst["quad_err"]] + [e / scale for e in errs])
            if idx % 3 == 0:
                with mp.workdps(CHECK_DPS):
                    f_hi, _ = force(b1, b2)
                worst["precision"] = max(worst["precision"], abs(f_hi - f) / scale)
            if not (b1.thick or b2.thick):
                f_swap, _ = force(b2, b1)
                worst["newton"] = max(worst["newton"], abs(f + f_swap) / scale)
            dip = ""
            if far:
                fd = dipole_force(b1, b2)
                dz = abs(b2.z - b1.z)
                size = max(2 * b1.ro, b1.h, 2 * b2.ro, b2.h)
                rel = abs(f - fd) / abs(fd) / (10 * (size / dz) ** 2)
                assert rel <= 1, (name, f, fd)
                worst["dipole"] = max(worst["dipole"], rel)
                dip = me.fmt(fd)
            if name in SYMMETRIC_ZERO:
                assert abs(f) <= mpf(10) ** -25 * scale, (name, f, scale)
                f = mpf(0)
            results[name] = (b1, b2, f, scale)
            rows.append([name, b1.kind, me.fmt(b1.ri), me.fmt(b1.ro), me.fmt(b1.h), me.fmt(b1.z),
                         me.fmt(b1.j), b2.kind, me.fmt(b2.ri), me.fmt(b2.ro), me.fmt(b2.h),
                         me.fmt(b2.z), me.fmt(b2.j), me.fmt(f), dip, region, me.fmt(scale)])
            print(f"  [{time.time() - t0:6.0f} s] {name}: {nstr(f, 17)} N", flush=True)
    assert worst["quad_err"] < mpf(10) ** -16, worst
    assert worst["precision"] < mpf(10) ** -20, worst
    assert worst["newton"] < mpf(10) ** -20, worst
    path = os.path.join(DATA, "force_pairs.csv")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["case", "kind1", "ri1", "ro1", "h1", "z1", "j1", "kind2", "ri2", "ro2", "h2",
                    "z2", "j2", "force_N", "dipole_N", "region", "scale_N"])
        w.writerows(rows)
    t1 = time.time()
    print(f"[{t1 - t0:.0f} s] force_pairs.csv: {len(rows)} rows")
    print("check 2 (worst quadrature error estimate / scale_N):", nstr(worst["quad_err"], 3))
    print("check 2 (30 vs 40 digits on every third row, / scale_N):", nstr(worst["precision"], 3))
    print("check 4 (Newton's third law, |F12 + F21| / scale_N):", nstr(worst["newton"], 3))
    print("check 5 (far field, worst |F - F_dip| / (10 (L/z)^2 |F_dip|)):", nstr(worst["dipole"], 3))

    # check 7: contact term of touching equal magnets
    with mp.workdps(BASE_DPS):
        b1, b2, f, _ = results["touch_equal"]
        terms = force_terms(b1, b2)
        contact = terms[-1]
        expect = -mpf(b1.j) * mpf(b2.j) * pi * mpf(R) ** 2 / (2 * mu0())
        assert abs(contact / expect - 1) < mpf(10) ** -25
    print("check 7 (contact term of touching magnets = -J1 J2 A / (2 mu0)): ok")

    # check 1: closed-form phi integral against the literal 2-D quadrature
    w1 = mpf(0)
    with mp.workdps(BASE_DPS):
        for name, i1, i2 in (("sep_equal_g1", 0, 1), ("sep_r2_1.5_g0.1", 0, 1),
                             ("sep_ring_ring_g0.5", 0, 1), ("nest_ring_r1_offset_0.25", 0, 0),
                             ("nest_coil_top_in_bottom_out", 1, 1), ("sep_r2_0.6_g1", 1, 0)):
            b1, b2, _, _ = results[name]
            f1, f2 = b1.faces()[i1], b2.faces()[i2]
            v1 = face_pair(f1, f2)
            v2 = face_pair_2d(f1, f2)
            w1 = max(w1, abs(v1 - v2) / abs(v2))
    assert w1 < mpf(10) ** -20, w1
    t2 = time.time()
    # (0 means bit-identical: mpmath.quad works with guard digits, so two routes that are both
    # accurate beyond the working precision round to the same number)
    print(f"[{t2 - t1:.0f} s] check 1 (closed-form phi integral vs 2-D quadrature, rel):", nstr(w1, 3))

    # check 3: Lorentz force on thin sheets around a magnet
    w3 = mpf(0)
    with mp.workdps(BASE_DPS):
        for name in ("nest_coil_top_in_bottom_out", "nest_coil_fully_inside", "nest_coil_top_coplanar"):
            b1, b2, f, _ = results[name]
            fl = lorentz_force_on_sheet(b1, b2)
            w3 = max(w3, abs(fl - f) / abs(f))
    assert w3 < mpf(10) ** -15, w3
    t3 = time.time()
    print(f"[{t3 - t2:.0f} s] check 3 (direct Lorentz force on the sheet, rel):", nstr(w3, 3))

    # check 6: thick coils as the integral of thin-sheet forces over the sheet radius, by a
    # fixed 16-point Gauss-Legendre rule per interval (split where the sheet radius crosses
    # the magnet's radius); the nodes are rounded to doubles, which moves them by 1e-16
    # relative, far below the 1e-12 target
    import numpy as np

    gl_x, gl_w = np.polynomial.legendre.leggauss(16)
    w6 = mpf(0)
    with mp.workdps(20):
        for name in ("thick_sep_above", "thick_around_offset_0.3"):
            b1, b2, f, _ = results[name]
            ri, ro = mpf(b2.ri), mpf(b2.ro)
            pts = sorted({ri, ro} | {x for x in (mpf(b1.ro),) if ri < x < ro})
            total = mpf(0)
            for lo, hi in zip(pts[:-1], pts[1:]):
                mid, half = (lo + hi) / 2, (hi - lo) / 2
                for x, w in zip(gl_x, gl_w):
                    rs = float(mid + half * mpf(float(x)))
                    sheet = Body("coil", rs, rs, b2.h, b2.z, b2.j)
                    total += half * mpf(float(w)) * force(b1, sheet)[0]
            fq = total / (ro - ri)
            w6 = max(w6, abs(fq - f) / abs(f))
    assert w6 < mpf(10) ** -12, w6
    print(f"[{time.time() - t3:.0f} s] check 6 (thick coil = 16-point Gauss-Legendre over sheets, rel):",
          nstr(w6, 3))
    print(f"total {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
