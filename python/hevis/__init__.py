"""hevis on numpy arrays: the kernels, bodies, sweeps and optimiser of hevis, a design-space
explorer for hybrid electromagnetic vibration isolation systems.

Everything runs in Rust with the GIL released; arrays go in and out without per-element Python
calls.

Kernels (float64 arrays in, float64 arrays out, numpy broadcasting):
    cel(kc, p, c, s), ellipk(m), ellipe(m), ellippi(n, m)
    cylinder_field(radius, height, polarization, r, z) -> (br, bz)   [m, T]

Bodies (SI units, keyword arguments):
    Magnet(ro=, h=, j=, ri=0, z=0), Coil(ro=, h=, turns=, current=, ri=0, z=0)
    field(body, r, z) -> (br, bz), force(lower, upper) -> N

Models (the same names, units and defaults as ``hevis sweep MODEL --help``):
    models(), inputs(model), outputs(model), describe(model)
    sweep(model, **inputs) -> Table, optimize(model, **inputs) -> OptimizeResult
    sensitivity(model, **inputs) -> SensitivityResult (Sobol indices)
    tolerance(model, tol=, require=, **inputs) -> ToleranceResult (spread and yield)

A bad value raises ValueError (or TypeError for a wrong type) with the one-line message the
command line prints; an unknown input name raises KeyError.
"""
from ._hevis import (
    Coil,
    Magnet,
    __version__,
    cel,
    cylinder_field,
    ellipe,
    ellipk,
    ellippi,
    field,
    force,
    models,
)
from ._models import Input, Output, describe, inputs, outputs
from ._runs import OptimizeResult, Table, optimize, sweep
from ._studies import SensitivityResult, ToleranceResult, sensitivity, tolerance

__all__ = [
    "Coil",
    "Input",
    "Magnet",
    "OptimizeResult",
    "Output",
    "SensitivityResult",
    "Table",
    "ToleranceResult",
    "__version__",
    "cel",
    "cylinder_field",
    "describe",
    "ellipe",
    "ellipk",
    "ellippi",
    "field",
    "force",
    "inputs",
    "models",
    "optimize",
    "outputs",
    "sensitivity",
    "sweep",
    "tolerance",
]
