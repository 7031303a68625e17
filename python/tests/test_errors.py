"""Bad input to the model layer raises a Python exception naming the value (the CLI's one-line
message for a value it refuses)."""
import numpy as np
import pytest

import hevis


def test_unknown_model_lists_the_models():
    with pytest.raises(ValueError, match=r"unknown model 'nope' \(models: stack, "):
        hevis.sweep("nope")
    with pytest.raises(ValueError, match="nope"):
        hevis.inputs("nope")


def test_unknown_input_is_a_key_error_with_a_suggestion():
    with pytest.raises(KeyError, match="unknown input 'gapmm'; did you mean 'gap_mm'"):
        hevis.sweep("stack", gapmm=3)
    with pytest.raises(KeyError, match="gapmm"):
        hevis.optimize("stack", gapmm=3)


@pytest.mark.parametrize(
    "kwargs,error,text",
    [
        (dict(gap_mm=-3), ValueError, r"--gap-mm '-3': -3 is out of range: gap_mm must be in \(0, 10000\]"),
        (dict(gap_mm=float("nan")), ValueError, "gap_mm is NaN"),
        (dict(gap_mm=[3.0, np.nan]), ValueError, "gap_mm is NaN"),
        (dict(gap_mm="abc"), ValueError, "'abc' is not a number"),
        (dict(gap_mm=[1, "a"]), TypeError, r"gap_mm .*'a'"),
        (dict(gap_mm=True), TypeError, "bool"),
        (dict(gap_mm=[]), ValueError, "empty"),
        (dict(b_over_a=np.zeros((2, 2))), ValueError, r"shape \(2, 2\)"),
        (dict(model="xx"), ValueError, "unknown value 'xx'"),
        (dict(model=3), TypeError, "model"),
        (dict(threads=0), ValueError, "threads must be at least 1, got 0"),
        (dict(sample="foo", samples=10), ValueError, "--sample 'foo'"),
        (dict(samples=-1, sample="lhs"), ValueError, "samples"),
        (dict(seed=1.5), TypeError, "seed"),
    ],
)
def test_bad_sweep_values_are_named(kwargs, error, text):
    with pytest.raises(error, match=text):
        hevis.sweep("stack", **kwargs)


def test_bad_optimize_values_are_named():
    with pytest.raises(ValueError, match="nope"):
        hevis.optimize("suspension", minimize="nope", population=8, generations=1)
    with pytest.raises(ValueError, match="front, all or archive"):
        hevis.optimize("suspension", select="best", population=8, generations=1)
    with pytest.raises(ValueError, match="population"):
        hevis.optimize("suspension", population=2, generations=1)


def test_a_refused_run_leaves_the_interpreter_usable():
    for _ in range(3):
        with pytest.raises(ValueError):
            hevis.sweep("stack", gap_mm=-1)
    assert hevis.sweep("stack", gap_mm=4, b_over_a=0.5, d_over_c=0.3, e_mm=12).num_rows == 1
