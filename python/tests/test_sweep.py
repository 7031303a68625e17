"""``hevis.sweep`` against ``hevis sweep``'s CSV: the same columns, cell by cell and to the last
bit, for one sweep of every model (and a sampled design, and any thread count)."""
import csv
import io
import subprocess

import numpy as np
import pytest

import hevis

# (model, keyword arguments of hevis.sweep, the same sweep as command-line flags)
CASES = [
    (
        "stack",
        dict(b_over_a=np.linspace(0.3, 0.9, 4), d_over_c=0.3, e_mm=[6, 12], gap_mm=[3.5, 4.0]),
        # numpy's linspace is not the CLI's lin: (0.7000000000000001 against 0.7), so the CLI is
        # given numpy's values, as their shortest round-trip texts
        ["--b-over-a", "list:" + ",".join(map(repr, np.linspace(0.3, 0.9, 4).tolist())), "--d-over-c", "0.3", "--e-mm", "list:6,12",
         "--gap-mm", "list:3.5,4.0"],
    ),
    (
        "damper",
        dict(tau_mm="lin:20:30:3", freq_hz=[5.0, 10.0]),
        ["--tau-mm", "lin:20:30:3", "--freq-hz", "list:5,10"],
    ),
    (
        "suspension",
        dict(ks=np.linspace(15000.0, 25000.0, 3), cs=[1000, 1388]),
        ["--ks", "lin:15000:25000:3", "--cs", "list:1000,1388"],
    ),
    (
        "suspension-bode",
        dict(ks=[20053.0, 25000.0], freq_hz="log:0.1:100:7"),
        ["--ks", "list:20053,25000", "--freq-hz", "log:0.1:100:7"],
    ),
    (
        "isolator",
        dict(freq_hz=[5.0, 8.0], settle_s=1, duration_s=2),
        ["--freq-hz", "list:5,8", "--settle-s", "1", "--duration-s", "2"],
    ),
    (
        "road",
        dict(controller="skyhook", road_seed=[1, 2], duration_s=1),
        ["--controller", "skyhook", "--road-seed", "list:1,2", "--duration-s", "1"],
    ),
    (
        "codesign",
        dict(tau_mm=[20.0, 30.0], ks=[15000.0, 25000.0], connection="star"),
        ["--tau-mm", "list:20,30", "--ks", "list:15000,25000", "--connection", "star"],
    ),
    (
        "ishigami",
        dict(x1="lin:-3:3:5", x2=[0.5, 1.0], x3=0.25),
        ["--x1", "lin:-3:3:5", "--x2", "list:0.5,1.0", "--x3", "0.25"],
    ),
    (
        "g-function",
        dict(x1=[0.1, 0.9], x2="lin:0:1:3", x3=0.5, x4=0.5, x5=0.5, x6=0.5, a1=[0.0, 2.0]),
        ["--x1", "list:0.1,0.9", "--x2", "lin:0:1:3", "--x3", "0.5", "--x4", "0.5", "--x5", "0.5",
         "--x6", "0.5", "--a1", "list:0,2"],
    ),
]


