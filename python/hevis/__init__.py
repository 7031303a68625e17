"""hevis: kernels, bodies, sweeps and the optimiser of hevis on numpy arrays."""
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
)
