"""Type stubs of hevis's native module (``hevis._hevis``); the package ``hevis`` re-exports it.

Every kernel takes anything numpy converts to float64 (floats, ints, arrays of them), broadcasts
its arguments by numpy's rules, runs in Rust with the GIL released and returns float64: an array
of the broadcast shape, or a numpy float64 scalar when every argument is a scalar. A point
without a value (a NaN argument, ``m > 1``, a negative radius, ...) raises ``ValueError`` naming
the argument, its value and its index; a wrong type (complex, text, object) raises
``TypeError``; shapes that do not broadcast raise ``ValueError`` naming both shapes.
"""
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
#: A float64 array, or a numpy float64 scalar for scalar arguments.
Float = Union[np.float64, npt.NDArray[np.float64]]

__version__: str

def cel(kc: ArrayLike, p: ArrayLike, c: ArrayLike, s: ArrayLike) -> Float:
    """Bulirsch's complete elliptic integral
    ``cel(kc, p, c, s) = int_0^{pi/2} (c cos^2 t + s sin^2 t) / ((cos^2 t + p sin^2 t)
    sqrt(cos^2 t + kc^2 sin^2 t)) dt``, element by element (dimensionless).

    ``kc`` is the complementary modulus (only ``kc^2`` enters); ``p`` of either sign (Cauchy principal value for
    ``p < 0``); ``c``, ``s`` finite. ``kc = 0`` gives the infinity of the right sign where the
    integral diverges. Runs the Rust ``cel_batch`` (AVX-512, AVX2 or portable lanes)."""

def ellipk(m: ArrayLike) -> Float:
    """Complete elliptic integral of the first kind ``K(m)``, parameter ``m = k^2 <= 1``
    (scipy's convention); ``K(1) = inf``."""

def ellipe(m: ArrayLike) -> Float:
    """Complete elliptic integral of the second kind ``E(m)``, parameter ``m = k^2 <= 1``."""

def ellippi(n: ArrayLike, m: ArrayLike) -> Float:
    """Complete elliptic integral of the third kind ``Pi(n|m)``, characteristic ``n``,
    parameter ``m <= 1`` (``n > 1``: Cauchy principal value; ``n = 1``: ``inf``)."""

def cylinder_field(
    radius: ArrayLike,
    height: ArrayLike,
    polarization: ArrayLike,
    r: ArrayLike,
    z: ArrayLike,
) -> Tuple[Float, Float]:
    """``(B_r, B_z)`` in tesla of a solid cylinder magnet centred at the origin, axis along z:
    ``radius`` and ``height`` in m (non-negative), ``polarization`` ``J = mu0 M`` in T (positive
    along +z), at radii ``r`` and heights ``z`` in m. On the side surface the field is the mean
    of both sides; on an edge circle ``B_r`` is +-inf. One cylinder (scalar ``radius``,
    ``height``, ``polarization``) takes the batch kernel."""

class Magnet:
    """An axially polarized ring (or solid, ``ri = 0``) magnet, SI units, keyword arguments:
    inner and outer radius ``ri``, ``ro`` (m), height ``h`` (m), centre height ``z`` (m),
    polarization ``j = mu0 M`` (T) along +z. Frozen, hashable, comparable."""

    def __init__(self, *, ro: float, h: float, j: float, ri: float = 0.0, z: float = 0.0) -> None: ...
    @property
    def ri(self) -> float:
        """Inner radius (m)."""
    @property
    def ro(self) -> float:
        """Outer radius (m)."""
    @property
    def h(self) -> float:
        """Height (m)."""
    @property
    def z(self) -> float:
        """Centre height (m)."""
    @property
    def j(self) -> float:
        """Polarization (T), positive along +z."""
    def field(self, r: ArrayLike, z: ArrayLike, *, order: int = 8) -> Tuple[Float, Float]:
        """``(B_r, B_z)`` in tesla at radii ``r`` and heights ``z`` (m, broadcast)."""

class Coil:
    """A coil of ``turns`` turns over a rectangular section (a thin sheet when ``ri == ro``):
    inner and outer winding radius ``ri``, ``ro`` (m), height ``h`` (m), centre height ``z``
    (m), current ``current`` (A); a positive current magnetizes it along +z."""

    def __init__(
        self, *, ro: float, h: float, turns: float, current: float, ri: float = 0.0, z: float = 0.0
    ) -> None: ...
    @property
    def ri(self) -> float:
        """Inner winding radius (m)."""
    @property
    def ro(self) -> float:
        """Outer winding radius (m)."""
    @property
    def h(self) -> float:
        """Height (m)."""
    @property
    def z(self) -> float:
        """Centre height (m)."""
    @property
    def turns(self) -> float:
        """Number of turns."""
    @property
    def current(self) -> float:
        """Current (A)."""
    def field(self, r: ArrayLike, z: ArrayLike, *, order: int = 8) -> Tuple[Float, Float]:
        """``(B_r, B_z)`` in tesla at radii ``r`` and heights ``z`` (m, broadcast); a thick
        coil's radial integral uses the Gauss-Legendre rule of ``order`` points."""

