#!/usr/bin/env python3
"""Independent peer for hevis's nonlinear FEM: a magnet above a thin saturating steel plate,
solved with scikit-fem (P2 triangles, Newton with the exact Jacobian, scipy's sparse LU).

Axisymmetric magnetostatics in A_phi with the volume weight 2 pi r, A = 0 on the axis and on
the outer boundary: the same mathematics as hevis, coded independently (mesh, assembly,
quadrature, B-H evaluation, linear solver, force method). The iron follows either the exact
atan law (H(B) by Newton inversion of B(H), no spline) or a tabulated curve splined by scipy
(PCHIP slopes inside, hevis's documented end-slope clamp, a cubic Hermite spline).

The force on the magnet is computed two ways, neither of which hevis's test uses as is:
- virtual work: F = -dPi/dz, Pi the minimized energy functional, by a central difference of
  two solves with the magnet moved by +-delta on meshes of identical topology;
- the weighted Maxwell stress with a weight g = 1 on the magnet, 0 on the plate and boundary.
Each on three uniformly refined meshes; the reference is the Richardson extrapolation of the
virtual-work values, and its uncertainty the spread of the estimates.

Writes tests/data/fem_plate_peer.csv (case, quantity, value) and
tests/data/fem_bh_pchip.csv (the tabulated curve's spline sampled by scipy).

  python3 scripts/fem_skfem_peer.py          # the reference data, about 25 minutes
  python3 scripts/fem_skfem_peer.py --time   # the speed peer of benches/fem.rs (fem_plate)
"""
import csv
import math
import os
import sys

import numpy as np
import scipy.sparse.linalg as spla
from scipy.interpolate import PchipInterpolator
import skfem
from skfem import MeshTri, ElementTriP2, Basis, BilinearForm, LinearForm, Functional, asm, condense
from skfem.helpers import dot

MU0 = 4e-7 * math.pi
HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "tests", "data")

# --- geometry (m) -------------------------------------------------------------------------
MAGNET_R, MAGNET_H, GAP = 0.010, 0.010, 0.001
BREM, MU_REC = 1.3, 1.05
PLATE_R, PLATE_T = 0.030, 0.001
FAR = 0.4  # outer boundary: r = FAR, z = +-FAR

# --- B-H laws -------------------------------------------------------------------------------
ATAN_MU_I, ATAN_JS = 1000.0, 2.0
# A FEMM-like low-carbon steel table (H A/m, B T)
TABLE_H = [0.0, 150.0, 300.0, 600.0, 1200.0, 3000.0, 8000.0, 20000.0, 60000.0, 200000.0]
TABLE_B = [0.0, 0.70, 1.05, 1.30, 1.45, 1.60, 1.74, 1.86, 2.00, 2.20]


class AtanLaw:
    def __init__(self, mu_i, js):
        self.c = 0.5 * math.pi * MU0 * (mu_i - 1.0) / js
        self.js = js

    def b_of_h(self, h):
        return MU0 * h + self.js * (2 / math.pi) * np.arctan(self.c * h)

    def db_dh(self, h):
        return MU0 + self.js * (2 / math.pi) * self.c / (1 + (self.c * h) ** 2)

    def h_of_b(self, b):
        """H and dH/dB by Newton on B(H) = b, vectorized (b >= 0)."""
        b = np.asarray(b, dtype=float)
        h = b / (MU0 * 1000.0)
        lo = np.zeros_like(b)
        hi = b / MU0 + 1.0
        for _ in range(100):
            f = self.b_of_h(h) - b
            lo = np.where(f < 0, h, lo)
            hi = np.where(f > 0, h, hi)
            step = f / self.db_dh(h)
            nxt = h - step
            bad = (nxt <= lo) | (nxt >= hi)
            nxt = np.where(bad, 0.5 * (lo + hi), nxt)
            if np.all(np.abs(nxt - h) <= 1e-15 * np.maximum(h, 1e-30)):
                h = nxt
                break
            h = nxt
        return h, 1.0 / self.db_dh(h)

    def energy(self, b):
        # w(B) = B H - ∫ B dH, ∫_0^H B dH = mu0 H^2/2 + Js (2/pi) [H atan(cH) - ln(1 + c^2 H^2)/(2c)]
        h, _ = self.h_of_b(b)
        c = self.c
        co = MU0 * h * h / 2 + self.js * (2 / math.pi) * (h * np.arctan(c * h) - np.log1p((c * h) ** 2) / (2 * c))
        return b * h - co


