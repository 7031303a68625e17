"""Time the scipy peer (scripts/reference_damper_dynamic.py) on one dynamic design point, for
the side-by-side speed comparison with `cargo bench --bench damper` in notes/damper-README.md.

The point: designed prototype, standard connection, 15 coils, 10 Hz, 3.82 mm, R_ext = 8 ohm,
square profile. The peer integrates from rest over 6 cycles (5 settled after a first one) with
solve_ivp DOP853 at rtol 1e-6 (a typical engineering setting) and at the reference setting
rtol 1e-11, and samples one cycle at 1024 points (as the Rust default does).
Run: python3 scripts/peer_timing_damper.py
"""
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reference_damper_dynamic as ref  # noqa: E402


def point(rtol):
    flux = ref.flux_prototype()
    r, l = ref.coil_electrics(275, 5.96e7)
    profile = ref.Profile(flux, 0.0)
    coil_len = ref.TAU / 3
    edges = (np.arange(ref.COILS + 1) - ref.COILS / 2) * coil_len
    n_density = 275 / coil_len
    omega, amp, r_ext = 2 * math.pi * 10.0, 3.82e-3, 8.0
    period = 2 * math.pi / omega

    def grads(t):
        phi = profile(edges - amp * math.sin(omega * t))
        return -n_density * (phi[1:] - phi[:-1])

    def rhs(t, i):
        return (-grads(t) * amp * omega * math.cos(omega * t) - (r + r_ext) * i) / l

    start = time.perf_counter()
    sol = solve_ivp(rhs, (0, 6 * period), np.zeros(ref.COILS), method="DOP853", rtol=rtol,
                    atol=1e-12, dense_output=True)
    ts = 5 * period + period * np.arange(1024) / 1024
    forces = [float(np.dot(sol.sol(t), grads(t))) for t in ts]
    elapsed = time.perf_counter() - start
    return elapsed, max(abs(f) for f in forces)


if __name__ == "__main__":
    for rtol in (1e-6, 1e-11):
        runs = [point(rtol) for _ in range(3)]
        best = min(t for t, _ in runs)
        print(f"scipy peer rtol {rtol:g}: {best * 1e3:.1f} ms per design point, F_max {runs[0][1]:.4f} N")
