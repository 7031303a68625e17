"""Peer for hevis's least-squares fit of thesis eq 5.21 (F = a z^2 + b z + c + (d z + e) I).

Writes tests/data/stack_fit_points.csv (a deterministic synthetic force table over the thesis's
range, 3-10.5 mm and -2.5..2.5 A, with a nonlinearity eq 5.21 cannot follow) and
tests/data/stack_fit_numpy.csv (numpy.linalg.lstsq's coefficients for z in mm, I in A).

    python3 scripts/reference_stack_fit.py
"""
import csv
import math

import numpy as np


def force(z_mm: float, i: float) -> float:
    return (
        1500.0 * math.exp(-z_mm / 9.0)
        + (95.0 - 3.2 * z_mm) * i
        + 4.5 * i * i
        + 2.0 * math.sin(0.7 * z_mm + 1.3 * i)
    )


def main() -> None:
    gaps = np.linspace(3.0, 10.5, 16)
    currents = np.linspace(-2.5, 2.5, 11)
    rows = [(z, i, force(z, i)) for z in gaps for i in currents]
    with open("tests/data/stack_fit_points.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["gap_m", "current_A", "force_N"])
        for z, i, fz in rows:
            w.writerow([repr(float(z) * 1e-3), repr(float(i)), repr(float(fz))])
    a = np.array([[z * z, z, 1.0, z * i, i] for z, i, _ in rows])
    b = np.array([fz for _, _, fz in rows])
    coef, *_ = np.linalg.lstsq(a, b, rcond=None)
    resid = a @ coef - b
    with open("tests/data/stack_fit_numpy.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["a_N_per_mm2", "b_N_per_mm", "c_N", "d_N_per_A_mm", "e_N_per_A", "rms_residual_N"])
        w.writerow([repr(float(x)) for x in coef] + [repr(float(np.sqrt(np.mean(resid**2))))])


if __name__ == "__main__":
    main()