class TableLaw:
    """hevis's documented curve: scipy's PCHIP slopes at the interior knots, its one-sided end
    slopes clamped to [s/2, 3 s] of the end secant (and the top one to 1/mu0), a cubic Hermite
    spline through the knots with those slopes, slope 1/mu0 beyond the last knot."""

    def __init__(self, h, b):
        from scipy.interpolate import CubicHermiteSpline
        self.b_knots = np.array(b, dtype=float)
        self.h_knots = np.array(h, dtype=float)
        slopes = PchipInterpolator(self.b_knots, self.h_knots).derivative()(self.b_knots)
        secant0 = (self.h_knots[1] - self.h_knots[0]) / (self.b_knots[1] - self.b_knots[0])
        secant_n = (self.h_knots[-1] - self.h_knots[-2]) / (self.b_knots[-1] - self.b_knots[-2])
        self.clamped = (not (0.5 * secant0 <= slopes[0] <= 3 * secant0),
                        not (0.5 * secant_n <= slopes[-1] <= min(3 * secant_n, 1 / MU0)))
        slopes[0] = min(max(slopes[0], 0.5 * secant0), 3 * secant0)
        slopes[-1] = min(max(slopes[-1], 0.5 * secant_n), 3 * secant_n, 1 / MU0)
        self.spline = CubicHermiteSpline(self.b_knots, self.h_knots, slopes)
        self.antiderivative = self.spline.antiderivative()
        self.b_end = self.b_knots[-1]
        self.h_end = self.h_knots[-1]
        self.w_end = float(self.antiderivative(self.b_end))

    def h_of_b(self, b):
        b = np.asarray(b, dtype=float)
        inside = b < self.b_end
        bi = np.minimum(b, self.b_end)
        h = np.where(inside, self.spline(bi), self.h_end + (b - self.b_end) / MU0)
        dh = np.where(inside, self.spline.derivative()(bi), 1 / MU0)
        return h, dh

    def energy(self, b):
        b = np.asarray(b, dtype=float)
        bi = np.minimum(b, self.b_end)
        x = np.maximum(b - self.b_end, 0.0)
        return np.where(b < self.b_end, self.antiderivative(bi), self.w_end + self.h_end * x + 0.5 * x * x / MU0)


# --- mesh ---------------------------------------------------------------------------------
def graded(a, b, h_a, h_b, h_max, ratio):
    """Nodes from a to b: sizes growing geometrically by `ratio` from h_a and h_b, capped."""
    def one_side(h0, length):
        xs, x, h = [0.0], 0.0, h0
        while x + h < length:
            x += h
            xs.append(x)
            h = min(h * ratio, h_max)
        return xs
    # symmetric two-sided grading by merging both ends
    length = b - a
    left = one_side(h_a, length / 2)
    right = one_side(h_b, length / 2)
    pts = [a + x for x in left] + [b - x for x in reversed(right)]
    pts = sorted(set(np.round(pts, 15)))
    # drop points closer than half the local size to the midpoint join
    out = [pts[0]]
    for p in pts[1:]:
        if p - out[-1] > 0.3 * min(h_a, h_b):
            out.append(p)
    if out[-1] != b:
        out[-1] = b
    return out


def axis_nodes(breaks, h_edge, h_max, ratio):
    nodes = []
    for a, b in zip(breaks[:-1], breaks[1:]):
        far = abs(a) >= FAR or abs(b) >= FAR
        if far:
            # one-sided geometric growth from the body edge out to the far boundary
            inner = b if abs(a) >= FAR else a
            outer = a if abs(a) >= FAR else b
            xs, x, h = [inner], inner, h_edge
            direction = 1.0 if outer > inner else -1.0
            while abs(outer - x) > 1.5 * h:
                x += direction * h
                xs.append(x)
                h *= ratio
            xs.append(outer)
            seg = sorted(xs)
        else:
            seg = graded(a, b, h_edge, h_edge, h_max, ratio)
        nodes.extend(seg[:-1])
    nodes.append(breaks[-1])
    return np.array(nodes)


