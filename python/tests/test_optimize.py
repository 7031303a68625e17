"""``hevis.optimize`` against ``hevis optimize``'s CSV (the same designs to the bit), its
history and determinism."""
import numpy as np
import pytest

import hevis
from test_sweep import assert_same, cli_rows


def test_optimize_equals_the_cli_to_the_last_bit(hevis_cli):
    header, rows = cli_rows(
        hevis_cli, ["optimize", "suspension", "--population", "20", "--generations", "10",
                    "--seed", "3", "--ks", "lin:5000:30000:2", "--cs", "list:500,1000,1388"]
    )
    result = hevis.optimize("suspension", population=20, generations=10, seed=3,
                            ks="lin:5000:30000:2", cs=[500, 1000, 1388])
    assert_same(result, header, rows)
    assert set(result.columns[-3:]) == {"rank", "crowding", "violation"}
    assert len(result.history["hypervolume"]) == 11
    assert result.hypervolume == result.history["hypervolume"][-1]
    assert result.evaluations == 20 * 11


def test_optimize_with_constraints_and_all_equals_the_cli(hevis_cli):
    header, rows = cli_rows(
        hevis_cli, ["optimize", "suspension", "--population", "12", "--generations", "4",
                    "--constraint", "power_W>=1", "--all"]
    )
    result = hevis.optimize("suspension", population=12, generations=4,
                            constraints=["power_W>=1"], select="all")
    assert_same(result, header, rows)


def test_threads_do_not_change_a_bit():
    a = hevis.optimize("suspension", population=16, generations=5, threads=1)
    b = hevis.optimize("suspension", population=16, generations=5, threads=2)
    for name in a:
        if a[name].dtype.kind == "f":
            assert np.array_equal(a[name].view(np.int64), b[name].view(np.int64)), name
    assert a.hypervolume == b.hypervolume


def test_every_front_row_is_a_sweep_of_its_inputs():
    result = hevis.optimize("suspension", population=24, generations=8, seed=11)
    assert result.num_rows > 0
    names = [i.name for i in hevis.inputs("suspension")]
    extra = {"rank", "crowding", "violation"}
    assert set(names) <= set(result.columns)
    for k in range(result.num_rows):
        given = {}
        for name in names:
            value = result[name][k]
            given[name] = str(value) if result[name].dtype.kind == "U" else float(value)
        row = hevis.sweep("suspension", **given)
        assert row.num_rows == 1
        for name in row.columns:
            want, got = row[name][0], result[name][k]
            if row[name].dtype.kind == "U":
                assert got == want, (k, name)
            elif np.isnan(want):
                assert np.isnan(got), (k, name)
            else:
                assert np.float64(got).view(np.int64) == np.float64(want).view(np.int64), (k, name)
        assert set(result.columns) - set(row.columns) == extra
        assert result["violation"][k] == 0.0


def test_the_front_is_non_dominated():
    result = hevis.optimize("suspension", population=24, generations=8, seed=5)
    # the suspension problem's defaults: minimise ride comfort and road holding, maximise power
    f = np.stack([result["ride_comfort"], result["road_holding"], -result["power_W"]], axis=1)
    for i in range(len(f)):
        dominated = np.all(f <= f[i], axis=1) & np.any(f < f[i], axis=1)
        assert not dominated.any(), i
    assert (result["rank"] == 0).all() or (result["rank"] == 1).all()


@pytest.mark.parametrize(
    "kwargs,error,text",
    [
        (dict(model="no-such-model"), ValueError, "no-such-model"),
        (dict(kss="lin:5000:30000:2"), KeyError, "kss"),
        (dict(ks=float("nan")), ValueError, "NaN"),
        (dict(ks="lin:5000:-3:2"), ValueError, "-3"),
        (dict(minimize="no_such_column"), ValueError, "no_such_column"),
        (dict(constraints=["power_W>>1"]), ValueError, "power_W>>1"),
        (dict(population=-4), ValueError, "-4"),
        (dict(population="many"), TypeError, "many"),
        (dict(select="best"), ValueError, "best"),
        (dict(hv_reference=[1.0, float("nan"), 0.0]), ValueError, "NaN"),
    ],
)
def test_bad_input_raises_naming_the_value(kwargs, error, text):
    kwargs = dict(kwargs)
    model = kwargs.pop("model", "suspension")
    kwargs.setdefault("population", 8)
    kwargs.setdefault("generations", 2)
    with pytest.raises(error) as caught:
        hevis.optimize(model, **kwargs)
    assert text in str(caught.value)
