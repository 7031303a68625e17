"""Peer computation of hevis's coil-by-coil dynamic model of the tubular damper (scipy).

Writes tests/data/damper_dynamic.csv: for a set of excitations, connections and flux profiles,
the settled-cycle peak force, energy-equivalent damping, mean and RMS load power and copper loss.

What is modelled (the same physics as crates/magnetics/src/tubular/{linkage,machine,dynamic}.rs)
-------------------------------------------------------------------------------------------------
Armature of 4 poles / 3 magnets, magnet j polarized (-1)^j, centred at x(t) = x0 + A sin(wt);
15 contiguous coils of length tau/3 centred on the stator; coil k in phase k mod 3 with series
sign s_k = (-1)^(k div 3), phase G reversed. The turn flux Phi(u) is the square (trapezoidal)
profile of the lumped circuit, or that profile's radial flux convolved with a triangular kernel
of half-width w. Coil EMF e_k = -n (Phi(top - x) - Phi(bottom - x)) ... times -v, force on the
armature sum_k i_k dlambda_k/dx.

Why it is independent of the Rust code
--------------------------------------
- Phi: numpy.interp through the pole-edge knots (square); the smoothed profile is the numerical
  convolution of that with the kernel by scipy.integrate.quad at 4001 grid points per 100 mm,
  interpolated by a cubic spline (Rust: closed-form cubic ramp pieces).
- Circuits: standard, each coil's ODE; star, two MESH currents (R-G and G-B meshes, 2x2 solve
  for the derivatives); delta, the three winding currents as states with the two free NODE
  potentials solved from Kirchhoff's current law at every right-hand-side call (Rust decomposes
  every connection into independent channels instead).
- Time integration: scipy solve_ivp DOP853, rtol 1e-11, from rest over 8 cycles (the electrical
  time constants are at most a few percent of a period, except the case with L = 2 H, which runs
  40 cycles), last cycle sampled at 40000 points; peak refined by a bounded scalar search
  (Rust: exponential first-order-hold steps, exact periodic start by shooting, 1024 samples).

Inputs are written with the outputs, so the Rust test can build the same machine directly.
Run: python3 scripts/reference_damper_dynamic.py   (about a minute; deterministic)
"""
import csv
import math
import os

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize_scalar

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "tests", "data")

TAU = 25.4e-3
RATIO = 3.0
POLES = 4
COILS = 15
MU0 = 4e-7 * math.pi


def flux_prototype():
    # The linear lumped circuit of the prototype, from the independent mpmath script.
    import sys

    sys.path.insert(0, HERE)
    import reference_damper_lumped as lumped

    res = lumped.solve(lumped.PROTOTYPE, lumped.h_linear(1000.0))
    return float(res["bm"]) * math.pi * (19.05e-3**2 - 6.35e-3**2)


def coil_electrics(turns, sigma):
    d = 0.127e-3 * 92 ** ((36 - 28) / 39)
    area = math.pi * d * d / 4
    ra, rc = 20.4e-3, 24.27e-3
    r_mean = (ra + rc) / 2
    resistance = turns * 2 * math.pi * r_mean / (sigma * area)
    inductance = MU0 * turns**2 * math.pi * r_mean**2 / (TAU / 3)
    return resistance, inductance


class Profile:
    def __init__(self, flux, half_width):
        tau_i = TAU / (1 + RATIO)
        tau_m = TAU - tau_i
        length = POLES * tau_i + (POLES - 1) * tau_m
        knots, values = [], []
        plateau = lambda j: 0.0 if (j < 0 or j >= POLES - 1) else (flux if j % 2 == 0 else -flux)
        for j in range(POLES):
            start = -length / 2 + j * TAU
            knots += [start, start + tau_i]
            values += [plateau(j - 1), plateau(j)]
        self.knots = np.array(knots)
        self.values = np.array(values)
        self.w = half_width
        if half_width > 0:
            w = half_width
            lo, hi = self.knots[0] - w - 1e-3, self.knots[-1] + w + 1e-3
            grid = np.linspace(lo, hi, int(round((hi - lo) / 25e-6)) + 1)
            kernel = lambda t: (w - abs(t)) / w**2

            def smooth(u):
                f = lambda t: self.square(u - t) * kernel(t)
                kinks = sorted({u - k for k in self.knots if -w < u - k < w} | {0.0})
                pts = [-w] + kinks + [w]
                return sum(quad(f, a, b, epsabs=1e-16, epsrel=1e-13, limit=200)[0]
                           for a, b in zip(pts[:-1], pts[1:]) if b > a)

            vals = np.array([smooth(u) for u in grid])
            self.spline = CubicSpline(grid, vals)
            self.lo, self.hi = lo, hi

    def square(self, u):
        return np.interp(u, self.knots, self.values, left=0.0, right=0.0)

    def __call__(self, u):
        if self.w == 0:
            return self.square(u)
        u = np.asarray(u)
        inside = (u > self.lo) & (u < self.hi)
        return np.where(inside, self.spline(np.clip(u, self.lo, self.hi)), 0.0)


