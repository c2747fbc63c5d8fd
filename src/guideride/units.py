"""Units at the boundary: parse strings with pint, keep SI inside.

A bare number is taken as SI. A string such as ``"400 lbf/in"`` is parsed
with pint and converted to the SI unit of the quantity's dimension. For the
quantities per angle (``c`` [N/rad], ``c_t`` [N m/rad], ``b_w``
[N m s/rad]) a string must carry an explicit angle unit: pint reads
``"600 lbf"`` as a force, which is dimensionally "per radian" only because
radians are dimensionless, so such strings are rejected rather than read
silently per radian. Likewise an angle unit where none belongs
(``"400 lbf*rad/in"`` for a stiffness) is an error, and an angular frequency
given for a frequency in Hz (``"10 rad/s"``) is converted with its 2 pi,
never read as Hz. A string holding only a number (``"0.35"``) is a bare
number, i.e. SI.
"""

from __future__ import annotations

import functools
import math
import numbers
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
    "angle": Dimension("angle [angle]", "rad"),
    "angular_velocity": Dimension("angular velocity [angle/time]", "rad/s"),
    "roughness_a": Dimension("roughness constant A [length]", "m"),
}

#: Power of the angle unit each dimension must carry in a string: ``-1`` for
#: the quantities per angle, ``+1`` for angles, ``0`` otherwise. pint treats
#: the radian as dimensionless, so this is checked separately from the
#: dimension: ``"600 lbf"`` for ``c`` and ``"400 lbf*rad/in"`` for ``k1``
#: are errors, not silent per-radian readings.
_ANGLE_POWER = {"angle": 1, "angular_velocity": 1}

#: Examples for the error message of a dimension that needs an angle unit.
_ANGLE_EXAMPLES = {"angle": "'2 deg' or '0.03 rad'",
                   "angular_velocity": "'0.01 rad/s' or '1 deg/s'"}

_TWO_PI = 2.0 * math.pi


def angle_power(q) -> int:
    """The net power of angle units (rad, deg, turn, ...) in a pint quantity.

    Parameters
    ----------
    q : pint.Quantity
        Any quantity of the package's registry.

    Returns
    -------
    int
        E.g. ``-1`` for ``lbf/deg``, ``+1`` for ``rad/s``, ``0`` for ``Hz``.
    """
    root = q.to_root_units()
    return int(round(dict(root.unit_items()).get("radian", 0)))


def _a(name: str) -> str:
    """``name`` with its indefinite article."""
    return ("an " if name[:1].lower() in "aeiou" else "a ") + name


def _expected_angle_power(dim: Dimension, dimension: str) -> int:
    if dim.per_angle:
        return -1
    return _ANGLE_POWER.get(dimension, 0)


def to_si(name: str, value, dimension: str) -> float:
    """Convert a boundary value to a float in SI.

    Parameters
    ----------
    name : str
        The parameter's key, used in error messages.
    value : float, int, str or pint.Quantity
        A bare number (taken as SI), a string with units (``"400 lbf/in"``),
        or a pint quantity. A string of a bare number (``"0.35"``) is a bare
        number.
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
        explicit angle unit (``"600 lbf"`` for ``c``; write ``"600 lbf/deg"``),
        an angle unit where none belongs, or a non-finite number.

    Notes
    -----
    Frequencies: ``"2 Hz"`` is 2 Hz; an angular frequency such as
    ``"10 rad/s"`` or ``"60 rpm"`` is converted with its factor 2 pi
    (``"2 pi rad/s"`` is 1 Hz), never read as Hz.
    """
    dim = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError(name, f"expected a number or a quantity string, got {value!r}")
    if isinstance(value, numbers.Real):
        out = float(value)
    else:
        reg = ureg()

        if isinstance(value, str):
            text = value.strip()
            if not text:
                raise UnitError(name, "empty string; give a number or e.g. '400 lbf/in'")
            try:
                q = reg.Quantity(text)
            except Exception as exc:  # noqa: BLE001 - pint's parser raises many kinds
                msg = " ".join(str(exc).split()) or type(exc).__name__
                raise UnitError(name, f"cannot parse {value!r} as a quantity ({msg})") from None
        elif isinstance(value, reg.Quantity):
            q = value
        elif hasattr(value, "to") and hasattr(value, "magnitude") and hasattr(value, "units"):
            q = reg.Quantity(value.magnitude, str(value.units))
        else:
            raise UnitError(name, f"expected a number or a quantity string, got {value!r}")
        if not isinstance(q, reg.Quantity):  # pint returns a plain number for "3*4"
            q = reg.Quantity(q)
        if not isinstance(q.magnitude, numbers.Real) or isinstance(q.magnitude, bool):
            raise UnitError(name, f"expected a scalar quantity, got {value!r}")
        if not q.unit_items():
            out = float(q.magnitude)  # a bare number in a string: SI
        else:
            out = _convert(name, value, q, dim, dimension)
    if not math.isfinite(out):
        raise UnitError(name, f"must be finite, got {value!r}")
    return out


def _convert(name, value, q, dim: Dimension, dimension: str) -> float:
    import pint

    units = f"{q.units:~}".replace(" ", "")
    power = angle_power(q)
    want = _expected_angle_power(dim, dimension)
    target = dim.si if dim.si else "dimensionless"
    if dimension == "frequency" and power == 1:
        # angular frequency (rad/s, rpm, turn/s): f = omega / 2 pi, stated, not silent
        try:
            return float(q.to("rad/s").magnitude) / _TWO_PI
        except pint.errors.DimensionalityError:
            raise UnitError(name, f"must be {_a(dim.name)}, got {units!r} (from {value!r})") \
                from None
    try:
        out = float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise UnitError(name, f"must be {_a(dim.name)}, got {units!r} (from {value!r})") from None
    if power != want:
        if dim.per_angle:
            raise UnitError(
                name,
                f"must be {_a(dim.name)} with an explicit angle unit "
                f"(e.g. '600 lbf/deg' or '{dim.si}'), got {value!r}",
            )
        if want == 1:
            example = _ANGLE_EXAMPLES.get(dimension, "'2 deg' or '0.03 rad'")
            raise UnitError(name, f"must be {_a(dim.name)} with an angle unit (e.g. "
                                  f"{example}), got {value!r}")
        raise UnitError(name, f"must be {_a(dim.name)} without an angle unit, got {value!r}")
    return out


def format_si(value: float, dimension: str) -> str | float:
    """Format an SI float for a parameter file: ``"1234.5 N/m"`` (a bare
    float for dimensionless numbers). ``repr`` keeps every digit so that the
    file reads back to the identical float.

    Parameters
    ----------
    value : float
        The value in SI.
    dimension : str
        A key of :data:`DIMENSIONS`.
    """
    dim = DIMENSIONS[dimension]
    if dim.si == "":
        return float(value)
    return f"{float(value)!r} {dim.si}"
