"""Bump energies for tests/cross_checks.rs: the quarter car of thesis eq 4.2 over the thesis's
haversine bump (10 cm, 1 m, 26.8224 m/s), integrated by scipy's DOP853 (rtol 1e-11) with the
energy integrals as extra states, to 3 s. Prints E_Rl, E_Rc and total for three designs."""
import numpy as np
from scipy.integrate import solve_ivp

ms, mu, kt = 362.7, 40.0, 182087.0
V, h, L = 26.8224, 0.1, 1.0
T, wb = L / V, 2 * np.pi * V / L
for name, ks, cs, rc, kv in [("not-optimized", 20053, 955.3, 10, 75), ("case 1", 9808.5, 189.7, 23.12, 197.55),
                             ("case 2", 9161.1, 282.9, 31.60, 161.61)]:
    rl, Lc = 0.3 * rc, 0.0025 * rc

    def rhs(t, s):
        xs, vs, xu, vu, fe = s[:5]
        y = h / 2 * (1 - np.cos(wb * t)) if t < T else 0.0
        i2 = (fe / kv) ** 2
        return [vs, (-ks * (xs - xu) - cs * (vs - vu) + fe) / ms, vu,
                (ks * (xs - xu) + cs * (vs - vu) - kt * (xu - y) - fe) / mu,
                (-(rc + rl) * fe - kv**2 * (vs - vu)) / Lc, rl * i2, rc * i2]

    a = solve_ivp(rhs, [0, T], np.zeros(7), method="DOP853", rtol=1e-11, atol=1e-13)
    b = solve_ivp(rhs, [T, 3.0], a.y[:, -1], method="DOP853", rtol=1e-11, atol=1e-13)
    e = b.y[5:, -1]
    print(f"{name}: E_Rl {e[0]:.3f} J, E_Rc {e[1]:.3f} J, total {e.sum():.3f} J")