def build_mesh(z_magnet_bottom, level):
    h_edge, h_max, ratio = 0.25e-3, 1.0e-3, 1.3
    r_breaks = [0.0, MAGNET_R, PLATE_R, FAR]
    z_breaks = [-FAR, -PLATE_T, 0.0, z_magnet_bottom, z_magnet_bottom + MAGNET_H, FAR]
    r = axis_nodes(r_breaks, h_edge, h_max, ratio)
    z = axis_nodes(z_breaks, h_edge, h_max, ratio)
    mesh = MeshTri.init_tensor(r, z)
    for _ in range(level):
        mesh = mesh.refined()
    return mesh


def build_mesh_moved(delta, level):
    """The mesh at magnet position +delta: the same topology, nodes between the plate and the
    far boundary stretched so the magnet's edges move by delta."""
    base = build_mesh(GAP, level)
    z_mag0 = GAP
    p = base.p.copy()
    z = p[1]
    top = z_mag0 + MAGNET_H
    # piecewise-linear map of z: fixed at 0 and FAR, shifted by delta on [GAP, GAP + H]
    new = z.copy()
    m1 = (z > 0) & (z < z_mag0)
    new[m1] = z[m1] * (z_mag0 + delta) / z_mag0
    m2 = (z >= z_mag0) & (z <= top)
    new[m2] = z[m2] + delta
    m3 = (z > top) & (z < FAR)
    new[m3] = top + delta + (z[m3] - top) * (FAR - top - delta) / (FAR - top)
    p[1] = new
    return MeshTri(p, base.t)


