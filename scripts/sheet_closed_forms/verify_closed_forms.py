"""Verification of the closed forms in coaxial_sheets.py against independent computations.

Run: python3 verify_closed_forms.py   (about a minute; prints a table, exits non-zero on failure)

1. W(R1,R2,d) (closed form, cel) vs 2 * int_0^d Maxwell(R1,R2,t) dt (mpmath quad of the loop formula).
2. U(R1,R2,d) (closed form) vs int_0^d W(t) dt (mpmath quad of W), >= 25 digits required.
3. Thin-sheet self-inductance (mu0 N^2/h^2) V(a,a,h) vs the Lorenz formula as written with
   Nagaoka's coefficient, K_N = 4/(3 pi k') [ (k'^2/k^2)(K - E) + E - k ].
4. Limits: long solenoid L h / (mu0 N^2 pi a^2) -> 1 - 8a/(3 pi h) + a^2/(2 h^2); short sheets ->
   Maxwell's loop formula; W(inf) = pi min(R1,R2)^2.
5. Offset sheets: M = -(mu0 N1 N2 / (2 h1 h2)) sum s1 s2 U(z2f - z1f) vs the double z-integral of
   Maxwell's formula; force F = I1 I2 dM/dz (numerical derivative) vs the W face sum.
"""
import random
import sys
import mpmath as mp
from coaxial_sheets import W_mp, U_mp, U1_mp, V_mp, maxwell_mp

mp.mp.dps = 35
fails = []


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a - b)


def check(name, got, ref, tol):
    e = rel(got, ref)
    flag = "ok" if e <= tol else "FAIL"
    if e > tol:
        fails.append(name)
    print(f"{name:58s} rel.err {mp.nstr(e, 3):>10s}  {flag}")
    return e


def int_maxwell_0_to(R1, R2, d):
    """2 int_0^d Maxwell dt, split where the integrand changes scale."""
    pts = [mp.mpf(0)]
    g = abs(mp.mpf(R1) - mp.mpf(R2))
    for x in (g / 10, g, 10 * g):
        if 0 < x < d:
            pts.append(x)
    pts.append(mp.mpf(d))
    return 2 * mp.quad(lambda t: maxwell_mp(R1, R2, t), pts)


def int_W_0_to(R1, R2, d):
    pts = [mp.mpf(0)]
    g = abs(mp.mpf(R1) - mp.mpf(R2))
    for x in (g / 10, g, 10 * g):
        if 0 < x < d:
            pts.append(x)
    pts.append(mp.mpf(d))
    return mp.quad(lambda t: W_mp(R1, R2, t), pts)


random.seed(20240611)
print("== 1, 2: W vs Maxwell quadrature, U vs quadrature of W (random points) ==")
cases = []
for i in range(40):
    R1 = mp.mpf(random.uniform(0.005, 0.1))
    kind = i % 5
    if kind == 0:
        R2 = R1  # equal radii
    elif kind == 1:
        R2 = R1 * (1 + mp.mpf(10) ** random.uniform(-8, -3))  # nearly equal radii
    elif kind == 2:
        R2 = R1 * mp.mpf(10) ** random.uniform(-2, -1)  # very different radii
    else:
        R2 = mp.mpf(random.uniform(0.005, 0.1))
    d = R1 * mp.mpf(10) ** random.uniform(-4, 2)  # d / R from 1e-4 to 100
    cases.append((R1, R2, d))
worst_W = worst_U = 0
for R1, R2, d in cases:
    tag = f"R1={mp.nstr(R1,4)} R2/R1-1={mp.nstr(R2/R1-1,2)} d/R1={mp.nstr(d/R1,3)}"
    worst_W = max(worst_W, check("W  " + tag, W_mp(R1, R2, d), int_maxwell_0_to(R1, R2, d), mp.mpf(10) ** -25))
    worst_U = max(worst_U, check("U  " + tag, U_mp(R1, R2, d), int_W_0_to(R1, R2, d), mp.mpf(10) ** -25))
print(f"worst W {mp.nstr(worst_W,3)}   worst U {mp.nstr(worst_U,3)}")

print("== symmetry ==")
check("U even: U(-d) = U(d)", U_mp(0.03, 0.02, -0.013), U_mp(0.03, 0.02, 0.013), mp.mpf(10) ** -30)
check("W odd: W(-d) = -W(d)", -W_mp(0.03, 0.02, -0.013), W_mp(0.03, 0.02, 0.013), mp.mpf(10) ** -30)
check("U symmetric in R1, R2", U_mp(0.02, 0.03, 0.013), U_mp(0.03, 0.02, 0.013), mp.mpf(10) ** -30)

