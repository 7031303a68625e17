"""Calibrates the node-count rule of quadrature_study.nodes_rule: smallest n_u (at n_s = 24) and n_s
(at n_u = 48) reaching a relative error of 2e-11 against the Fourier-Bessel reference, on a grid
of h/w and w/ri (radius scale ro = 0.03 m; the rule is scale-free)."""
import math
from quadrature_study import diag
from reference_inductance import L_over_mu0N2_bessel

TOL = 2e-11
hws = [100, 10, 3, 1, 0.5, 0.3, 0.2, 0.1, 0.05, 0.03, 0.02, 0.01]
wris = [0.05, 0.2, 0.5, 1, 2, 4, 8, 16, math.inf]
nus = [6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 28, 32, 36, 40, 48]
nss = [2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24]
print("h/w  w/ri  q  min n_u  min n_s")
for wr in wris:
    for hw in hws:
        ro = 0.03
        ri = 0.0 if wr == math.inf else ro / (1 + wr)
        w = ro - ri
        h = hw * w
        ref = L_over_mu0N2_bessel(ri, ro, h) * h * h * w * w
        for q in ((1, 2) if wr >= 8 else (1,)):
            nu_min = next((n for n in nus if abs(diag(ri, ro, h, n, 24, 3, q) - ref) / ref < TOL), None)
            ns_min = next((n for n in nss if abs(diag(ri, ro, h, 48, n, 3, q) - ref) / ref < TOL), None)
            print(f"{hw:6g} {wr:5g} {q}  {nu_min}  {ns_min}", flush=True)
