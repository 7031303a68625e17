"""Each model's inputs and outputs, read from the tables the command line's flags are made of."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Optional, Tuple

from . import _hevis


@dataclass(frozen=True)
class Input:
    """A model input: a keyword argument of ``sweep`` and ``optimize`` (and a CLI flag)."""

    name: str
    """Keyword and column name (``gap_mm``)."""
    flag: str
    """The command-line flag (``--gap-mm``)."""
    help: str
    unit: str
    """The unit values are given in (``mm``); empty for a dimensionless number."""
    si_unit: str
    """The SI unit the models compute in (``m``)."""
    default: str
    """The default, as ``--help`` shows it (a value, ``lin:A:B:N`` or a choice)."""
    kind: str
    """``number`` or ``choice``."""
    domain: str
    """The admissible values, in words (``> 0``, ``one of analytic, fem``)."""
    whole: bool
    """Whether only whole numbers are admissible."""
    choices: Optional[Tuple[str, ...]]
    """The names of a choice; ``None`` for a number."""
    methods: Tuple[str, ...]
    """The methods that read it (empty: every method)."""
    aliases: Tuple[str, ...]
    """Other accepted keyword spellings."""


@dataclass(frozen=True)
class Output:
    """A model output column."""

    name: str
    help: str
    unit: str
    methods: Tuple[str, ...]


@lru_cache(maxsize=None)
def _table(model: str) -> dict:
    return _hevis._describe(model)


def describe(model: str) -> dict:
    """Everything the tables say of ``model``: ``about``, ``inputs``, ``outputs``, ``options``
    (one value for the whole run, e.g. ``preset``) and ``optimization`` (default objectives and
    search ranges of ``optimize``). Unknown models raise ``ValueError``."""
    return dict(_table(model))


def inputs(model: str) -> Tuple[Input, ...]:
    """The inputs of ``model``, in column order, with units, defaults and domains."""
    return tuple(
        Input(
            name=i["name"],
            flag=i["flag"],
            help=i["help"],
            unit=i["unit"],
            si_unit=i["si_unit"],
            default=i["default"],
            kind=i["kind"],
            domain=i["domain"],
            whole=i["whole"],
            choices=tuple(i["choices"]) if i["choices"] is not None else None,
            methods=tuple(i["methods"]),
            aliases=tuple(i["aliases"]),
        )
        for i in _table(model)["inputs"]
    )


def outputs(model: str) -> Tuple[Output, ...]:
    """The output columns of ``model`` (then ``status``, a text column)."""
    return tuple(
        Output(name=o["name"], help=o["help"], unit=o["unit"], methods=tuple(o["methods"]))
        for o in _table(model)["outputs"]
    )
