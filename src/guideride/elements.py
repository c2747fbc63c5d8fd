"""Element laws: the constitutive relationships of the report (Part II).

Each element of the vehicle (guidewheel spring K1, guidebar stop K2,
steering link K3, funk spring K4, tyre force C, aligning torque C_t,
steering damper B_w) is a *law* ``F = law(s)`` of one scalar argument ``s``:
a deflection [m], a slip angle [rad] or an angular velocity [rad/s],
exactly the bracketed argument of the report's operators in eqs. (1)-(6).

The equations of motion (:mod:`guideride.model`) are written once in terms
of these laws. The linear model (eq. 17) is the same model with every law
replaced by its slope at the straight-path equilibrium ``s = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Law groups, in the order used by :func:`guideride.model.element_table`.
LAW_NAMES = ("k1", "k2", "k3", "k4", "c", "c_t", "b_w")


class ElementLaw:
    """Base class of an element law ``F = law(s)``.

    Subclasses implement :meth:`force` (vectorised over ``s``) and
    :meth:`slope`. ``slope(0)`` is the small-signal coefficient that the
    linear model uses.
    """

    def force(self, s):  # pragma: no cover - interface
        raise NotImplementedError

    def slope(self, s=0.0):
        """dF/ds at ``s``, by default a central difference of :meth:`force`."""
        s = np.asarray(s, dtype=float)
        h = 1e-7 * np.maximum(1.0, np.abs(s))
        return (self.force(s + h) - self.force(s - h)) / (2 * h)

    @property
    def is_linear(self) -> bool:
        return False


@dataclass(frozen=True)
class LinearLaw(ElementLaw):
    """The linear law of eq. (17): ``F = k s``.

    Parameters
    ----------
    k : float
        Slope, in the SI unit of force (or torque) per unit of ``s``.
    """

    k: float

    def force(self, s):
        return self.k * np.asarray(s, dtype=float)

    def slope(self, s=0.0):
        return np.full_like(np.asarray(s, dtype=float), self.k)

    @property
    def is_linear(self) -> bool:
        return True


def linear_laws(params) -> dict[str, ElementLaw]:
    """The linear laws of eq. (17) for a parameter set: K1 = k1 X, K2 = k2 X
    (0 for AIRTRANS), K3 = k3 X, K4 = k4 X, C = c alpha, C_t = c_t alpha,
    B_w = b_w theta'."""
    return {name: LinearLaw(float(getattr(params, name))) for name in LAW_NAMES}