print("== alternative forms and structure ==")
from coaxial_sheets import cel_mp
for R1, R2, d in [("0.02", "0.015", "0.013"), ("0.03", "0.0004", "0.2"), ("0.02", "0.02", "0.005")]:
    R1, R2, d = mp.mpf(R1), mp.mpf(R2), mp.mpf(d)
    d3s = (R1 + R2) ** 2 + d * d
    D = (R1 - R2) ** 2 + d * d
    kc = mp.sqrt(D / d3s)
    P = mp.inf if R1 == R2 else (R1 + R2) ** 2 * D / (d3s * (R1 - R2) ** 2)
    # the same U1 from the lanes cel(kc,1,1,0), cel(kc,1,0,1) (shared with W), cel(kc,P,1,0)
    lanes = 4 * R1 * R2 / (3 * mp.sqrt(d3s)) * (d3s * cel_mp(kc, 1, 1, 0) + (2 * d * d - (R1 - R2) ** 2) * cel_mp(kc, 1, 0, 1)
                                                - 3 * d * d * cel_mp(kc, P, 1, 0))
    check(f"U1 from W's lanes R=({R1},{R2}) d={d}", lanes, U1_mp(R1, R2, d), mp.mpf(10) ** -30)
    # U1 = d W - Q,  Q = R1 R2 int cos(phi) sqrt(rho^2+d^2) dphi = (4/3) R1 R2 d3 cel(kc, 1, -1, kc^2)
    Q = mp.mpf(4) / 3 * R1 * R2 * mp.sqrt(d3s) * cel_mp(kc, 1, -1, kc * kc)
    Qq = R1 * R2 * mp.quad(lambda f: mp.cos(f) * mp.sqrt((R1 - R2) ** 2 + 4 * R1 * R2 * mp.sin(f / 2) ** 2 + d * d),
                           [0, mp.pi, 2 * mp.pi])
    check(f"  Q closed form vs quadrature", Q, Qq, mp.mpf(10) ** -30)
    check(f"  U1 = d W - Q", d * W_mp(R1, R2, d) - Q, U1_mp(R1, R2, d), mp.mpf(10) ** -30)
    # integral representation U1 = R1^2 R2^2 int sin^2 sqrt(rho^2+d^2)/rho^2 dphi
    rho2 = lambda f: (R1 - R2) ** 2 + 4 * R1 * R2 * mp.sin(f / 2) ** 2  # = R1^2 + R2^2 - 2 R1 R2 cos(phi)
    Uq = R1 ** 2 * R2 ** 2 * mp.quad(lambda f: mp.sin(f) ** 2 * mp.sqrt(rho2(f) + d * d) / rho2(f), [0, mp.pi, 2 * mp.pi])
    check(f"  U1 = R1^2 R2^2 int sin^2 sqrt(rho^2+d^2)/rho^2 dphi", Uq, U1_mp(R1, R2, d), mp.mpf(10) ** -28)
# kink across R1 = R2: W = W0 - pi R |R1-R2| + ..., U = U0 - pi R |d| |R1-R2| + ...
R, d, dl = mp.mpf("0.02"), mp.mpf("0.01"), mp.mpf("1e-9")  # next term is O(dl ln dl / R)
kw = (W_mp(R + dl, R, d) + W_mp(R - dl, R, d) - 2 * W_mp(R, R, d)) / (2 * dl)
ku = (U_mp(R + dl, R, d) + U_mp(R - dl, R, d) - 2 * U_mp(R, R, d)) / (2 * dl)
check("kink of W across R1 = R2: coefficient -pi R", kw, -mp.pi * R, mp.mpf(10) ** -5)
check("kink of U across R1 = R2: coefficient -pi R d", ku, -mp.pi * R * d, mp.mpf(10) ** -5)

print("== 3: thin sheet vs Lorenz / Nagaoka ==")
for a, h in [("0.02", "0.01"), ("0.01", "0.2"), ("0.05", "0.001"), ("0.0175", "0.0175")]:
    a, h = mp.mpf(a), mp.mpf(h)
    k2 = 4 * a * a / (4 * a * a + h * h)
    k, kp = mp.sqrt(k2), h / mp.sqrt(4 * a * a + h * h)
    K, E = mp.ellipk(k2), mp.ellipe(k2)
    KN = 4 / (3 * mp.pi * kp) * ((kp ** 2 / k2) * (K - E) + E - k)
    L_lorenz = mp.pi * a * a * KN / h  # / (mu0 N^2)
    check(f"Lorenz a={a} h={h}", V_mp(a, a, h) / h ** 2, L_lorenz, mp.mpf(10) ** -28)

