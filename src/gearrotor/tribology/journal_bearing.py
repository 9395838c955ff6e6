"""The linearised journal bearing: the oil film's eight stiffness and damping coefficients.

For small motions (x, y) of the journal about its static equilibrium the film force is

    (F_x, F_y) = -K (x, y) - C (x', y'),  K = [[kxx, kxy], [kyx, kyy]],  C likewise

(Lund's linearised dynamic coefficients [1]).  The coefficients are taken as given: the
paper adopts them from the Journal Bearing Data-book (1989), its Table 1 [2]; the finite
elements (:mod:`gearrotor.fe`) place them at a node and the configuration
(:mod:`gearrotor.io.schema`) reads them from ``rotorN.bearings``, both through
:class:`BearingCoefficients`.

References
----------
.. [1] J. W. Lund, "Review of the concept of dynamic coefficients for fluid film journal
   bearings", ASME J. Tribol. 109(1), 37-41, 1987.
.. [2] Wang et al., Mech. Sci. 12, 677-688, 2021 (the paper), Sect. 2.1 and Table 1.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from numbers import Real

import numpy as np

__all__ = ["BearingCoefficients", "COEFFICIENT_NAMES"]


@dataclass(frozen=True, kw_only=True)
class BearingCoefficients:
    """The eight linearised coefficients of an oil film (keyword-only).

    Parameters
    ----------
    kxx, kyy : float
        Direct stiffness, >= 0 [N/m].
    cxx, cyy : float
        Direct damping, >= 0 [N s/m].
    kxy, kyx : float
        Cross-coupled stiffness, any sign; default 0 [N/m].
    cxy, cyx : float
        Cross-coupled damping, any sign; default 0 [N s/m].

    Raises
    ------
    ValueError
        A coefficient is not a finite number, or a direct one is negative (the message
        names the class and the coefficient).

    Examples
    --------
    >>> film = BearingCoefficients(kxx=1.80e8, kyy=1.74e8, cxx=2.38e5, cyy=2.34e5)
    >>> film.coefficients()["kyy"], film.kxy  # paper, Table 1; cross terms 0 by default
    (174000000.0, 0.0)
    """

    kxx: float
    kyy: float
    cxx: float
    cyy: float
    kxy: float = 0.0
    kyx: float = 0.0
    cxy: float = 0.0
    cyx: float = 0.0

    def __post_init__(self) -> None:
        owner = type(self).__name__
        for name in COEFFICIENT_NAMES:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, Real) or not np.isfinite(value):
                raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
        for name in ("kxx", "kyy", "cxx", "cyy"):
            value = getattr(self, name)
            if value < 0.0:
                raise ValueError(f"{owner}.{name} must be >= 0, got {value!r}")

    def coefficients(self) -> dict[str, float]:
        """The eight coefficients by name (those of a subclass's other fields left out)."""
        return {name: getattr(self, name) for name in COEFFICIENT_NAMES}


#: The coefficients' names in the order of the fields of :class:`BearingCoefficients`.
COEFFICIENT_NAMES = tuple(f.name for f in fields(BearingCoefficients))
