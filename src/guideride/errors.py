"""Exception types of guideride.

Every error raised for bad input subclasses a builtin (``ValueError`` or
``TypeError``), in the manner of python-control's ``control.exception``, so
that callers may catch either the specific class or the builtin. Messages
name the parameter, the value received and what is allowed.
"""

from __future__ import annotations


class GuiderideError(Exception):
    """Base class of all guideride errors."""


class ParameterError(GuiderideError, ValueError):
    """A vehicle or analysis parameter is missing, unknown or out of range.

    Parameters
    ----------
    name : str
        The parameter's key (e.g. ``"k1"``).
    message : str
        What is wrong and what is allowed.
    """

    def __init__(self, name: str, message: str):
        self.name = name
        super().__init__(f"{name}: {message}")


class UnitError(ParameterError):
    """A quantity has the wrong dimension, or an unknown unit."""


class ParameterFileError(GuiderideError, ValueError):
    """A parameter or data file is malformed (bad TOML, CSV header, ...)."""


class ModelError(GuiderideError, ValueError):
    """The model cannot do what was asked (e.g. asymmetric vehicle for the
    non-dimensional groups)."""


class UnstableSystemError(ModelError):
    """The linear model has an eigenvalue with positive real part, so it has
    no stationary response (no spectrum)."""
