"""Side-by-side NSGA-II on the thesis's suspension problem (eq 4.18): pymoo against hevis.

Same population (100), generations (200), bounds lb = [4000, 100, 4, 18],
ub = [30000, 3000, 50, 300] for (k_s, c_s, R_c, k_v), three seeds, exact H2 objectives at
G_r = 64e-7, V = 26.8224 m/s. hevis's side runs the command line,
`hevis optimize suspension --population 100 --generations 200 --seed S -o FRONT.csv`
(build it first: cargo build --release -p hevis-cli), whose stderr summary gives the run's own
time; the wall time with process start and file writing is recorded too.
Both fronts are scored by pymoo's HV indicator with reference point (2.0, 0.4, 0.0) for
(ride comfort, road holding, -power); the hevis fronts are also re-evaluated here with scipy's
Lyapunov solver to check hevis's objective values. Writes tests/data/suspension_pymoo_compare.csv.
Run from the repository root.
"""
import re, resource, subprocess, sys, time
import numpy as np
import scipy.linalg as sl
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from pymoo.indicators.hv import HV

MS, MU, KT, G = 362.7, 40.0, 182087.0, 9.81
W = 2 * np.pi * 64e-7 * 26.8224
REF = np.array([2.0, 0.4, 0.0])
POP, GEN = 100, 200
AW = np.array([[0, 1, 0], [0, 0, 1], [-5614.0, -2412.0, -78.92]])
BW = np.array([0, 0, 1.0])
CW = np.array([0.02108, 989.0, 80.03])


def objectives(ks, cs, rc, kv, alpha=0.0025, ratio=0.3):
    L, rt, rl = alpha * rc, rc * (1 + ratio), ratio * rc
    A = np.array([[0, 1, 0, -1, 0], [-ks / MS, -cs / MS, 0, cs / MS, 1 / MS], [0, 0, 0, 1, 0],
                  [ks / MU, cs / MU, -KT / MU, -cs / MU, -1 / MU], [0, -kv**2 / L, 0, kv**2 / L, -rt / L]])
    B = np.array([0, 0, -1.0, 0, 0])
    AA = np.zeros((8, 8)); AA[:5, :5] = A; AA[5:, :5] = np.outer(BW, A[1]); AA[5:, 5:] = AW
    BB = np.zeros(8); BB[:5] = B
    P = sl.solve_continuous_lyapunov(AA, -np.outer(BB, BB))
    f1 = np.sqrt(W * CW @ P[5:, 5:] @ CW)
    f2 = KT / ((MS + MU) * G) * np.sqrt(W * P[2, 2])
    power = rl * W * P[4, 4] / kv**2
    return f1, f2, -power


class Suspension(Problem):
    def __init__(self):
        super().__init__(n_var=4, n_obj=3, xl=np.array([4000, 100, 4, 18.0]),
                         xu=np.array([30000, 3000, 50, 300.0]))

    def _evaluate(self, X, out, *args, **kwargs):
        out["F"] = np.array([objectives(*x) for x in X])


hv = HV(ref_point=REF)
rows = []
for seed in (1, 2, 3):
    t, cpu = time.perf_counter(), time.process_time()
    res = minimize(Suspension(), NSGA2(pop_size=POP), ("n_gen", GEN), seed=seed, verbose=False)
    t_pymoo, cpu_pymoo = time.perf_counter() - t, time.process_time() - cpu
    front = res.F
    hv_pymoo = hv(front)
    path = f"/tmp/hevis_front_{seed}.csv"
    t, children = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    summary = subprocess.run(["target/release/hevis", "optimize", "suspension", "--population", str(POP),
                              "--generations", str(GEN), "--seed", str(seed), "-o", path],
                             check=True, capture_output=True, text=True).stderr
    t_hevis_wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_hevis = (after.ru_utime + after.ru_stime) - (children.ru_utime + children.ru_stime)
    t_hevis = float(re.search(r"evaluations in ([0-9.]+) s", summary).group(1))
    data = np.genfromtxt(path, delimiter=",", names=True)
    F = np.stack([data["ride_comfort"], data["road_holding"], -data["power_W"]], axis=1)
    hv_hevis = hv(F)
    check = np.array([objectives(r["ks"], r["cs"], r["rc"], r["kv"]) for r in data])
    rel = float(np.max(np.abs(check / F - 1)))
    rows.append((seed, hv_pymoo, hv_hevis, t_pymoo, t_hevis, t_hevis_wall, cpu_pymoo, cpu_hevis, rel))
    print(f"seed {seed}: HV pymoo {hv_pymoo:.5f} hevis {hv_hevis:.5f}; time pymoo {t_pymoo:.2f} s "
          f"(CPU {cpu_pymoo:.2f} s), hevis {t_hevis:.3f} s ({t_hevis_wall:.3f} s with process start, "
          f"CPU {cpu_hevis:.3f} s); objective check {rel:.1e}", flush=True)

with open("tests/data/suspension_pymoo_compare.csv", "w") as f:
    f.write("seed,hv_pymoo,hv_hevis,seconds_pymoo,seconds_hevis,seconds_hevis_process,"
            "cpu_seconds_pymoo,cpu_seconds_hevis_process,max_rel_objective_diff\n")
    for r in rows:
        f.write(",".join(repr(float(v)) if not isinstance(v, int) else str(v) for v in r) + "\n")
med_p = np.median([r[1] for r in rows]); med_h = np.median([r[2] for r in rows])
tp = np.median([r[3] for r in rows]); th = np.median([r[4] for r in rows])
cp = np.median([r[6] for r in rows]); ch = np.median([r[7] for r in rows])
print(f"median HV pymoo {med_p:.5f}, hevis {med_h:.5f}; median time pymoo {tp:.2f} s, hevis {th:.3f} s, "
      f"ratio {tp / th:.0f}x; median CPU pymoo {cp:.2f} s, hevis process {ch:.3f} s, ratio {cp / ch:.0f}x")
print(f"load average: {__import__('os').getloadavg()}")
