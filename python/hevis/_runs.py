"""``sweep`` and ``optimize``: keyword arguments become the command line's spec texts, the Rust
engines run them, and the columns come back as numpy arrays in a :class:`Table`."""
from __future__ import annotations

import difflib
import math
import numbers
from collections.abc import Mapping
from typing import Any, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _hevis
from ._models import _table

#: What an input accepts: one value, a sequence or 1-d array of values (``list:``), or a spec
#: text as the command line takes it (``"lin:0.3:0.9:13"``, ``"log:1:100:5"``, a choice name).
Spec = Union[str, float, int, Sequence[Any], np.ndarray]

_DESIGN_KEYWORDS = {"sample", "samples", "seed", "columns", "threads"}


def _number_text(model: str, name: str, value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{model}: {name} must be a number, got a bool ({value!r})")
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        x = float(value)
        if math.isnan(x):
            raise ValueError(f"{model}: {name} is NaN")
        # repr is the shortest text that reads back as the same double, as the CLI's own.
        return repr(x)
    raise TypeError(
        f"{model}: {name} must be a number, a sequence of numbers or a spec text, got {type(value).__name__} ({value!r})"
    )


def _spec_text(model: str, info: dict, value: Spec) -> str:
    """The spec text the CLI's flag would be given for ``value``."""
    name = info["name"]
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (np.ndarray, list, tuple, range)):
        values = list(np.asarray(value).tolist()) if isinstance(value, np.ndarray) else list(value)
        if isinstance(value, np.ndarray) and value.ndim != 1:
            raise ValueError(
                f"{model}: {name} must be one value or a 1-d sequence, got an array of shape {value.shape}"
            )
        if not values:
            raise ValueError(f"{model}: {name} is an empty sequence")
        if info["kind"] == "choice":
            bad = [v for v in values if not isinstance(v, str)]
            if bad:
                raise TypeError(
                    f"{model}: {name} takes names ({', '.join(info['choices'])}), got {bad[0]!r}"
                )
            return "list:" + ",".join(values)
        return "list:" + ",".join(_number_text(model, name, v) for v in values)
    if info["kind"] == "choice":
        raise TypeError(
            f"{model}: {name} takes a name ({', '.join(info['choices'])}) or a list of names, got {value!r}"
        )
    return _number_text(model, name, value)


def _unknown(model: str, key: str, known: Iterable[str]) -> KeyError:
    known = sorted(known)
    close = difflib.get_close_matches(key, known, n=1)
    hint = f"; did you mean '{close[0]}'?" if close else ""
    return KeyError(f"{model}: unknown input '{key}'{hint} (inputs and options: {', '.join(known)})")


def _requests(model: str, given: Dict[str, Any]) -> Tuple[Dict[str, str], Dict[str, str]]:
    """Keyword arguments as (specs by input name, option values by option name)."""
    table = _table(model)
    by_name = {}
    for info in table["inputs"]:
        by_name[info["name"]] = info
        for alias in info["aliases"]:
            by_name[alias.replace("-", "_")] = info
    options = {o["name"]: o for o in table["options"]}
    specs: Dict[str, str] = {}
    chosen: Dict[str, str] = {}
    for key, value in given.items():
        if value is None:
            continue
        if key in by_name:
            info = by_name[key]
            if info["name"] in specs:
                raise ValueError(f"{model}: {info['name']} given twice (as {key})")
            specs[info["name"]] = _spec_text(model, info, value)
        elif key in options:
            if not isinstance(value, str):
                value = _number_text(model, key, value) if isinstance(value, numbers.Real) else value
            if not isinstance(value, str):
                raise TypeError(f"{model}: option {key} takes a text, got {value!r}")
            chosen[key] = value
        else:
            raise _unknown(model, key, list(by_name) + list(options))
    return specs, chosen


