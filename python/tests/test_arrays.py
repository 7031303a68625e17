"""Broadcasting and dtype rules of the kernels: float64 in, float64 out, numpy's broadcasting,
numpy scalars for scalar arguments, and a clear error for anything else."""
import numpy as np
import pytest

import hevis


def test_scalars_give_numpy_float64_scalars():
    for value in [hevis.cel(0.5, 1, 1, 1), hevis.ellipk(0.5), hevis.ellipe(0.5),
                  hevis.ellippi(0.3, 0.5), *hevis.cylinder_field(0.01, 0.01, 1.3, 0.0, 0.02)]:
        assert type(value) is np.float64
    br, bz = hevis.field(hevis.Magnet(ro=0.01, h=0.01, j=1.3), 0.0, 0.02)
    assert type(br) is np.float64 and type(bz) is np.float64


def test_float64_out_for_integers_and_smaller_floats():
    m = np.array([0, 1, 0], dtype=np.int32)
    assert hevis.ellipk(m * 0).dtype == np.float64
    x32 = np.array([0.25, 0.5], dtype=np.float32)
    got = hevis.ellipk(x32)
    assert got.dtype == np.float64
    assert np.array_equal(got, hevis.ellipk(x32.astype(np.float64)))
    assert hevis.ellipk([0.1, 0.2]).dtype == np.float64


def test_broadcasting_follows_numpy():
    m = np.linspace(0.0, 0.9, 4)
    n = np.linspace(-2.0, 0.5, 3)[:, None]
    got = hevis.ellippi(n, m)
    assert got.shape == (3, 4)
    for i in range(3):
        for j in range(4):
            assert got[i, j] == hevis.ellippi(n[i, 0], m[j])
    r = np.linspace(0.0, 0.02, 5)[None, :]
    z = np.linspace(0.006, 0.03, 6)[:, None]
    br, bz = hevis.cylinder_field(0.01, 0.01, 1.3, r, z)
    assert br.shape == bz.shape == (6, 5)
    want = hevis.cylinder_field(0.01, 0.01, 1.3, *np.broadcast_arrays(r, z))
    assert np.array_equal(br, want[0]) and np.array_equal(bz, want[1])


def test_strided_and_noncontiguous_arrays():
    m = np.linspace(0.0, 0.99, 200)
    assert np.array_equal(hevis.ellipk(m[::3]), hevis.ellipk(m)[::3])
    grid = np.linspace(0.0, 0.9, 12).reshape(3, 4)
    assert np.array_equal(hevis.ellipk(grid.T), hevis.ellipk(grid).T)
    assert hevis.ellipk(np.zeros((0, 3))).shape == (0, 3)


def test_mismatched_shapes_name_the_shapes():
    with pytest.raises(ValueError, match=r"n \(3,\), m \(4,\)"):
        hevis.ellippi(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="do not broadcast"):
        hevis.cylinder_field(0.01, 0.01, 1.3, np.zeros(2), np.zeros(3))


@pytest.mark.parametrize(
    "value,error,text",
    [
        (True, TypeError, "booleans"),
        (np.array([1j]), TypeError, "complex"),
        ("0.5", TypeError, "strings"),
        ([[0.1], [0.1, 0.2]], ValueError, "m is not an array of numbers"),
        (object(), TypeError, "m must be real numbers"),
    ],
)
def test_wrong_types_are_refused_by_name(value, error, text):
    with pytest.raises(error, match=text):
        hevis.ellipk(value)


def test_nan_and_out_of_domain_values_are_named_with_their_index():
    with pytest.raises(ValueError, match=r"hevis.cel: kc is NaN at index 1"):
        hevis.cel(np.array([0.5, np.nan]), 1, 1, 1)
    with pytest.raises(ValueError, match=r"m = 2.0 at index \(1, 0\)|m = 2.0 at index"):
        hevis.ellipk(np.array([[0.5], [2.0]]))
    with pytest.raises(ValueError, match="cel has no value for an infinite c or s"):
        hevis.cel(0.5, 1, np.inf, 1)
    with pytest.raises(ValueError, match=r"radius = -0.01"):
        hevis.cylinder_field(-0.01, 0.01, 1.3, 0.0, 0.1)
    with pytest.raises(ValueError, match=r"z is NaN"):
        hevis.field(hevis.Magnet(ro=0.01, h=0.01, j=1.3), 0.0, np.nan)


def test_bodies_refuse_bad_sizes_by_value():
    with pytest.raises(ValueError, match="-1"):
        hevis.Magnet(ro=-1, h=0.01, j=1.3)
    with pytest.raises(ValueError, match="NaN"):
        hevis.Magnet(ro=0.01, h=0.01, j=float("nan"))
    with pytest.raises(ValueError):
        hevis.Coil(ro=0.01, h=-0.01, turns=100, current=1.0)
    with pytest.raises(TypeError):
        hevis.Magnet(0.01, 0.01, 1.3)  # keywords only
    with pytest.raises(TypeError, match="upper must be a hevis.Magnet or hevis.Coil, got int"):
        hevis.force(hevis.Magnet(ro=0.01, h=0.01, j=1.3), 3)
    with pytest.raises(ValueError, match="lower and upper"):
        hevis.force(hevis.Magnet(ro=0.01, h=0.01, j=1.3), hevis.Magnet(ro=0.01, h=0.01, j=1.3, z=0.005))
