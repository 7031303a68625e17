"""``sensitivity`` and ``tolerance``: keyword arguments become the command line's spec texts
and flags, the Rust studies run them, and the tables come back as numpy arrays in a
:class:`~hevis.Table`."""
from __future__ import annotations

import numbers
import os
from collections.abc import Mapping
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

from . import _hevis
from ._models import _table
from ._runs import Spec, Table, _number_text, _requests, _unknown, _whole


class SensitivityResult(Table):
    """Sobol indices, one row per (output, factor): ``output``, ``factor`` (texts), ``S1``,
    ``S1_conf``, ``ST``, ``ST_conf`` (float64; ``*_conf`` the half-width of the interval at
    ``meta['confidence']``), the rows ``hevis sensitivity MODEL`` writes. ``second_order`` holds
    ``output``, ``factor_i``, ``factor_j``, ``S2``, ``S2_conf`` when asked for (else ``None``).
    ``meta`` adds ``base_points``, ``runs``, ``factors`` (each factor's distribution),
    ``variance`` (each output's) and ``skipped`` (outputs left out, with the reason)."""

    def __init__(self, columns, second_order, meta):
        super().__init__(columns, meta)
        self.second_order: Optional[Table] = second_order

    def index(self, output: str, factor: str) -> Dict[str, float]:
        """``{'S1':, 'S1_conf':, 'ST':, 'ST_conf':}`` of ``factor`` for ``output``."""
        for k, (o, f) in enumerate(zip(self["output"], self["factor"])):
            if o == output and f == factor:
                return {c: float(self[c][k]) for c in ("S1", "S1_conf", "ST", "ST_conf")}
        raise KeyError(f"no row for output '{output}' and factor '{factor}'")


class ToleranceResult(Table):
    """A tolerance study's statistics, one row per output: ``output`` (text), ``nominal``,
    ``mean``, ``sd`` (divided by n - 1), ``p1``, ``p5``, ``p50``, ``p95``, ``p99`` (numpy's
    default quantile rule), ``count`` (builds where the output is not empty), ``yield``,
    ``yield_low``, ``yield_high`` (the same on every row; NaN without requirements), in each
    output's unit, the rows ``hevis tolerance MODEL`` writes. ``meta`` adds ``builds``,
    ``passed``, ``tolerances`` (input: (nominal, half-width, distribution)) and
    ``requirements`` (text: builds meeting it)."""

    @property
    def yield_interval(self) -> Optional[Tuple[float, float, float]]:
        """``(yield, low, high)``: the share of builds meeting every requirement and its
        Wilson interval at ``meta['confidence']``; ``None`` without requirements."""
        y = self.meta.get("yield")
        return None if y is None else tuple(float(v) for v in y)


def _texts(value: Union[None, str, Sequence[str]]) -> List[str]:
    if value is None:
        return []
    return [value] if isinstance(value, str) else list(value)


def _input_name(model: str, key: str) -> str:
    """An input's name for ``key`` (its name, a flag alias, or its flag), else ``KeyError``."""
    table = _table(model)
    by_name = {}
    for info in table["inputs"]:
        by_name[info["name"]] = info["name"]
        for alias in info["aliases"]:
            by_name[alias.replace("-", "_")] = info["name"]
    name = key.strip().lstrip("-").replace("-", "_")
    if name not in by_name:
        raise _unknown(model, key, by_name)
    return by_name[name]


def _path(value: Union[None, str, os.PathLike]) -> Optional[str]:
    return None if value is None else os.fspath(value)


def _level(value: Optional[float]) -> Optional[float]:
    if value is None:
        return None
    if isinstance(value, (bool,)) or not isinstance(value, numbers.Real):
        raise TypeError(f"confidence must be a number, got {value!r}")
    return float(value)


