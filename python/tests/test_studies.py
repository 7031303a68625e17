"""``hevis.sensitivity`` and ``hevis.tolerance`` against ``hevis sensitivity`` and ``hevis
tolerance``'s CSV (the same rows, to the last bit, for the same options and seed), Ishigami's
indices against their closed forms, and the errors of bad studies."""
import math

import numpy as np
import pytest

import hevis
from test_sweep import assert_same, cli_rows

PI = math.pi
ISHIGAMI = dict(x1=f"lin:{-PI!r}:{PI!r}:2", x2=f"lin:{-PI!r}:{PI!r}:2", x3=f"lin:{-PI!r}:{PI!r}:2")


def ishigami_closed_forms(a=7.0, b=0.1):
    """S1 and ST of Ishigami's function (Ishigami and Homma 1990; the partial variances as
    Sobol' and Levitan 1999 give them), each x uniform on [-pi, pi]."""
    v1 = (1 + b * PI**4 / 5) ** 2 / 2
    v2 = a**2 / 8
    v13 = b**2 * PI**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return {"x1": (v1 / v, (v1 + v13) / v), "x2": (v2 / v, v2 / v), "x3": (0.0, v13 / v)}


def test_ishigami_indices_equal_the_cli_to_the_last_bit(hevis_cli):
    header, rows = cli_rows(
        hevis_cli,
        ["sensitivity", "ishigami", "--samples", "512", "--seed", "3", "--bootstrap", "50",
         "--confidence", "0.9"],
    )
    result = hevis.sensitivity("ishigami", samples=512, seed=3, bootstrap=50, confidence=0.9)
    assert header == ["output", "factor", "S1", "S1_conf", "ST", "ST_conf"]
    assert_same(result, header, rows)
    assert result.meta["runs"] == 512 * 5 and result.meta["base_points"] == 512
    assert result.second_order is None


def test_given_ranges_distributions_and_threads_equal_the_cli(hevis_cli):
    flags = ["--x1", "lin:-3:3:2", "--x3", "0.5", "--distribution", "x2=normal:0:1",
             "--samples", "256", "--second-order"]
    header, rows = cli_rows(hevis_cli, ["sensitivity", "ishigami", *flags])
    for threads in (1, 2):
        result = hevis.sensitivity(
            "ishigami", x1="lin:-3:3:2", x3=0.5, distributions={"x2": "normal:0:1"},
            samples=256, second_order=True, threads=threads,
        )
        assert_same(result, header, rows)
    assert result["factor"].tolist() == ["x1", "x2"]
    pairs = result.second_order
    assert pairs.columns == ["output", "factor_i", "factor_j", "S2", "S2_conf"]
    assert pairs["factor_i"].tolist() == ["x1"] and pairs["factor_j"].tolist() == ["x2"]


def test_ishigami_indices_match_their_closed_forms():
    result = hevis.sensitivity("ishigami", samples=4096, **ISHIGAMI)
    for factor, (s1, st) in ishigami_closed_forms().items():
        got = result.index("y", factor)
        assert abs(got["S1"] - s1) < 0.02, (factor, got, s1)
        assert abs(got["ST"] - st) < 0.02, (factor, got, st)
    assert result["S1"].dtype == np.float64


TOLERANCE_FLAGS = ["--x1", "1", "--x2", "0.5", "--x3", "0.2", "--tol", "x1=+-5%", "--tol",
                   "x3=+-0.1:uniform", "--tol", "x2=+-0.3", "--require", "y>=2.3", "--require",
                   "y<3", "--samples", "500", "--seed", "11"]


def test_tolerance_equals_the_cli_to_the_last_bit(hevis_cli):
    header, rows = cli_rows(hevis_cli, ["tolerance", "ishigami", *TOLERANCE_FLAGS])
    result = hevis.tolerance(
        "ishigami", x1=1, x2=0.5, x3=0.2,
        tol={"x1": "+-5%", "x3": "±0.1:uniform", "x2": 0.3},
        require=["y>=2.3", "y<3"], samples=500, seed=11,
    )
    assert_same(result, header, rows)
    p, low, high = result.yield_interval
    assert low <= p <= high
    assert p == result["yield"][0] and result.meta["builds"] == 500
    assert result.meta["passed"] == round(p * 500)


def test_tolerance_without_requirements_has_no_yield(hevis_cli):
    flags = ["--x1", "1", "--x2", "0.5", "--x3", "0.2", "--tol", "x1=+-0.1", "--samples", "100"]
    header, rows = cli_rows(hevis_cli, ["tolerance", "ishigami", *flags])
    result = hevis.tolerance("ishigami", x1=1, x2=0.5, x3=0.2, tol={"x1": 0.1}, samples=100)
    assert_same(result, header, rows)
    assert result.yield_interval is None and np.isnan(result["yield"]).all()


def test_unknown_model_is_a_value_error():
    with pytest.raises(ValueError, match="unknown model 'nope'"):
        hevis.sensitivity("nope")
    with pytest.raises(ValueError, match="unknown model 'nope'"):
        hevis.tolerance("nope")


def test_unknown_input_is_a_key_error():
    with pytest.raises(KeyError, match="unknown input 'x9'"):
        hevis.sensitivity("ishigami", x9="lin:0:1:2")
    with pytest.raises(KeyError, match="unknown input 'x9'"):
        hevis.sensitivity("ishigami", distributions={"x9": "normal:0:1"})
    with pytest.raises(KeyError, match="unknown input 'x9'"):
        hevis.tolerance("ishigami", x1=1, x2=0, x3=0, tol={"x9": "5%"})


def test_a_tolerance_on_a_choice_input_is_the_clis_error(hevis_cli):
    flags = dict(tau_mm=25, ks=20000, connection="star")
    done = cli_error(hevis_cli, ["tolerance", "codesign", "--tau-mm", "25", "--ks", "20000",
                                 "--connection", "star", "--tol", "connection=+-5%"])
    with pytest.raises(ValueError) as raised:
        hevis.tolerance("codesign", tol={"connection": "+-5%"}, **flags)
    assert str(raised.value) == done
    assert "connection is a choice" in done


def test_bad_studies_raise_the_clis_message(hevis_cli):
    cases = [
        (["sensitivity", "ishigami", "--samples", "8"], lambda: hevis.sensitivity("ishigami", samples=8)),
        (["sensitivity", "ishigami", "--confidence", "1.5"],
         lambda: hevis.sensitivity("ishigami", confidence=1.5)),
        (["sensitivity", "ishigami", "--outputs", "nope"],
         lambda: hevis.sensitivity("ishigami", outputs="nope")),
        (["tolerance", "ishigami", "--x2", "0", "--x3", "0", "--tol", "x2=+-1%"],
         lambda: hevis.tolerance("ishigami", x2=0, x3=0, tol={"x2": "+-1%"})),
        (["tolerance", "ishigami", "--x1", "1", "--x2", "0", "--x3", "0", "--require", "nope>1"],
         lambda: hevis.tolerance("ishigami", x1=1, x2=0, x3=0, require="nope>1")),
    ]
    for args, call in cases:
        want = cli_error(hevis_cli, args)
        with pytest.raises(ValueError) as raised:
            call()
        assert str(raised.value) == want, args


def cli_error(binary, args):
    """The message ``hevis ARGS`` prints after ``error: `` (it must fail with status 2)."""
    import subprocess

    done = subprocess.run([binary, *args, "--quiet"], capture_output=True, text=True)
    assert done.returncode == 2, (args, done.stdout, done.stderr)
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), done.stderr
    return line[len("error: "):]
