#!/usr/bin/env python3
"""Calibrate the stack's tolerance-chosen coil orders (hevis_magnetics::stack::quadrature).

Runs `hevis sweep stack --coil-quadrature order` over a grid of 1800 designs (b/a, d/c, e,
gap, outer radius c) at Gauss-Legendre orders 2, 4, ..., 40, 48 and 64, takes order 64 as the
reference wherever order 48 agrees with it to a hundredth of the tolerance, finds each design's
smallest order from which k1 (and, separately, k2) stays within each tolerance from 1e-4 to
1e-10, and prints the smallest slope B of the rule

    n = ceil(3 + B log10(1/tol) sqrt(w/gap) / (1 + 0.1 log2(1 + e/gap)))

that covers every design (w the coil's radial build). The rule in the library takes these
slopes raised by about 5 %. Usage: python3 scripts/calibrate_coil_orders.py [path/to/hevis]
"""

import csv
import io
import math
import subprocess
import sys

HEVIS = sys.argv[1] if len(sys.argv) > 1 else "target/release/hevis"
ORDERS = list(range(2, 41, 2)) + [48, 64]
GRID = [
    "--b-over-a", "list:0.03,0.1,0.3,0.6,0.9",
    "--d-over-c", "list:0.03,0.1,0.3,0.6,0.8",
    "--e-mm", "list:2,4,10,30",
    "--gap-mm", "list:0.5,1,2,4,8,16",
    "--c-mm", "list:20,60,150",
    "--awg", "36",
]
COLUMNS = "b_over_a,d_over_c,e_mm,gap_mm,c_mm,k1_N_per_A,k2_N_per_A2"
TOLERANCES = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]


def run(order):
    out = subprocess.run(
        [HEVIS, "sweep", "stack", *GRID, "-q", "--coil-quadrature", "order",
         "--coil-order", str(order), "--columns", COLUMNS],
        check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def main():
    runs = {order: run(order) for order in ORDERS}
    reference, check = runs[64], runs[48]
    slopes = {}
    for key in ["k1_N_per_A", "k2_N_per_A2"]:
        slope = 0.0
        for i, row in enumerate(reference):
            exact = float(row[key])
            e_mm, gap, c = float(row["e_mm"]), float(row["gap_mm"]), float(row["c_mm"])
            d = float(row["d_over_c"]) * c
            build = (c - d) * (1.0 - float(row["b_over_a"]))
            errors = [abs(float(runs[o][i][key]) - exact) / abs(exact) for o in ORDERS[:-1]]
            converged = abs(float(check[i][key]) - exact) / abs(exact)
            soften = 1.0 + 0.1 * math.log2(1.0 + e_mm / gap)
            for tol in TOLERANCES:
                if converged >= tol / 100:
                    continue
                need = next((o for j, o in enumerate(ORDERS[:-1])
                             if all(e < tol for e in errors[j:])), None)
                if need is None:
                    continue
                reach = math.log10(1 / tol) * math.sqrt(build / gap) / soften
                # Orders are sampled every second one: the order below `need` may suffice.
                if need - 1 > 3:
                    slope = max(slope, (need - 1 - 3) / reach)
        slopes[key] = slope
        print(f"{key}: B = {slope:.3f}")


if __name__ == "__main__":
    main()