def simulate(case, flux):
    turns, resistance, inductance = case["turns"], case["R"], case["L"]
    profile = Profile(flux, case["w"])
    coil_len = TAU / 3
    edges = (np.arange(COILS + 1) - COILS / 2) * coil_len
    n_density = turns / coil_len
    signs = np.array([(1 if (k // 3) % 2 == 0 else -1) * (-1 if k % 3 == 1 else 1) for k in range(COILS)])
    phase_of = np.arange(COILS) % 3
    omega = 2 * math.pi * case["f"]
    amp, x0, r_ext = case["A"], case["x0"], case["Rext"]
    conn = case["conn"]
    n_ph = COILS // 3
    r_ph, l_ph = n_ph * resistance, n_ph * inductance

    def grads(t):
        x = x0 + amp * math.sin(omega * t)
        phi = profile(edges - x)
        return -n_density * (phi[1:] - phi[:-1])

    def vel(t):
        return amp * omega * math.cos(omega * t)

    def phase_sum(values):
        return np.array([np.sum(signs[phase_of == p] * values[phase_of == p]) for p in range(3)])

    if conn == "standard":
        n_state = COILS

        def rhs(t, i):
            e = -grads(t) * vel(t)
            if inductance == 0:
                raise AssertionError
            return (e - (resistance + r_ext) * i) / inductance

        def coil_currents(t, i):
            return i
    elif conn == "star":
        n_state = 2

        def phase_currents(j):
            return np.array([j[0], j[1] - j[0], -j[1]])

        def rhs(t, j):
            e = phase_sum(-grads(t) * vel(t))
            i = phase_currents(j)
            rt = r_ph + r_ext
            # Mesh m: branch a minus branch b = 0, branch p: L di_p + rt i_p - e_p.
            # di = [dj0, dj1 - dj0, -dj1]  ->  solve the 2x2 system for dj.
            b1 = (e[0] - e[1]) - rt * (i[0] - i[1])
            b2 = (e[1] - e[2]) - rt * (i[1] - i[2])
            m = l_ph * np.array([[2.0, -1.0], [-1.0, 2.0]])
            return np.linalg.solve(m, np.array([b1, b2]))

        def coil_currents(t, j):
            return signs * phase_currents(j)[phase_of]
    elif conn == "delta":
        n_state = 3
        # Winding p from node minus[p] to node plus[p]: R 2->1, G 3->2, B 1->3 (node 3 grounded).
        minus = [2, 3, 1]
        plus = [1, 2, 3]

        def node_voltages(i):
            g = 1.0 / r_ext
            # Unknowns V1, V2; V3 = 0. KCL: winding current enters plus node, leaves minus node;
            # load p carries (V_plus - V_minus) / r_ext from plus to minus.
            a = np.zeros((2, 2))
            b = np.zeros(2)
            for p in range(3):
                for node, sgn in ((plus[p], 1.0), (minus[p], -1.0)):
                    if node == 3:
                        continue
                    row = node - 1
                    b[row] += sgn * i[p]  # winding current into the node, moved to the rhs
                    # load current out of the node: sgn * (V_plus - V_minus) * g
                    for n2, s2 in ((plus[p], 1.0), (minus[p], -1.0)):
                        if n2 != 3:
                            a[row, n2 - 1] += sgn * s2 * g
            v12 = np.linalg.solve(a, b)
            volts = {1: v12[0], 2: v12[1], 3: 0.0}
            return np.array([volts[plus[p]] - volts[minus[p]] for p in range(3)])

        def rhs(t, i):
            e = phase_sum(-grads(t) * vel(t))
            v_term = node_voltages(i)
            return (e - r_ph * i - v_term) / l_ph

        def coil_currents(t, i):
            return signs * i[phase_of]
    else:
        raise ValueError(conn)

    period = 2 * math.pi / omega
    settle = case.get("settle", 8)
    sol = solve_ivp(rhs, (0.0, settle * period), np.zeros(n_state), method="DOP853",
                    rtol=1e-11, atol=1e-14, max_step=period / 400, dense_output=True)
    assert sol.success, sol.message
    t0 = (settle - 1) * period

    def outputs_at(t):
        state = sol.sol(t)
        ic = coil_currents(t, state)
        force = float(np.dot(ic, grads(t)))
        if conn == "standard":
            p_load = r_ext * float(np.dot(state, state))
            p_cu = resistance * float(np.dot(state, state))
        elif conn == "star":
            ip = np.array([state[0], state[1] - state[0], -state[1]])
            p_load = r_ext * float(np.dot(ip, ip))
            p_cu = r_ph * float(np.dot(ip, ip))
        else:
            v_term = node_voltages(state)
            p_load = float(np.dot(v_term, v_term)) / r_ext
            p_cu = r_ph * float(np.dot(state, state))
        return force, p_load, p_cu

    m = 40000
    ts = t0 + period * np.arange(m) / m
    samples = np.array([outputs_at(t) for t in ts])
    forces, p_load, p_cu = samples[:, 0], samples[:, 1], samples[:, 2]
    v = np.array([vel(t) for t in ts])
    k = int(np.argmax(np.abs(forces)))
    dt = period / m
    res = minimize_scalar(lambda t: -abs(outputs_at(t)[0]), bounds=(ts[k] - dt, ts[k] + dt),
                          method="bounded", options=dict(xatol=1e-13))
    f_max = max(float(np.max(np.abs(forces))), -float(res.fun))
    v_max = amp * omega
    return dict(
        force_max=f_max,
        damping_energy=-float(np.mean(forces * v)) / (0.5 * v_max**2),
        power_load_mean=float(np.mean(p_load)),
        power_load_rms=float(np.sqrt(np.mean(p_load**2))),
        power_copper_mean=float(np.mean(p_cu)),
    )


def main():
    flux = flux_prototype()
    r275, l275 = coil_electrics(275, 5.96e7)
    r245, l245 = coil_electrics(245, 5.3e7)
    designed = dict(turns=275, R=r275, L=l275)
    built = dict(turns=245, R=r245, L=l245)
    w = 24.27e-3 - 19.05e-3
    cases = [
        dict(designed, conn="standard", w=0.0, x0=0.0, f=15.0, A=12.7e-3, Rext=8.0),
        dict(built, conn="standard", w=0.0, x0=0.0, f=10.0, A=3.82e-3, Rext=0.0),
        dict(designed, conn="standard", w=w, x0=0.0, f=15.0, A=12.7e-3, Rext=3.0),
        dict(built, conn="star", w=0.0, x0=0.0, f=10.0, A=4.03e-3, Rext=40.0),
        dict(designed, conn="star", w=w, x0=0.0, f=15.0, A=12.7e-3, Rext=0.0),
        dict(built, conn="delta", w=0.0, x0=0.0, f=10.0, A=4.03e-3, Rext=40.0),
        dict(designed, conn="delta", w=w, x0=0.0, f=15.0, A=12.7e-3, Rext=10.0),
        dict(designed, conn="standard", w=0.0, x0=3e-3, f=5.0, A=20e-3, Rext=5.0),
        dict(designed, conn="standard", w=0.0, x0=1e-3, f=10.0, A=5e-3, Rext=2.0, L=2.0, settle=40),
        dict(built, conn="delta", w=0.0, x0=-2e-3, f=25.0, A=8e-3, Rext=1.0),
    ]
    header = ["connection", "half_width_m", "offset_m", "freq_hz", "amp_m", "r_ext_ohm", "flux_Wb",
              "turns", "coil_resistance_ohm", "coil_inductance_H", "force_max_N",
              "damping_energy_N_s_per_m", "power_load_mean_W", "power_load_rms_W",
              "power_copper_mean_W"]
    rows = []
    for case in cases:
        out = simulate(case, flux)
        rows.append([case["conn"], repr(case["w"]), repr(case["x0"]), repr(case["f"]), repr(case["A"]),
                     repr(case["Rext"]), repr(flux), repr(float(case["turns"])), repr(case["R"]),
                     repr(case["L"])] + [repr(out[k]) for k in ("force_max", "damping_energy",
                     "power_load_mean", "power_load_rms", "power_copper_mean")])
        print(case["conn"], case["w"], case["f"], case["A"], case["Rext"], out)
    with open(os.path.join(OUT, "damper_dynamic.csv"), "w", newline="") as f:
        wr = csv.writer(f, lineterminator="\n")
        wr.writerow(header)
        wr.writerows(rows)


if __name__ == "__main__":
    main()