class Table(Mapping):
    """A run's columns: a read-only mapping of column name to a 1-d numpy array.

    Number columns are float64 in the column's unit (an empty CSV cell is NaN); text columns
    (choices and ``status``) are arrays of ``str``, kept as codes plus their distinct texts so
    :meth:`to_pandas`, :meth:`to_polars` and :meth:`to_arrow` make categoricals of them.
    ``meta`` holds what the files' metadata holds (``command_line``, ``spec``, ``spec_hash``,
    ``seed``, ``hevis_version``, ...).
    """

    def __init__(self, columns: List[Tuple[str, Any]], meta: Dict[str, Any]):
        self._numbers: Dict[str, np.ndarray] = {}
        self._texts: Dict[str, Tuple[np.ndarray, List[str]]] = {}
        self._order: List[str] = []
        self._decoded: Dict[str, np.ndarray] = {}
        for name, values in columns:
            self._order.append(name)
            if isinstance(values, tuple):
                self._texts[name] = values
            else:
                values.flags.writeable = False
                self._numbers[name] = values
        self.meta: Dict[str, Any] = dict(meta)

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self._numbers:
            return self._numbers[name]
        if name in self._texts:
            if name not in self._decoded:
                codes, texts = self._texts[name]
                decoded = np.asarray(texts if texts else [""], dtype=str)[codes]
                decoded.flags.writeable = False
                self._decoded[name] = decoded
            return self._decoded[name]
        raise KeyError(f"no column '{name}' (columns: {', '.join(self._order)})")

    def __iter__(self) -> Iterator[str]:
        return iter(self._order)

    def __len__(self) -> int:
        return len(self._order)

    @property
    def columns(self) -> List[str]:
        """The column names, in the order the CSV writes them."""
        return list(self._order)

    @property
    def num_rows(self) -> int:
        """Number of rows."""
        if not self._order:
            return 0
        first = self._order[0]
        return len(self._numbers[first]) if first in self._numbers else len(self._texts[first][0])

    def categories(self, name: str) -> Tuple[np.ndarray, List[str]]:
        """A text column as ``(codes, texts)``: ``texts[codes[i]]`` is row ``i``'s text."""
        return self._texts[name]

    def __repr__(self) -> str:
        model = self.meta.get("model", "?")
        return f"<hevis.{type(self).__name__} {model}: {self.num_rows} rows x {len(self)} columns ({', '.join(self._order)})>"

    def to_pandas(self):
        """A ``pandas.DataFrame`` (text columns as ``Categorical``; ``meta`` in ``attrs``)."""
        import pandas as pd

        data = {}
        for name in self._order:
            if name in self._numbers:
                data[name] = self._numbers[name]
            else:
                codes, texts = self._texts[name]
                data[name] = pd.Categorical.from_codes(codes.astype(np.int64), categories=texts)
        frame = pd.DataFrame(data, columns=self._order)
        frame.attrs.update(self.meta)
        return frame

    def to_polars(self):
        """A ``polars.DataFrame`` (text columns as ``Categorical``)."""
        import polars as pl

        series = []
        for name in self._order:
            if name in self._numbers:
                series.append(pl.Series(name, self._numbers[name]))
            else:
                series.append(pl.Series(name, self[name].tolist(), dtype=pl.Categorical))
        return pl.DataFrame(series)

    def to_arrow(self):
        """A ``pyarrow.Table`` (text columns dictionary-encoded; ``meta`` in the schema's
        metadata)."""
        import pyarrow as pa

        arrays = []
        for name in self._order:
            if name in self._numbers:
                arrays.append(pa.array(self._numbers[name], type=pa.float64()))
            else:
                codes, texts = self._texts[name]
                arrays.append(
                    pa.DictionaryArray.from_arrays(
                        pa.array(codes.astype(np.int32)), pa.array(texts, type=pa.string())
                    )
                )
        metadata = {str(k): str(v) for k, v in self.meta.items()}
        return pa.Table.from_arrays(arrays, names=self._order, metadata=metadata)


class OptimizeResult(Table):
    """An optimisation's designs (the model's columns, then ``rank``, ``crowding``,
    ``violation``), with ``history``: the hypervolume after every generation
    (``generation``, ``evaluations``, ``hypervolume`` arrays)."""

    def __init__(self, columns, history, meta):
        super().__init__(columns, meta)
        self.history: Dict[str, np.ndarray] = {name: values for name, values in history}

    @property
    def hypervolume(self) -> float:
        """The final hypervolume (in the objectives' column values, against ``meta['hv_reference']``)."""
        return float(self.meta["hypervolume"])

    @property
    def evaluations(self) -> int:
        """Model evaluations over the run."""
        return int(self.meta["evaluations"])