print("== 4: limits ==")
a = mp.mpf("0.01")
for h in (mp.mpf(10), mp.mpf(100)):
    Lr = V_mp(a, a, h) / h ** 2 * h / (mp.pi * a * a)
    # asymptotic expansion of the Nagaoka coefficient for h >> a
    asym = 1 - 8 * a / (3 * mp.pi * h) + a * a / (2 * h * h)
    check(f"long solenoid h/a={h/a}: K_N vs 1-8a/(3pi h)+a^2/(2h^2)", Lr, asym, (a / h) ** 4 * 2)
R1, R2, z = mp.mpf("0.02"), mp.mpf("0.012"), mp.mpf("0.007")
for h in (mp.mpf("1e-4"), mp.mpf("1e-6")):
    # two sheets of height h, centres z apart: M/(mu0 N1 N2) -> Maxwell(R1,R2,z) as h -> 0
    faces1 = [(-h / 2, -1), (h / 2, 1)]
    faces2 = [(z - h / 2, -1), (z + h / 2, 1)]
    S = sum(s1 * s2 * U_mp(R1, R2, z2 - z1) for z1, s1 in faces1 for z2, s2 in faces2)
    M = -S / (2 * h * h)
    check(f"short sheets h={h}: M -> Maxwell (tol (h/z)^2)", M, maxwell_mp(R1, R2, z), (h / z) ** 2)
check("W(inf) = pi min^2 (d = 1e12 R)", W_mp(mp.mpf("0.02"), mp.mpf("0.03"), mp.mpf("2e10")), mp.pi * mp.mpf("0.02") ** 2, mp.mpf(10) ** -20)

print("== 5: offset sheets vs double z-integral of Maxwell; force vs dM/dz ==")
mp.mp.dps = 25
for (R1, R2, h1, h2, zc) in [(0.02, 0.015, 0.01, 0.006, 0.004), (0.02, 0.015, 0.01, 0.006, 0.02),
                             (0.03, 0.03, 0.01, 0.01, 0.0), (0.03, 0.03, 0.01, 0.004, 0.012)]:
    R1, R2, h1, h2, zc = [mp.mpf(str(x)) for x in (R1, R2, h1, h2, zc)]
    a1, b1 = -h1 / 2, h1 / 2
    def Mclosed(zc):
        a2, b2 = zc - h2 / 2, zc + h2 / 2
        S = sum(s1 * s2 * U_mp(R1, R2, z2 - z1) for z1, s1 in ((a1, -1), (b1, 1)) for z2, s2 in ((a2, -1), (b2, 1)))
        return -S / (2 * h1 * h2)
    a2, b2 = zc - h2 / 2, zc + h2 / 2
    # int_{a1}^{b1} int_{a2}^{b2} Maxwell(z2 - z1) dz2 dz1 = int over t of Maxwell(t) * overlap length(t)
    lo, hi = a2 - b1, b2 - a1
    def overlap(t):
        return max(mp.mpf(0), min(b1, b2 - t) - max(a1, a2 - t))
    brk = sorted(set([lo, hi, a2 - a1, b2 - b1] + ([mp.mpf(0)] if lo < 0 < hi else [])))
    Mref = mp.quad(lambda t: maxwell_mp(R1, R2, t) * overlap(t), brk) / (h1 * h2)
    check(f"M offset R=({R1},{R2}) h=({h1},{h2}) z_centre={zc}", Mclosed(zc), Mref, mp.mpf(10) ** -20)
    # force / (mu0 N1 N2 I1 I2) from the W face sum; the derivative of M is taken numerically
    F = -sum(s1 * s2 * W_mp(R1, R2, z2 - z1) for z1, s1 in ((a1, -1), (b1, 1)) for z2, s2 in ((a2, -1), (b2, 1))) / (2 * h1 * h2)
    check(f"  F = dM/dz (numerical derivative)", F, mp.diff(Mclosed, zc), mp.mpf(10) ** -15)

print("FAILED:" if fails else "all checks passed", *fails)
sys.exit(1 if fails else 0)
