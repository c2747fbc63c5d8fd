"""Shared test set-up: hypothesis profiles and the AIRTRANS fixtures.

Hypothesis strategies for random vehicles live in ``tests/strategies.py``
(``from strategies import vehicles, symmetric_vehicles, asymmetric_vehicles``).

Profiles (``HYPOTHESIS_PROFILE=...``): ``guideride`` (default: no deadline, as
first calls may compile numba kernels), ``ci`` (the same, derandomized, so a
CI run is reproducible) and ``thorough`` (ten times the examples).
"""

from __future__ import annotations

import os
import warnings

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

import guideride as gr

matplotlib.use("Agg")

# Hypothesis writes its failure patches with libcst, whose import (where libcst is
# installed) raises a DeprecationWarning that `filterwarnings = error` would turn
# into an INTERNALERROR hiding the falsifying example. Import it once, quietly.
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    try:
        import hypothesis.extra._patching  # noqa: F401
    except ImportError:  # pragma: no cover - libcst not installed
        pass

settings.register_profile("guideride", deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("ci", parent=settings.get_profile("guideride"), derandomize=True)
settings.register_profile("thorough", parent=settings.get_profile("guideride"),
                          max_examples=1000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "guideride"))


@pytest.fixture(scope="session")
def airtrans_params() -> gr.VehicleParameters:
    """The airtrans preset."""
    return gr.airtrans()


@pytest.fixture(scope="session")
def airtrans6(airtrans_params) -> gr.LinearModel:
    """The 6-DOF linear model of the airtrans preset."""
    return gr.linearize(airtrans_params, dof=6)


@pytest.fixture(scope="session")
def airtrans4(airtrans_params) -> gr.LinearModel:
    """The 4-DOF linear model of the airtrans preset."""
    return gr.linearize(airtrans_params, dof=4)


@pytest.fixture(scope="session")
def air(airtrans_params) -> gr.VehicleParameters:
    """Short name of :func:`airtrans_params` (frequency and spectra tests)."""
    return airtrans_params


@pytest.fixture(scope="session")
def m6(airtrans6) -> gr.LinearModel:
    """Short name of :func:`airtrans6`."""
    return airtrans6