# --- solver -------------------------------------------------------------------------------
def solve(mesh, law, z_magnet_bottom, want_force=True):
    basis = Basis(mesh, ElementTriP2(), intorder=6)
    r_q = basis.global_coordinates().value[0]
    z_q = basis.global_coordinates().value[1]
    in_magnet = (r_q < MAGNET_R) & (z_q > z_magnet_bottom) & (z_q < z_magnet_bottom + MAGNET_H)
    in_plate = (r_q < PLATE_R) & (z_q > -PLATE_T) & (z_q < 0.0)
    nu0 = 1 / MU0
    nu_lin = np.where(in_magnet, nu0 / MU_REC, nu0)
    brem_q = np.where(in_magnet, BREM, 0.0)

    def curl(u, r):
        return (-u.grad[1], u.grad[0] + u / r)

    def field(a_interp, r):
        return (-a_interp.grad[1], a_interp.grad[0] + a_interp.value / r)

    boundary = basis.get_dofs(lambda x: (x[0] < 1e-14) | (x[0] > FAR - 1e-12) | (np.abs(x[1]) > FAR - 1e-12))
    n = basis.N
    a = np.zeros(n)

    def material(br, bz):
        bmag = np.sqrt(br * br + bz * bz)
        h, dh = law.h_of_b(bmag)
        with np.errstate(divide="ignore", invalid="ignore"):
            nu = np.where(bmag > 0, h / np.where(bmag > 0, bmag, 1.0), dh)
        return bmag, nu, dh

    def energy_of(a_vec):
        interp = basis.interpolate(a_vec)
        br, bz = field(interp, r_q)
        bmag = np.sqrt(br * br + bz * bz)
        w_lin = 0.5 * nu_lin * (br * br + (bz - brem_q) ** 2)
        w_iron = law.energy(bmag)
        w = np.where(in_plate, w_iron, w_lin)
        return float(np.sum(w * 2 * np.pi * r_q * basis.dx))

    iterations = 0
    for it in range(60):
        interp = basis.interpolate(a)
        br, bz = field(interp, r_q)
        bmag, nu_fe, dh_fe = material(br, bz)
        nu = np.where(in_plate, nu_fe, nu_lin)
        extra = np.where(in_plate & (bmag > 0), (dh_fe - nu_fe) / np.where(bmag > 0, bmag * bmag, 1.0), 0.0)
        t_rr = nu + extra * br * br
        t_rz = extra * br * bz
        t_zz = nu + extra * bz * bz
        hr = nu * br
        hz = np.where(in_magnet, nu_lin * (bz - BREM), nu * bz)

        @BilinearForm
        def jac(u, v, w):
            r = w.x[0]
            cu, cv = curl(u, r), curl(v, r)
            return 2 * np.pi * r * (cv[0] * (w["trr"] * cu[0] + w["trz"] * cu[1]) + cv[1] * (w["trz"] * cu[0] + w["tzz"] * cu[1]))

        @LinearForm
        def res(v, w):
            r = w.x[0]
            cv = curl(v, r)
            return 2 * np.pi * r * (w["hr"] * cv[0] + w["hz"] * cv[1])

        K = asm(jac, basis, trr=t_rr, trz=t_rz, tzz=t_zz)
        R = asm(res, basis, hr=hr, hz=hz)
        free = basis.complement_dofs(boundary)
        rnorm = np.linalg.norm(R[free])
        if it == 0:
            r0 = rnorm
        if it > 0 and rnorm <= 1e-11 * r0:
            break
        Kf = K[free][:, free].tocsc()
        delta = np.zeros(n)
        delta[free] = spla.spsolve(Kf, -R[free])
        e0 = energy_of(a)
        slope = float(delta[free] @ R[free])
        alpha = 1.0
        for _ in range(40):
            e1 = energy_of(a + alpha * delta)
            if e1 <= e0 + 1e-4 * alpha * slope + 1e-13 * abs(e0):
                break
            alpha *= 0.5
        a = a + alpha * delta
        iterations += 1
        if alpha == 1.0 and np.max(np.abs(delta)) <= 1e-10 * np.max(np.abs(a)):
            break
    result = {"energy": energy_of(a), "iterations": iterations, "basis": basis, "a": a}
    if want_force:
        # weighted Maxwell stress: g = 1 on the magnet, 0 on the plate and the boundary
        xs = basis.doflocs
        def dist(rect, x):
            dr = np.maximum(np.maximum(rect[0] - x[0], x[0] - rect[1]), 0.0)
            dz = np.maximum(np.maximum(rect[2] - x[1], x[1] - rect[3]), 0.0)
            return np.hypot(dr, dz)
        d_body = dist((0.0, MAGNET_R, z_magnet_bottom, z_magnet_bottom + MAGNET_H), xs)
        d_plate = dist((0.0, PLATE_R, -PLATE_T, 0.0), xs)
        d_wall = np.minimum(FAR - xs[0], FAR - np.abs(xs[1]))
        d_other = np.minimum(d_plate, np.maximum(d_wall, 0.0))
        g = np.where(d_body <= 0, 1.0, np.where(d_other <= 0, 0.0, d_other / (d_body + d_other + 1e-300)))
        interp = basis.interpolate(a)
        gi = basis.interpolate(g)
        br, bz = field(interp, r_q)
        air = ~(in_magnet | in_plate)
        integrand = -(bz * br * gi.grad[0] + 0.5 * (bz * bz - br * br) * gi.grad[1]) / MU0
        result["force_stress"] = float(np.sum(np.where(air, integrand, 0.0) * 2 * np.pi * r_q * basis.dx))
    return result


def field_at(res, points):
    """B at points by central differences of probed potentials within an element."""
    basis, a = res["basis"], res["a"]
    eps = 1e-7
    out = []
    for (r, z) in points:
        pts = np.array([[r + eps, r - eps, r, r, r], [z, z, z + eps, z - eps, z]])
        vals = basis.probes(pts) @ a
        da_dr = (vals[0] - vals[1]) / (2 * eps)
        da_dz = (vals[2] - vals[3]) / (2 * eps)
        out.append((-da_dz, da_dr + vals[4] / r))
    return out


