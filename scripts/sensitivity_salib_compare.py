"""Sobol indices of the stack model by hevis and by SALib from the same samples.

SALib draws Saltelli's sample (SALib.sample.sobol) for five geometry and gap factors; hevis
evaluates it through `hevis sweep stack --design`; SALib's `sobol.analyze` computes the indices
from those outputs, and `hevis sensitivity stack --design` computes its own from the same file.
Every index of one must lie within the confidence intervals of the other (the two use the same
total-effect estimator, Jansen's; SALib's first-order estimator is Saltelli 2010's, hevis's is
Jansen's, so S1 agrees within sampling error, not to the last digit).

Usage: python3 scripts/sensitivity_salib_compare.py [path/to/hevis] [N]
(needs `pip install SALib`; prints a Markdown table for docs/sensitivity.md and exits 1 if an
index falls outside the combined interval.)
"""
import csv
import math
import subprocess
import sys
import tempfile

import numpy as np
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

hevis = sys.argv[1] if len(sys.argv) > 1 else "target/release/hevis"
base = int(sys.argv[2]) if len(sys.argv) > 2 else 4096
problem = {
    "num_vars": 5,
    "names": ["b_over_a", "d_over_c", "e_mm", "gap_mm", "c_mm"],
    "bounds": [[0.2, 0.8], [0.1, 0.8], [5.0, 25.0], [2.0, 6.0], [40.0, 80.0]],
}
outputs = ["force0_N", "force_variation_N", "mass_kg"]

with tempfile.TemporaryDirectory() as tmp:
    X = sobol_sample.sample(problem, base, calc_second_order=False, seed=7)
    design = f"{tmp}/design.csv"
    with open(design, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(problem["names"])
        for row in X:
            w.writerow([repr(float(v)) for v in row])
    swept = f"{tmp}/y.csv"
    subprocess.run([hevis, "sweep", "stack", "--design", design, "--columns", ",".join(outputs),
                    "-q", "-o", swept], check=True)
    with open(swept, newline="") as f:
        rows = list(csv.DictReader(f))
    indices = f"{tmp}/indices.csv"
    subprocess.run([hevis, "sensitivity", "stack", "--design", design, "--outputs",
                    ",".join(outputs), "--bootstrap", "200", "-q", "-o", indices], check=True)
    with open(indices, newline="") as f:
        ours = {(r["output"], r["factor"]): r for r in csv.DictReader(f)}

print(f"Saltelli sample of N = {base} base points, {len(rows)} runs (SALib {X.shape[1]} factors)\n")
print("| output | factor | hevis S1 | SALib S1 | hevis ST | SALib ST | within |")
print("| --- | --- | --- | --- | --- | --- | --- |")
outside = 0
for output in outputs:
    Y = np.array([float(r[output]) for r in rows])
    s = sobol_analyze.analyze(problem, Y, calc_second_order=False, num_resamples=200, seed=7)
    for i, name in enumerate(problem["names"]):
        h = ours[(output, name)]
        ok = True
        cells = []
        for key in ("S1", "ST"):
            mine, conf = float(h[key]), float(h[key + "_conf"])
            theirs, their_conf = float(s[key][i]), float(s[key + "_conf"][i])
            # Agreement: the difference within the combined 95 % interval of the two estimates.
            ok &= abs(mine - theirs) <= math.hypot(conf, their_conf)
            cells.append(f"{mine:.4f} ± {conf:.4f} | {theirs:.4f} ± {their_conf:.4f}")
        outside += not ok
        print(f"| {output} | {name} | {cells[0]} | {cells[1]} | {'yes' if ok else 'NO'} |")
print(f"\n{outside} index pairs outside their combined intervals")
sys.exit(1 if outside else 0)