def cli_rows(binary, args):
    """The header and rows of the CSV ``hevis ARGS --quiet`` prints."""
    done = subprocess.run([binary, *args, "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    rows = list(csv.reader(io.StringIO(done.stdout)))
    return rows[0], rows[1:]


def cli_csv(binary, model, flags, extra=()):
    return cli_rows(binary, ["sweep", model, *flags, *extra])


def assert_same(table, header, rows):
    assert table.columns == header
    assert table.num_rows == len(rows)
    for k, name in enumerate(header):
        cells = [r[k] for r in rows]
        got = table[name]
        if got.dtype.kind == "U":
            assert got.tolist() == cells, name
            continue
        assert got.dtype == np.float64, name
        want = np.array([float(c) if c != "" else np.nan for c in cells])
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan), f"{name}: empty cells differ"
        # to the last bit, signed zeros included
        same = got[~nan].view(np.int64) == want[~nan].view(np.int64)
        if not same.all():
            i = int(np.flatnonzero(~nan)[np.argmin(same)])
            pytest.fail(f"{name} row {i}: {got[i]!r} vs CSV {cells[i]}")


def test_every_model_has_a_case():
    assert sorted(c[0] for c in CASES) == sorted(hevis.models())


@pytest.mark.parametrize("model,kwargs,flags", CASES, ids=[c[0] for c in CASES])
def test_sweep_equals_the_cli_to_the_last_bit(hevis_cli, model, kwargs, flags):
    header, rows = cli_csv(hevis_cli, model, flags)
    table = hevis.sweep(model, **kwargs)
    assert_same(table, header, rows)
    assert table.meta["model"] == model
    assert table.meta["total"] == len(rows)


def test_sampled_sweep_equals_the_cli(hevis_cli):
    flags = ["--b-over-a", "lin:0.3:0.9:2", "--gap-mm", "lin:3:5:2", "--e-mm", "12"]
    sampling = ["--sample", "sobol", "--samples", "16", "--seed", "7"]
    header, rows = cli_csv(hevis_cli, "stack", flags, sampling)
    table = hevis.sweep(
        "stack", b_over_a="lin:0.3:0.9:2", gap_mm="lin:3:5:2", e_mm=12,
        sample="sobol", samples=16, seed=7,
    )
    assert_same(table, header, rows)


def test_selected_columns_equal_the_cli(hevis_cli):
    flags = ["--gap-mm", "list:3,4,5", "--e-mm", "12", "--b-over-a", "0.5", "--d-over-c", "0.3"]
    header, rows = cli_csv(hevis_cli, "stack", flags, ["--columns", "gap_mm,force_N,status"])
    table = hevis.sweep("stack", gap_mm=[3, 4, 5], e_mm=12, b_over_a=0.5, d_over_c=0.3,
                        columns=["gap_mm", "force_N", "status"])
    assert_same(table, header, rows)


def test_thread_count_does_not_change_a_bit():
    kwargs = dict(b_over_a="lin:0.3:0.9:7", d_over_c="lin:0.2:0.6:5", gap_mm=[3.5, 4.0])
    one = hevis.sweep("stack", threads=1, **kwargs)
    two = hevis.sweep("stack", threads=2, **kwargs)
    for name in one:
        a, b = one[name], two[name]
        if a.dtype.kind == "f":
            assert np.array_equal(a.view(np.int64), b.view(np.int64)), name
        else:
            assert a.tolist() == b.tolist(), name


def test_table_is_a_read_only_mapping_of_arrays():
    table = hevis.sweep("stack", gap_mm=[3.5, 4.0], b_over_a=0.5, d_over_c=0.3, e_mm=12)
    assert len(table["gap_mm"]) == table.num_rows == 2
    assert list(table) == table.columns
    assert table["gap_mm"].tolist() == [3.5, 4.0]
    with pytest.raises(ValueError):
        table["gap_mm"][0] = 1.0
    with pytest.raises(KeyError, match="nope"):
        table["nope"]
    assert table["status"].dtype.kind == "U"
    assert "spec_hash" in table.meta and "command_line" in table.meta


def test_to_pandas_and_polars_when_installed():
    table = hevis.sweep("stack", gap_mm=[3.5, 4.0], b_over_a=0.5, d_over_c=0.3, e_mm=12)
    try:
        import pandas  # noqa: F401
    except ImportError:
        pass
    else:
        frame = table.to_pandas()
        assert list(frame.columns) == table.columns
        assert frame["force_N"].to_numpy().tolist() == table["force_N"].tolist()
        assert frame["status"].astype(str).tolist() == table["status"].tolist()
    try:
        import polars  # noqa: F401
    except ImportError:
        pass
    else:
        frame = table.to_polars()
        assert frame.columns == table.columns
        assert frame["force_N"].to_list() == table["force_N"].tolist()


def test_inputs_are_the_cli_flags(hevis_cli):
    for model in hevis.models():
        done = subprocess.run([hevis_cli, "sweep", model, "--help"], capture_output=True, text=True)
        assert done.returncode == 0
        for info in hevis.inputs(model):
            assert info.flag == "--" + info.name.replace("_", "-")
            assert info.flag + " " in done.stdout, (model, info.flag)
            assert f"[default: {info.default}]" in done.stdout, (model, info.name)
