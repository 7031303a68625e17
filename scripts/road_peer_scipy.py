"""Peer of `hevis simulate road --hydraulic twin-tube`: the quarter car of thesis eqs 4.1-4.2
with the twin-tube damper (the independent peer of scripts/reference_twin_tube.py), the coil's
current as a state, a fixed load, integrated by scipy's solve_ivp (Radau, rtol 1e-6) over the
road that hevis wrote, for a side-by-side timing and a check of the statistics.

    hevis simulate road --hydraulic twin-tube --duration-s 60 --every 1 -o run.csv
    python3 scripts/road_peer_scipy.py run.csv 60

The road heights are read from the series' road_height_m column (one sample per node with
--every 1 and --substeps 1); the ground velocity is constant over each segment, and the peer
hands solve_ivp the whole record at once (the usual way), its right-hand side looking the
segment up. Prints the peer's wall time and its RMS body acceleration, RMS tyre load ratio and
mean load power, beside hevis's from the same series.
"""
import csv
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import reference_twin_tube as tt  # noqa: E402

# Table 4.2 case 1, R_l = 0.3 R_c, hevis's road-model defaults.
MS, MU, KT, KS = 362.7, 40.0, 182087.0, 9808.5
RC, KV, ALPHA, RL = 23.12, 197.55, 0.0025, 6.936
L = ALPHA * RC
G = 9.81


def main(path, duration):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time_s"]) for r in rows])
    y = np.array([0.0] + [float(r["road_height_m"]) for r in rows])
    h = t[0]
    n = int(round(duration / h))
    vy = np.diff(y)[:n] / h
    p = tt.default_params()
    rest = [p["pa0"]] * 4
    f0 = tt.force(p, rest)

    def rhs(tt_, u):
        k = min(int(tt_ / h), n - 1)
        zs, vs, zt, vu, cur = u[:5]
        v = vs - vu
        fh = tt.force(p, u[5:9]) - f0
        fd = fh + KV * cur
        dp = tt.rates(p, zs, v, u[5:9])
        return [v, (-KS * zs + fd) / MS, vu - vy[k],
                (KS * zs - fd - KT * zt) / MU,
                (-KV * v - (RC + RL) * cur) / L] + dp

    u0 = np.array([0.0] * 5 + rest)
    atol = np.array([1e-9, 1e-8, 1e-9, 1e-8, 1e-8] + [1e-6 * p["pa0"]] * 4)
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, n * h), u0, method="Radau", rtol=1e-6, atol=atol,
                    t_eval=t[:n], max_step=h)
    wall = time.perf_counter() - start
    if not sol.success:
        raise RuntimeError(sol.message)
    zs, vs, zt, vu, cur = sol.y[:5]
    fh = np.array([tt.force(p, sol.y[5:9, k]) for k in range(sol.y.shape[1])]) - f0
    acc = (-KS * zs + fh + KV * cur) / MS
    tyre = KT * zt / ((MS + MU) * G)
    power = RL * cur**2
    hevis_acc = np.array([float(r["body_accel_m_s2"]) for r in rows[:n]])
    hevis_tyre = np.array([float(r["tyre_load_ratio"]) for r in rows[:n]])
    hevis_power = np.array([float(r["power_W"]) for r in rows[:n]])
    rms = lambda a: math.sqrt(float(np.mean(a**2)))
    print(f"scipy Radau rtol 1e-6: {wall:.2f} s wall for {n * h:.3f} s simulated, {sol.nfev} rhs calls, {sol.njev} Jacobians")
    print(f"rms body accel  scipy {rms(acc):.6f}  hevis {rms(hevis_acc):.6f} m/s2")
    print(f"rms tyre load   scipy {rms(tyre):.6f}  hevis {rms(hevis_tyre):.6f}")
    print(f"mean load power scipy {float(np.mean(power)):.6f}  hevis {float(np.mean(hevis_power)):.6f} W")


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]))
