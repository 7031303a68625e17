"""Every kernel against the committed mpmath references in tests/data, at the bounds the Rust
tests hold them to (tests/reference_kernels.rs, tests/reference_force.rs)."""
import numpy as np
import pytest

import hevis
from conftest import read_table

MU0 = 4e-7 * np.pi


def numbers(rows, columns):
    return np.array([[float(r[k]) if r[k] != "" else np.nan for k in columns] for r in rows])


def error(got, want, scale):
    """|got - want| / max(|want|, scale), equal values (infinities too) counted exact."""
    with np.errstate(invalid="ignore"):
        e = np.abs(got - want) / np.maximum(np.abs(want), scale)
    return np.where(got == want, 0.0, e)


def test_cel_matches_mpmath_to_2e15_of_the_largest_contribution():
    header, rows = read_table("elliptic_cel.csv")
    assert header == ["kc", "p", "c", "s", "value", "scale", "region"]
    assert len(rows) >= 2000
    kc, p, c, s, value, scale = numbers(rows, range(6)).T
    got = hevis.cel(kc, p, c, s)
    assert got.dtype == np.float64 and got.shape == kc.shape
    e = error(got, value, scale)
    worst = int(np.argmax(e))
    assert e.max() <= 2e-15, f"{rows[worst]}: got {got[worst]!r}, error {e[worst]:.2e}"
    # one point at a time (the scalar kernel, where the array takes the vector one) holds the
    # same bound
    one = np.array([hevis.cel(*args) for args in zip(kc, p, c, s)])
    assert error(one, value, scale).max() <= 2e-15


def test_legendre_integrals_match_mpmath():
    header, rows = read_table("elliptic_legendre.csv")
    assert header == ["m", "n", "K", "E", "Pi", "pi_scale", "region"]
    m, n, k, e_, pi, pi_scale = numbers(rows, range(6)).T
    for name, got, want, scale in [
        ("ellipk", hevis.ellipk(m), k, np.abs(k)),
        ("ellipe", hevis.ellipe(m), e_, np.abs(e_)),
        ("ellippi", hevis.ellippi(n, m), pi, pi_scale),
    ]:
        e = error(got, want, scale)
        worst = int(np.argmax(e))
        assert e.max() <= 2e-15, f"{name} {rows[worst]}: got {got[worst]!r}, error {e[worst]:.2e}"


def test_legendre_integrals_in_bulirsch_form_match_mpmath_by_complementary_modulus():
    # K, E and Pi of tests/data/elliptic_legendre_kc.csv are cel(kc, 1, 1, 1),
    # cel(kc, 1, 1, kc^2) and cel(kc, 1 - n, 1, 1) (Bulirsch 1969); K and Pi at 2e-15.
    header, rows = read_table("elliptic_legendre_kc.csv")
    assert header == ["kc", "n", "K", "E", "Pi", "pi_scale", "region"]
    kc, n, k, _, pi, pi_scale = numbers(rows, range(6)).T
    for name, got, want, scale in [
        ("K", hevis.cel(kc, 1.0, 1.0, 1.0), k, np.abs(k)),
        ("Pi", hevis.cel(kc, 1.0 - n, 1.0, 1.0), pi, pi_scale),
    ]:
        e = error(got, want, scale)
        worst = int(np.argmax(e))
        assert e.max() <= 2e-15, f"{name} {rows[worst]}: got {got[worst]!r}, error {e[worst]:.2e}"


def test_cylinder_field_matches_mpmath_to_1e13_of_b():
    header, rows = read_table("field_cylinder.csv")
    assert header == ["radius", "height", "polarization", "r", "z", "br", "bz", "region"]
    assert len(rows) >= 500
    a, h, j, r, z, br, bz = numbers(rows, range(7)).T
    got_r, got_z = hevis.cylinder_field(a, h, j, r, z)
    e = np.maximum(np.abs(got_r - br), np.abs(got_z - bz)) / np.hypot(br, bz)
    worst = int(np.argmax(e))
    assert e.max() <= 1e-13, f"{rows[worst]}: got ({got_r[worst]!r}, {got_z[worst]!r})"


def test_magnet_field_is_the_cylinder_field():
    header, rows = read_table("field_cylinder.csv")
    a, h, j, r, z = numbers(rows[:50], range(5)).T
    for k in range(len(a)):
        magnet = hevis.Magnet(ro=a[k], h=h[k], j=j[k])
        br, bz = hevis.field(magnet, r[k], z[k])
        want = hevis.cylinder_field(a[k], h[k], j[k], r[k], z[k])
        np.testing.assert_allclose([br, bz], want, rtol=1e-14, atol=1e-15 * abs(j[k]))


def body(kind, ri, ro, h, z, j):
    if kind == "magnet":
        return hevis.Magnet(ri=ri, ro=ro, h=h, z=z, j=j)
    # the reference gives a coil as its equivalent polarization J = mu0 N I / h
    return hevis.Coil(ri=ri, ro=ro, h=h, z=z, turns=1.0, current=j * h / MU0)


def test_force_matches_the_charge_integral_to_1e12():
    header, rows = read_table("force_pairs.csv")
    col = {name: k for k, name in enumerate(header)}
    assert len(rows) >= 60
    for row in rows:
        num = lambda name: float(row[col[name]]) if row[col[name]] != "" else np.nan
        lower = body(row[col["kind1"]], *(num(f"{q}1") for q in ("ri", "ro", "h", "z", "j")))
        upper = body(row[col["kind2"]], *(num(f"{q}2") for q in ("ri", "ro", "h", "z", "j")))
        want, scale = num("force_N"), num("scale_N")
        got = hevis.force(lower, upper, order=32)
        denominator = max(abs(want), scale if np.isfinite(scale) else 0.0)
        assert abs(got - want) <= 1e-12 * denominator, f"{row[0]}: {got!r} vs {want!r}"
        swapped = hevis.force(upper, lower, order=32)
        assert abs(got + swapped) <= 1e-15 * max(abs(got), 1e-300), row[0]