def _columns_text(columns: Union[None, str, Sequence[str]]) -> Optional[str]:
    if columns is None or isinstance(columns, str):
        return columns
    return ",".join(columns)


def _whole(name: str, value: Any, minimum: int = 0) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be a whole number, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {value}")
    return int(value)


def sweep(
    model: str,
    /,
    *,
    sample: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    columns: Union[None, str, Sequence[str]] = None,
    threads: Optional[int] = None,
    **inputs: Spec,
) -> Table:
    """Evaluate ``model`` over a design, as ``hevis sweep MODEL`` does, into a :class:`Table`.

    Every keyword not listed here is an input (``hevis.inputs(model)``) or an option
    (``describe(model)['options']``), named as its column and given in its flag's unit: one
    value, a sequence or 1-d array of values (swept, as ``list:``), or a spec text
    (``"lin:0.3:0.9:13"``, ``"log:1:100:5"``). Inputs not given keep their defaults. The factorial
    grid of every swept input is evaluated, or ``samples`` points drawn by ``sample``
    (``"lhs"``, ``"halton"`` or ``"sobol"``) with ``seed``. ``columns`` selects and orders the
    columns; ``threads`` defaults to every core. The values are those ``hevis sweep`` writes,
    to the bit, whatever the thread count.

    Raises ``KeyError`` for an unknown input, ``ValueError`` (the CLI's message) for a value it
    refuses, ``TypeError`` for a value of the wrong type; Ctrl-C stops the run.
    """
    specs, options = _requests(model, inputs)
    columns_list, meta, summary = _hevis._sweep(
        model,
        specs,
        options,
        sample=sample,
        samples=_whole("samples", samples, 1),
        seed=_whole("seed", seed),
        columns=_columns_text(columns),
        threads=_whole("threads", threads, 1),
    )
    table = Table(columns_list, meta)
    table.summary = summary
    return table


def optimize(
    model: str,
    /,
    *,
    minimize: Union[None, str, Sequence[str]] = None,
    maximize: Union[None, str, Sequence[str]] = None,
    constraints: Union[None, str, Sequence[str]] = None,
    population: Optional[int] = None,
    generations: Optional[int] = None,
    seed: Optional[int] = None,
    hv_reference: Optional[Sequence[float]] = None,
    select: str = "front",
    threads: Optional[int] = None,
    **inputs: Spec,
) -> OptimizeResult:
    """Multi-objective optimisation (NSGA-II) of ``model``, as ``hevis optimize MODEL`` does.

    Inputs as in :func:`sweep`: an input given a range (``"lin:A:B:N"``, ``"log:A:B:N"``, ``N``
    ignored) is a continuous decision variable, one given a sequence a discrete one, any other a
    constant; the model's defaults supply the rest (``describe(model)['optimization']``).
    ``minimize``/``maximize`` name columns; ``constraints`` are ``"COL>=VALUE"`` or
    ``"COL<=VALUE"`` texts; ``population``, ``generations`` and ``seed`` default to the CLI's;
    ``hv_reference`` is the hypervolume reference point in the objectives' column values;
    ``select`` is ``"front"`` (the final first front), ``"all"`` (the final population) or
    ``"archive"`` (the non-dominated set of every design evaluated). The same seed gives the
    same designs, to the bit, for any thread count.
    """

    def names(value):
        if value is None:
            return []
        return [value] if isinstance(value, str) else list(value)

    specs, options = _requests(model, inputs)
    reference = None
    if hv_reference is not None:
        reference = ",".join(_number_text(model, "hv_reference", v) for v in hv_reference)
    columns, history, meta = _hevis._optimize(
        model,
        specs,
        options,
        names(minimize),
        names(maximize),
        names(constraints),
        population=_whole("population", population),
        generations=_whole("generations", generations),
        seed=_whole("seed", seed),
        hv_reference=reference,
        selection=select,
        threads=_whole("threads", threads, 1),
    )
    return OptimizeResult(columns, history, meta)