Body = Union[Magnet, Coil]

def field(body: Body, r: ArrayLike, z: ArrayLike, *, order: int = 8) -> Tuple[Float, Float]:
    """``(B_r, B_z)`` in tesla of ``body`` at radii ``r`` and heights ``z`` (m, broadcast)."""

def force(lower: Body, upper: Body, *, order: int = 8) -> float:
    """The axial force in newtons on ``upper`` from ``lower`` (repulsion of an upper body
    positive). Bodies whose volumes intersect raise ``ValueError``; touching and radially
    nested bodies are valid."""

def models() -> List[str]:
    """The names of every sweepable model, in the order ``hevis sweep --help`` lists them."""

def _describe(name: str) -> Dict[str, Any]: ...
def _sweep(
    model: str,
    specs: Dict[str, str],
    options: Dict[str, str],
    sample: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    columns: Optional[str] = None,
    threads: Optional[int] = None,
) -> Tuple[List[Tuple[str, Any]], Dict[str, Any], Dict[str, Any]]: ...
def _optimize(
    model: str,
    specs: Dict[str, str],
    options: Dict[str, str],
    minimize: List[str],
    maximize: List[str],
    constraints: List[str],
    population: Optional[int] = None,
    generations: Optional[int] = None,
    seed: Optional[int] = None,
    hv_reference: Optional[str] = None,
    selection: str = "front",
    threads: Optional[int] = None,
) -> Tuple[List[Tuple[str, Any]], List[Tuple[str, Any]], Dict[str, Any]]: ...
def _sensitivity(
    model: str,
    specs: Dict[str, str],
    options: Dict[str, str],
    distributions: List[Tuple[str, str]],
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    second_order: bool = False,
    bootstrap: Optional[int] = None,
    confidence: Optional[float] = None,
    outputs: Optional[List[str]] = None,
    design: Optional[str] = None,
    samples_out: Optional[str] = None,
    threads: Optional[int] = None,
) -> Tuple[List[Tuple[str, Any]], List[Tuple[str, Any]], Dict[str, Any]]:
    """``hevis.sensitivity``'s engine (``hevis sensitivity MODEL``): ``specs`` and ``options``
    as the CLI's flag texts (in each flag's unit), ``distributions`` as ``(input,
    "normal:MEAN:SD")`` pairs; ``samples`` base points N (1024), ``seed`` (0), ``bootstrap``
    resamples (100), ``confidence`` level (0.95); ``None`` is the CLI's default. Returns the
    columns ``output, factor, S1, S1_conf, ST, ST_conf`` (dimensionless indices and interval
    half-widths), the second-order columns ``output, factor_i, factor_j, S2, S2_conf`` (empty
    without ``second_order``) and the metadata. Raises ``ValueError`` with the CLI's message."""

def _tolerance(
    model: str,
    specs: Dict[str, str],
    options: Dict[str, str],
    tolerances: List[str],
    requirements: List[str],
    distribution: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    confidence: Optional[float] = None,
    design: Optional[str] = None,
    samples_out: Optional[str] = None,
    threads: Optional[int] = None,
) -> Tuple[List[Tuple[str, Any]], Dict[str, Any]]:
    """``hevis.tolerance``'s engine (``hevis tolerance MODEL``): the nominal design of ``specs``
    (constants, in each flag's unit) built ``samples`` times (10000) with ``tolerances``
    (``"INPUT=±X%"`` or ``"INPUT=±X"`` in the flag's unit, optionally ``:normal``/``:uniform``;
    normal X is 3 sigma) scattered by ``distribution`` (``"normal"``), against
    ``requirements`` (``"COL>=V"`` in the column's unit); ``seed`` (0), ``confidence`` (0.95).
    Returns the columns ``output, nominal, mean, sd, p1, p5, p50, p95, p99, count, yield,
    yield_low, yield_high`` (each output's statistics in its unit; the yield a fraction, NaN
    without requirements) and the metadata. Raises ``ValueError`` with the CLI's message."""

def _time_cel_batch(
    kc: npt.NDArray[np.float64],
    p: npt.NDArray[np.float64],
    c: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    repeats: int,
) -> float:
    """The Rust ``cel_batch`` alone on contiguous 1-d float64 arrays of one length, timed in
    Rust: the best of ``repeats`` calls, in seconds (for the side-by-side speed check)."""