POINTS = [(0.004, 0.0005), (0.012, -0.0005), (0.018, -0.0005), (0.006, GAP + 0.5 * MAGNET_H), (0.015, 0.004)]


def run_case(name, law, levels):
    rows = []
    delta = 2e-5
    forces_vw, forces_st, fields = [], [], []
    for level in levels:
        mp = solve(build_mesh_moved(+delta, level), law, GAP + delta, want_force=False)
        mm = solve(build_mesh_moved(-delta, level), law, GAP - delta, want_force=False)
        m0 = solve(build_mesh(GAP, level), law, GAP)
        f_vw = -(mp["energy"] - mm["energy"]) / (2 * delta)
        forces_vw.append(f_vw)
        forces_st.append(m0["force_stress"])
        fields.append(field_at(m0, POINTS))
        print(f"{name} level {level}: dofs {m0['basis'].N} newton {m0['iterations']} "
              f"F_vw {f_vw:.6f} F_stress {m0['force_stress']:.6f}", flush=True)
    # Richardson extrapolation of the virtual-work force (order from the three levels)
    f = forces_vw
    ratio = (f[1] - f[0]) / (f[2] - f[1])
    order = math.log(abs(ratio), 2) if ratio > 0 else 2.0
    order = min(max(order, 1.0), 4.0)
    extrapolated = f[2] + (f[2] - f[1]) / (2 ** order - 1)
    print(f"{name}: observed order {order:.2f}, extrapolated force {extrapolated:.6f}")
    rows.append((name, "force_N", extrapolated))
    rows.append((name, "force_uncertainty_N", max(abs(extrapolated - f[2]), abs(forces_st[-1] - f[2]))))
    rows.append((name, "force_stress_finest_N", forces_st[-1]))
    for k, (r, z) in enumerate(POINTS):
        br = fields[-1][k][0] + (fields[-1][k][0] - fields[-2][k][0]) / 3
        bz = fields[-1][k][1] + (fields[-1][k][1] - fields[-2][k][1]) / 3
        rows.append((name, f"br_T@{r * 1e3:g},{z * 1e3:g}", br))
        rows.append((name, f"bz_T@{r * 1e3:g},{z * 1e3:g}", bz))
    return rows


def time_peer():
    """The speed peer of the benchmark fem_plate: one nonlinear solve and its force per mesh
    level, timed (mesh, assembly, Newton with scipy's sparse LU, weighted-stress force)."""
    import time
    law = AtanLaw(ATAN_MU_I, ATAN_JS)
    for level in [0, 1]:
        t0 = time.perf_counter()
        res = solve(build_mesh(GAP, level), law, GAP)
        elapsed = time.perf_counter() - t0
        print(f"scikit-fem level {level}: {res['basis'].N} dofs, {res['iterations']} Newton steps, "
              f"force {res['force_stress']:.6f} N, {elapsed:.2f} s")


def main():
    if "--time" in sys.argv:
        time_peer()
        return
    levels = [0, 1, 2] if "--quick" not in sys.argv else [0, 1, 1]
    rows = []
    rows += run_case("atan", AtanLaw(ATAN_MU_I, ATAN_JS), levels)
    table = TableLaw(TABLE_H, TABLE_B)
    print(f"table end-slope clamps active (B = 0, top): {table.clamped}")
    rows += run_case("table", table, levels)
    with open(os.path.join(DATA, "fem_plate_peer.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "quantity", "value"])
        for row in rows:
            w.writerow([row[0], row[1], repr(float(row[2]))])
    # the tabulated curve's spline as scipy evaluates it, for hevis's spline test
    with open(os.path.join(DATA, "fem_bh_pchip.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["b_T", "h_A_per_m", "dh_db"])
        for b in np.linspace(0.0, 2.5, 251):
            h, dh = table.h_of_b(np.array([b]))
            w.writerow([repr(float(b)), repr(float(h[0])), repr(float(dh[0]))])
    with open(os.path.join(DATA, "fem_bh_table.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["h_A_per_m", "b_T"])
        for h, b in zip(TABLE_H, TABLE_B):
            w.writerow([h, b])


if __name__ == "__main__":
    main()