def sensitivity(
    model: str,
    /,
    *,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    distributions: Optional[Mapping[str, str]] = None,
    outputs: Union[None, str, Sequence[str]] = None,
    second_order: bool = False,
    bootstrap: Optional[int] = None,
    confidence: Optional[float] = None,
    design: Union[None, str, os.PathLike] = None,
    samples_out: Union[None, str, os.PathLike] = None,
    threads: Optional[int] = None,
    **inputs: Spec,
) -> SensitivityResult:
    """Sobol indices of ``model``'s outputs to its factors, as ``hevis sensitivity MODEL`` does.

    Inputs as in :func:`sweep`: every input given a range (``"lin:A:B:N"`` uniform on [A, B],
    ``"log:A:B:N"`` log-uniform, a sequence: its values equally likely; ``N`` ignored), or whose
    default is one, is a factor; the others are constants. ``distributions`` maps a factor to
    ``"normal:MEAN:SD"``, ``"uniform:A:B"`` or ``"loguniform:A:B"`` (in its flag's unit).
    ``samples`` is the base points N (default 1024, best a power of two): N (k + 2) runs for k
    factors, N (2k + 2) with ``second_order``. ``seed`` (0) seeds the Sobol scrambling and the
    bootstrap; ``bootstrap`` (100) resamples give intervals at ``confidence`` (0.95).
    ``outputs`` names the output columns analysed (default every output; one empty on some point
    is then left out, listed in ``meta['skipped']``). ``design`` reads the samples from a file in
    SALib's layout; ``samples_out`` writes every evaluated point as ``hevis sweep --design``
    would. The indices are those the CLI writes, to the bit, for any thread count.

    Raises ``KeyError`` for an unknown input (keyword or ``distributions`` key), ``ValueError``
    with the CLI's message for a study it refuses.
    """
    specs, options = _requests(model, inputs)
    dists = []
    for key, text in (distributions or {}).items():
        if not isinstance(text, str):
            raise TypeError(f"{model}: the distribution of {key} must be a text, got {text!r}")
        dists.append((_input_name(model, key), text))
    table, pairs, meta = _hevis._sensitivity(
        model,
        specs,
        options,
        dists,
        samples=_whole("samples", samples, 1),
        seed=_whole("seed", seed),
        second_order=bool(second_order),
        bootstrap=_whole("bootstrap", bootstrap),
        confidence=_level(confidence),
        outputs=None if outputs is None else _texts(outputs),
        design=_path(design),
        samples_out=_path(samples_out),
        threads=_whole("threads", threads, 1),
    )
    return SensitivityResult(table, Table(pairs, meta) if second_order else None, meta)


def _tolerance_text(model: str, key: str, value: Any) -> str:
    name = _input_name(model, key)
    if isinstance(value, str):
        return f"{name}={value}"
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return f"{name}=+-{_number_text(model, name, value)}"
    raise TypeError(
        f"{model}: the tolerance of {key} must be a text ('±5%', '+-0.2:uniform') or a number, got {value!r}"
    )


def tolerance(
    model: str,
    /,
    *,
    tol: Optional[Mapping[str, Union[str, float]]] = None,
    require: Union[None, str, Sequence[str]] = None,
    tol_distribution: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    confidence: Optional[float] = None,
    design: Union[None, str, os.PathLike] = None,
    samples_out: Union[None, str, os.PathLike] = None,
    threads: Optional[int] = None,
    **inputs: Spec,
) -> ToleranceResult:
    """A tolerance study of ``model``, as ``hevis tolerance MODEL`` does: the nominal design
    built ``samples`` times (default 10,000, at least 100) with its toleranced inputs scattered.

    Every input is a constant (the nominal design; inputs not given keep their defaults, which
    must then be constants). ``tol`` maps an input to its tolerance: ``"±5%"`` (of the nominal
    value), ``"±0.2"`` or a number ``0.2`` (in the flag's unit; ``+-`` for ``±``), optionally
    ``":normal"`` or ``":uniform"`` after it; ``tol_distribution`` (``"normal"``) is the
    distribution of one that names none. **A normal tolerance takes X as three standard
    deviations**; a uniform one is uniform on nominal ± X. ``require`` holds ``"COL>=V"``
    (``<=``, ``>``, ``<``) texts on number columns, in the column's unit: the yield is the share
    of builds meeting all of them, with Wilson's interval at ``confidence`` (0.95). ``seed`` (0)
    seeds the draws; ``design`` reads the builds from a file; ``samples_out`` writes every build.

    Raises ``KeyError`` for an unknown input (keyword or ``tol`` key), ``ValueError`` with the
    CLI's message for a study it refuses (a range where a constant is needed, a tolerance on a
    choice input, a requirement on an unknown column).
    """
    specs, options = _requests(model, inputs)
    tolerances = [_tolerance_text(model, k, v) for k, v in (tol or {}).items()]
    table, meta = _hevis._tolerance(
        model,
        specs,
        options,
        tolerances,
        _texts(require),
        distribution=tol_distribution,
        samples=_whole("samples", samples, 1),
        seed=_whole("seed", seed),
        confidence=_level(confidence),
        design=_path(design),
        samples_out=_path(samples_out),
        threads=_whole("threads", threads, 1),
    )
    return ToleranceResult(table, meta)
