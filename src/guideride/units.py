"""Units at the boundary: parse strings with pint, keep SI inside.

A bare number is taken as SI. A string such as ``"400 lbf/in"`` is parsed
with pint and converted to the SI unit of the quantity's dimension. For the
quantities per angle (``c`` [N/rad], ``c_t`` [N m/rad], ``b_w``
[N m s/rad]) a string must carry an explicit angle unit: pint reads
``"600 lbf"`` as a force, which is dimensionally "per radian" only because
radians are dimensionless, so such strings are rejected rather than read
silently per radian.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from .errors import UnitError


@functools.cache
def ureg():
    """The package's pint ``UnitRegistry`` (created on first use)."""
    import pint

    reg = pint.UnitRegistry()
    return reg


@dataclass(frozen=True)
class Dimension:
    """A physical dimension with its SI unit.

    Parameters
    ----------
    name : str
        Readable name, e.g. ``"stiffness [force/length]"``.
    si : str
        The SI unit string pint converts to, e.g. ``"N/m"``.
    per_angle : bool
        True when the quantity is per angle, so strings must name an angle unit.
    """

    name: str
    si: str
    per_angle: bool = False


DIMENSIONS: dict[str, Dimension] = {
    "mass": Dimension("mass [mass]", "kg"),
    "inertia": Dimension("moment of inertia [mass*length^2]", "kg*m**2"),
    "length": Dimension("length [length]", "m"),
    "dimensionless": Dimension("dimensionless number", ""),
    "stiffness": Dimension("stiffness [force/length]", "N/m"),
    "force": Dimension("force [force]", "N"),
    "force_per_angle": Dimension("cornering coefficient [force/angle]", "N/rad", True),
    "torque_per_angle": Dimension("torque coefficient [torque/angle]", "N*m/rad", True),
    "damping_per_angle": Dimension(
        "angular damping [torque*time/angle]", "N*m*s/rad", True
    ),
    "torque": Dimension("torque [force*length]", "N*m"),
    "speed": Dimension("speed [length/time]", "m/s"),
    "time": Dimension("time [time]", "s"),
    "frequency": Dimension("frequency [1/time] (Hz)", "Hz"),
    "acceleration": Dimension("acceleration [length/time^2]", "m/s**2"),
    "angle": Dimension("angle", "rad"),
    "roughness_a": Dimension("roughness constant A [length]", "m"),
}

_ANGLE_UNITS = ("rad", "radian", "deg", "degree", "°", "arcmin", "arcsec", "grad", "turn", "rev")


def to_si(name: str, value, dimension: str) -> float:
    """Convert a boundary value to a float in SI.

    Parameters
    ----------
    name : str
        The parameter's key, used in error messages.
    value : float, int, str or pint.Quantity
        A bare number (taken as SI), a string with units (``"400 lbf/in"``),
        or a pint quantity.
    dimension : str
        A key of :data:`DIMENSIONS`.

    Returns
    -------
    float
        The value in the SI unit of ``dimension``.

    Raises
    ------
    UnitError
        Unknown unit, wrong dimension, a per-angle quantity without an
        explicit angle unit, or a non-finite number.
    """
    dim = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError(name, f"expected a number or a quantity string, got {value!r}")
    if isinstance(value, (int, float)):
        out = float(value)
    else:
        reg = ureg()
        import pint

        if isinstance(value, str):
            text = value.strip()
            if not text:
                raise UnitError(name, "empty string; give a number or e.g. '400 lbf/in'")
            if dim.per_angle and not any(a in text for a in _ANGLE_UNITS):
                raise UnitError(
                    name,
                    f"must be a {dim.name} with an explicit angle unit "
                    f"(e.g. '600 lbf/deg' or '{dim.si}'), got {value!r}",
                )
            try:
                q = reg.Quantity(text)
            except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError,
                    ValueError, TypeError, AttributeError, AssertionError) as exc:
                raise UnitError(name, f"cannot parse {value!r} as a quantity ({exc})") from None
        elif isinstance(value, reg.Quantity):
            q = value
        elif hasattr(value, "to") and hasattr(value, "magnitude"):
            q = reg.Quantity(value.magnitude, str(value.units))
        else:
            raise UnitError(name, f"expected a number or a quantity string, got {value!r}")
        try:
            if dim.si == "":
                out = float(q.to("dimensionless").magnitude)
            else:
                out = float(q.to(dim.si).magnitude)
        except pint.errors.DimensionalityError:
            raise UnitError(
                name, f"must be a {dim.name}, got {value!r}"
            ) from None
    if not math.isfinite(out):
        raise UnitError(name, f"must be finite, got {value!r}")
    return out


def format_si(value: float, dimension: str) -> str | float:
    """Format an SI float for a parameter file: ``"1234.5 N/m"`` (a bare
    float for dimensionless numbers). ``repr`` keeps every digit so that the
    file reads back to the identical float."""
    dim = DIMENSIONS[dimension]
    if dim.si == "":
        return float(value)
    return f"{float(value)!r} {dim.si}"
