"""Hypothesis strategies for random valid vehicles, for every test module.

Import them in a test file with ``from strategies import vehicles`` (pytest puts
``tests/`` on ``sys.path``). Every draw is a :class:`guideride.VehicleParameters`
near the AIRTRANS preset: each parameter is the preset's value times a factor
drawn log-uniformly in [0.5, 2] (``spread``), which keeps the vehicle physically
plausible. ``k2`` (0 for AIRTRANS) is either 0 or up to ``2 k1``, so that the
guidebar-stop terms are exercised; ``ell`` is any position in [-3, 3] m.

Draws are *not* filtered for stability: an unstable vehicle is as valid an input
as a stable one for every property that does not need a stationary response.
Tests that do need stability should ``assume(model.is_stable())`` and say so.

* ``vehicles()`` -- symmetric or asymmetric, at random;
* ``symmetric_vehicles()`` -- m_r = m_f, r2 = r1, n_r = n_f (the report's
  non-dimensional groups need this);
* ``asymmetric_vehicles()`` -- m_r, r2, n_r drawn independently of the front.
"""

from __future__ import annotations

import math

from hypothesis import strategies as st

import guideride as gr

#: The preset every draw is scattered around.
BASE = gr.airtrans()

#: Parameters scaled by a random factor (the rest are set explicitly below).
SCALED = ("M", "I", "m_f", "I_w", "d1", "d2", "r1", "n_f", "k1", "k3", "k4", "c", "c_t",
          "b_w", "V")
REAR = {"m_r": "m_f", "r2": "r1", "n_r": "n_f"}


def factors(spread: float = 2.0):
    """A factor drawn log-uniformly in [1/spread, spread]."""
    lo = -math.log(spread)
    return st.floats(min_value=lo, max_value=-lo, allow_nan=False).map(math.exp)


@st.composite
def vehicles(draw, symmetric: bool | None = None, spread: float = 2.0, k2: bool = True,
             base: gr.VehicleParameters = BASE) -> gr.VehicleParameters:
    """A random valid vehicle near ``base``.

    Parameters
    ----------
    symmetric : bool, optional
        True: front-rear symmetric; False: asymmetric; None: either.
    spread : float
        Each parameter lies within a factor ``spread`` of the preset's.
    k2 : bool
        Whether k2 may be non-zero (else 0 as in the report).
    base : VehicleParameters
        The vehicle to scatter around.
    """
    if symmetric is None:
        symmetric = draw(st.booleans())
    f = factors(spread)
    values = {k: getattr(base, k) * draw(f) for k in SCALED}
    for rear, front in REAR.items():
        values[rear] = values[front] if symmetric else getattr(base, rear) * draw(f)
    values["k2"] = draw(st.one_of(st.just(0.0), st.floats(0.0, 2.0).map(
        lambda x: x * values["k1"]))) if k2 else 0.0
    values["ell"] = draw(st.floats(-3.0, 3.0, allow_nan=False))
    return gr.VehicleParameters(**values, name="random")


def symmetric_vehicles(**kw):
    """Random front-rear symmetric vehicles (see :func:`vehicles`)."""
    return vehicles(symmetric=True, **kw)


def asymmetric_vehicles(**kw):
    """Random asymmetric vehicles (see :func:`vehicles`)."""
    return vehicles(symmetric=False, **kw)


#: Wall inputs u1..u4 [m], moderate.
wall_inputs = st.lists(st.floats(-0.05, 0.05, allow_nan=False), min_size=4, max_size=4)

__all__ = ["BASE", "vehicles", "symmetric_vehicles", "asymmetric_vehicles", "factors",
           "wall_inputs"]
